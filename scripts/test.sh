#!/usr/bin/env bash
# The test command: install what is missing, build, run the tests (labels
# unit and validation, not slow), then once more under
# -fsanitize=address,undefined (unit tests).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# --paraview: pvpython and xvfb for the ParaView test (about 2.5 min, once)
"$root/scripts/install-deps.sh" --paraview
jobs=$(nproc)
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$root/build" -j"$jobs"
(cd "$root/build" && ctest --output-on-failure -j"$jobs" -LE slow)
cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=Debug -DCROSSDYN_SANITIZE=ON >/dev/null
cmake --build "$root/build-asan" -j"$jobs"
(cd "$root/build-asan" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
   ctest --output-on-failure -j"$jobs" -L unit)
