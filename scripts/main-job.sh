#!/usr/bin/env bash
# The main job: install what is missing, build, run the embedded default case
# (the paper's crossing, cases/paper-consistent.ini): one wheel pass, then the
# paper's lifecycle of 2e6 load cycles (the settlement loop with cycle
# jumping, docs/longterm.md); draw the figures.
# Usage: scripts/main-job.sh [OUTDIR]   (default: ./results)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-"$PWD/results"}
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$root/build" -j"$(nproc)" >/dev/null
mkdir -p "$out"
"$root/build/crossdyn" run -o "$out/paper-consistent.h5"
/usr/bin/python3 "$root/postprocess/plot_pass.py" "$out/paper-consistent.h5"
"$root/build/crossdyn" run --set longterm.cycles=2e6 \
  --set longterm.snapshot_cycles=3e3,1e4,1e5,1e6,2e6 \
  -o "$out/paper-consistent-lifecycle.h5"
/usr/bin/python3 "$root/postprocess/plot_longterm.py" \
  "$out/paper-consistent-lifecycle.h5" --cycles 1,3e3,1e4,1e5,1e6,2e6
echo "main job: results in $out"
