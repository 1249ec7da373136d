#!/usr/bin/env bash
# The main job: install what is missing, build, run the embedded default case
# (the paper's crossing, cases/paper-consistent.ini), draw the figures.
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
echo "main job: results in $out"
