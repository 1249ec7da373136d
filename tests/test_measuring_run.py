#!/usr/bin/python3
"""The sensor's measuring run ([sensor] x_start, x_end; docs/measurements.md).

usage: /usr/bin/python3 tests/test_measuring_run.py CROSSDYN SOURCE_DIR

A lifecycle whose passes run over 10..25 m and whose sensor measures over
5..35 m must store, as each snapshot's row of /longterm/wheel_trajectory,
the wheel's path of one pass over 5..35 m on the snapshot's state, and
`crossdyn sensor` must rerun that run. The independent truth: with no
settlement (plastic constant 1e-30 m^2/N, viscoplastic 0, no wear) the snapshot's
state is the new track, k_T = k_B0/3 = [track] bed_stiffness (eq. 49, 50),
so a plain `crossdyn run` with the vehicle over 5..35 m is the same pass:
its wheel trajectory, interpolated at the nodes as the lifecycle does, and
its sensor record must agree to 1e-9 of their largest value. Bad runs
(outside the track, start not before end) exit 2 naming the key and write
nothing.
"""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

FAILS = []
TOL = 1e-9


def check(cond, what):
    print("%s %s" % ("ok  " if cond else "FAIL", what))
    if not cond:
        FAILS.append(what)


def crossdyn(exe, args, cwd):
    return subprocess.run([exe] + args, cwd=cwd, capture_output=True,
                          text=True, timeout=600)


def sets(pairs):
    out = []
    for p in pairs:
        out += ["--set", p]
    return out


def main():
    exe, src = sys.argv[1], sys.argv[2]
    case = os.path.join(src, "cases", "paper-consistent.ini")
    quiet = ["settlement.plastic_constant=1e-30 m^2/N",
             "settlement.viscoplastic_constant=0", "geometry.wear_rate=0 m",
             "settlement.settlement_in_geometry=off"]
    with tempfile.TemporaryDirectory() as d:
        life = crossdyn(exe, ["run", case, "--quiet", "-o", "life.h5"] + sets(
            quiet + ["vehicle.x_start=10 m", "vehicle.x_end=25 m",
                     "sensor.x_start=5 m", "sensor.x_end=35 m",
                     "longterm.cycles=2", "longterm.snapshots=1"]), d)
        check(life.returncode == 0, "the lifecycle runs: " + life.stderr)
        plain = crossdyn(exe, ["run", case, "--quiet", "-o", "pass.h5"] + sets(
            quiet + ["vehicle.x_start=5 m", "vehicle.x_end=35 m"]), d)
        check(plain.returncode == 0, "the plain pass runs: " + plain.stderr)
        if FAILS:
            return 1
        with h5py.File(os.path.join(d, "life.h5"), "r") as f:
            x = f["/mesh/x"][:]
            row = f["/longterm/wheel_trajectory"][-1, :]
            cycle = f["/longterm/cycle"][-1]
            passes = f["/longterm/passes"][-1]
        with h5py.File(os.path.join(d, "pass.h5"), "r") as f:
            xc = f["/pass/x_contact"][:]
            zu = f["/pass/wheel_displacement"][:]
        check(cycle == 2 and passes == 2,
              "the snapshot at cycle 2 after 2 loop passes (the measuring "
              "run is not counted): cycle %g, passes %g" % (cycle, passes))
        inside = (x >= xc[0]) & (x <= xc[-1])
        check(np.all(np.isfinite(row[inside])) and
              np.all(~np.isfinite(row[~inside]) | (row[~inside] > 1e30)),
              "the row spans the measuring run %.3g..%.3g m, no more" %
              (xc[0], xc[-1]))
        truth = np.interp(x[inside], xc, zu)
        err = np.max(np.abs(row[inside] - truth)) / np.max(np.abs(truth))
        check(err <= TOL, "the row is the plain pass over 5..35 m: %.2e "
              "(tolerance %.0e)" % (err, TOL))
        recs = []
        for name, sim, extra in (("rl.h5", "life.h5", ["--cycle", "2"]),
                                 ("rp.h5", "pass.h5", [])):
            p = crossdyn(exe, ["sensor", sim, "--quiet", "-o", name] + extra,
                         d)
            check(p.returncode == 0, "sensor of %s: %s" % (sim, p.stderr))
            if p.returncode == 0:
                with h5py.File(os.path.join(d, name), "r") as f:
                    recs.append((f["/record/t"][:],
                                 f["/record/acceleration"][:]))
        if len(recs) == 2:
            (t1, a1), (t2, a2) = recs
            same = t1.shape == t2.shape
            e = (np.max(np.abs(a1 - a2)) / np.max(np.abs(a2)) if same
                 else np.inf)
            check(same and e <= TOL,
                  "the sensor reruns the measuring run: %d and %d samples, "
                  "%.2e" % (t1.size, t2.size, e))
        for pair, key in ((["sensor.x_start=-1 m"], "x_start"),
                          (["sensor.x_end=41 m"], "x_end"),
                          (["sensor.x_start=30 m", "sensor.x_end=20 m"],
                           "x_end")):
            p = crossdyn(exe, ["run", case, "--quiet", "-o", "bad.h5"] +
                         sets(pair), d)
            check(p.returncode == 2 and ("[sensor] " in p.stderr) and
                  (key in p.stderr) and
                  not os.path.exists(os.path.join(d, "bad.h5")),
                  "%s: exit 2 naming [sensor] %s, nothing written (exit %d: "
                  "%s)" % (" ".join(pair), key, p.returncode,
                           p.stderr.strip()))
    print("%d failed" % len(FAILS))
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
