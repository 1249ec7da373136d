#!/usr/bin/python3
"""Bench of crossdyn calibrate (issue #13): the recovery fit of two
parameters (validation/calibration.py part A: plastic_constant and
viscoplastic_constant from the defaults against a synthetic truth) with
newmark-paper at dx 20 mm, on one rank and under mpirun on two; prints the
number of lifecycle runs, the wall time and the fitted values of each.
Timings only: nothing is asserted.

usage: /usr/bin/python3 bench/bench_calibrate.py CROSSDYN WORKDIR
       [--dx 20mm] [--mpiexec "mpirun --oversubscribe --allow-run-as-root"]
       [--ranks 1,2]
"""
import argparse
import os
import shlex
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "..", "validation"))
import calibration as V  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("crossdyn")
    ap.add_argument("workdir")
    ap.add_argument("--dx", default="20mm")
    ap.add_argument("--mpiexec",
                    default="mpirun --oversubscribe --allow-run-as-root")
    ap.add_argument("--ranks", default="1,2")
    a = ap.parse_args()
    cx = os.path.abspath(a.crossdyn)
    V.GEOM[V.GEOM.index("track.dx=40mm")] = "track.dx=" + a.dx
    work = os.path.abspath(os.path.join(a.workdir, "dx" + a.dx))
    camp = V.measured(cx, work, V.CAMPAIGNS)
    print("bench_calibrate: dx %s, campaigns at %s cycles" % (a.dx,
                                                              V.CAMPAIGNS))
    for n in [int(r) for r in a.ranks.split(",")]:
        mpi = None if n == 1 else shlex.split(a.mpiexec) + ["-n", str(n)]
        name = "fit_%drank.h5" % n
        r = V.fit(cx, work, camp, name, mpi=mpi)
        runs = [l for l in r["out"].splitlines() if "lifecycle runs" in l]
        print("  %d rank(s): %s; wall %.0f s; plastic_constant %.6g mm^2/N, "
              "viscoplastic_constant %.6g" % (
                  n, runs[0].strip() if runs else "?", r["wall"],
                  r["value"][0] * 1e6, r["value"][1]))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
