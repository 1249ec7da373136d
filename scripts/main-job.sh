#!/usr/bin/env bash
# The main job: install what is missing, build, run the embedded default case
# (the paper's crossing, cases/paper-consistent.ini): one wheel pass, then the
# paper's lifecycle of 2e6 load cycles (the settlement loop with cycle
# jumping, docs/longterm.md), a synthetic measurement campaign from it
# (docs/measurements.md); draw the figures.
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
# the lifecycle, with snapshots also at the synthetic campaigns' cycles
# (0.15, 1, 5, 15, 27.2 Mt at 22.5 t per axle: the paper's Fig. 12)
campaign_mt=(0.15 1 5 15 27.2)
campaign_cycles=(6667 44444 222222 666667 1208889)
life="$out/paper-consistent-lifecycle.h5"
"$root/build/crossdyn" run --set longterm.cycles=2e6 \
  --set longterm.snapshot_cycles=3e3,6667,1e4,44444,1e5,222222,666667,1e6,1208889,2e6 \
  -o "$life"
/usr/bin/python3 "$root/postprocess/plot_longterm.py" \
  "$life" --cycles 1,3e3,1e4,1e5,1e6,2e6
# one synthetic measurement campaign (docs/measurements.md): the virtual
# axle-box sensor at each campaign's snapshot, with noise, then the
# trajectories, the campaign beside the simulation, and its figure
mkdir -p "$out/campaign"
trajs=()
for i in "${!campaign_mt[@]}"; do
  mt=${campaign_mt[$i]}
  rec="$out/campaign/record-${mt}Mt.h5"
  traj="$out/campaign/trajectory-${mt}Mt.h5"
  "$root/build/crossdyn" sensor "$life" --cycle "${campaign_cycles[$i]}" \
    --set "sensor.noise=0.5 m/s^2" --set "sensor.bias=0.2 m/s^2" \
    --set sensor.speed_error=0.005 --set "sensor.seed=$((i + 1))" \
    --set record.date=2016-0$((i + 1))-01 -o "$rec"
  "$root/build/crossdyn" trajectory "$rec" -o "$traj"
  trajs+=("$traj")
done
"$root/build/crossdyn" campaign "${trajs[@]}" --compare "$life" \
  -o "$out/campaign/campaign.h5"
/usr/bin/python3 "$root/postprocess/plot_campaign.py" "$out/campaign/campaign.h5"
echo "main job: results in $out"
