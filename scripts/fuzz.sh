#!/usr/bin/env bash
# Fuzz the readers of outside input (docs/fuzzing.md): build the libFuzzer
# targets with clang in build-fuzz (library and targets only), then run each
# for SECONDS (default 60; 0 = no time limit) on a copy of its seed corpus
# (fuzz/corpus/<target>, left as it is) with its dictionary and the LSan
# suppressions. Arguments after `--` go to every target, e.g.
#   bash scripts/fuzz.sh 0 -- -runs=10000000
# XD_FUZZ_TARGETS="fuzz_case fuzz_table" picks targets. Prints each target's
# executions; exits non-zero on any finding (crash, sanitizer report, leak,
# timeout, out of memory). A finding's input is in build-fuzz/fuzz-run/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=60
if [ $# -gt 0 ] && [ "$1" != "--" ]; then seconds=$1; shift; fi
if [ $# -gt 0 ] && [ "$1" = "--" ]; then shift; fi
extra=("$@")
case "$seconds" in
  ''|*[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number, got '$seconds'" >&2; exit 2 ;;
esac

# clang 14 and its runtime (libFuzzer is in libclang-rt-14-dev, which
# clang-14 only recommends); apt-get update only when something is missing
pkgs=(clang-14 libclang-rt-14-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "fuzz.sh: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
"$root/scripts/install-deps.sh"

build="$root/build-fuzz"
cmake -S "$root" -B "$build" -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCROSSDYN_FUZZ=ON \
  -DCROSSDYN_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" --target fuzzers -j"$(nproc)"

declare -A max_len=([fuzz_case]=4096 [fuzz_table]=4096 [fuzz_restart]=512 [fuzz_record]=4096
                 [fuzz_trajectory]=512)
declare -A dict=([fuzz_case]="$root/fuzz/case.dict" [fuzz_table]="$root/fuzz/table.dict"
              [fuzz_restart]="" [fuzz_record]="$root/fuzz/record.dict" [fuzz_trajectory]="")
# the HDF5 targets: a smaller ASan quarantine keeps HDF5's many small blocks
# on resident pages (twice the executions/s); 64 MiB still holds far more
# than one execution frees
declare -A asan=([fuzz_case]="" [fuzz_table]="" [fuzz_restart]="quarantine_size_mb=64"
              [fuzz_record]="quarantine_size_mb=64" [fuzz_trajectory]="quarantine_size_mb=64")
read -r -a targets <<<"${XD_FUZZ_TARGETS:-fuzz_case fuzz_table fuzz_restart fuzz_record fuzz_trajectory}"

run="$build/fuzz-run"
rm -rf "$run"
mkdir -p "$run"
status=0
summary=()
for t in "${targets[@]}"; do
  [ -n "${max_len[$t]+x}" ] || { echo "fuzz.sh: unknown target '$t'" >&2; exit 2; }
  work="$run/$t"
  mkdir -p "$work/corpus"
  cp "$root/fuzz/corpus/$t/"* "$work/corpus/"
  args=(-max_total_time="$seconds" -max_len="${max_len[$t]}" -timeout=10
        -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/")
  [ -z "${dict[$t]}" ] || args+=(-dict="${dict[$t]}")
  echo "fuzz.sh: $t for ${seconds} s (log $work.log)"
  rc=0
  ASAN_OPTIONS="${asan[$t]:+${asan[$t]}:}detect_leaks=1" \
  LSAN_OPTIONS="suppressions=$root/fuzz/lsan.supp:print_suppressions=0" \
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    "$build/fuzz/$t" "${args[@]}" ${extra[@]+"${extra[@]}"} "$work/corpus" \
    >"$work.log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work.log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work.log" | tail -1)
  if [ -z "$execs" ]; then # stopped by a finding: the last status line
    execs=$(grep -oE '^#[0-9]+' "$work.log" | tail -1 | tr -d '#')
  fi
  if [ "$rc" -eq 0 ]; then
    summary+=("$t: ${execs:-?} executions (${rate:-?}/s), no finding")
  else
    status=1
    found=$(find "$work" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' \
              -o -name 'timeout-*' -o -name 'oom-*' \) | tr '\n' ' ')
    summary+=("$t: FINDING after ${execs:-?} executions (exit $rc); input: ${found:-none written}")
    echo "fuzz.sh: $t found something; the end of $work.log:" >&2
    grep -vE '^#[0-9]+ +(NEW|REDUCE|pulse)|^	NEW_FUNC' "$work.log" | tail -40 >&2
  fi
done
printf 'fuzz.sh: %s\n' "${summary[@]}"
exit "$status"
