#!/usr/bin/python3
"""A run rebuilt from its file alone, and a restart that checks the case.

Usage: test_reproduce.py CROSSDYN SOURCE_DIR

Independent truths: the datasets of the original file (bit for bit, with
h5py), the bytes of a file that a refused command must not touch, and the
case text the command was given.

- `crossdyn case FILE` prints an INI that `crossdyn run` accepts and that
  gives the same datasets (a pass and a lifecycle);
- `crossdyn rerun FILE -o NEW` from another directory gives bit-identical
  datasets, also after the geometry table file is gone;
- `--restart` with a different case exits 2, names each differing key with
  both values and leaves the file's bytes as they were; at its cycles it
  says so and changes nothing; an extension records the command in the
  `history` attribute and the cycles reached in /input.
"""
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

CROSSDYN, SRC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SHORT = os.path.join(SRC, "cases", "validation-longterm-short.ini")
results = []


def run(args, cwd):
    p = subprocess.run([CROSSDYN] + args, cwd=cwd, capture_output=True,
                       text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                v = obj[()]
                out[name] = v if isinstance(v, (bytes, str)) else np.asarray(v).tobytes()
        f.visititems(visit)
    return out


def same_datasets(a, b, skip=()):
    da, db = datasets(a), datasets(b)
    names = (set(da) | set(db)) - set(skip)
    diff = sorted(n for n in names if da.get(n) != db.get(n))
    return diff


def check(name, ok, detail=""):
    results.append(ok)
    print(("PASS " if ok else "FAIL ") + name + ("" if ok else ": " + detail))


def case_and_rerun(tag, args, work, other):
    a = os.path.join(work, tag + ".h5")
    rc, _, err = run(args + ["-o", a, "--quiet"], work)
    check(tag + ": run", rc == 0, err)
    rc, ini, err = run(["case", a], other)
    check(tag + ": case prints the resolved case", rc == 0 and "[track]" in ini, err)
    ini_path = os.path.join(other, tag + "-resolved.ini")
    with open(ini_path, "w") as f:
        f.write(ini)
    b = os.path.join(other, tag + "-from-ini.h5")
    rc, _, err = run(["run", ini_path, "-o", b, "--quiet"], other)
    # the INI is now the case file as given, so /input/case_file differs, and
    # the default output.file follows the case file's name
    skip = ("input/case_file", "input/parameters/output/file")
    d = same_datasets(a, b, skip=skip) if rc == 0 else ["(run failed)"]
    check(tag + ": run of the printed case gives the same datasets", rc == 0 and not d,
          err + " differ: " + ", ".join(d))
    c = os.path.join(other, tag + "-rerun.h5")
    rc, _, err = run(["rerun", a, "-o", c, "--quiet"], other)
    d = same_datasets(a, c) if rc == 0 else ["(rerun failed)"]
    check(tag + ": rerun from another directory is bit-identical", rc == 0 and not d,
          err + " differ: " + ", ".join(d))
    return a


def table_case(work, other):
    table = os.path.join(work, "measured.txt")
    with open(table, "w") as f:
        f.write("# units: m mm\n")
        for i in range(41):
            x = 10.0 + 0.25 * i
            f.write("%.3f %.6f\n" % (x, 1.5 * np.exp(-((x - 15.0) / 0.8) ** 2)))
    case = os.path.join(work, "tabled.ini")
    with open(SHORT) as f:
        text = f.read()
    with open(case, "w") as f:
        f.write(text + "\n")
    a = os.path.join(work, "tabled.h5")
    rc, _, err = run(["run", case, "--set", "geometry.table=measured.txt",
                      "--set", "longterm.cycles=0", "-o", a, "--quiet"], work)
    check("table: run", rc == 0, err)
    with h5py.File(a, "r") as f:
        emb = f["input/geometry_table"][()]
        emb = emb.decode() if isinstance(emb, bytes) else emb
    with open(table) as f:
        check("table: /input/geometry_table holds the file's bytes", emb == f.read())
    os.remove(table)
    c = os.path.join(other, "tabled-rerun.h5")
    rc, _, err = run(["rerun", a, "-o", c, "--quiet"], other)
    d = same_datasets(a, c) if rc == 0 else ["(rerun failed)"]
    check("table: rerun after the table file is gone is bit-identical",
          rc == 0 and not d, err + " differ: " + ", ".join(d))
    rc, ini, _ = run(["case", a], other)
    check("table: case says the table is embedded", "embedded" in ini)


def restart_checks(work):
    base = ["run", SHORT, "--quiet", "--set", "vehicle.speed=100 km/h"]
    f = os.path.join(work, "mix.h5")
    rc, _, err = run(base + ["--set", "longterm.cycles=1000", "-o", f], work)
    check("restart: first run", rc == 0, err)
    before = open(f, "rb").read()
    rc, _, err = run(["run", SHORT, "--quiet", "--set", "vehicle.speed=160 km/h",
                      "--set", "longterm.cycles=3000", "--restart", f], work)
    names = "[vehicle] speed" in err and "27.77777778" in err and "44.44444444" in err
    check("restart: a different speed exits 2 naming the key and both values",
          rc == 2 and names and err.count("crossdyn: error:") == 1, "rc %d: %s" % (rc, err))
    check("restart: the refused restart leaves the file's bytes",
          open(f, "rb").read() == before and not os.path.exists(f + ".partial"))
    rc, _, err = run(base + ["--set", "longterm.cycles=1000", "--restart", f], work)
    check("restart: at its cycles says so and changes nothing",
          rc == 0 and "already at its 1000 cycles" in err and open(f, "rb").read() == before,
          "rc %d: %s" % (rc, err))
    rc, _, err = run(base + ["--set", "longterm.cycles=3000", "--restart", f], work)
    check("restart: an extension to 3000 cycles", rc == 0, err)
    with h5py.File(f, "r") as h:
        hist = h.attrs["history"]
        hist = hist.decode() if isinstance(hist, bytes) else hist
        lines = hist.strip().split("\n")
        cyc = h["input/parameters/longterm/cycles"][()]
        case = h["input/case"][()]
        case = case.decode() if isinstance(case, bytes) else case
        last = h["longterm/cycle"][-1]
    check("restart: history has one line per command, with UTC time",
          len(lines) == 2 and "--restart" in lines[1] and lines[1][:4].isdigit()
          and lines[1][19] == "Z", hist)
    check("restart: /input says the cycles reached",
          cyc == 3000 and last == 3000 and "cycles = 3000" in case, "%s %s" % (cyc, last))


def main():
    work = tempfile.mkdtemp(prefix="xd-reproduce-")
    other = tempfile.mkdtemp(prefix="xd-elsewhere-")
    try:
        case_and_rerun("pass", ["run"], work, other)
        case_and_rerun("lifecycle", ["run", SHORT, "--set", "longterm.cycles=3000"],
                       work, other)
        table_case(work, other)
        restart_checks(work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
        shutil.rmtree(other, ignore_errors=True)
    n_fail = results.count(False)
    print("%d passed, %d failed" % (len(results) - n_fail, n_fail))
    return 1 if n_fail else 0


if __name__ == "__main__":
    sys.exit(main())
