#!/usr/bin/python3
"""Table 5 and section 4 of the seed paper through the measurement chain
(issue #23 item 5; docs/measurements.md, docs/campaign.md).

usage: /usr/bin/python3 validation/table5_chain.py CROSSDYN OUTDIR

For the laws `paper` and `paper-gradual`, on the default case
(cases/reference.ini), on the bilateral bed and on the tensionless bed
with the settlement as a gap (`settlement_in_geometry = gap`, model-notes
B1-B5; TABLE5_BEDS=bilateral or =tensionless runs one): the lifecycle to 2e6 cycles with snapshots at the
campaigns' cycles (the new track after its first axle, 1e4 axles, 0.15, 1,
5, 15, 27.2 Mt at 22.5 t per axle), then at each campaign 4 runs of the
virtual axle-box sensor with the main job's errors (noise 0.5 m/s^2, bias
0.2 m/s^2, odometer +0.5 %), their trajectories in the default band (3-40
m), and the campaign with --compare. The same readings are taken four
ways, each relative to the first campaign (the new track) and levelled on
the campaign's reference zone (-18..-12 m from the nose):

  bed truth         the settlement of the bed, /longterm/settlement, held at
                    the evaluated window's edges beyond them (K8)
  wheel-path truth  the wheel's path over the measuring run, unfiltered
                    (/longterm/wheel_trajectory at the snapshot)
  in band           the same band-passed as the measurements (campaign
                    --compare: /compare/growth_sim)
  through the chain the measured campaign (/campaign/growth)

Readings: the initial intensity (growth at the nose from 0.15 Mt to 1 Mt,
per Mt: the paper's measured campaigns start at 0.15 Mt), the overall
intensity (0.15 to 27.2 Mt, per 10 Mt), the share of the 27.2 Mt growth at
the nose reached by 0.15 Mt and by 1e4 axles, the position of the largest
growth at 27.2 Mt, and the extent of the wave before and after the nose
(where the 27.2 Mt growth exceeds 10 % of its largest, the region around
it). Writes OUTDIR/report.md and OUTDIR/table5.csv.

The check (exit 1 when missed): through the chain within 10 % of the in-band
truth for the overall intensity (the chain's own accuracy; the comparison
with the paper is reported, not asserted: it is what the study is for).
"""
import csv
import os
import subprocess
import sys

import h5py
import numpy as np

AXLE = 22500.0
CYCLES = [1, 10000, 6667, 44444, 222222, 666667, 1208889]
RUNS = 4
PAPER = {"initial (mm/Mt)": "5.5 / 7.8", "overall (mm/10 Mt)": "4.5 / 4.6",
         "share by 0.15 Mt": "- / up to 2/3", "share by 1e4 axles": "- / up to 2/3",
         "largest growth at (m)": "- / under the nose",
         "extent before (m)": "- / 5", "extent after (m)": "- / 10"}
FAILS = []


def xd(exe, args, cwd):
    p = subprocess.run([exe] + args, cwd=cwd, capture_output=True, text=True,
                       timeout=3600)
    if p.returncode != 0:
        raise RuntimeError("crossdyn %s: exit %d: %s" % (
            " ".join(args), p.returncode, p.stderr.strip()[-600:]))
    return p.stdout


# The tensionless bed with the settlement as a gap (model-notes B1-B5): the
# adaptive jumps collapse to single cycles there once sleepers at the edges
# of the gap switch between bearing and hanging from pass to pass (the
# support load's envelope changes by its whole size at such a node), so its
# lifecycle takes the calibration's fixed schedule (docs/longterm.md,
# "Sleeper voids").
BEDS = {"bilateral": [],
        "tensionless": ["--set", "track.bed=tensionless", "--set",
                        "settlement.settlement_in_geometry=gap", "--set",
                        "longterm.cycle_jump=geometric", "--set",
                        "longterm.jump_ratio=0.05"]}


def chain(exe, d, law, bed):
    life = "life.h5"
    if os.environ.get("TABLE5_REUSE") and os.path.exists(
            os.path.join(d, "camp.h5")):  # the readings again, same files
        return os.path.join(d, life), os.path.join(d, "camp.h5")
    snaps = ",".join(str(c) for c in sorted(CYCLES)) + ",2000000"
    xd(exe, ["run", "--quiet", "--set", "settlement.law=" + law, "--set",
             "longterm.cycles=2e6", "--set", "longterm.snapshots=2", "--set",
             "longterm.snapshot_cycles=" + snaps, "-o", life] + BEDS[bed], d)
    trajs = []
    for i, c in enumerate(CYCLES):
        xd(exe, ["sensor", life, "--cycle", str(c), "--quiet",
                 "--set", "sensor.noise=0.5 m/s^2", "--set",
                 "sensor.bias=0.2 m/s^2", "--set", "sensor.speed_error=0.005",
                 "--set", "sensor.runs=%d" % RUNS,
                 "--set", "sensor.seed=%d" % (100 * i + 1),
                 "-o", "rec-%d-%%d.h5" % c], d)
        for r in range(1, RUNS + 1):
            t = "traj-%d-%d.h5" % (c, r)
            xd(exe, ["trajectory", "rec-%d-%d.h5" % (c, r), "--quiet", "-o",
                     t], d)
            trajs.append(t)
    xd(exe, ["campaign"] + trajs + ["--compare", life, "--quiet", "-o",
                                    "camp.h5"], d)
    return os.path.join(d, life), os.path.join(d, "camp.h5")


def levelled(x, rows, zone):
    """rows (campaigns x nodes) less their mean over the zone, relative to
    the first (the new track)."""
    ref = (x >= zone[0]) & (x <= zone[1])
    z = rows - rows[:, ref].mean(axis=1, keepdims=True)
    return z - z[0]


def held(f, x, s):
    """The settlement line the model uses (K8): s held at the evaluated
    window's edges [x_start + m/beta, x_end - m/beta] beyond them (the bed
    outside the wheel's run carries no load in the model; the plain track
    settles alike, which no axle-box sees). x from the nose."""
    P = lambda k: float(f["/input/parameters/" + k][()])  # noqa: E731
    nose = P("geometry/nose_position")
    m_beta = P("settlement/window_margin") * (
        4.0 * P("track/bending_stiffness") / P("track/bed_stiffness")) ** 0.25
    lo = P("vehicle/x_start") + m_beta - nose
    hi = P("vehicle/x_end") - m_beta - nose
    inside = (x >= lo) & (x <= hi)
    a, b = np.argmax(inside), len(x) - 1 - np.argmax(inside[::-1])
    s = s.copy()
    s[:, :a] = s[:, a:a + 1]
    s[:, b + 1:] = s[:, b:b + 1]
    return s


def life_profiles(life, zone):
    with h5py.File(life, "r") as f:
        P = lambda k: float(f["/input/parameters/" + k][()])  # noqa: E731
        cyc = list(f["/longterm/cycle"][()])
        nose = P("geometry/nose_position")
        x = f["/mesh/x"][()] - nose
        idx = [cyc.index(float(c)) for c in sorted(CYCLES)]
        s = held(f, x, f["/longterm/settlement"][()][idx])
        w = f["/longterm/wheel_trajectory"][()][idx]
    keep = (x >= -20.0) & (x <= 20.0)
    return x[keep], levelled(x, s, zone)[:, keep], levelled(x, w, zone)[:, keep]


def readings(x, g, mt):
    """The Table 5 readings of growth profiles g (campaigns by tonnage)."""
    j = int(np.argmin(np.abs(x)))
    D = g[:, j]
    k = {m: i for i, m in enumerate(mt)}
    last = g[-1]
    i_max = int(np.argmax(last))
    above = last > 0.1 * last[i_max]
    a = i_max
    while a > 0 and above[a - 1]:
        a -= 1
    b = i_max
    while b + 1 < len(x) and above[b + 1]:
        b += 1
    return {
        "initial (mm/Mt)": (D[k[1.0]] - D[k[0.15]]) / (1.0 - 0.15) * 1e3,
        "overall (mm/10 Mt)": (D[k[27.2]] - D[k[0.15]]) / (27.2 - 0.15)
                              * 1e4,
        "share by 0.15 Mt": D[k[0.15]] / D[k[27.2]],
        "share by 1e4 axles": D[k["1e4"]] / D[k[27.2]],
        "largest growth at (m)": x[i_max],
        "extent before (m)": -x[a],
        "extent after (m)": x[b],
    }


def over_life(life, zone):
    """Per snapshot: the trough's depth at the nose (the settlement line,
    held beyond the window's edges as the bed truth is, levelled on the
    reference zone, relative to the new track), its extent before and
    after the nose (where it exceeds 10 % of its largest within 20 m), and
    the support-load envelope of the snapshot's pass at the nose and its
    largest 3-8 m from the nose (the side zones)."""
    with h5py.File(life, "r") as f:
        P = lambda k: float(f["/input/parameters/" + k][()])  # noqa: E731
        cyc = f["/longterm/cycle"][()]
        x = f["/mesh/x"][()] - P("geometry/nose_position")
        s = held(f, x, f["/longterm/settlement"][()])
        q = f["/longterm/support_load_max"][()]
    ref = (x >= zone[0]) & (x <= zone[1])
    g = s - s[:, ref].mean(axis=1, keepdims=True)
    g = g - g[0]
    keep = np.abs(x) <= 20.0
    side = (np.abs(x) >= 3.0) & (np.abs(x) <= 8.0)
    j = int(np.argmin(np.abs(x)))
    out = []
    for i in range(len(cyc)):
        gi = np.where(keep, g[i], -np.inf)
        i_max = int(np.argmax(gi))
        above = gi > 0.1 * gi[i_max]
        a = b = i_max
        while a > 0 and above[a - 1]:
            a -= 1
        while b + 1 < len(x) and above[b + 1]:
            b += 1
        grown = gi[i_max] > 0.0  # the first snapshot is the reference
        out.append((cyc[i], cyc[i] * AXLE / 1e9, g[i, j] * 1e3,
                    -x[a] if grown else np.nan, x[b] if grown else np.nan,
                    q[i, j] * 1e-3, q[i, side].max() * 1e-3))
    return out


def study(exe, out, law, bed):
    d = os.path.join(out, law if bed == "bilateral" else law + "-" + bed)
    os.makedirs(d, exist_ok=True)
    life, camp = chain(exe, d, law, bed)
    with h5py.File(camp, "r") as f:
        xc = f["/campaign/x_from_nose"][()]
        meas = f["/campaign/growth"][()]
        sim = f["/compare/growth_sim"][()]
        ga = f["/campaign"].attrs
        zone = (float(ga["reference_start"]), float(ga["reference_end"]))
        wear = f["/compare/wear_nose_depth"][()]
    xl, bed, wheel = life_profiles(life, zone)
    mt = []
    for c in sorted(CYCLES):
        mt.append("1e4" if c == 10000 else
                  (0.0 if c == 1 else round(c * AXLE / 1e9, 2)))
    cols = {"bed truth": readings(xl, bed, mt),
            "wheel-path truth": readings(xl, wheel, mt),
            "in band": readings(xc, sim, mt),
            "through the chain": readings(xc, meas, mt)}
    return cols, wear[-1], over_life(life, zone)


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    exe, out = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    os.makedirs(out, exist_ok=True)
    lines = ["# Table 5 and section 4 through the chain (issue #23 item 5)",
             "", "`/usr/bin/python3 validation/table5_chain.py CROSSDYN "
             "OUTDIR` on the default case (cases/reference.ini); each column "
             "relative to the new track, levelled on -18..-12 m from the "
             "nose; paper: theory / measured (model-notes, Table 5 and "
             "section 4). The study's docstring defines every reading.", ""]
    rows = []
    beds = os.environ.get("TABLE5_BEDS", "bilateral,tensionless").split(",")
    for law, bed in [(law, bed) for bed in beds
                     for law in ("paper", "paper-gradual")]:
        lines += ["## law = %s, bed = %s" % (law, bed), ""]
        try:
            cols, wear, life_rows = study(exe, out, law, bed)
        except RuntimeError as e:  # reported, and the study exits 1
            lines += ["The lifecycle failed: `%s`" % str(e).replace("\n", " "),
                      ""]
            FAILS.append("%s, %s: %s" % (law, bed, e))
            continue
        lines += [
                  "| quantity | paper | bed truth | wheel-path truth | in band "
                  "(3-40 m) | through the chain |", "|---|---|---|---|---|---|"]
        for q in PAPER:
            v = [cols[c][q] for c in ("bed truth", "wheel-path truth",
                                      "in band", "through the chain")]
            lines.append("| %s | %s | %s |" % (q, PAPER[q], " | ".join(
                "%.3g" % e for e in v)))
            rows.append([law, bed, q, PAPER[q]] + ["%.6g" % e for e in v])
        o_band = cols["in band"]["overall (mm/10 Mt)"]
        o_meas = cols["through the chain"]["overall (mm/10 Mt)"]
        ok = abs(o_meas - o_band) <= 0.1 * abs(o_band)
        lines += ["", "The chain's overall intensity against the in-band "
                  "truth: %.3g against %.3g mm per 10 Mt (%+.1f %%, tolerance "
                  "10 %%): %s. The case's wear bump alone grows %.3f mm at "
                  "the nose by 27.2 Mt in the band (in every column but the "
                  "bed's)." % (o_meas, o_band, 100 * (o_meas / o_band - 1),
                               "ok" if ok else "MISSED", wear * 1e3), ""]
        if not ok:
            FAILS.append(law + ", " + bed)
        lines += ["Over the life (the bed's settlement, levelled and relative "
                  "to the new track; side zones 3-8 m from the nose):", "",
                  "| cycle | Mt | depth at the nose (mm) | extent before (m) "
                  "| extent after (m) | support load at the nose (kN/m) | "
                  "largest 3-8 m from it (kN/m) |",
                  "|---|---|---|---|---|---|---|"]
        for r in life_rows:
            lines.append("| %.0f | %.3g | %.3f | %.2f | %.2f | %.2f | %.2f |"
                         % r)
        lines.append("")
    with open(os.path.join(out, "table5.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["law", "bed", "quantity", "paper", "bed_truth",
                    "wheel_path_truth",
                    "in_band", "through_chain"])
        w.writerows(rows)
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
