#!/usr/bin/env bash
# The worked example of docs/calibration.md: a synthetic crossing measured
# eleven times, the settlement constants fitted to the campaign, and the
# tonnage at a maintenance limit predicted with its band.
#
#   1. the "truth": a lifecycle with plastic_constant 0.12 mm^2/N and
#      viscoplastic_constant -5e-6 (not the defaults 0.16 and -3e-6);
#   2. its measurements: crossdyn sensor (0.5 m/s^2 noise), trajectory and
#      campaign at 5e3 cycles and every 5e4 cycles to 5e5;
#   3. crossdyn calibrate of both constants from the defaults;
#   4. crossdyn predict of the tonnage at a nose settlement of 12 mm, with
#      the band of 20 parameter samples, and its figure.
#
# Usage: scripts/calibration-example.sh [OUTDIR]   (default ./calibration;
# needs a build: scripts/main-job.sh or cmake; about 10 minutes on 2 cores,
# under mpirun -n 2 when MPIEXEC is set, e.g. MPIEXEC="mpirun -n 2
# --oversubscribe --allow-run-as-root")
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-"$PWD/calibration"}
cx="$root/build/crossdyn"
mpi=(${MPIEXEC:-})
mkdir -p "$out"
cd "$out"
# the synthetic crossing (docs/calibration.md, "Worked example"): a longer
# approach than the default case, so that the records reach the reference
# zone 8-11 m before the nose
geom=(--set track.length=45m --set vehicle.x_end=40m
      --set geometry.nose_position=25m --set track.dx=40mm
      --set settlement.settlement_in_geometry=rail
      --set longterm.cycle_jump=geometric)
cycles=(5000 50000 100000 150000 200000 250000 300000 350000 400000 450000
        500000)
snaps=$(IFS=,; echo "${cycles[*]}")
"$cx" run "${geom[@]}" --set "settlement.plastic_constant=0.12 mm^2/N" \
  --set settlement.viscoplastic_constant=-5e-6 \
  --set "longterm.cycles=${cycles[-1]}" --set longterm.snapshots=1 \
  --set "longterm.snapshot_cycles=$snaps" -o truth.h5 -q
trajs=()
for i in "${!cycles[@]}"; do
  c=${cycles[$i]}
  "$cx" sensor truth.h5 --cycle "$c" --set "sensor.noise=0.5 m/s^2" \
    --set "sensor.seed=$((i + 1))" -o "record-$c.h5" -q
  "$cx" trajectory "record-$c.h5" -o "trajectory-$c.h5" -q
  trajs+=("trajectory-$c.h5")
done
"$cx" campaign "${trajs[@]}" -o campaign.h5 \
  --set campaign.reference_start=-11m --set campaign.reference_end=-8m
"${mpi[@]}" "$cx" calibrate default campaign.h5 "${geom[@]}" \
  --fit settlement.plastic_constant,settlement.viscoplastic_constant \
  --set calibrate.model=sensor -o fit.h5
"${mpi[@]}" "$cx" predict fit.h5 --limit "nose_settlement=12 mm" \
  --set predict.cycles=2e6 \
  --set "predict.daily_tonnage=60000 t/day" -o prediction.h5
/usr/bin/python3 "$root/postprocess/plot_predict.py" prediction.h5 \
  -o prediction.png
echo "calibration example: results in $out (fit.h5, fit.ini, prediction.h5, prediction.png)"
