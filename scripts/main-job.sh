#!/usr/bin/env bash
# The main job: install what is missing, build, run the embedded default case
# (the paper's crossing as a reference solution, cases/reference.ini: ida
# with Hertz contact, the settlement in the wheel's path as the rail's line,
# a 240 m graded track): one wheel pass, then the paper's lifecycle of 2e6
# load cycles (the settlement loop with cycle jumping, docs/longterm.md), a
# synthetic measurement campaign from it that sees the settlement
# (docs/measurements.md, docs/campaign.md); draw the figures.
# Usage: scripts/main-job.sh [OUTDIR]   (default: ./results)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-"$PWD/results"}
xd="$root/build/crossdyn"
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$root/build" -j"$(nproc)" >/dev/null
mkdir -p "$out"
"$xd" run -o "$out/reference.h5"
/usr/bin/python3 "$root/postprocess/plot_pass.py" "$out/reference.h5"
# the lifecycle, with snapshots at the campaigns' cycles (the new track after
# its first axle, then 0.15, 1, 5, 15, 27.2 Mt at 22.5 t per axle: the
# paper's Fig. 12) and at those of the profile figure; at each listed cycle
# it also records the wheel's path over the sensor's 222 m measuring run,
# the truth the campaign is compared with (no log-spaced snapshots: each is
# a jump limit, and these 11 are enough for the figures)
campaign_mt=(0 0.15 1 5 15 27.2)
campaign_cycles=(1 6667 44444 222222 666667 1208889)
life="$out/reference-lifecycle.h5"
"$xd" run --set longterm.cycles=2e6 --set longterm.snapshots=2 \
  --set longterm.snapshot_cycles=1,3e3,6667,1e4,44444,1e5,222222,666667,1e6,1208889,2e6 \
  -o "$life"
/usr/bin/python3 "$root/postprocess/plot_longterm.py" \
  "$life" --cycles 1,3e3,1e4,1e5,1e6,2e6
# one synthetic measurement campaign (docs/measurements.md): at each
# campaign's snapshot 4 runs of the virtual axle-box sensor over the
# measuring run, with noise, bias and an odometer error; their trajectories
# in the default band (3-40 m); the campaign (the runs of a tonnage
# averaged) beside the simulation, the case's wear apart; its figures
mkdir -p "$out/campaign"
trajs=()
for i in "${!campaign_mt[@]}"; do
  mt=${campaign_mt[$i]}
  rec="$out/campaign/record-${mt}Mt-run%d.h5"
  "$xd" sensor "$life" --cycle "${campaign_cycles[$i]}" --quiet \
    --set "sensor.noise=0.5 m/s^2" --set "sensor.bias=0.2 m/s^2" \
    --set sensor.speed_error=0.005 --set sensor.runs=4 \
    --set "sensor.seed=$((10 * i + 1))" \
    --set record.date=2016-0$((i + 1))-01 -o "$rec"
  for r in 1 2 3 4; do
    traj="$out/campaign/trajectory-${mt}Mt-run$r.h5"
    "$xd" trajectory "$out/campaign/record-${mt}Mt-run$r.h5" --quiet -o "$traj"
    trajs+=("$traj")
  done
done
"$xd" campaign "${trajs[@]}" --compare "$life" -o "$out/campaign/campaign.h5"
/usr/bin/python3 "$root/postprocess/plot_campaign.py" "$out/campaign/campaign.h5"
echo "main job: results in $out"
