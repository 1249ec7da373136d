#!/usr/bin/python3
"""crossdyn compare from the command line (docs/compare.md).

usage: /usr/bin/python3 tests/test_compare.py CROSSDYN SOURCE_DIR

1. Round trip: a pass (newmark-paper, dx = 20 mm) written as CSV tables in
   other units (ms, mm, kN, kN/m, cm, um) with %.17g; compare must give
   every relative norm < 1e-10 (the unit conversions and the printing
   round at 1e-16), peak positions equal and |lag| < 1e-9 of the axis.
2. Probes: /pass/probes added to a copy of the file with h5py when the run
   has none (z, z_t, support_load at 15 and 17 m), OTHER a CSV of them and
   an HDF5 copy delayed by 0.37 samples: the lag within 1e-3 samples.
3. Tolerances: met -> exit 0; exceeded -> exit 1 naming the key; an unknown
   quantity or norm -> exit 2. The files CMP.h5, CMP.md, CMP.png written,
   no .partial left.
"""
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

FAILS = []


def check(cond, what):
    print("%s %s" % ("ok  " if cond else "FAIL", what))
    if not cond:
        FAILS.append(what)


def run(argv, cwd):
    p = subprocess.run(argv, cwd=cwd, capture_output=True, text=True,
                       timeout=300)
    return p.returncode, p.stdout, p.stderr


def write_table(path, header, cols):
    with open(path, "w") as f:
        f.write("# written by tests/test_compare.py\n")
        f.write(", ".join(header) + "\n")
        for row in np.column_stack(cols):
            f.write(", ".join("%.17g" % v for v in row) + "\n")


def norms(path, q):
    with h5py.File(path, "r") as f:
        g = f["/compare/" + q]
        return {k: float(g[k][()]) for k in g if g[k].shape == ()}


def round_trip(exe, d):
    with h5py.File(os.path.join(d, "ref.h5"), "r") as f:
        t, xc = f["/pass/t"][:], f["/pass/x_contact"][:]
        F = f["/pass/contact_force"][:]
        zw, zr = f["/pass/wheel_displacement"][:], f["/pass/rail_displacement"][:]
        x = f["/mesh/x"][:]
        env = [f["/pass/" + n][:] for n in
               ("support_load_max", "deflection_max", "deflection_min")]
    write_table(os.path.join(d, "time.csv"),
                ["t [ms]", "x_contact [mm]", "contact_force [kN]",
                 "wheel_displacement [mm]", "rail_displacement [um]"],
                [t * 1e3, xc * 1e3, F * 1e-3, zw * 1e3, zr * 1e6])
    ok = np.all([np.abs(e) < 1e36 for e in env], axis=0)
    write_table(os.path.join(d, "env.csv"),
                ["x [cm]", "support_load_max [kN/m]", "deflection_max [mm]",
                 "deflection_min [mm]"],
                [x[ok] * 1e2, env[0][ok] * 1e-3, env[1][ok] * 1e3,
                 env[2][ok] * 1e3])
    for csv, qs in (("time.csv", ["contact_force", "contact_force_vs_x",
                                  "wheel_displacement", "rail_displacement"]),
                    ("env.csv", ["support_load_max", "deflection_max",
                                 "deflection_min"])):
        out = csv.replace(".csv", "_cmp.h5")
        rc, so, se = run([exe, "compare", "ref.h5", csv, "-o", out,
                          "--no-plot", "--tolerance",
                          "contact_force.l2_rel=1e-10" if csv == "time.csv"
                          else "support_load_max.max_rel=1e-10"], d)
        check(rc == 0, "round trip %s: exit 0 (got %d: %s)" % (csv, rc,
                                                               se.strip()))
        if rc != 0:
            continue
        worst = 0.0
        for q in qs:
            n = norms(os.path.join(d, out), q)
            span = abs(n["peak_position_ref"]) + 1.0
            worst = max(worst, n["l2_rel"], n["max_rel"], n["peak_rel"])
            check(n["peak_position_error"] == 0.0 and abs(n["lag"]) < 1e-9 * span,
                  "round trip %s: peak position equal, lag %.3g" % (q, n["lag"]))
        check(worst < 1e-10, "round trip %s: relative norms %.3g < 1e-10"
              % (csv, worst))
        print("     largest relative norm of %s: %.3g" % (csv, worst))


def add_probes(path, xp):
    """Synthetic probes over /pass/t (only when the run wrote none)."""
    with h5py.File(path, "r+") as f:
        if "/pass/probes" in f:
            return f["/pass/probes/x_probe"][:]
        t = f["/pass/t"][:]
        g = f.create_group("/pass/probes")
        g["x_probe"] = np.array(xp)
        g["x_probe"].attrs["units"] = "m"
        zz = np.column_stack([1e-3 * np.exp(-((t - 0.3 - 0.05 * k) / 0.02) ** 2)
                              for k in range(len(xp))])
        for name, v, u in (("z", zz, "m"), ("z_t", np.gradient(zz, t, axis=0), "m/s"),
                           ("support_load", 1.6e7 * zz, "N/m")):
            g[name] = v
            g[name].attrs["units"] = u
        return np.array(xp)


def probes(exe, d):
    shutil.copy(os.path.join(d, "ref.h5"), os.path.join(d, "refp.h5"))
    xp = add_probes(os.path.join(d, "refp.h5"), [15.0, 17.0])
    with h5py.File(os.path.join(d, "refp.h5"), "r") as f:
        t = f["/pass/t"][:]
        z = f["/pass/probes/z"][:]
        zt = f["/pass/probes/z_t"][:]
        q = f["/pass/probes/support_load"][:]
    write_table(os.path.join(d, "probes.csv"),
                ["t [s]", "z@%g m [mm]" % xp[0], "z_t@%g cm [mm/s]" % (100 * xp[1]),
                 "support_load@%g m [kN/m]" % xp[0]],
                [t, z[:, 0] * 1e3, zt[:, 1] * 1e3, q[:, 0] * 1e-3])
    rc, so, se = run([exe, "compare", "refp.h5", "probes.csv", "-o", "p.h5",
                      "--no-plot", "--tolerance", "z.max_rel=1e-10",
                      "--tolerance", "z_t.l2_rel=1e-10"], d)
    check(rc == 0, "probes CSV: exit 0 (got %d: %s)" % (rc, se.strip()))
    if rc != 0:
        return
    names = ["z@%gm" % xp[0], "z_t@%gm" % xp[1], "support_load@%gm" % xp[0]]
    for n in names:
        v = norms(os.path.join(d, "p.h5"), n)
        check(max(v["l2_rel"], v["max_rel"], v["peak_rel"]) < 1e-10,
              "probes CSV: %s relative norms < 1e-10" % n)
    # an HDF5 OTHER whose probes are REF's 0.37 samples later (uniform t?)
    dt = t[1] - t[0]
    shutil.copy(os.path.join(d, "refp.h5"), os.path.join(d, "late.h5"))
    with h5py.File(os.path.join(d, "late.h5"), "r+") as f:
        zz = f["/pass/probes/z"][:]
        late = np.column_stack([np.interp(t - 0.37 * dt, t, zz[:, k])
                                for k in range(zz.shape[1])])
        f["/pass/probes/z"][...] = late
    rc, so, se = run([exe, "compare", "refp.h5", "late.h5", "-o", "late_cmp.h5",
                      "--no-plot"], d)
    check(rc == 0, "probes HDF5: exit 0 (got %d: %s)" % (rc, se.strip()))
    lag = norms(os.path.join(d, "late_cmp.h5"), names[0])["lag"]
    check(abs(lag / dt - 0.37) < 1e-3,
          "probes HDF5: lag %.5f samples for 0.37 (within 1e-3)" % (lag / dt))


def tolerances(exe, d):
    with h5py.File(os.path.join(d, "ref.h5"), "r") as f:
        t, F = f["/pass/t"][:], f["/pass/contact_force"][:]
    write_table(os.path.join(d, "f101.csv"), ["t [s]", "contact_force [N]"],
                [t, 1.01 * F])
    base = [exe, "compare", "ref.h5", "f101.csv", "--no-plot"]
    rc, so, se = run(base + ["--tolerance", "contact_force.peak_rel=0.02",
                             "--tolerance", "contact_force.lag=0.1 ms"], d)
    check(rc == 0, "tolerance met: exit 0 (got %d: %s)" % (rc, se.strip()))
    rc, so, se = run(base + ["--tolerance", "contact_force.peak_rel=1e-3"], d)
    check(rc == 1 and "contact_force.peak_rel" in se,
          "tolerance exceeded: exit 1 naming the key (got %d: %s)"
          % (rc, se.strip()))
    rc, so, se = run(base + ["--tolerance", "support_load_max.max_rel=1"], d)
    check(rc == 2 and "support_load_max" in se,
          "tolerance of a quantity not compared: exit 2 (got %d)" % rc)
    rc, so, se = run(base + ["--tolerance", "contact_force.rms=1"], d)
    check(rc == 2 and "rms" in se, "unknown norm: exit 2 (got %d)" % rc)
    rc, so, se = run([exe, "compare", "ref.h5", "f101.csv", "-o", "fig.h5"], d)
    made = [n for n in ("fig.h5", "fig.md", "fig.png") if
            os.path.exists(os.path.join(d, n))]
    partial = [n for n in os.listdir(d) if n.endswith(".partial")]
    check(rc == 0 and len(made) == 3 and not partial,
          "-o fig.h5 writes fig.h5, fig.md, fig.png and no .partial (%s)"
          % made)
    # -o naming an input: exit 2 naming it, the input untouched
    import hashlib
    digest = lambda: hashlib.sha256(open(os.path.join(d, "ref.h5"),  # noqa
                                         "rb").read()).hexdigest()
    before = digest()
    rc, so, se = run([exe, "compare", "ref.h5", "f101.csv", "-o", "ref.h5"],
                     d)
    check(rc == 2 and "-o ref.h5" in se and "reference input" in se and
          digest() == before,
          "-o the reference itself: exit 2 naming it, ref.h5 unchanged "
          "(got %d: %s)" % (rc, se.strip()))
    rc, so, se = run([exe, "compare", "--help"], d)
    check(rc == 0 and "--tolerance" in so, "compare --help: exit 0")


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    exe = os.path.abspath(sys.argv[1])
    d = tempfile.mkdtemp(prefix="xd-compare-")
    try:
        paper = os.path.join(os.path.abspath(sys.argv[2]), "cases",
                             "paper-consistent.ini")
        rc, so, se = run([exe, "run", paper, "--set", "track.dx=20 mm", "-o",
                          "ref.h5", "--quiet"], d)
        if rc != 0:
            print("FAIL the reference run: %s" % se)
            return 1
        round_trip(exe, d)
        probes(exe, d)
        tolerances(exe, d)
    finally:
        shutil.rmtree(d, ignore_errors=True)
    print("%d failed" % len(FAILS))
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
