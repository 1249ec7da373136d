#!/usr/bin/python3
"""crossdyn calibrate and crossdyn predict from the command line
(docs/calibration.md).

usage: /usr/bin/python3 tests/test_calibrate_cli.py CROSSDYN SOURCE_DIR WORKDIR
       [MPIEXEC]

A small crossing (40 m beam, dx 50 mm, nose at 20 m, newmark-paper, the
rail's line over the settlement in the path): a "measured" campaign made
by sensor, trajectory and campaign from a lifecycle with plastic_constant 0.12
mm^2/N, then
  - calibrate of plastic_constant alone, started at the truth, through
    the same chain (calibrate.model=sensor): the runs repeat the measured
    run's schedule, so the chained nose depths equal the measured ones to
    1e-12 m and the value stays (recovery from elsewhere is
    validation/calibration.py); FIT.h5 has no NaN or inf; FIT.ini holds
    the value, and crossdyn check and run accept it;
  - with MPIEXEC: the same calibration under `MPIEXEC -n 2
    --allow-run-as-root --oversubscribe` gives the same FIT values and
    nose depths (every rank computes the residual; the chain's files are
    each process's own);
  - predict from FIT.h5 (its covariance set to (5 % of the value)^2) with
    four samples: the crossing of the limit at
    the fit equals the crossing of the nose settlement series of the run
    file (case-0000.h5, read here with h5py, linear in log cycles) to
    1e-9; the band's ends equal the smallest and largest of the four
    samples' crossings read from their files (the ranks 1 and 4 of a
    prediction interval of probability 3/5, attribute band_coverage); no
    NaN or inf in PRED.h5;
    plot_predict.py writes a PNG and a PDF;
  - predict of a case with an unreachable limit: exit 0, "not reached",
    the _FillValue;
  - bad input: exit 2, one message naming the key, file or dataset, and
    no output file;
  - a calibrate whose FIT.h5 cannot be written: exit 4, and the FIT.ini
    and FIT.h5 of the first calibrate untouched.
Prints one line per check; exits 1 if any failed.
"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "faults"))
import common  # noqa: E402  (tests/faults/common.py: the paper case)

FILL = 9.969209968386869e36
FAILED = []
GEOM = ["--set", "track.length=40m", "--set", "vehicle.x_start=2m",
        "--set", "vehicle.x_end=38m", "--set", "geometry.nose_position=20m",
        "--set", "track.dx=50mm",
        "--set", "settlement.settlement_in_geometry=rail"]
CAMPAIGNS = [5000, 15000, 30000]
REF = ["--set", "campaign.reference_start=-9m",
       "--set", "campaign.reference_end=-6m"]


def check(name, ok, detail=""):
    print("%s  %s%s" % ("ok  " if ok else "FAIL", name,
                        "" if ok or not detail else ": " + str(detail)))
    if not ok:
        FAILED.append(name)


def paper(argv):
    """argv with the paper case (tests/faults/common.py, with_paper) after
    the crossdyn program, wherever it stands (mpiexec ... crossdyn ...)."""
    for i in range(len(argv) - 1):
        if os.path.basename(argv[i]) == "crossdyn":
            return argv[:i + 1] + common.with_paper(argv[i + 1:])
    return argv


def run(argv, cwd, timeout=600):
    p = subprocess.run(paper(argv), cwd=cwd, capture_output=True, text=True,
                       timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def must(argv, cwd):
    rc, out, err = run(argv, cwd)
    if rc != 0:
        print("FAIL  %s: exit %d\n%s%s" % (" ".join(argv), rc, out, err))
        sys.exit(1)
    return out


def crossing(c, y, limit):
    """First crossing of limit, linear in log(c) (NaN: not reached)."""
    for i in range(len(c)):
        if y[i] >= limit:
            if i == 0:
                return c[0]
            f = (limit - y[i - 1]) / (y[i] - y[i - 1])
            return np.exp(np.log(c[i - 1]) + f * (np.log(c[i]) -
                                                  np.log(c[i - 1])))
    return np.nan


def nose_series(path):
    """Cycles and the settlement at the node nearest the nose of a
    lifecycle file."""
    with h5py.File(path, "r") as f:
        x = f["/longterm/x"][()]
        nose = float(f["/input/parameters/geometry/nose_position"][()])
        cy = f["/longterm/cycle"][()]
        s = f["/longterm/settlement"][()]
    i = int(np.argmin(np.abs(x - nose)))
    return cy, s[:, i]


def no_nonfinite(path):
    bad = []
    with h5py.File(path, "r") as f:
        def visit(name, o):
            if isinstance(o, h5py.Dataset) and o.dtype.kind == "f":
                if not np.all(np.isfinite(o[()])):
                    bad.append(name)
            for k, v in o.attrs.items():
                a = np.asarray(v)
                if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
                    bad.append(name + "@" + k)
        f.visititems(visit)
    return bad


def bad_input(cx, work, name, argv, words, out=None):
    if out and os.path.exists(out):
        os.remove(out)
    rc, so, se = run([cx] + argv, work)
    first = (se.splitlines() or [""])[0]  # a usage text may follow it
    ok = rc == 2 and first.startswith("crossdyn: error: ") and \
        all(w in first for w in words) and \
        (out is None or not os.path.exists(out))
    check("bad input: " + name, ok, "exit %d, stderr %r" % (rc, se))


def main():
    cx, src, work = sys.argv[1], os.path.abspath(sys.argv[2]), sys.argv[3]
    cx = os.path.abspath(cx)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    snaps = ",".join(str(c) for c in CAMPAIGNS)
    # the measured campaign: the truth through sensor, trajectory, campaign
    must([cx, "run"] + GEOM +
          ["--set", "settlement.plastic_constant=0.12 mm^2/N",
           "--set", "longterm.cycles=%d" % CAMPAIGNS[-1],
           "--set", "longterm.snapshots=1",
           "--set", "longterm.cycle_jump=geometric",
           "--set", "longterm.snapshot_cycles=" + snaps,
           "-o", "life.h5", "-q"], work)
    trajs = []
    for c in CAMPAIGNS:
        must([cx, "sensor", "life.h5", "--cycle", str(c), "-o",
              "rec%d.h5" % c, "-q"], work)
        must([cx, "trajectory", "rec%d.h5" % c, "-o", "traj%06d.h5" % c,
              "-q"], work)
        trajs.append("traj%06d.h5" % c)
    must([cx, "campaign"] + trajs + ["-o", "camp.h5", "-q"] + REF, work)

    # calibrate one key, started at the truth: the runs repeat the measured
    # run's schedule, so the chained campaign equals the measured one
    out = must([cx, "calibrate", "default", "camp.h5"] + GEOM +
               ["--fit", "settlement.plastic_constant",
                "--set", "settlement.plastic_constant=0.12 mm^2/N",
                "--set", "calibrate.model=sensor", "-o", "fit.h5"], work)
    with h5py.File(os.path.join(work, "fit.h5"), "r") as f:
        v = f["/fit/value"][0]
        dm = f["/fit/nose_depth_measured"][()]
        df = f["/fit/nose_depth_fitted"][()]
    check("calibrate at the truth: the chained nose depths equal the "
          "measured ones (max difference %.3g m <= 1e-12 m, growth up to "
          "%.3g mm > 1e-4 mm)" % (np.max(np.abs(dm - df)), 1e3 * np.max(dm)),
          np.max(np.abs(dm - df)) <= 1e-12 and np.max(dm) > 1e-7, out)
    check("calibrate at the truth: the value stays 0.12 mm^2/N (%.9g)"
          % (v * 1e6), abs(v / 0.12e-6 - 1) < 1e-9)
    check("calibrate: no NaN or inf in FIT.h5",
          not no_nonfinite(os.path.join(work, "fit.h5")),
          no_nonfinite(os.path.join(work, "fit.h5")))
    mpiexec = sys.argv[4] if len(sys.argv) > 4 and sys.argv[4] else None
    if mpiexec:
        out = must([mpiexec, "-n", "2", "--allow-run-as-root",
                    "--oversubscribe", cx, "calibrate", "default", "camp.h5"]
                   + GEOM + ["--fit", "settlement.plastic_constant",
                             "--set", "settlement.plastic_constant=0.12 mm^2/N",
                             "--set", "calibrate.model=sensor",
                             "-o", "fit_mpi.h5"], work)
        with h5py.File(os.path.join(work, "fit_mpi.h5"), "r") as f:
            vm = f["/fit/value"][0]
            dfm = f["/fit/nose_depth_fitted"][()]
        check("calibrate under %s -n 2: the serial fit's value and nose "
              "depths (bitwise)" % os.path.basename(mpiexec),
              vm == v and np.array_equal(dfm, df), out)
    vals = [l.split("=")[1].split()[0] for l in
            open(os.path.join(work, "fit.ini")).read().splitlines()
            if l.split("=")[0].strip() == "plastic_constant"]
    check("calibrate: FIT.ini holds the fitted value",
          len(vals) == 1 and abs(float(vals[0]) / v - 1) < 1e-12, vals)
    rc, so, se_ = run([cx, "check", "fit.ini"], work)
    check("calibrate: crossdyn check FIT.ini accepts it", rc == 0, se_)

    # from a start 67 % off, with two quasi-random starting points: LM
    # from the best of the three, to the truth, and the solution's run not
    # repeated (every evaluation is one LM needs)
    out = must([cx, "calibrate", "default", "camp.h5"] + GEOM +
               ["--fit", "settlement.plastic_constant",
                "--set", "settlement.plastic_constant=0.2 mm^2/N",
                "--set", "calibrate.starts=2",
                "--set", "calibrate.model=sensor", "-o", "fit_ms.h5"], work)
    with h5py.File(os.path.join(work, "fit_ms.h5"), "r") as f:
        vs = f["/fit/value"][0]
        hv = f["/history/value"][:, 0]
        stop = f["/fit"].attrs["stop"]
        stop = stop.decode() if isinstance(stop, bytes) else stop
    check("calibrate.starts=2 from 0.2 mm^2/N: the truth 0.12 mm^2/N within "
          "1e-4 (%.9g), %s" % (vs * 1e6, stop),
          abs(vs / 0.12e-6 - 1) < 1e-4 and stop.startswith("converged"), out)
    check("calibrate.starts=2: the start and two points within a factor 2 "
          "(%s mm^2/N) first in the history" % (hv[:3] * 1e6),
          abs(hv[0] / 0.2e-6 - 1) < 1e-12 and
          all(0.1e-6 - 1e-15 <= h <= 0.4e-6 + 1e-15 for h in hv[:3]) and
          len(set(hv[:3])) == 3)
    runs = len(os.listdir(os.path.join(work, "fit_ms.h5.work")))
    check("calibrate: no 'solution' run repeats an evaluation (%d sweeps)"
          % runs, not os.path.exists(os.path.join(work, "fit_ms.h5.work",
                                                  "solution-%03d" % 0)) and
          not any(d.startswith("solution") for d in
                  os.listdir(os.path.join(work, "fit_ms.h5.work"))))

    # a fit stopped by max_iter before it converged: exit 3; FIT.h5 keeps
    # the verdict (status "refused"), no FIT.ini; predict refuses it
    rc, so, se_ = run([cx, "calibrate", "default", "camp.h5"] + GEOM +
                      ["--fit", "settlement.plastic_constant",
                       "--set", "settlement.plastic_constant=0.2 mm^2/N",
                       "--set", "calibrate.max_iter=1",
                       "--set", "calibrate.model=sensor", "-o", "fit_nc.h5"],
                      work)
    status = ""
    if os.path.exists(os.path.join(work, "fit_nc.h5")):
        with h5py.File(os.path.join(work, "fit_nc.h5"), "r") as f:
            status = f["/fit"].attrs.get("status", b"")
            status = status.decode() if isinstance(status, bytes) else status
    check("calibrate: a fit stopped by max_iter = 1 from 0.2 mm^2/N exits 3 "
          "with 'did not converge', FIT.h5 with status 'refused', no FIT.ini",
          rc == 3 and "did not converge" in se_ and
          se_.count("crossdyn: error") == 1 and status == "refused" and
          not os.path.exists(os.path.join(work, "fit_nc.ini")), se_)
    rc, so, se_ = run([cx, "predict", "fit_nc.h5", "--limit",
                       "nose_settlement=12 mm", "-o", "pred_nc.h5"], work)
    check("predict: a refused FIT.h5 is bad input naming the file and the "
          "status, nothing written",
          rc == 2 and "fit_nc.h5" in se_ and "status" in se_ and
          not os.path.exists(os.path.join(work, "pred_nc.h5")), se_)

    # a fit that runs into a bound (the truth 0.12 mm^2/N above the
    # given maximum 0.08 mm^2/N): exit 3 naming the bound, no FIT.ini
    rc, so, se_ = run([cx, "calibrate", "default", "camp.h5"] + GEOM +
                      ["--fit", "settlement.plastic_constant",
                       "--set", "settlement.plastic_constant=0.07 mm^2/N",
                       "--set", "fit.settlement.plastic_constant."
                       "max=0.08e-6",
                       "--set", "calibrate.model=sensor", "-o", "fit_bd.h5"],
                      work)
    check("calibrate: a fit ending at fit.KEY.max gives exit 3 "
          "'at its upper bound', no FIT.ini",
          rc == 3 and "at its upper bound" in se_ and
          not os.path.exists(os.path.join(work, "fit_bd.ini")), se_)

    # a key without effect on the settlement (the wear's cycle count, which
    # the lifecycle sets itself, G3): J^T J is singular, exit 3, no FIT.ini
    rc, so, se_ = run([cx, "calibrate", "default", "camp.h5"] + GEOM +
                      ["--fit", "settlement.plastic_constant,"
                       "geometry.wear_cycles",
                       "--set", "geometry.wear_cycles=10",
                       "--set", "calibrate.model=sensor", "-o", "fit_sg.h5"],
                      work)
    check("calibrate: a key with no effect (geometry.wear_cycles) gives exit "
          "3 naming J^T J singular, no FIT.ini",
          rc == 3 and "singular" in se_ and
          not os.path.exists(os.path.join(work, "fit_sg.ini")), se_)

    # predict from FIT.h5, at a limit past the fitted run's end
    must([cx, "run", "fit.ini", "-o", "fitrun.h5", "-q"], work)
    limit = nose_series(os.path.join(work, "fitrun.h5"))[1][-1] * 1.01
    # a covariance of 5 % in the value, so that the samples differ
    shutil.copy(os.path.join(work, "fit.h5"), os.path.join(work, "fitcov.h5"))
    with h5py.File(os.path.join(work, "fitcov.h5"), "r+") as f:
        f["/fit/covariance"][...] = (0.05 * v) ** 2
    out = must([cx, "predict", "fitcov.h5", "--limit",
                "nose_settlement=%.9g mm" % (limit * 1e3),
                "--set", "predict.cycles=200000", "--set", "predict.samples=4",
                "--set", "predict.daily_tonnage=60000 t/day",
                "-o", "pred.h5"], work)
    with h5py.File(os.path.join(work, "pred.h5"), "r") as f:
        limit = float(f["/predict"].attrs["limit"])  # as the program read it
    pw = os.path.join(work, "pred.h5.work")
    at = []
    for i in range(5):
        cy, s = nose_series(os.path.join(pw, "case-%04d.h5" % i))
        at.append(crossing(cy, s, limit))
    with h5py.File(os.path.join(work, "pred.h5"), "r") as f:
        g = f["/predict"]
        c0 = float(g.attrs["cycles_at_limit"])
        b5, b95 = float(g.attrs["band_cycles_5"]), float(g.attrs["band_cycles_95"])
        yrs = float(g.attrs["years_at_limit"])
        axle = float(g.attrs["axle_load"])
        cov = float(g.attrs["band_coverage"])
    check("predict: samples differ (%d distinct crossings)" % len(set(at)),
          len(set(at)) == 5)
    check("predict: cycles at the limit %.10g = the run file's crossing %.10g"
          % (c0, at[0]), np.isfinite(at[0]) and abs(c0 / at[0] - 1) < 1e-9)
    samp = np.array([a if np.isfinite(a) else np.inf for a in at[1:]])
    q5, q95 = samp.min(), samp.max()
    okb = abs(b5 / q5 - 1) < 1e-9 and (abs(b95 / q95 - 1) < 1e-9 if
                                       np.isfinite(q95) else b95 >= 0.5 * FILL)
    check("predict: band %.6g..%.6g = the samples' extremes %.6g..%.6g, "
          "coverage %.4g = 3/5" % (b5, b95, q5, q95, cov),
          okb and abs(cov - 0.6) < 1e-12)
    check("predict: years = tonnage / (60000 t/day)",
          abs(yrs / (c0 * axle / (6e7 / 86400 * 365.25 * 86400)) - 1) < 1e-12)
    check("predict: no NaN or inf in PRED.h5",
          not no_nonfinite(os.path.join(work, "pred.h5")),
          no_nonfinite(os.path.join(work, "pred.h5")))
    plot = os.path.join(src, "postprocess", "plot_predict.py")
    for fmt, magic in (("png", b"\x89PNG"), ("pdf", b"%PDF")):
        rc, so, se_ = run(["/usr/bin/python3", plot, "pred.h5", "--format",
                           fmt, "-o", "pred." + fmt], work)
        p = os.path.join(work, "pred." + fmt)
        ok = rc == 0 and os.path.exists(p) and os.path.getsize(p) > 10000 \
            and open(p, "rb").read(4) == magic
        check("plot_predict.py: a %s figure" % fmt, ok, se_)

    # a case, a limit it does not reach
    rc, so, se_ = run([cx, "predict", "default"] + GEOM +
                      ["--limit", "nose_settlement=1 m",
                       "--set", "predict.cycles=200", "-o", "nr.h5"], work)
    with h5py.File(os.path.join(work, "nr.h5"), "r") as f:
        c = float(f["/predict"].attrs["cycles_at_limit"])
        r = int(f["/predict"].attrs["reached"])
    check("predict: a limit not reached: exit 0, said, the _FillValue",
          rc == 0 and "not reached by 200 cycles" in so and c == FILL and
          r == 0, so + se_)

    # bad input: exit 2, one message, nothing written
    P = os.path.join(work, "bad.h5")
    pr = [cx, "predict", "fit.h5"]
    bad_input(cx, work, "no --limit", ["predict", "fit.h5", "-o", P],
              ["--limit"], P)
    bad_input(cx, work, "unknown quantity",
              ["predict", "fit.h5", "--limit", "depth=1 mm", "-o", P],
              ["--limit depth=1 mm", "nose_settlement"], P)
    bad_input(cx, work, "negative limit",
              ["predict", "fit.h5", "--limit", "nose_settlement=-1 mm",
               "-o", P], ["nose_settlement", "> 0"], P)
    bad_input(cx, work, "a limit in kg",
              ["predict", "fit.h5", "--limit", "nose_settlement=3 kg",
               "-o", P], ["nose_settlement", "3 kg"], P)
    bad_input(cx, work, "predict.samples not a number",
              ["predict", "fit.h5", "--limit", "nose_settlement=20 mm",
               "--set", "predict.samples=many", "-o", P],
              ["predict.samples=many"], P)
    bad_input(cx, work, "predict.samples=1 (a band needs two)",
              ["predict", "fit.h5", "--limit", "nose_settlement=20 mm",
               "--set", "predict.samples=1", "-o", P],
              ["predict.samples=1", "2 to"], P)
    bad_input(cx, work, "unknown predict key",
              ["predict", "fit.h5", "--limit", "nose_settlement=20 mm",
               "--set", "predict.tolerance=1", "-o", P],
              ["predict.tolerance"], P)
    bad_input(cx, work, "a lifecycle file, not FIT.h5",
              ["predict", "life.h5", "--limit", "nose_settlement=20 mm",
               "-o", P], ["life.h5", "/fit"], P)
    bad_input(cx, work, "no such file",
              ["predict", "nothere.h5", "--limit", "nose_settlement=20 mm",
               "-o", P], ["nothere.h5"], P)
    bad_input(cx, work, "an unknown case key",
              ["predict", "fit.h5", "--limit", "nose_settlement=20 mm",
               "--set", "settlement.nokey=1", "-o", P], ["nokey"], P)
    # a FIT.h5 with a NaN in a campaign's tonnage (issue #24 item 4)
    shutil.copy(os.path.join(work, "fit.h5"), os.path.join(work, "fitnan.h5"))
    with h5py.File(os.path.join(work, "fitnan.h5"), "r+") as f:
        f["/fit/tonnage"][1] = np.nan
    PN = os.path.join(work, "badnan.h5")
    bad_input(cx, work, "a FIT.h5 with a NaN tonnage",
              ["predict", "fitnan.h5", "--limit", "nose_settlement=20 mm",
               "-o", PN], ["fitnan.h5", "dataset /fit/tonnage, row 1",
                           "not a finite number"], PN)
    check("predict: no PRED.h5.partial or .work after the NaN tonnage",
          not os.path.exists(PN + ".partial") and
          not os.path.exists(PN + ".work"))
    F = os.path.join(work, "badfit.h5")
    bad_input(cx, work, "calibrate: an unknown key",
              ["calibrate", "default", "camp.h5", "--fit",
               "settlement.nokey", "-o", F], ["settlement.nokey"], F)
    bad_input(cx, work, "calibrate: a key that is not a number",
              ["calibrate", "default", "camp.h5", "--fit",
               "track.boundary", "-o", F], ["track.boundary", "not a real"], F)
    bad_input(cx, work, "calibrate: bounds that exclude the start",
              ["calibrate", "default", "camp.h5", "--fit",
               "settlement.plastic_constant", "--set",
               "fit.settlement.plastic_constant.max=1e-9", "-o", F],
              ["fit.settlement.plastic_constant.min/max"], F)
    bad_input(cx, work, "calibrate: a sigma in kg",
              ["calibrate", "default", "camp.h5", "--fit",
               "settlement.plastic_constant", "--set", "calibrate.sigma=2 kg",
               "-o", F], ["calibrate.sigma"], F)
    bad_input(cx, work, "calibrate: a negative sigma",
              ["calibrate", "default", "camp.h5", "--fit",
               "settlement.plastic_constant", "--set",
               "calibrate.sigma=-2 um", "-o", F], ["calibrate.sigma"], F)
    bad_input(cx, work, "calibrate: max_iter not a whole number",
              ["calibrate", "default", "camp.h5", "--fit",
               "settlement.plastic_constant", "--set",
               "calibrate.max_iter=2.5", "-o", F], ["calibrate.max_iter"], F)
    for key, val in (("tolerance", "0"), ("step", "-0.01"),
                     ("start_spread", "0"), ("starts", "1.5")):
        bad_input(cx, work, "calibrate: %s = %s" % (key, val),
                  ["calibrate", "default", "camp.h5", "--fit",
                   "settlement.plastic_constant", "--set",
                   "calibrate.%s=%s" % (key, val), "-o", F],
                  ["calibrate.%s" % key], F)
    shutil.copy(os.path.join(work, "fit.ini"), os.path.join(work, "own.ini"))
    before = open(os.path.join(work, "own.ini"), "rb").read()
    bad_input(cx, work, "calibrate: FIT.ini would be the case file",
              ["calibrate", "own.ini", "camp.h5", "--fit",
               "settlement.plastic_constant", "-o",
               os.path.join(work, "own.h5")], ["-o", "case file"],
              os.path.join(work, "own.h5"))
    check("calibrate: the case file own.ini is untouched",
          open(os.path.join(work, "own.ini"), "rb").read() == before)
    bad_input(cx, work, "calibrate: more keys than campaigns",
              ["calibrate", "default", "camp.h5", "--fit",
               "settlement.plastic_constant,settlement.viscoplastic_constant,"
               "settlement.ballast_stiffness,vehicle.speed", "-o", F],
              ["camp.h5", "residuals"], F)

    # a calibrate that fails after its runs (FIT.h5.partial cannot be
    # made: a directory of that name) leaves the FIT.ini and FIT.h5 there
    # were, byte for byte and unwritten (its own FIT.ini would differ: the
    # command line, --quiet)
    kept = [os.path.join(work, n) for n in ("fit.ini", "fit.h5")]
    before = [(open(k, "rb").read(), os.stat(k).st_mtime_ns) for k in kept]
    os.mkdir(kept[1] + ".partial")
    rc, so, se_ = run([cx, "calibrate", "default", "camp.h5"] + GEOM +
                      ["--fit", "settlement.plastic_constant", "--set",
                       "settlement.plastic_constant=0.12 mm^2/N", "--set",
                       "calibrate.model=sensor", "-o", "fit.h5", "--quiet"],
                      work)
    os.rmdir(kept[1] + ".partial")
    after = [(open(k, "rb").read(), os.stat(k).st_mtime_ns) for k in kept]
    check("calibrate failing to write FIT.h5: exit 4, FIT.ini and FIT.h5 "
          "untouched, no FIT.ini.partial, one message (no HDF5 error "
          "stack)", rc == 4 and after == before and
          not os.path.exists(kept[0] + ".partial") and
          se_.count("crossdyn: error") == 1 and
          "HDF5-DIAG" not in se_, "exit %d, %s" % (rc, se_))
    del pr
    if FAILED:
        print("%d check(s) failed" % len(FAILED))
        sys.exit(1)


if __name__ == "__main__":
    main()
