#!/usr/bin/python3
"""The model's range of validity (issue #24 item 5; docs/cases.md, "Range of
validity").

usage: /usr/bin/python3 tests/test_validity.py CROSSDYN SOURCE_DIR

Each reproducer of the issue, run on the embedded default case, must give
the documented warning on stderr and the same criterion in the root
attribute `model_range` (or, for the settlement beyond the ballast layer,
exit 3 naming the cycle); the default pass, a pass on a mesh just inside
the mesh criterion and a normal lifecycle must give neither (no false
positives). The truth each flag is checked against is independent of the
code's check: the thresholds as docs/cases.md states them, applied here to
the case's own parameters (beta from EI and k) or to the data the file
holds (/pass/deflection_max, /pass/contact_force, /longterm/settlement).
"""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

FAILS = []
WARN = "crossdyn: warning: outside the model's range"

# the paper-consistent case (cases/paper-consistent.ini, `crossdyn check`)
EI, K, F0, DIP_LENGTH, LENGTH = 24.4e6, 16e6, 100e3, 2.0, 40.0
# docs/cases.md, "Range of validity"
DEFLECTION_MAX, FORCE_RATIO, SETTLEMENT_WARN, BALLAST = 0.025, 10.0, 0.05, 0.3


def check(cond, what):
    print("%s %s" % ("ok  " if cond else "FAIL", what))
    if not cond:
        FAILS.append(what)


PAPER = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(
    __file__))), "cases", "paper-consistent.ini")


def run(exe, sets, cwd, name, case=PAPER):
    argv = [exe, "run"] + ([case] if case else []) + ["--quiet", "-o", name]
    for s in sets:
        argv += ["--set", s]
    p = subprocess.run(argv, cwd=cwd, capture_output=True, text=True,
                       timeout=600)
    return p.returncode, p.stderr, os.path.join(cwd, name)


def flags(path):
    """The criteria named in model_range (empty when absent)."""
    with h5py.File(path, "r") as f:
        text = f.attrs.get("model_range")
    if text is None:
        return set(), ""
    if isinstance(text, bytes):
        text = text.decode()
    return {part.split(":")[0].strip() for part in text.split(";")}, text


def warned(stderr):
    out = set()
    for line in stderr.splitlines():
        if line.startswith(WARN):
            out.add(line[len(WARN):].split(")")[0].strip(" ("))
    return out


def expect(label, rc, err, path, want):
    """Exit 0, the criteria `want` warned and flagged, and no other."""
    check(rc == 0, "%s: exit 0 (got %d: %s)" % (label, rc, err.strip()[-300:]))
    if rc != 0:
        return
    got, text = flags(path)
    check(warned(err) == want, "%s: warned %s, expected %s"
          % (label, sorted(warned(err)), sorted(want)))
    check(got == want, "%s: model_range %s (%r), expected %s"
          % (label, sorted(got), text, sorted(want)))


def main():
    exe = os.path.abspath(sys.argv[1])
    tmp = tempfile.mkdtemp(prefix="xd_validity_")
    beta = (K / (4.0 * EI)) ** 0.25
    dx_max = min(0.25 / beta, DIP_LENGTH / 10.0)  # 0.2 m: the dip decides

    # no false positives: the embedded default's pass (cases/reference.ini),
    # the paper-consistent pass, a mesh just inside the limit
    rc, err, path = run(exe, [], tmp, "reference.h5", case=None)
    expect("default pass (reference)", rc, err, path, set())
    rc, err, path = run(exe, [], tmp, "default.h5")
    expect("paper-consistent pass", rc, err, path, set())
    rc, err, path = run(exe, ["track.dx=%g m" % dx_max], tmp, "inside.h5")
    expect("dx = %g m (= the limit)" % dx_max, rc, err, path, set())

    # (d) a mesh that resolves nothing, and one just outside the limit
    for dx in (1.0, 0.25):
        check(dx > dx_max and abs(LENGTH / dx - round(LENGTH / dx)) < 1e-9,
              "dx = %g m is outside the mesh limit %g m" % (dx, dx_max))
        rc, err, path = run(exe, ["track.dx=%g m" % dx], tmp, "mesh.h5")
        expect("dx = %g m" % dx, rc, err, path, {"mesh"})

    # a graded mesh (docs/model.md): its coarse cells against a quarter of
    # 1/beta (0.39 m): dx_max 1 m warns, 100 mm does not
    graded = ["solver.method=ida", "solver.contact=hertz",
              "track.length=60 m", "geometry.nose_position=30 m",
              "vehicle.x_start=5 m", "vehicle.x_end=55 m",
              "track.fine_zone=20 m, 40 m", "track.grading=1.5"]
    check(1.0 > 0.25 / beta > 0.1, "1/(4 beta) = %g m between 0.1 and 1 m"
          % (0.25 / beta))
    rc, err, path = run(exe, graded + ["track.dx_max=1 m"], tmp, "g1.h5")
    expect("graded, dx_max = 1 m", rc, err, path, {"mesh"})
    rc, err, path = run(exe, graded + ["track.dx_max=100 mm"], tmp, "g2.h5")
    expect("graded, dx_max = 100 mm", rc, err, path, set())

    # (b) a 1 GN wheel load: the deflection; the force stays ~F_0 (= load)
    rc, err, path = run(exe, ["vehicle.wheel_load=1e6 kN"], tmp, "load.h5")
    expect("wheel_load = 1e6 kN", rc, err, path, {"deflection"})
    if rc == 0:
        with h5py.File(path, "r") as f:
            z = max(f["pass/deflection_max"][...].max(),
                    -f["pass/deflection_min"][...].min())
        check(z > DEFLECTION_MAX, "1 GN: the file's |z| = %g m > 25 mm" % z)

    # (c) and the rigid tensile force: a 1 m dip under rigid contact
    rc, err, path = run(exe, ["geometry.dip_depth=1 m"], tmp, "dip.h5")
    expect("dip_depth = 1 m", rc, err, path,
           {"deflection", "contact_force", "tensile_contact"})
    if rc == 0:
        with h5py.File(path, "r") as f:
            F = f["pass/contact_force"][...]
        check(F.max() > FORCE_RATIO * F0 and F.min() < 0.0,
              "1 m dip: the file's F_C in [%g, %g] N" % (F.min(), F.max()))
        check("solver.contact = hertz" in err and " t = " in err,
              "1 m dip: the tensile warning names the time and hertz")

    # a normal lifecycle: no warning, no flag
    life = ["longterm.cycles=2e4", "track.dx=20mm"]
    rc, err, path = run(exe, life, tmp, "life.h5")
    expect("lifecycle 2e4 cycles", rc, err, path, set())
    if rc == 0:
        with h5py.File(path, "r") as f:
            s = np.abs(f["longterm/settlement"][...]).max()
        check(s < SETTLEMENT_WARN, "lifecycle: the file's settlement %g m "
              "is within 50 mm" % s)

    # a lifecycle on a coarse mesh: the same mesh criterion as the pass
    rc, err, path = run(exe, ["longterm.cycles=3", "track.dx=0.25 m"], tmp,
                        "life_mesh.h5")
    expect("lifecycle dx = 0.25 m", rc, err, path, {"mesh"})

    # (a) settlement beyond 50 mm: a warning, the file's field says so
    fast = "settlement.plastic_constant=%s m^2/N"
    rc, err, path = run(exe, ["longterm.cycles=10", "track.dx=20mm",
                              fast % "2e-6"], tmp, "settle.h5")
    if rc == 0:
        with h5py.File(path, "r") as f:
            s = np.abs(f["longterm/settlement"][...]).max()
        want = {"settlement"} if SETTLEMENT_WARN < s < BALLAST else None
        check(want is not None, "settlement %g m within (50 mm, 0.3 m)" % s)
        expect("settlement warning", rc, err, path, want or set())
        check("cycle" in " ".join(l for l in err.splitlines()
                                  if "(settlement)" in l),
              "the settlement warning names the cycle")
    else:
        check(False, "settlement warning run: exit %d: %s" % (rc, err))

    # (a) settlement beyond the ballast layer: exit 3 naming the cycle
    rc, err, path = run(exe, ["longterm.cycles=10", "track.dx=20mm",
                              fast % "1e-5"], tmp, "stop.h5")
    errors = [l for l in err.splitlines() if l.startswith("crossdyn: error:")]
    check(rc == 3, "settlement beyond the ballast layer: exit 3 (got %d)" % rc)
    check(len(errors) == 1 and "ballast layer" in errors[0]
          and "cycle 1" in errors[0],
          "one error naming the ballast layer and the cycle: %s" % errors)
    check(not os.path.exists(path), "no stop.h5 written")

    # ... after snapshots: PATH.partial keeps the last one, which is within
    # the layer, and the message does not offer a --restart (it would stop
    # at the same cycle again)
    rc, err, path = run(exe, ["longterm.cycles=20", "track.dx=20mm",
                              fast % "2.8e-6"], tmp, "late.h5")
    errors = [l for l in err.splitlines() if l.startswith("crossdyn: error:")]
    check(rc == 3 and len(errors) == 1 and "ballast layer" in errors[0]
          and "--restart" not in errors[0],
          "a later stop: exit 3, no --restart offered: %d %s" % (rc, errors))
    partial = path + ".partial"
    check(not os.path.exists(path) and os.path.exists(partial),
          "a later stop: late.h5.partial kept, no late.h5")
    if os.path.exists(partial):
        with h5py.File(partial, "r") as f:
            s = np.abs(f["longterm/settlement"][...]).max(axis=1)
        check(len(s) >= 1 and s[-1] <= BALLAST,
              "the kept snapshots are within the layer: %s" % s)

    print("%d failed" % len(FAILS))
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
