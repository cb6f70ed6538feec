#!/bin/sh
# The gap a landing portion leaves, and the filling run's first 10 s
# without and with gap closing (docs/scenarios.md §4). Needs a release
# build (cargo build --release) and Python 3 with numpy and matplotlib.
# About 5 min on 2 threads.
set -e
here=$(dirname "$0")
mpm=${MPM:-$here/../../../target/release/mpm}
out=${OUT:-/tmp/silo-mpm-gap}
rm -rf "$out" && mkdir -p "$out"
"$mpm" run "$here/drops.ron" --out "$out/drops" > "$out/drops.log"
filling="$here/../../../scenarios/filling.ron"
sed 's/t_end: 45.0/t_end: 10.0/' "$filling" > "$out/with.ron"
sed 's/gap_closing: Some((time: 0.05, tolerance: 0.2))/gap_closing: None/' "$out/with.ron" > "$out/without.ron"
"$mpm" run "$out/without.ron" --out "$out/without" > "$out/without.log"
"$mpm" run "$out/with.ron" --out "$out/with" > "$out/with.log"
python3 "$here/gap.py" "$out" "$here/gap-closing.png"
