#!/usr/bin/env bash
# Writes a hostile tune journal of about SIZE_MB megabytes of part lines, for measuring the
# journal reader's memory (e.g. /usr/bin/time -f %M mottrack tune merge OUT --out DIR).
# MODE "header": one split header of SIZE_MB whose last part ends it (a JSON string that long);
# MODE "tail": the header line of JOURNAL, then SIZE_MB of part lines that never end;
# MODE "list": the header line of JOURNAL, then one trial record of SIZE_MB whose params are
# one list of small numbers ("1,1,1,..."), as whole part lines.
# Usage: scripts/hostile_journal.sh header SIZE_MB OUT
#        scripts/hostile_journal.sh tail|list SIZE_MB OUT JOURNAL
set -euo pipefail
mode=${1:?header, tail or list}
size_mb=${2:?size in MB}
out=${3:?output file}
part=$(head -c 262144 /dev/zero | tr '\0' y)
if [ "$mode" = list ]; then part=$(printf '1,%.0s' $(seq 131072)); fi
count=$((size_mb * 1000000 / 262155))
{
    case $mode in
    header) printf '{"part":"{\\"header\\":{\\"mottrack_tune\\":2,\\"space_origin\\":\\"%s"}\n' "$part" ;;
    tail) head -n 1 "${4:?journal whose header to use}" ;;
    list)
        head -n 1 "${4:?journal whose header to use}"
        printf '{"part":"{\\"trial\\":0,\\"params\\":["}\n'
        ;;
    *) echo "unknown mode $mode" >&2 && exit 2 ;;
    esac
    for _ in $(seq 2 "$count"); do printf '{"part":"%s"}\n' "$part"; done
    if [ "$mode" = header ]; then printf '{"part":"\\"}}","end":true}\n'; fi
    if [ "$mode" = list ]; then printf '{"part":"1],\\"combined\\":[],\\"sequences\\":[]}","end":true}\n'; fi
} >"$out"
