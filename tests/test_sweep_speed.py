#!/usr/bin/python3
"""The speed sweep reproduces the sensitivity table (label slow).

usage: /usr/bin/python3 tests/test_sweep_speed.py CROSSDYN SOURCE_DIR [MPIEXEC]

Runs cases/sweeps/speed.ini (paper-consistent, 80 to 160 km/h, 2e6 cycles,
the controller of validation/reproduction/run.sh) with `crossdyn sweep`
(under MPIEXEC -n 2 when given) and compares the index with the rows of the
sensitivity table of docs/reproduction.md, which were made by one `crossdyn
run` per speed: s_nose(end) to the table's 0.01 mm, the peak contact force
of the first and the last pass to its 1 kN. The 140 km/h case is not in
the table and is only checked to lie between its neighbours.
"""
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile


def table_rows(src):
    """{speed km/h: (s_nose mm, F first kN, F end kN)} of paper-consistent."""
    out = {}
    with open(os.path.join(src, "docs", "reproduction.md")) as f:
        for line in f:
            c = [x.strip() for x in line.strip().strip("|").split("|")]
            if len(c) < 14 or c[0] != "paper-consistent":
                continue
            m = re.match(r"(\d+) km/h(, 10 mm, 4 m \(base\))?$", c[1])
            if m:
                out[int(m.group(1))] = (float(c[2]), float(c[11]),
                                        float(c[12]))
    return out


def main():
    xd, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    mpiexec = sys.argv[3] if len(sys.argv) > 3 and sys.argv[3] else None
    want = table_rows(src)
    work = tempfile.mkdtemp(prefix="xd-sweep-speed-")
    failed = 0
    try:
        d = os.path.join(work, "speed")
        cmd = [xd, "sweep", os.path.join(src, "cases/sweeps/speed.ini"),
               "-o", d, "--quiet"]
        if mpiexec:
            cmd = [mpiexec, "-n", "2", "--allow-run-as-root",
                   "--oversubscribe"] + cmd
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=3600)
        if p.returncode != 0:
            print("FAIL  the sweep: exit %d: %s" % (p.returncode,
                                                    p.stderr[-500:]))
            return 1
        rows = list(csv.DictReader(open(os.path.join(d, "index.csv"))))
        got = {}
        for r in rows:
            v = round(float(r["vehicle.speed [m/s]"]) * 3.6)
            got[v] = (round(1e3 * float(r["nose_settlement [m]"]), 2),
                      round(1e-3 * float(r["contact_force_first [N]"])),
                      round(1e-3 * float(r["contact_force_last [N]"])))
        for v in sorted(want):
            ok = v in got and got[v] == want[v]
            failed += not ok
            print("%s  %d km/h: s_nose(end) %s mm, F_C max first/end %s/%s kN"
                  " (table: %s)" % ("ok  " if ok else "FAIL", v,
                                    *(got.get(v, ("-", "-", "-"))), want[v]))
        ok = len(want) == 4 and 140 in got and \
            want[120][0] < got[140][0] < want[160][0]
        failed += not ok
        print("%s  140 km/h between 120 and 160 km/h: %s" %
              ("ok  " if ok else "FAIL", got.get(140)))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("%d failed" % failed)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
