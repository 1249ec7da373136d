#!/usr/bin/python3
"""Validation study: the campaign round trip (issue #9; docs/campaign.md).

The paper-consistent lifecycle to 2e6 cycles with the IDA reference and
Hertz contact (whose wheel acceleration is Newton's for the wheel, exact to
the integrator's tolerance), five synthetic campaigns made from it by the
virtual sensor at 0.15, 1, 5, 15 and 27.2 Mt (no noise: the check is of the
chain, the noise study is validation/measure_roundtrip), their trajectories,
and `campaign --compare` against the same run. Checked: the growth of the
nose depth from the first to the last campaign, measured, within 3 % of the
simulated in-band growth. The same with newmark-paper is reported, not
checked: its wheel acceleration is the scheme's (S4 without the convective
terms v^2 w'' + 2 v w_t' of the rail under the moving wheel), so a sensor on
its passes does not see its own wheel trajectory.

Usage: campaign_roundtrip.py CROSSDYN SOURCE_DIR OUTPUT_DIR   (exit 1 on a
failed check). About 8 minutes on 2 cores (the IDA lifecycle).
"""
import os
import subprocess
import sys
import time

import h5py

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "..", "tests", "faults"))
import common  # noqa: E402  (the paper case: these studies are of it)


CROSSDYN, SRC, OUT = (os.path.abspath(a) for a in sys.argv[1:4])
MT = [0.15, 1, 5, 15, 27.2]
AXLE = 22500.0
TOL = 0.03


def run(args):
    p = subprocess.run([CROSSDYN] + common.with_paper(args), cwd=OUT, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("crossdyn %s: exit %d: %s" % (args[0], p.returncode, p.stderr))
    return p.stdout


def chain(tag, solver):
    cycles = [round(m * 1e9 / AXLE) for m in MT]
    life = "%s-life.h5" % tag
    snaps = ",".join(str(c) for c in sorted(set(cycles + [3000, 10000, 100000, 1000000, 2000000])))
    t0 = time.time()
    run(["run", "--quiet", "--set", "longterm.cycles=2e6", "--set",
         "longterm.snapshot_cycles=" + snaps] + solver + ["-o", life])
    wall = time.time() - t0
    trajs = []
    for m, c in zip(MT, cycles):
        rec, traj = "%s-rec-%g.h5" % (tag, m), "%s-traj-%g.h5" % (tag, m)
        run(["sensor", life, "--cycle", str(c), "--quiet", "-o", rec])
        run(["trajectory", rec, "--quiet", "-o", traj])
        trajs.append(traj)
    camp = "%s-campaign.h5" % tag
    run(["campaign"] + trajs + ["--compare", life, "--quiet", "-o", camp])
    with h5py.File(os.path.join(OUT, camp), "r") as f:
        meas = f["campaign/nose_depth"][:]
        sim = f["compare/nose_depth_sim"][:]
        rms = f["compare/rms"][:]
    return meas, sim, rms, wall


def main():
    os.makedirs(OUT, exist_ok=True)
    rows, fail = [], False
    for tag, solver, checked in (
            ("ida", ["--set", "solver.method=ida", "--set", "solver.contact=hertz"], True),
            ("newmark", [], False)):
        meas, sim, rms, wall = chain(tag, solver)
        g_m, g_s = meas[-1] - meas[0], sim[-1] - sim[0]
        rel = (g_m - g_s) / g_s
        ok = abs(rel) <= TOL
        if checked:
            fail |= not ok
        rows.append((tag, meas, sim, rms, rel, ok, checked, wall))
        print("%s: nose growth measured %.4f mm, simulated %.4f mm (%+.2f %%)"
              % (tag, 1e3 * g_m, 1e3 * g_s, 100 * rel))
    with open(os.path.join(OUT, "report.md"), "w") as f:
        f.write("# Validation: the campaign round trip\n\n"
                "The paper-consistent lifecycle (2e6 cycles, 22.5 t), the virtual "
                "sensor at the snapshots of 0.15, 1, 5, 15 and 27.2 Mt (no noise), "
                "`trajectory`, `campaign --compare` against the same run. Produced "
                "by `validation/campaign_roundtrip.py` (ctest -L slow -R "
                "campaign_roundtrip).\n\n")
        for tag, meas, sim, rms, rel, ok, checked, wall in rows:
            f.write("## %s (lifecycle %.0f s)\n\n| Mt | nose depth measured (mm) | "
                    "simulated (mm) | in-band RMS difference (mm) |\n|---|---|---|---|\n"
                    % (tag, wall))
            for m, a, b, r in zip(MT, meas, sim, rms):
                f.write("| %g | %.4f | %.4f | %.4f |\n" % (m, 1e3 * a, 1e3 * b, 1e3 * r))
            f.write("\nGrowth of the nose depth, first to last campaign: measured "
                    "minus simulated %+.2f %% of the simulated; %s\n\n"
                    % (100 * rel, ("within %.0f %%: passed" % (100 * TOL) if ok else
                                   "**beyond %.0f %%**" % (100 * TOL)) if checked
                       else "not checked (the scheme's acceleration, see above)"))
        f.write("Timings from a noisy shared machine.\n\n%s\n"
                % ("**FAILED**" if fail else "All checks passed."))
    print("1 passed, 0 failed" if not fail else "0 passed, 1 failed")
    return 1 if fail else 0


if __name__ == "__main__":
    sys.exit(main())
