#!/usr/bin/python3
"""The hanging sleeper's signature (issue #25 item 6; docs/measurements.md,
"A void under the crossing").

usage: /usr/bin/python3 validation/void_signature.py CROSSDYN OUTDIR

The default case (IDA, Hertz, 240 m graded track) on the bilateral bed and
on the tensionless bed over a cosine void 6 m long and 3 mm deep centred on
the nose (117..123 m): the static rail hanging over the void, one pass of
each (peak contact force, the support load at the nose and the largest over
the side zones, and where the rail closes the gap), and what the virtual
axle-box sensor sees: `crossdyn sensor` (no noise, then the main job's sensor errors)
over the measuring run 9..231 m, `crossdyn trajectory` in the campaign band
`settlement` (3-40 m). Writes OUTDIR/report.md and OUTDIR/void_signature.png.

Checks (each against an independent truth, a stated tolerance):
- the static rail over the void (exact law) rests on the bed outside it and
  hangs inside it: its sag at the nose below its far line is less than the
  void's depth, and more than the free span's own sag under its weight with
  clamped ends, q (2c)^4 / (384 EI) with 2c the part of the void deeper than
  the sag (a lower bound: the bed's edges are not clamps);
- without noise, the trajectory's dip at the nose over the void less the
  one over the bilateral bed is at least half the static sag and at most
  the void's depth (the wheel rides the loaded rail, which closes part of
  the void).
"""
import os
import subprocess
import sys

import h5py
import numpy as np

FAILS = []
VOID = ["--set", "track.bed=tensionless", "--set", "track.void_start=117m",
        "--set", "track.void_end=123m", "--set", "track.void_depth=3mm"]
NOSE, DEPTH = 120.0, 3e-3
# the main job's sensor errors (scripts/main-job.sh)
MAIN_JOB_SENSOR = ["--set", "sensor.noise=0.5 m/s^2", "--set",
                   "sensor.bias=0.2 m/s^2", "--set", "sensor.speed_error=0.005"]


def check(cond, what):
    print("%s %s" % ("ok  " if cond else "FAIL", what))
    if not cond:
        FAILS.append(what)


def cli(exe, args, cwd):
    r = subprocess.run([exe] + args, cwd=cwd, capture_output=True, text=True,
                       timeout=900)
    if r.returncode != 0:
        sys.exit("void_signature: %s failed: %s" % (" ".join(args),
                                                   r.stderr.strip()))
    return r


def near(x, v, x0):
    return v[np.argmin(np.abs(x - x0))]


def main():
    exe, out = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    os.makedirs(out, exist_ok=True)
    rows = {}
    for bed, sets in (("bilateral", []), ("void", VOID)):
        cli(exe, ["static", "-o", "static-%s.h5" % bed, "--quiet"] + sets, out)
        cli(exe, ["run", "-o", "pass-%s.h5" % bed, "--quiet"] + sets, out)
        for noise in ("0", "default"):
            rec = "rec-%s-%s.h5" % (bed, noise)
            extra = [] if noise == "0" else MAIN_JOB_SENSOR
            cli(exe, ["sensor", "pass-%s.h5" % bed, "-o", rec, "--quiet"] +
                extra, out)
            cli(exe, ["trajectory", rec, "-o", "traj-%s-%s.h5" % (bed, noise),
                      "--quiet"], out)
        with h5py.File(os.path.join(out, "pass-%s.h5" % bed), "r") as f:
            x = f["/mesh/x"][()]
            q = f["/pass/support_load_max"][()]
            F = f["/pass/contact_force"][()]
            zU = f["/pass/wheel_displacement"][()]
            xc = f["/pass/x_contact"][()]
        side = (np.abs(x - NOSE) > 3.0) & (np.abs(x - NOSE) < 8.0)
        row = {"x": x, "q": q, "xc": xc, "zU": zU, "F": F.max(),
               "q_nose": near(x, q, NOSE), "q_side": q[side].max(),
               "x_side": x[side][np.argmax(q[side])]}
        for noise in ("0", "default"):
            with h5py.File(os.path.join(out, "traj-%s-%s.h5" % (bed, noise)),
                           "r") as f:
                tx = f["/trajectory/x"][()] if "/trajectory/x" in f else None
                tz = f["/trajectory/z"][()] if "/trajectory/z" in f else None
                if tx is None:
                    keys = []
                    f.visit(keys.append)
                    sys.exit("void_signature: no /trajectory/x, z in %s"
                             % keys)
            row["tx_" + noise], row["tz_" + noise] = tx, tz
        with h5py.File(os.path.join(out, "static-%s.h5" % bed), "r") as f:
            row["sx"] = f["/static/x"][()]
            row["sz"] = f["/static/deflection"][()]
            row["sw"] = (f["/static/rail_position"][()]
                         if "/static/rail_position" in f else row["sz"])
        rows[bed] = row

    b, v = rows["bilateral"], rows["void"]
    # the static sag into the void, below the rail's line 10 m away
    sx, sw = v["sx"], v["sw"]
    far = 0.5 * (near(sx, sw, NOSE - 10.0) + near(sx, sw, NOSE + 10.0))
    sag = near(sx, sw, NOSE) - far
    EI, m, g = 2.44e7, 480.0, 9.81
    deep = sag / DEPTH  # the void deeper than the sag: 2c from the cosine
    c2 = 6.0 * (1.0 - 2.0 * np.arccos(1.0 - 2.0 * min(deep, 1.0)) / (2 * np.pi))
    clamped = m * g * c2 ** 4 / (384.0 * EI)
    check(clamped <= sag < DEPTH,
          "static: the rail sags %.3f mm into the 3 mm void, between the "
          "clamped free span's %.3f mm and the depth" % (1e3 * sag,
                                                        1e3 * clamped))

    def dip(row, key):
        tx, tz = row["tx_" + key], row["tz_" + key]
        ref = (np.abs(tx - NOSE) > 12.0) & (np.abs(tx - NOSE) < 18.0)
        return near(tx, tz, NOSE) - np.mean(tz[ref])

    d0 = dip(v, "0") - dip(b, "0")
    dn = dip(v, "default") - dip(b, "default")
    check(0.5 * sag <= d0 <= DEPTH,
          "sensor (no noise): the void deepens the trajectory's dip at the "
          "nose by %.3f mm (at least half the static sag %.3f mm, at most "
          "the depth)" % (1e3 * d0, 1e3 * sag))

    lines = [
        "# The hanging sleeper's signature",
        "",
        "`/usr/bin/python3 validation/void_signature.py build/crossdyn DIR`:"
        " the default case (IDA, Hertz) on the bilateral bed and on the "
        "tensionless bed over a cosine void 6 m long, 3 mm deep, at the "
        "nose (117..123 m).",
        "",
        "| quantity | bilateral | tensionless, void |",
        "|---|---|---|",
        "| peak contact force (kN) | %.2f | %.2f |" % (1e-3 * b["F"],
                                                   1e-3 * v["F"]),
        "| support load at the nose (kN/m) | %.2f | %.2f |"
        % (1e-3 * b["q_nose"], 1e-3 * v["q_nose"]),
        "| largest support load 3-8 m from the nose (kN/m), at x (m) | "
        "%.2f at %.2f | %.2f at %.2f |" % (1e-3 * b["q_side"], b["x_side"],
                                          1e-3 * v["q_side"], v["x_side"]),
        "| static sag into the void (mm) | - | %.3f |" % (1e3 * sag),
        "| trajectory dip at the nose, band 3-40 m, no noise (mm) | %.3f | "
        "%.3f |" % (1e3 * dip(b, "0"), 1e3 * dip(v, "0")),
        "| the same with the main job's sensor errors (mm) | %.3f | %.3f |"
        % (1e3 * dip(b, "default"), 1e3 * dip(v, "default")),
        "",
        "The void deepens the measured dip by %.3f mm without noise and "
        "%.3f mm with it; the static rail hangs %.3f mm into it, and the "
        "loaded rail closes more of it under the wheel." % (1e3 * d0,
                                                           1e3 * dn,
                                                           1e3 * sag),
    ]
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
        m_g = m * g  # the hanging weight: the self-weight line is q/k
        m = np.abs(b["x"] - NOSE) < 15
        for row, lab in ((b, "bilateral bed"), (v, "tensionless, void")):
            mm = np.abs(row["sx"] - NOSE) < 15
            ax[0].plot(row["sx"][mm], 1e3 * row["sz"][mm], label=lab)
            ax[1].plot(row["x"][m], 1e-3 * row["q"][m], label=lab)
            tx = row["tx_0"]
            mt = np.abs(tx - NOSE) < 15
            ax[2].plot(tx[mt], 1e3 * row["tz_0"][mt], label=lab)
        xg = np.linspace(117, 123, 61)
        ax[0].plot(xg, 1e3 * (0.5 * DEPTH * (1 - np.cos(
            2 * np.pi * (xg - 117) / 6)) - m_g / 1.6e7), "k:",
            label="void's bottom")
        ax[0].set_ylabel("static deflection (mm, down)\nwheel at 108 m")
        ax[0].invert_yaxis()
        ax[1].set_ylabel("support load envelope (kN/m)")
        ax[2].set_ylabel("wheel trajectory, 3-40 m (mm)")
        ax[2].set_xlabel("x (m)")
        for a in ax:
            a.legend(fontsize=8)
            a.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "void_signature.png"), dpi=110)
    except ImportError:
        print("matplotlib missing: no figure")

    if FAILS:
        print("%d check(s) failed" % len(FAILS))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
