#!/usr/bin/python3
"""crossdyn compare reproduces the work-precision figures of
docs/convergence.md from the command line alone (label slow, ~40 s).

usage: /usr/bin/python3 validation/compare_workprecision.py CROSSDYN SOURCE_DIR OUTDIR

The reference of bench/bench_workprecision.c, ida Hertz at dx = 10 mm, rtol
1e-9, atol 1e-12 m, atol_velocity 1e-7 m/s, max_order 2, output every
2e-5 s; against it newmark-paper at dt = 0.00036 s. The table's
"err q max-norm" is compare's support_load_max.max_rel (window [x_start,
x_end], the same nodes) and "err peak F_C" its contact_force.peak_rel.

Checks: (1) compare's two figures equal the bench's formula evaluated here
with h5py on the same two files to 1e-12 (relative); (2) they agree with
the table (1.360e-01, 8.174e-02) to 3 digits: within 5e-3 relative of the
table for the peak force, 2e-2 for the envelope (the IDA envelopes are
being made exact from dense output, which moves the reference's maximum).
Writes OUTDIR/report.md (copied by hand to validation/reports/compare.md).
"""
import os
import subprocess
import sys
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "..", "tests", "faults"))
import common  # noqa: E402  (the paper case: these studies are of it)


TABLE = {"q": 1.360e-01, "F": 8.174e-02}
REF_SETS = ["solver.method=ida", "solver.contact=hertz",
            "solver.output_interval=2e-5 s", "solver.rtol=1e-9",
            "solver.atol=1e-12 m", "solver.atol_velocity=1e-7 m/s",
            "solver.max_order=2"]
NM_SETS = ["solver.method=newmark-paper", "solver.dt=0.00036 s"]


def run(argv, cwd):
    t0 = time.time()
    p = subprocess.run(argv[:1] + common.with_paper(argv[1:]), cwd=cwd, capture_output=True, text=True,
                       timeout=3000)
    return p.returncode, p.stdout, p.stderr, time.time() - t0


def sets(lst):
    return sum((["--set", s] for s in lst), [])


def bench_formula(ref, nm):
    """errors() of bench/bench_workprecision.c on the two files."""
    with h5py.File(ref, "r") as r, h5py.File(nm, "r") as o:
        x = r["/mesh/x"][:]
        x0 = r["/input/parameters/vehicle/x_start"][()]
        x1 = r["/input/parameters/vehicle/x_end"][()]
        m = (x >= x0 - 1e-9) & (x <= x1 + 1e-9)
        qr, qo = r["/pass/support_load_max"][:][m], o["/pass/support_load_max"][:][m]
        Fr, Fo = r["/pass/contact_force"][:].max(), o["/pass/contact_force"][:].max()
        meta = {"commit": r.attrs["git_commit"], "steps": int(r["/pass"].attrs["n_steps"]),
                "peak_ref": Fr, "peak_nm": Fo, "q_ref": np.max(np.abs(qr))}
    return np.max(np.abs(qo - qr)) / np.max(np.abs(qr)), abs(Fo - Fr) / Fr, meta


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 2
    exe, src, out = (os.path.abspath(a) for a in sys.argv[1:4])
    os.makedirs(out, exist_ok=True)
    cmd_ref = [exe, "run"] + sets(REF_SETS) + ["-o", "ref.h5", "--quiet"]
    cmd_nm = [exe, "run"] + sets(NM_SETS) + ["-o", "nm.h5", "--quiet"]
    cmd_cmp = [exe, "compare", "ref.h5", "nm.h5", "-o", "cmp.h5",
               "--tolerance", "support_load_max.max_rel=0.14",
               "--tolerance", "contact_force.peak_rel=0.082"]
    walls = []
    for c in (cmd_ref, cmd_nm):
        rc, so, se, w = run(c, out)
        walls.append(w)
        if rc != 0:
            print("FAIL %s: %s" % (" ".join(c), se))
            return 1
    rc, so, se, w = run(cmd_cmp, out)
    print(so + se)
    if rc != 0:
        print("FAIL compare: exit %d" % rc)
        return 1
    with h5py.File(os.path.join(out, "cmp.h5"), "r") as f:
        q = float(f["/compare/support_load_max/max_rel"][()])
        F = float(f["/compare/contact_force/peak_rel"][()])
    bq, bF, meta = bench_formula(os.path.join(out, "ref.h5"),
                                 os.path.join(out, "nm.h5"))
    checks = [
        ("support_load_max.max_rel equals the bench formula", abs(q - bq) <= 1e-12 * bq),
        ("contact_force.peak_rel equals the bench formula", abs(F - bF) <= 1e-12 * bF),
        ("q max-norm within 2e-2 of the table's 1.360e-01", abs(q / TABLE["q"] - 1) < 2e-2),
        ("peak F_C error within 5e-3 of the table's 8.174e-02", abs(F / TABLE["F"] - 1) < 5e-3),
    ]
    q_txt = " ".join(a if " " not in a else '"%s"' % a for a in cmd_ref[1:])
    n_txt = " ".join(a if " " not in a else '"%s"' % a for a in cmd_nm[1:])
    c_txt = " ".join(cmd_cmp[1:])
    lines = [
        "# crossdyn compare: the work-precision figures from the command alone",
        "",
        "`validation/compare_workprecision.py` (CTest `validation_compare_workprecision`, "
        "labels validation, slow). Library commit `%s` (the files' `git_commit`); "
        "the IDA reference took %d steps and %.1f s wall." % (meta["commit"], meta["steps"], walls[0]),
        "",
        "```sh",
        "crossdyn " + q_txt,
        "crossdyn " + n_txt,
        "crossdyn " + c_txt,
        "```",
        "",
        "| figure | docs/convergence.md | crossdyn compare | bench formula (h5py) |",
        "|---|---|---|---|",
        "| err q max-norm = support_load_max.max_rel | %.3e | %.6e | %.6e |" % (TABLE["q"], q, bq),
        "| err peak F_C = contact_force.peak_rel | %.3e | %.6e | %.6e |" % (TABLE["F"], F, bF),
        "",
        "Peak F_C: reference %.4f kN, newmark-paper %.4f kN; max support load of the "
        "reference %.4f kN/m." % (meta["peak_ref"] / 1e3, meta["peak_nm"] / 1e3, meta["q_ref"] / 1e3),
        "",
    ]
    for what, ok in checks:
        lines.append("- %s: %s" % (what, "PASS" if ok else "FAIL"))
    lines += ["", "compare's table:", "", "```", so.strip(), "```", ""]
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))
    return 0 if all(ok for _, ok in checks) else 1


if __name__ == "__main__":
    sys.exit(main())
