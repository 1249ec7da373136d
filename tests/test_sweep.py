#!/usr/bin/python3
"""crossdyn sweep from the command line (docs/sweeps.md).

usage: /usr/bin/python3 tests/test_sweep.py CROSSDYN SOURCE_DIR [MPIEXEC]

A tiny lifecycle sweep (the short case, dx 50 mm, 200 cycles) of four
cases, one of which fails (IDA with a 1e30 N/m Hertz spring), run:
  - serially: exit 5, the failed case recorded with its message, the others
    done; the index's metrics against the case files read here with h5py;
  - under `MPIEXEC -n 2 --allow-run-as-root --oversubscribe`: the index and
    every case file equal the serial run's (bit-identical datasets and
    attributes, except provenance: created_utc, history, command_line,
    wall_time, and the index's wall time, host and rank);
  - again: only the failed case runs; a changed sweep is refused (exit 2,
    naming the case); --case N and --index; --list;
  - SIGINT in the middle: exit 130, an index saying what is done, and the
    same command finishes it; a rank killed with SIGKILL: an index of what
    is done, and the same command finishes it.
No timings are asserted. Prints one line per check; exits 1 if any failed.
"""
import csv
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

PROVENANCE = {"created_utc", "history", "command_line", "wall_time"}
INDEX_PROVENANCE = {"wall_time [s]", "host", "rank"}
FAILED = []


def check(name, ok, detail=""):
    print("%s  %s%s" % ("ok  " if ok else "FAIL", name,
                        "" if ok or not detail else ": " + str(detail)))
    if not ok:
        FAILED.append(name)


def run(argv, cwd, timeout=300):
    p = subprocess.run(argv, cwd=cwd, capture_output=True, text=True,
                       timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def sweep_text(src, speeds, cycles=200, name_extra="", fail=True,
               jump="settled"):
    n = len(speeds)
    method = ["newmark-paper"] * n
    contact = ["rigid"] * n
    hertz = ["0 N/m"] * n
    if n > 2 and fail:  # case 2 fails: IDA with an absurdly stiff Hertz spring
        method[2], contact[2], hertz[2] = "ida", "hertz", "1e30 N/m"
    return ("; test sweep%s\n[sweep]\nbase = %s/cases/validation-longterm-"
            "short.ini\n\n[set]\nlongterm.cycles = %d\nlongterm.snapshot_cycles"
            " = 10,100\nlongterm.cycle_jump = %s\n\n[axes]\n"
            "vehicle.speed = %s\n"
            "solver.method = with vehicle.speed: %s\n"
            "solver.contact = with vehicle.speed: %s\n"
            "vehicle.hertz_stiffness = with vehicle.speed: %s\n"
            % (name_extra, src, cycles, jump,
               ", ".join("%g km/h" % v for v in speeds), ", ".join(method),
               ", ".join(contact), ", ".join(hertz)))


def read_index(d):
    with open(os.path.join(d, "index.csv"), newline="") as f:
        return list(csv.DictReader(f))


def index_rows(d):
    return [{k: v for k, v in r.items() if k not in INDEX_PROVENANCE}
            for r in read_index(d)]


def h5_items(path):
    """{name: ('dataset', array, attrs) | ('group', None, attrs)}"""
    out = {}

    with h5py.File(path, "r") as f:
        def norm(v):  # object references (dimension scales) by their name
            if isinstance(v, h5py.Reference):
                return f[v].name if v else None
            if isinstance(v, np.ndarray) and v.dtype.names:  # REFERENCE_LIST
                return tuple(tuple(norm(x) for x in rec) for rec in v.ravel())
            if isinstance(v, np.ndarray) and v.dtype.kind == "O":
                return tuple(norm(e) for e in v.ravel())
            if isinstance(v, np.void) and v.dtype.names:
                return tuple(norm(x) for x in v)
            return v

        def attrs(obj):
            return {k: norm(obj.attrs[k]) for k in obj.attrs
                    if k not in PROVENANCE}

        out["/"] = ("group", None, attrs(f))

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                v = obj[()]
                out[name] = ("dataset", v, attrs(obj))
            else:
                out[name] = ("group", None, attrs(obj))
        f.visititems(visit)
    return out


def same_value(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        if a.dtype != b.dtype or a.shape != b.shape:
            return False
        if a.dtype.kind == "f":
            return a.tobytes() == b.tobytes()  # bit-identical, NaN included
        return np.array_equal(a, b)
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (np.isnan(a) and np.isnan(b))
    return a == b


def h5_equal(p, q, skip=()):
    a, b = h5_items(p), h5_items(q)
    a = {k: v for k, v in a.items() if k not in skip}
    b = {k: v for k, v in b.items() if k not in skip}
    if set(a) != set(b):
        return "objects differ: %s" % sorted(set(a) ^ set(b))[:5]
    for k in a:
        ka, va, aa = a[k]
        kb, vb, ab = b[k]
        if ka != kb or not same_value(va, vb):
            return "%s differs" % k
        if set(aa) != set(ab) or any(not same_value(aa[n], ab[n]) for n in aa):
            return "attributes of %s differ" % k
    return None


def dirs_equal(d1, d2, n):
    if index_rows(d1) != index_rows(d2):
        return "index.csv differs"
    why = h5_equal(os.path.join(d1, "index.h5"), os.path.join(d2, "index.h5"),
                   skip={"cases/wall_time", "cases/host", "cases/rank"})
    if why:
        return "index.h5: " + why
    for i in range(n):
        name = "case-%04d.h5" % i
        if os.path.exists(os.path.join(d1, name)) != \
                os.path.exists(os.path.join(d2, name)):
            return "%s in one only" % name
        if os.path.exists(os.path.join(d1, name)):
            why = h5_equal(os.path.join(d1, name), os.path.join(d2, name))
            if why:
                return "%s: %s" % (name, why)
    return None


def metrics_against_file(d, rows):
    """nose settlement, peak force, passes of done cases, read by h5py."""
    for r in rows:
        if r["status"] != "done":
            continue
        with h5py.File(os.path.join(d, r["file"]), "r") as f:
            x = f["/mesh/x"][()]
            xn = f["/input/parameters/geometry/nose_position"][()]
            p = int(np.argmin(np.abs(x - xn)))
            s = f["/longterm/settlement"][()][:, p]
            cyc = list(f["/longterm/cycle"][()])
            fm = f["/longterm/contact_force_max"][()]
            passes = int(f["/longterm/passes"][-1])
        got = (float(r["nose_settlement [m]"]),
               float(r["nose_settlement@100 [m]"]),
               float(r["peak_contact_force [N]"]), int(r["passes"]))
        want = (s[-1], s[cyc.index(100.0)], fm.max(), passes)
        if got != want:
            return "case %s: index %s vs file %s" % (r["index"], got, want)
    return None


def mtimes(d):
    return {n: os.stat(os.path.join(d, n)).st_mtime_ns
            for n in os.listdir(d) if n.endswith(".h5") and
            n.startswith("case-")}


def wait_for(cond, timeout):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if cond():
            return True
        time.sleep(0.05)
    return False


def status_files(d):
    return [n for n in os.listdir(d) if n.endswith(".status")] \
        if os.path.isdir(d) else []


def test_serial_mpi(xd, src, mpiexec, work):
    speeds = [80, 100, 120, 140]
    sw = os.path.join(work, "s.ini")
    with open(sw, "w") as f:
        f.write(sweep_text(src, speeds))
    rc, out, err = run([xd, "sweep", sw, "--list"], work)
    check("--list: exit 0, four cases, nothing written",
          rc == 0 and out.count("vehicle.speed=") == 4 and
          sorted(os.listdir(work)) == ["s.ini"], (rc, err))
    ser = os.path.join(work, "serial")
    rc, out, err = run([xd, "sweep", sw, "-o", ser], work)
    rows = read_index(ser) if os.path.exists(os.path.join(ser, "index.csv")) \
        else []
    st = [r["status"] for r in rows]
    check("serial: exit 5 (a case failed), the others done",
          rc == 5 and st == ["done", "done", "failed", "done"], (rc, st, err))
    check("serial: the failure's message in the index",
          len(rows) == 4 and "IDA" in rows[2]["message"] and
          not os.path.exists(os.path.join(ser, "case-0002.h5")),
          rows[2]["message"] if len(rows) > 2 else rows)
    why = metrics_against_file(ser, rows) if rows else "no index"
    check("serial: index metrics equal the case files' (h5py)", why is None,
          why)
    png = os.path.join(work, "plot.png")
    rc, out, err = run(["/usr/bin/python3", os.path.join(
        src, "postprocess", "plot_sweep.py"), ser, "--x", "vehicle.speed",
        "--y", "nose_settlement@100", "-o", png], work)
    check("plot_sweep.py: a PNG of a metric against an axis",
          rc == 0 and os.path.getsize(png) > 1000 if rc == 0 else False,
          err[-300:])
    if mpiexec:
        par = os.path.join(work, "mpi")
        rc, out, err = run([mpiexec, "-n", "2", "--allow-run-as-root",
                            "--oversubscribe", xd, "sweep", sw, "-o", par],
                           work)
        check("mpirun -n 2: exit 5", rc == 5, (rc, err[-500:]))
        why = dirs_equal(ser, par, len(speeds)) \
            if os.path.exists(os.path.join(par, "index.csv")) else "no index"
        check("mpirun -n 2: index and case files equal the serial run's",
              why is None, why)
        ranks = {r["rank"] for r in read_index(par) if r["status"] == "done"} \
            if why is None else set()
        check("mpirun -n 2: both ranks ran cases", ranks == {"0", "1"}, ranks)
    else:
        check("mpirun -n 2 (skipped: built without MPI)", True)
    before = mtimes(ser)
    rc, out, err = run([xd, "sweep", sw, "-o", ser], work)
    check("again: only the failed case runs, the files of the done ones "
          "untouched",
          rc == 5 and out.count("sweep: case") == 1 and "case 2" in out and
          mtimes(ser) == before, (rc, out))
    with open(sw, "w") as f:
        f.write(sweep_text(src, [80, 100, 120, 150]))
    files = sorted(os.listdir(ser))
    rc, out, err = run([xd, "sweep", sw, "-o", ser], work)
    check("changed sweep: exit 2 naming case 3, nothing written",
          rc == 2 and "case 3" in err and "1 case (3)" in err and
          sorted(os.listdir(ser)) == files and mtimes(ser) == before,
          (rc, err))
    with open(sw, "w") as f:
        f.write(sweep_text(src, speeds))
    one = os.path.join(work, "one")
    rc, out, err = run([xd, "sweep", sw, "-o", one, "--case", "1"], work)
    names = sorted(os.listdir(one)) if os.path.isdir(one) else []
    check("--case 1: exit 0, case 1's files only (no index)",
          rc == 0 and {"case-0001.h5", "case-0001.status"} <= set(names) and
          all(n.startswith("case-0001.") for n in names), (rc, names, err))
    env = dict(os.environ, SLURM_ARRAY_TASK_ID="3")
    p = subprocess.run([xd, "sweep", sw, "-o", one, "--case"], cwd=work,
                       capture_output=True, text=True, env=env)
    check("--case from SLURM_ARRAY_TASK_ID", p.returncode == 0 and
          os.path.exists(os.path.join(one, "case-0003.h5")), p.stderr)
    rc, out, err = run([xd, "sweep", sw, "-o", one, "--index"], work)
    st = [r["status"] for r in read_index(one)] if rc in (0, 5) else []
    check("--index: exit 5, cases 1 and 3 done, 0 and 2 not run",
          rc == 5 and st == ["not run", "done", "not run", "done"], (rc, st))
    why = h5_equal(os.path.join(ser, "case-0001.h5"),
                   os.path.join(one, "case-0001.h5"))
    check("--case 1: the file equals the sweep's", why is None, why)


def test_interrupt(xd, src, mpiexec, work):
    sw = os.path.join(work, "long.ini")
    with open(sw, "w") as f:
        # one pass per cycle: about 3 s of CPU a case, whatever the load
        f.write(sweep_text(src, [80, 90], cycles=1000, name_extra=" (long)",
                           jump="off"))
    d = os.path.join(work, "int")
    p = subprocess.Popen([xd, "sweep", sw, "-o", d], cwd=work,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    wait_for(lambda: any(n.endswith(".partial") for n in os.listdir(d))
             if os.path.isdir(d) else False, 60)
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    st = [r["status"] for r in read_index(d)] \
        if os.path.exists(os.path.join(d, "index.csv")) else []
    check("SIGINT: exit 130, the index says interrupted / not run",
          p.returncode == 130 and "interrupted" in st and
          st.count("done") + st.count("interrupted") + st.count("not run")
          == 2, (p.returncode, st, err[-300:]))
    rc, out, err = run([xd, "sweep", sw, "-o", d, "--quiet"], work, 600)
    st = [r["status"] for r in read_index(d)]
    check("SIGINT: the same command finishes the sweep",
          rc == 0 and st == ["done", "done"], (rc, st, err[-300:]))
    if not mpiexec:
        return
    d = os.path.join(work, "kill")
    with open(sw, "w") as f:
        f.write(sweep_text(src, [80, 85, 90, 95], cycles=1000, fail=False,
                           jump="off"))
    p = subprocess.Popen([mpiexec, "-n", "2", "--allow-run-as-root",
                          "--oversubscribe", xd, "sweep", sw, "-o", d],
                         cwd=work, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    wait_for(lambda: len(status_files(d)) >= 1 and
             any(n.endswith(".h5") for n in os.listdir(d)), 120)
    victim = rank_pid(1, d)
    if victim:
        os.kill(victim, signal.SIGKILL)
    try:
        out, err = p.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
    rows = read_index(d) if os.path.exists(os.path.join(d, "index.csv")) \
        else []
    done = {int(r["index"]) for r in rows if r["status"] == "done"}
    on_disk = {int(n[5:9]) for n in os.listdir(d)
               if n.startswith("case-") and n.endswith(".h5")}
    check("killed rank: mpirun fails, the index lists done cases whose "
          "files exist", victim is not None and p.returncode != 0 and
          rows and done and done <= on_disk,
          (victim, p.returncode, done, on_disk))
    rc, out, err = run([xd, "sweep", sw, "-o", d, "--quiet"], work, 900)
    st = [r["status"] for r in read_index(d)]
    check("killed rank: the same command finishes the sweep",
          rc == 0 and st == ["done"] * 4, (rc, st, err[-300:]))


def rank_pid(rank, d):
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open("/proc/%s/environ" % pid, "rb") as f:
                env = f.read().split(b"\0")
            with open("/proc/%s/cmdline" % pid, "rb") as f:
                cmd = f.read()
        except OSError:
            continue
        if (b"OMPI_COMM_WORLD_RANK=%d" % rank) in env and \
                d.encode() in cmd and b"sweep" in cmd:
            return int(pid)
    return None


def main():
    xd, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    mpiexec = sys.argv[3] if len(sys.argv) > 3 and sys.argv[3] else None
    work = tempfile.mkdtemp(prefix="xd-sweep-")
    try:
        os.mkdir(os.path.join(work, "a"))
        test_serial_mpi(xd, src, mpiexec, os.path.join(work, "a"))
        os.mkdir(os.path.join(work, "b"))
        test_interrupt(xd, src, mpiexec, os.path.join(work, "b"))
    finally:
        if "--keep" not in sys.argv:
            shutil.rmtree(work, ignore_errors=True)
    print("%d failed" % len(FAILED))
    return 1 if FAILED else 0


if __name__ == "__main__":
    sys.exit(main())
