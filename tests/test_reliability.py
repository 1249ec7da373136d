#!/usr/bin/python3
"""Reliability on valid input, under concurrent writers, and nothing
non-finite or absurd (issue #24, items 1, 2 and 4).

Usage: test_reliability.py CROSSDYN

Independent truths: a record's length and time span from its pass's own
time axis and the sample rate; the bytes of the file a refused writer must
not touch; the first writer's command line in the file it completes; the
number of cases a sweep file has.

- item 1: `crossdyn sensor` of a 10 km/h and a 1 km/h pass (resampling
  ratios 72 and 720, past the old 64-sample buffer) and of a 40 mm pass at
  50 kHz, and at 5 and
  10 Hz (ratios below liquid-dsp's 0.004) exits 0 with the record the
  rate gives; 1 Hz, which leaves fewer than 4 samples of the pass, is bad
  input naming `[sensor] sample_rate`.
- item 2: a second `crossdyn run -o SAME.h5` while the first writes
  SAME.h5.partial fails at once (exit 4, "SAME.h5.partial is being written
  by another process (pid N)" with the first's pid), the older SAME.h5 is
  the same bytes until the first renames its file over it, and the first
  completes with its own file; a stale SAME.h5.partial (no writer) is
  replaced; a --restart while a lifecycle writes is refused the same way
  (and `sweep --case N` of a case a sweep is running),
  and after SIGINT the kept partial is continued to the lifecycle's last
  cycle; two sweeps on one DIR run each case once and both index every
  case as done.
- item 4: the index.h5 of a sweep of single passes holds no NaN: the
  first and last snapshot's force and the nose settlement, which a single
  pass does not have, are netCDF's fill with _FillValue; a record sample
  of 1e300 m/s^2 and a trajectory of 1e300 m are bad input (exit 2) naming
  the file, the dataset, the row and the limit, and nothing is written.
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

# the children run with the environment as given; this process reads a
# partial file while its writer holds the claim (HDF5's own lock would
# refuse that)
CHILD_ENV = dict(os.environ)
os.environ["HDF5_USE_FILE_LOCKING"] = "FALSE"

import h5py  # noqa: E402
import numpy as np  # noqa: E402

CROSSDYN = os.path.abspath(sys.argv[1])
results = []


def check(name, ok, detail=""):
    results.append(bool(ok))
    print(("PASS " if ok else "FAIL ") + name + ("" if ok else ": " + detail))


# The runs here are of the paper-consistent case (newmark-paper on the 40 m
# track, whose sensor record spans its 30 m pass), not of the embedded
# default (cases/reference.ini: ida on 240 m, a 222 m measuring run).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "faults"))
import common  # noqa: E402  (with_paper)
PAPER = common.PAPER


def run(args, cwd, timeout=600):
    args = common.with_paper(args)
    p = subprocess.run([CROSSDYN] + args, cwd=cwd, capture_output=True,
                       text=True, timeout=timeout, env=CHILD_ENV)
    return p.returncode, p.stdout, p.stderr


def record_matches_pass(d, sim, rec, fs):
    """The record spans its pass at rate fs: (ok, detail)."""
    with h5py.File(os.path.join(d, sim), "r") as f:
        t = f["pass/t"][()]
    with h5py.File(os.path.join(d, rec), "r") as f:
        rt = f["record/t"][()]
        ra = f["record/acceleration"][()]
    span = t[-1] - t[0]
    n_expected = np.floor(span * fs + 1e-9) + 1
    ok = (abs(len(rt) - n_expected) <= 3 and rt[0] >= t[0] - 1e-12
          and rt[-1] <= t[-1] + 1e-9 and np.all(np.isfinite(ra))
          and np.allclose(np.diff(rt), 1.0 / fs, rtol=1e-6))
    return ok, "n %d vs %g, t [%g, %g] vs [%g, %g]" % (
        len(rt), n_expected, rt[0], rt[-1], t[0], t[-1])


# the reproducers: (the pass's --set, the sensor's --set, the rate)
PASSES = (("vehicle.speed=10 km/h", None, 2e4),
          ("vehicle.speed=1 km/h", None, 2e4),
          ("track.dx=40 mm", "sensor.sample_rate=50 kHz", 5e4),
          (None, "sensor.sample_rate=5 Hz", 5.0),
          (None, "sensor.sample_rate=10 Hz", 10.0))


def sets(s):
    return ["--set", s] if s else []


def item1(d):
    for k, (pset, sset, fs) in enumerate(PASSES):
        sim, rec = "p%d.h5" % k, "sens%d.h5" % k
        rc, _, err = run(["run", "-o", sim] + sets(pset), d)
        check("the pass %s runs" % (pset or "(default)"), rc == 0, err)
        rc, _, err = run(["sensor", sim, "-o", rec] + sets(sset), d)
        check("sensor of the pass %s %s exits 0 (was SIGSEGV)"
              % (pset or "(default)", sset or ""), rc == 0,
              "exit %d: %s" % (rc, err))
        if rc == 0:
            ok, why = record_matches_pass(d, sim, rec, fs)
            check("its record spans the pass at %g Hz" % fs, ok, why)
    rc, _, err = run(["run", "-o", "p.h5"], d)
    rc, _, err = run(["sensor", "p.h5", "--set", "sensor.sample_rate=1 Hz",
                      "-o", "r1.h5"], d)
    check("sensor at 1 Hz (under 4 samples) is exit 2 naming the key",
          rc == 2 and "[sensor] sample_rate" in err
          and not os.path.exists(os.path.join(d, "r1.h5"))
          and not os.path.exists(os.path.join(d, "r1.h5.partial")),
          "exit %d: %s" % (rc, err))


def wait_for(path, limit):
    t0 = time.monotonic()
    while not os.path.exists(path) and time.monotonic() - t0 < limit:
        time.sleep(0.01)
    return os.path.exists(path)


def wait_snapshot(path, limit):
    """Until the partial of a running lifecycle holds a snapshot."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < limit:
        try:
            with h5py.File(path, "r") as f:
                if f["/longterm/cycle"].shape[0] >= 1:
                    return True
        except (OSError, KeyError):
            pass
        time.sleep(0.05)
    return False


def item2_run(d):
    rc, _, err = run(["run", "-o", "good.h5"], d)
    check("the good file runs", rc == 0, err)
    shutil.copy(os.path.join(d, "good.h5"), os.path.join(d, "same.h5"))
    good = open(os.path.join(d, "good.h5"), "rb").read()
    # the first writer: a pass of about 2 s (solver.dt 20 us)
    first = subprocess.Popen([CROSSDYN, "run", PAPER, "--set", "solver.dt=20 us",
                              "-o", "same.h5"], cwd=d, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=CHILD_ENV)
    partial = os.path.join(d, "same.h5.partial")
    check("the first writer makes same.h5.partial", wait_for(partial, 30))
    t0 = time.monotonic()
    rc, _, err = run(["run", "--set", "vehicle.speed=120 km/h", "-o",
                      "same.h5"], d)
    dt = time.monotonic() - t0
    running = first.poll() is None
    check("the second writer fails with exit 4 while the first runs",
          rc == 4 and running, "exit %d, first running %s: %s" %
          (rc, running, err))
    check("... at once (%.2f s)" % dt, dt < 1.5)
    m = re.search(r"same\.h5\.partial is being written by another process "
                  r"\(pid (\d+)\)", err)
    check("... naming the partial and the first's pid",
          m is not None and int(m.group(1)) == first.pid, err)
    same_now = open(os.path.join(d, "same.h5"), "rb").read()
    check("the older same.h5 is untouched while the first runs",
          first.poll() is not None or same_now == good)
    out, err1 = first.communicate(timeout=300)
    check("the first writer completes (exit 0)", first.returncode == 0, err1)
    with h5py.File(os.path.join(d, "same.h5"), "r") as f:
        cmd = f.attrs["command_line"]
        cmd = cmd.decode() if isinstance(cmd, bytes) else str(cmd)
        fc = f["pass/contact_force"][()]
    check("same.h5 is the first writer's, complete and finite",
          "solver.dt=20 us" in cmd and "120 km/h" not in cmd
          and fc.size > 0 and np.all(np.isfinite(fc)), cmd)
    check("no partial left", not os.path.exists(partial))
    # a stale partial (its writer gone) is replaced
    with open(os.path.join(d, "stale.h5.partial"), "wb") as f:
        f.write(b"left by a killed run" * 100)
    rc, _, err = run(["run", "-o", "stale.h5"], d)
    ok = rc == 0
    if ok:
        with h5py.File(os.path.join(d, "stale.h5"), "r") as f:
            ok = "pass/contact_force" in f
    check("a stale partial is replaced by the next run", ok,
          "exit %d: %s" % (rc, err))


def item2_restart(d):
    """A --restart while the lifecycle still writes is refused; after SIGINT
    its kept partial (no writer) is continued."""
    life = ["run", PAPER, "--set", "longterm.cycles=2e6", "-q"]
    first = subprocess.Popen([CROSSDYN] + life + ["-o", "life.h5"], cwd=d,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, env=CHILD_ENV)
    partial = os.path.join(d, "life.h5.partial")
    wait_for(partial, 30)
    check("the lifecycle has written a snapshot", wait_snapshot(partial, 120))
    rc, _, err = run(life + ["--restart", "life.h5"], d)
    running = first.poll() is None
    check("--restart while the lifecycle writes: exit 4 naming its partial "
          "and pid", rc == 4 and running and
          "life.h5.partial is being written by another process (pid %d)"
          % first.pid in err, "exit %d, running %s: %s" % (rc, running, err))
    first.send_signal(signal.SIGINT)
    first.communicate(timeout=60)
    check("the lifecycle stopped by SIGINT (exit 130) keeps its partial",
          first.returncode == 130 and os.path.exists(partial),
          "exit %d" % first.returncode)
    rc, _, err = run(life + ["--restart", "life.h5"], d)
    ok = rc == 0 and not os.path.exists(partial)
    if ok:
        with h5py.File(os.path.join(d, "life.h5"), "r") as f:
            ok = float(f["/longterm/cycle"][-1]) == 2e6
    check("then --restart continues the kept partial to 2e6 cycles", ok,
          "exit %d: %s" % (rc, err))


SWEEP = """[sweep]
base = default
[set]
solver.dt = 40 us
[axes]
vehicle.speed = 80 km/h, 100 km/h, 120 km/h, 140 km/h
"""


def item2_sweep(d):
    with open(os.path.join(d, "sw.ini"), "w") as f:
        f.write(SWEEP)
    a = subprocess.Popen([CROSSDYN, "sweep", "sw.ini", "-o", "sw"], cwd=d,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, env=CHILD_ENV)
    wait_for(os.path.join(d, "sw", "case-0000.status.partial"), 30)
    rc, _, err = run(["sweep", "sw.ini", "-o", "sw", "--case", "0"], d)
    check("--case 0 while a sweep runs it: exit 4, left to the sweep's pid",
          rc == 4 and "left to another process (pid %d)" % a.pid in err,
          "exit %d: %s" % (rc, err))
    b = subprocess.Popen([CROSSDYN, "sweep", "sw.ini", "-o", "sw"], cwd=d,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, env=CHILD_ENV)
    oa, ea = a.communicate(timeout=600)
    ob, eb = b.communicate(timeout=600)
    text = oa + ea + ob + eb
    computed = re.findall(r"sweep: case (\d+) done in", text)
    check("two sweeps on one DIR both exit 0", a.returncode == 0 and
          b.returncode == 0, "exit %d, %d: %s" % (a.returncode, b.returncode,
                                                  text))
    check("each of the 4 cases computed once (%s)" % ",".join(computed),
          sorted(computed) == ["0", "1", "2", "3"], text)
    rows = open(os.path.join(d, "sw", "index.csv")).read().splitlines()[1:]
    status = [r.split(",")[1] for r in rows]
    check("the index has every case done", status == ["done"] * 4,
          str(status))
    left = [n for n in os.listdir(os.path.join(d, "sw")) if "partial" in n]
    check("no partial left in DIR", not left, str(left))
    # item 4: the index of single passes holds no NaN; what a single pass
    # does not have (no snapshots) is netCDF's fill, with _FillValue
    nonfinite, fills = [], {}
    with h5py.File(os.path.join(d, "sw", "index.h5"), "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.dtype.kind == "f":
                v = obj[()]
                if not np.all(np.isfinite(v)):
                    nonfinite.append(name)
                fills[name] = (np.asarray(v), obj.attrs.get("_FillValue"))
        f.visititems(visit)
    check("index.h5 holds no NaN or inf", not nonfinite, str(nonfinite))
    for name in ("metrics/contact_force_first", "metrics/contact_force_last",
                 "metrics/nose_settlement"):
        v, fv = fills.get(name, (None, None))
        check("index.h5 %s: every case the _FillValue 9.969209968386869e36"
              % name, v is not None and fv is not None
              and float(np.ravel(fv)[0]) == FILL and np.all(v == FILL),
              "%r, _FillValue %r" % (v, fv))


FILL = 9.969209968386869e36  # netCDF's default fill for doubles


def item4(d):
    """Absurd but finite inputs are bad input naming file, dataset and row."""
    if not os.path.exists(os.path.join(d, "p.h5")):
        run(["run", "-o", "p.h5"], d)
    rc, _, err = run(["sensor", "p.h5", "-o", "rec.h5"], d)
    check("item 4: a record from the sensor", rc == 0, err)
    rc, _, err = run(["trajectory", "rec.h5", "-o", "traj.h5"], d)
    check("item 4: its trajectory", rc == 0, err)
    shutil.copy(os.path.join(d, "rec.h5"), os.path.join(d, "rec_big.h5"))
    with h5py.File(os.path.join(d, "rec_big.h5"), "r+") as f:
        f["/record/acceleration"][1000] = 1e300
    rc, _, err = run(["trajectory", "rec_big.h5", "-o", "tbig.h5"], d)
    check("a record sample of 1e300 m/s^2 is exit 2 naming file, dataset, "
          "row and the limit", rc == 2 and "rec_big.h5" in err
          and "/record/acceleration, row 1000" in err
          and "limit of 10000 m/s^2" in err
          and not os.path.exists(os.path.join(d, "tbig.h5")), err)
    shutil.copy(os.path.join(d, "traj.h5"), os.path.join(d, "traj_big.h5"))
    with h5py.File(os.path.join(d, "traj_big.h5"), "r+") as f:
        f["/trajectory/z"][7] = 1e300
        f.attrs["tonnage_kg"] = 1e9
    rc, _, err = run(["campaign", "traj.h5", "traj_big.h5", "-o",
                      "camp.h5"], d)
    check("a trajectory of 1e300 m is exit 2 naming file, dataset and row",
          rc == 2 and "traj_big.h5" in err and "/trajectory/z, row 7" in err
          and "limit of 1 m" in err
          and not os.path.exists(os.path.join(d, "camp.h5")), err)


def main():
    d = tempfile.mkdtemp(prefix="xd-reliability-")
    try:
        item1(d)
        item2_run(d)
        item2_restart(d)
        item2_sweep(d)
        item4(d)
    finally:
        shutil.rmtree(d, ignore_errors=True)
    print("%d of %d checks passed" % (sum(results), len(results)))
    return 0 if all(results) else 1


if __name__ == "__main__":
    sys.exit(main())
