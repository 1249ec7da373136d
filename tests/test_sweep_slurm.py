#!/usr/bin/python3
"""The Slurm templates on a single-node Slurm of the test's own (label slow).

usage: /usr/bin/python3 tests/test_sweep_slurm.py CROSSDYN SOURCE_DIR [MPIEXEC]

Starts munged, slurmctld and slurmd as root with a generated slurm.conf and
munge key in a temporary directory (scripts/slurm/local-slurm.sh, which
installs slurm-wlm and munge when missing), submits
scripts/slurm/sweep-array.sbatch for a small sweep (four cases, one core per
task) with the index job after it (--dependency=afterany), and, when built
with MPI, scripts/slurm/sweep-mpi.sbatch (srun --mpi=pmix, two ranks); waits
for the queue to drain; checks that every case is done and that both
indexes and all case files equal a serial run of the same sweep; stops
everything it started. Exits 77 (skipped) when not root or when Slurm
cannot start here, saying why.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_sweep as ts  # noqa: E402


def sh(argv, env=None, timeout=300, cwd=None):
    p = subprocess.run(argv, capture_output=True, text=True, env=env,
                       timeout=timeout, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def drain(env, timeout=900):
    t0 = time.time()
    while time.time() - t0 < timeout:
        rc, out, err = sh(["squeue", "-h"], env)
        if rc == 0 and not out.strip():
            return True
        time.sleep(1)
    return False


def main():
    xd, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    mpiexec = sys.argv[3] if len(sys.argv) > 3 and sys.argv[3] else None
    if os.geteuid() != 0:
        print("SKIP: needs root (slurmd, munged run as root here)")
        return 77
    work = tempfile.mkdtemp(prefix="xd-slurm-")
    slurm = os.path.join(work, "slurm")
    script = os.path.join(src, "scripts", "slurm", "local-slurm.sh")
    rc, out, err = sh(["bash", script, "start", slurm], timeout=900)
    if rc != 0:
        print("SKIP: Slurm does not start here: %s %s" % (out, err[-800:]))
        sh(["bash", script, "stop", slurm])
        return 77
    env = dict(os.environ, SLURM_CONF=os.path.join(slurm, "slurm.conf"))
    try:
        sw = os.path.join(work, "s.ini")
        with open(sw, "w") as f:
            f.write(ts.sweep_text(src, [80, 90, 100, 110], fail=False))
        ser = os.path.join(work, "serial")
        rc, out, err = sh([xd, "sweep", sw, "-o", ser, "--quiet"])
        ts.check("serial reference run", rc == 0, err[-300:])
        arr = os.path.join(work, "array")
        exp = "ALL,SWEEP=%s,OUT=%s,CROSSDYN=%s" % (sw, arr, xd)
        tmpl = os.path.join(src, "scripts", "slurm")
        rc, jid, err = sh(["sbatch", "--parsable", "--array=0-3%2",
                           "--export=" + exp,
                           os.path.join(tmpl, "sweep-array.sbatch")], env,
                          cwd=work)
        ts.check("sbatch the array template", rc == 0, err)
        rc, jid2, err = sh(["sbatch", "--parsable", "--dependency=afterany:" +
                            jid.strip(), "--export=" + exp + ",INDEX=1",
                            os.path.join(tmpl, "sweep-array.sbatch")], env,
                           cwd=work)
        ts.check("sbatch the index job after it", rc == 0, err)
        if mpiexec:
            mpi = os.path.join(work, "mpi")
            rc, jid3, err = sh(["sbatch", "--parsable", "--ntasks=2",
                                "--export=ALL,SWEEP=%s,OUT=%s,CROSSDYN=%s"
                                % (sw, mpi, xd),
                                os.path.join(tmpl, "sweep-mpi.sbatch")], env,
                               cwd=work)
            ts.check("sbatch the MPI template", rc == 0, err)
        ts.check("the queue drains", drain(env))
        st = [r["status"] for r in ts.read_index(arr)] \
            if os.path.exists(os.path.join(arr, "index.csv")) else []
        ts.check("array: every case done in the index", st == ["done"] * 4,
                 st)
        why = ts.dirs_equal(ser, arr, 4) if st else "no index"
        ts.check("array: index and case files equal the serial run's",
                 why is None, why)
        if mpiexec:
            why = ts.dirs_equal(ser, mpi, 4) \
                if os.path.exists(os.path.join(mpi, "index.csv")) \
                else "no index: " + open(os.path.join(
                    work, "slurm-%s.out" % jid3.strip())).read()[-500:]
            ts.check("srun (MPI template): index and case files equal the "
                     "serial run's", why is None, why)
            ranks = {r["rank"] for r in ts.read_index(mpi)} if why is None \
                else set()
            ts.check("srun: both ranks ran cases", ranks == {"0", "1"}, ranks)
    finally:
        sh(["bash", script, "stop", slurm])
        left = [p for p in ("slurmctld", "slurmd", "munged")
                if os.path.exists(os.path.join(slurm, p + ".pid"))]
        ts.check("stopped what it started", not left, left)
        if "--keep" not in sys.argv:
            shutil.rmtree(work, ignore_errors=True)
    print("%d failed" % len(ts.FAILED))
    return 1 if ts.FAILED else 0


if __name__ == "__main__":
    sys.exit(main())
