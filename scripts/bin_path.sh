#!/usr/bin/env bash
# Prints the path of the mottrack binary that `cargo build --release` makes:
# target/<host triple>/release/mottrack (.cargo/config.toml builds for an explicit target),
# under $CARGO_TARGET_DIR when that is set.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
host=$(rustc -vV | sed -n 's/^host: //p')
echo "${CARGO_TARGET_DIR:-$root/target}/$host/release/mottrack"
