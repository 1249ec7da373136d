"""Make one file of each kind crossdyn writes (a helper of test_netcdf.py,
test_paraview.py and python/tests): make(XD, DIR) returns {kind: path}."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "faults"))
import common  # noqa: E402  (the paper case)


def _run(cmd, cwd):
    # the files of the paper-consistent case (tests/faults/common.py)
    cmd = cmd[:1] + common.with_paper(cmd[1:])
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s: exit %d: %s" % (" ".join(cmd), p.returncode,
                                                 p.stderr.strip()[-400:]))


def make(xd, d):
    """pass (fields, probes), lifecycle, record, trajectory, campaign,
    compare and a sweep's index in d; about 10 s."""
    j = lambda n: os.path.join(d, n)  # noqa: E731
    _run([xd, "run", "--set", "output.field_interval=5 ms",
          "--set", "output.probes=15 m, 17.5 m", "-o", j("pass.h5")], d)
    _run([xd, "run", "--set", "longterm.cycles=2000",
          "--set", "longterm.snapshot_cycles=1000,2000", "-o",
          j("life.h5")], d)
    _run([xd, "sensor", j("life.h5"), "--cycle", "0", "-o", j("rec0.h5")], d)
    _run([xd, "sensor", j("life.h5"), "--cycle", "2000", "-o",
          j("rec1.h5")], d)
    _run([xd, "trajectory", j("rec0.h5"), "-o", j("traj0.h5")], d)
    _run([xd, "trajectory", j("rec1.h5"), "-o", j("traj1.h5")], d)
    _run([xd, "campaign", j("traj0.h5"), j("traj1.h5"), "-o", j("camp.h5"),
          "--compare", j("life.h5")], d)
    _run([xd, "compare", j("pass.h5"), j("pass.h5"), "-o", j("cmp.h5")], d)
    with open(j("sw.ini"), "w") as f:
        f.write("[sweep]\nbase = %s\n[axes]\nvehicle.speed = "
                "linear(80 km/h, 100 km/h, 2)\n" % os.path.join(
                    os.path.dirname(os.path.abspath(__file__)), "..",
                    "cases", "paper-consistent.ini"))
    _run([xd, "sweep", j("sw.ini"), "-o", j("sweep")], d)
    return {"pass": j("pass.h5"), "lifecycle": j("life.h5"),
            "record": j("rec0.h5"), "trajectory": j("traj0.h5"),
            "campaign": j("camp.h5"), "compare": j("cmp.h5"),
            "sweep_index": j("sweep/index.h5")}
