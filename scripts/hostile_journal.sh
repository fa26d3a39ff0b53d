#!/usr/bin/env bash
# Writes a hostile tune journal of about SIZE_MB megabytes of part lines, for measuring the
# journal reader's memory (e.g. /usr/bin/time -f %M mottrack tune merge OUT --out DIR).
# MODE "header": one split header of SIZE_MB whose last part ends it (a JSON string that long);
# MODE "tail": the header line of JOURNAL, then SIZE_MB of part lines that never end.
# Usage: scripts/hostile_journal.sh header SIZE_MB OUT
#        scripts/hostile_journal.sh tail SIZE_MB OUT JOURNAL
set -euo pipefail
mode=${1:?header or tail}
size_mb=${2:?size in MB}
out=${3:?output file}
part=$(head -c 262144 /dev/zero | tr '\0' y)
count=$((size_mb * 1000000 / 262155))
{
    case $mode in
    header) printf '{"part":"{\\"header\\":{\\"mottrack_tune\\":2,\\"space_origin\\":\\"%s"}\n' "$part" ;;
    tail) head -n 1 "${4:?journal whose header to use}" ;;
    *) echo "unknown mode $mode" >&2 && exit 2 ;;
    esac
    for _ in $(seq 2 "$count"); do printf '{"part":"%s"}\n' "$part"; done
    if [ "$mode" = header ]; then printf '{"part":"\\"}}","end":true}\n'; fi
} >"$out"
