#!/usr/bin/env bash
# Reproduction of the seed paper's section 4 (Fig. 10-12, Table 5) for both
# presets, paper-consistent and paper-literal, and the base run of the
# default case, reference: every lifecycle run to 2e6 cycles, one at a
# time, under `nice` (docs/reproduction.md).
#
#   bash validation/reproduction/run.sh [DIR]      (default build/reproduction)
#   /usr/bin/python3 postprocess/plot_reproduction.py DIR
#
# Writes DIR/<preset>_<variant>.h5, DIR/<preset>_<variant>.log (the program's
# messages) and DIR/runs.csv (one line per run: the settings, the exit code,
# the wall time in s, the commit, the program's sha1: the program may be
# rebuilt between two runs, the figures script warns when runs differ). Every run is redone each time (the
# program's defaults may change). Environment:
#   ONLY=REGEX       run only the runs whose name matches REGEX; the lines of
#                    the other runs are kept from the previous runs.csv
#   SKIP_EXISTING=1  keep runs that finished (rc 0 in the previous runs.csv)
#   TIMEOUT=S        bound each run to S seconds (default 900; rc 124)
#   CROSSDYN=PATH    the program (default build/crossdyn)
set -u
here=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-$here/build/reproduction}
mkdir -p "$out"
out=$(cd "$out" && pwd)
bin=${CROSSDYN:-$here/build/crossdyn}
[ -x "$bin" ] || { echo "run.sh: $bin missing: cmake --build $here/build -j2" >&2; exit 1; }
timeout_s=${TIMEOUT:-900}
csv=$out/runs.csv
old=$out/runs.csv.old
rm -f "$old"
[ -f "$csv" ] && mv -f "$csv" "$old"
echo "name,preset,speed_kmh,dx_mm,curvature_length_m,extra,rc,wall_s,git_commit,binary_sha1,started_utc" > "$csv"

cycles=2e6
snaps=3e3,1e4,1e5,1e6,2e6
commit=$(git -C "$here" rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
[ -n "$(git -C "$here" status --porcelain -- src include 2>/dev/null)" ] && commit="$commit+dirty"

# name-suffix preset speed(km/h) dx(mm) curvature_length(m) [extra --set]
# The jump controller the numbers of docs/reproduction.md were made with
# (the defaults of that day), pinned so that a rerun reproduces them; the
# default since then (cycle_jump = settled, max_change 0.02) changes the
# settlement by less than 1 % (docs/longterm.md).
controller="--set longterm.cycle_jump=adaptive --set longterm.max_change=0.01"
runs=()
for p in paper-consistent paper-literal; do
  runs+=("base $p 100 10 4")
done
# the default case (ida, Hertz, `rail`, the 240 m graded track: issue #23),
# its base run with the same controller
runs+=("base reference 100 10 4")
for p in paper-consistent paper-literal; do
  for v in 80 120 160; do runs+=("v$v $p $v 10 4"); done
  for d in 20 40; do runs+=("dx$d $p 100 $d 4"); done
  for l in 5 3; do runs+=("ell$l $p 100 10 $l"); done
done
# the jump controller's tolerance, 10x tighter than the default 1e-2
# (numerical check: both base runs, and the two runs whose nose
# settlement steps late in life)
runs+=("tol1e-3 paper-consistent 100 10 4 longterm.tolerance=1e-3")
runs+=("v160-tol1e-3 paper-consistent 160 10 4 longterm.tolerance=1e-3")
runs+=("tol1e-3 paper-literal 100 10 4 longterm.tolerance=1e-3")
runs+=("dx40-tol1e-3 paper-literal 100 40 4 longterm.tolerance=1e-3")

keep_old() {  # copy the previous runs.csv line of run $1, if any
  [ -f "$old" ] && grep "^$1," "$old" | tail -1 >> "$csv"
}

for r in "${runs[@]}"; do
  set -- $r
  preset=$2; name=${preset}_$1; v=$3; d=$4; l=$5; extra=${6:-}
  if [ -n "${ONLY:-}" ] && ! [[ $name =~ $ONLY ]]; then keep_old "$name"; continue; fi
  h5=$out/$name.h5
  if [ "${SKIP_EXISTING:-0}" = 1 ] && [ -f "$h5" ] && [ -f "$old" ] &&
     grep "^$name," "$old" | tail -1 | awk -F, '{exit !($7 == 0)}'; then
    keep_old "$name"
    echo "$name: kept"
    continue
  fi
  rm -f "$h5"
  xs=()
  [ -n "$extra" ] && xs=(--set "$extra")
  sha=$(sha1sum "$bin" | cut -c1-12)   # the program may be rebuilt meanwhile
  start=$(date -u +%Y-%m-%dT%H:%M:%SZ)
  t0=$(date +%s.%N)
  nice -n 10 timeout "$timeout_s" "$bin" run "$here/cases/$preset.ini" --quiet \
    --set longterm.cycles=$cycles --set "longterm.snapshot_cycles=$snaps" \
    $controller \
    --set "vehicle.speed=$v km/h" --set "track.dx=$d mm" \
    --set "settlement.curvature_length=$l m" "${xs[@]}" \
    -o "$h5" > "$out/$name.log" 2>&1
  rc=$?
  t1=$(date +%s.%N)
  wall=$(echo "$t1 - $t0" | bc)
  printf '%s,%s,%s,%s,%s,%s,%s,%.1f,%s,%s,%s\n' "$name" "$preset" "$v" "$d" "$l" \
    "$extra" "$rc" "$wall" "$commit" "$sha" "$start" >> "$csv"
  echo "$name: rc $rc, ${wall%.*} s"
done
rm -f "$old"
