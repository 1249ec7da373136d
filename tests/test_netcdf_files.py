"""Make one file of each kind crossdyn writes (a helper of test_netcdf.py,
test_paraview.py and python/tests): make(XD, DIR) returns {kind: path};
make_fit(XD, DIR) adds a calibration (FIT.h5) and a prediction (PRED.h5)."""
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


# the small crossing of tests/test_calibrate_cli.py: 40 m, dx 50 mm
SMALL = ["--set", "track.length=40m", "--set", "vehicle.x_start=2m",
         "--set", "vehicle.x_end=38m", "--set", "geometry.nose_position=20m",
         "--set", "track.dx=50mm",
         "--set", "settlement.settlement_in_geometry=rail"]


def make_fit(xd, d):
    """{"fit": FIT.h5, "predict": PRED.h5} in d, about 1 min: campaigns at
    100 and 300 cycles of the small crossing, plastic_constant fitted from
    0.1 mm^2/N, the prediction to 3000 cycles with 2 samples at the nose
    settlement the campaign's lifecycle had at 300 cycles."""
    import h5py
    import numpy as np
    j = lambda n: os.path.join(d, n)  # noqa: E731
    _run([xd, "run"] + SMALL + ["--set", "longterm.cycles=300", "--set",
                                "longterm.snapshots=1", "--set",
                                "longterm.cycle_jump=geometric", "--set",
                                "longterm.snapshot_cycles=100,300", "-q",
                                "-o", j("fit_life.h5")], d)
    for c in (100, 300):
        _run([xd, "sensor", j("fit_life.h5"), "--cycle", str(c), "-q",
              "-o", j("fit_rec%d.h5" % c)], d)
        _run([xd, "trajectory", j("fit_rec%d.h5" % c), "-q",
              "-o", j("fit_traj%d.h5" % c)], d)
    _run([xd, "campaign", j("fit_traj100.h5"), j("fit_traj300.h5"), "-q",
          "--set", "campaign.reference_start=-9m",
          "--set", "campaign.reference_end=-6m", "-o", j("fit_camp.h5")], d)
    _run([xd, "calibrate", "default", j("fit_camp.h5")] + SMALL +
         ["--fit", "settlement.plastic_constant",
          "--set", "settlement.plastic_constant=0.1 mm^2/N",
          "-o", j("FIT.h5")], d)
    with h5py.File(j("fit_life.h5"), "r") as f:
        x = f["/longterm/x"][()]
        nose = float(f["/input/parameters/geometry/nose_position"][()])
        limit = f["/longterm/settlement"][-1, int(np.argmin(np.abs(
            x - nose)))]
    _run([xd, "predict", j("FIT.h5"), "--limit",
          "nose_settlement=%.9g mm" % (limit * 1e3),
          "--set", "predict.cycles=3000", "--set", "predict.samples=2",
          "-o", j("PRED.h5")], d)
    return {"fit": j("FIT.h5"), "predict": j("PRED.h5")}
