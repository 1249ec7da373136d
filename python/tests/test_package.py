#!/usr/bin/python3
"""The crossdyn Python package: pip install ./python --target TMP (offline,
no build isolation), import it from there, open every group kind with
crossdyn.open (values equal h5py's), draw the figures in png/pdf/svg
through the postprocess/ command lines, the stiffness axis in N/mm^2.

usage: test_package.py CROSSDYN WORKDIR"""
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests"))
import test_netcdf_files  # noqa: E402

FAILS = []


def check(what, ok, detail=""):
    print("%s  %s%s" % ("ok  " if ok else "FAIL", what,
                        "" if ok else ": %s" % (detail,)))
    if not ok:
        FAILS.append(what)


def main():
    xd, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    target = os.path.join(work, "site")
    p = subprocess.run([sys.executable, "-m", "pip", "install", "--no-index",
                        "--no-build-isolation", "--no-deps", "--target",
                        target, os.path.join(ROOT, "python")],
                       capture_output=True, text=True, cwd=work)
    check("pip install ./python --target", p.returncode == 0,
          p.stderr[-500:])
    sys.path.insert(0, target)
    import crossdyn
    import h5py
    import numpy as np
    check("imported from the install", crossdyn.__file__.startswith(target),
          crossdyn.__file__)
    files = test_netcdf_files.make(xd, work)
    cases = [("pass", None, "pass", "contact_force"),
             ("pass", "pass/fields", "pass/fields", "z"),
             ("lifecycle", None, "longterm", "settlement"),
             ("trajectory", None, "trajectory", "z"),
             ("campaign", None, "campaign", "growth")]
    for kind, group, h5group, var in cases:
        ds = crossdyn.open(files[kind], group)
        with h5py.File(files[kind], "r") as f:
            ref = f[h5group + "/" + var][()]
        check("open(%s, %s).%s equals h5py" % (kind, group, var),
              ds.attrs["group"] == "/" + h5group and
              np.array_equal(ds[var].values, ref))
    idx = crossdyn.open(os.path.dirname(files["sweep_index"]))
    check("open(sweep dir): the index's cases", idx.attrs["group"] == "/cases"
          and len(idx.data_vars) > 0)
    post = os.path.join(ROOT, "postprocess")
    for script, kind, stems in [
            ("plot_pass.py", "pass", ["contact_force", "envelopes"]),
            ("plot_longterm.py", "lifecycle", ["profiles", "nose", "jumps"])]:
        for fmt in ("png", "pdf", "svg"):
            out = os.path.join(work, "fig_" + fmt)
            p = subprocess.run([sys.executable, os.path.join(post, script),
                                files[kind], "--outdir", out, "--format",
                                fmt], capture_output=True, text=True)
            stem = os.path.splitext(os.path.basename(files[kind]))[0]
            ok = p.returncode == 0 and all(
                os.path.getsize(os.path.join(out, "%s_%s.%s" % (stem, s, fmt)))
                > 1000 for s in stems)
            check("%s --format %s" % (script, fmt), ok, p.stderr[-300:])
    svg = open(os.path.join(work, "fig_svg", "life_profiles.svg")).read()
    check("stiffness axis in N/mm^2 (not kN/mm^2)",
          "kN/mm" not in svg and "N/mm" in svg)
    print("%d failed" % len(FAILS))
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
