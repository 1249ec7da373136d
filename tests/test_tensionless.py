#!/usr/bin/python3
"""The tensionless bed ([track] bed = tensionless; docs/model.md, B1-B5).

usage: /usr/bin/python3 tests/test_tensionless.py CROSSDYN SOURCE_DIR

Independent truths:
- the continuum solutions of an infinite beam on a tensionless Winkler bed
  (validation/tensionless_closed_forms.py, checked on its own by
  validation/test_tensionless_closed_forms.py): Weitsman's lift-off on
  either side of a point load on a light rail, a rail hanging over a void
  under its weight, with a load that does not close it and with one that
  does. `crossdyn static` solves the exact law (the active set) on a 60 m
  track at dx = 4 mm (beta L = 38: the pinned ends are far; the error is
  about 1e-6 there, while finer cells lose more to the rounding of the
  fourth difference, which grows as dx^-4: 3e-5 at 2 mm, measured); its rail
  position must match the closed form to 1e-4 of the largest deflection,
  and the ends of contact to one cell, within 12 m of the load (18 m from
  the pinned ends, where their own line has decayed to e^-11 of q/k). A rectangular void's edges lie on
  cell midpoints, where the lumped bed of each node is wholly in or out.
- the bilateral bed: with no gap and no lift-off (the reference case's rail
  hangs 0.29 mm under its weight, the wheel lifts it at most 0.09 mm) a
  tensionless pass and a static solve equal the bilateral ones to 1e-12 of
  each dataset's largest value (the law adds exactly 0.0 there).
- the regularised law's limit: a pass over a void with bed_smoothing 4 um
  and 0.25 um agree to 1e-5 in the peak force and 1e-4 in the support load
  (rtol 1e-8; measured 3e-8 and 2.7e-5).
- bad input: `gap` without `tensionless`, a negative hanging mass or void
  depth, a void outside the track, a void on a bilateral bed, a solver
  without the tensionless bed exit 2 naming the key and write nothing.
"""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

FAILS = []


def check(cond, what):
    print("%s %s" % ("ok  " if cond else "FAIL", what))
    if not cond:
        FAILS.append(what)


def crossdyn(exe, args, cwd):
    return subprocess.run([exe] + args, cwd=cwd, capture_output=True,
                          text=True, timeout=600)


EI, K = 2.44e7, 1.6e7  # N m^2, N/m^2 (the paper's Table 1)
G = 9.81
L, DX, X0 = 60.0, 0.004, 30.0

CASE = """[track]
length            = %(L)g m
dx                = %(dx)g m
bending_stiffness = %(EI)g N*m^2
mass_per_length   = 480 kg/m
bed_stiffness     = %(k)g N/m^2
bed_viscosity     = 0 N*s/m^2
bed               = tensionless
hanging_mass      = %(m)g kg/m
%(void)s
[vehicle]
wheel_load    = %(P)g N
unsprung_mass = 0 kg
speed         = 10 m/s
x_start       = %(x0)g m
x_end         = %(x1)g m
gravity       = %(g)g m/s^2

[geometry]
nose_position = 50 m

[solver]
method = ida
contact = hertz
"""


def static(exe, d, name, m, P, x0=X0, void=""):
    path = os.path.join(d, name + ".ini")
    with open(path, "w") as f:
        f.write(CASE % dict(L=L, dx=DX, EI=EI, k=K, m=m, void=void, P=P,
                            x0=x0, x1=x0 + 1.0, g=G))
    r = crossdyn(exe, ["static", path, "-o", name + ".h5", "--quiet"], d)
    check(r.returncode == 0, "%s: static runs (%s)" % (name, r.stderr.strip()))
    with h5py.File(os.path.join(d, name + ".h5"), "r") as f:
        return (f["/static/x"][()], f["/static/rail_position"][()],
                f["/static/support_force"][()])


def compare(name, x, w, truth, inner):
    """max |w - truth| over |x - X0| < inner, relative to max |truth|."""
    m = np.abs(x - X0) < inner
    e = np.max(np.abs(w[m] - truth(x[m] - X0))) / np.max(np.abs(truth(x[m] - X0)))
    check(e <= 1e-4, "%s: the rail's position against the closed form: "
          "%.2e of the largest (tolerance 1e-4)" % (name, e))
    return e


def contact_ends(x, f):
    """x - X0 where the support force changes between zero and nonzero,
    on the right of the load."""
    right = x > X0
    on = f[right] > 0.0
    xs = x[right] - X0
    return xs[1:][on[1:] != on[:-1]]


def main():
    exe, src = sys.argv[1], sys.argv[2]
    sys.path.insert(0, os.path.join(src, "validation"))
    import tensionless_closed_forms as cf
    d = tempfile.mkdtemp(prefix="xd-tensionless-")

    # Weitsman: a light rail (48 kg/m) under 100 kN lifts off
    q, P = 48 * G, 1e5
    sol = cf.weitsman(EI, K, q, P)
    x, w, f = static(exe, d, "weitsman", 48, P)
    compare("weitsman (P beta/q = 135)", x, w, sol.w, 12.0)
    ends = contact_ends(x, f)
    ok = len(ends) >= 2 and abs(ends[0] - sol.a) <= 1.5 * DX and \
        abs(ends[1] - sol.b) <= 1.5 * DX
    check(ok, "weitsman: contact ends at %s m, closed form a = %.4f m, "
          "b = %.4f m (tolerance 1.5 dx)" % (np.round(ends[:2], 4), sol.a,
                                             sol.b))

    # a void of 2c = 4 m + dx, 5 mm deep, edges on cell midpoints
    c, g0 = 2.0 + DX / 2, 5e-3
    void = ("void_start = %.4f m\nvoid_end = %.4f m\nvoid_depth = %g m\n"
            "void_shape = rectangular\n" % (X0 - c, X0 + c, g0))
    q = 480 * G
    # the rail hanging under its weight (the wheel 25 m away: e^(-16))
    x, w, f = static(exe, d, "void_hanging", 480, 1.0, x0=5.0, void=void)
    sol = cf.void_hanging(EI, K, q, c, g0)
    compare("void, hanging under its weight", x, w, sol.w, 12.0)
    # and under a load that does not close it, and one that does
    P_close = cf.void_closing_load(EI, K, q, c, g0)
    x, w, f = static(exe, d, "void_loaded", 480, 0.5 * P_close, void=void)
    compare("void under %.0f N (hanging)" % (0.5 * P_close), x, w,
            cf.void_hanging(EI, K, q, c, g0, 0.5 * P_close).w, 12.0)
    x, w, f = static(exe, d, "void_closed", 480, 1e5, void=void)
    sol = cf.void_closed(EI, K, q, c, g0, 1e5)
    compare("void closed by 100 kN", x, w, sol.w, 12.0)
    ends = contact_ends(x, f)
    check(len(ends) >= 1 and abs(ends[0] - sol.a) <= 1.5 * DX,
          "void closed: contact with the void's bottom ends at %s m, "
          "closed form a = %.4f m (tolerance 1.5 dx)"
          % (np.round(ends[:1], 4), sol.a))

    # no gap, no lift-off: the bilateral bed's results
    for cmd in (["static"], ["run"]):
        outs = []
        for bed in ("bilateral", "tensionless"):
            name = "%s-%s.h5" % (cmd[0], bed)
            r = crossdyn(exe, cmd + ["--set", "track.bed=" + bed, "-o", name,
                                     "--quiet"], d)
            check(r.returncode == 0, "%s on the %s bed runs" % (cmd[0], bed))
            outs.append(os.path.join(d, name))
        grp = "/static" if cmd[0] == "static" else "/pass"
        worst, n = 0.0, 0
        with h5py.File(outs[0], "r") as a, h5py.File(outs[1], "r") as b:
            def visit(name, obj):
                nonlocal worst, n
                if not isinstance(obj, h5py.Dataset) or obj.dtype.kind != "f":
                    return
                if "wall" in name or "last_step" in name:
                    return
                u, v = obj[()], b[grp + "/" + name][()]
                s = max(np.max(np.abs(u)) if u.size else 0.0, 1e-300)
                worst = max(worst, np.max(np.abs(u - v)) / s if u.size else 0)
                n += 1
            a[grp].visititems(visit)
        check(n > 0 and worst <= 1e-12,
              "%s: tensionless = bilateral with no gap and no lift-off, %d "
              "datasets, worst %.1e (tolerance 1e-12)" % (cmd[0], n, worst))

    # the regularisation's limit (B3): a pass over a 6 m void 3 mm deep at
    # rtol 1e-8, bed_smoothing 4 um against 0.25 um (16 times narrower)
    res = []
    for e in ("4um", "0.25um"):
        name = "smooth-%s.h5" % e
        r = crossdyn(exe, ["run", "-o", name, "--quiet", "--set",
                           "track.bed=tensionless", "--set",
                           "track.void_start=117m", "--set",
                           "track.void_end=123m", "--set",
                           "track.void_depth=3mm", "--set", "solver.rtol=1e-8",
                           "--set", "track.bed_smoothing=" + e], d)
        check(r.returncode == 0, "pass over a void, bed_smoothing %s" % e)
        with h5py.File(os.path.join(d, name), "r") as f:
            res.append((f["/pass/contact_force"][()].max(),
                        f["/pass/support_load_max"][()]))
    dF = abs(res[0][0] - res[1][0]) / res[1][0]
    dq = np.max(np.abs(res[0][1] - res[1][1])) / np.max(res[1][1])
    check(dF <= 1e-5 and dq <= 1e-4,
          "bed_smoothing 4 um against 0.25 um: peak contact force %.1e, "
          "support load envelope %.1e of its largest (tolerances 1e-5, 1e-4)"
          % (dF, dq))

    # bad input: exit 2, the key named, nothing written
    bad = [
        (["settlement.settlement_in_geometry=gap"], "settlement_in_geometry"),
        (["track.bed=tensionless", "track.hanging_mass=-1 kg/m"],
         "hanging_mass"),
        (["track.bed=tensionless", "track.void_depth=-1 mm"], "void_depth"),
        (["track.void_depth=1 mm", "track.void_start=100 m",
          "track.void_end=110 m"], "void_depth"),
        (["track.bed=tensionless", "track.void_depth=1 mm",
          "track.void_start=100 m", "track.void_end=300 m"], "void_end"),
        (["track.bed=tensionless", "solver.method=newmark-paper",
          "solver.contact=rigid", "track.dx_max=10 mm"], "tensionless"),
    ]
    for sets, key in bad:
        out = os.path.join(d, "bad.h5")
        args = ["run", "-o", "bad.h5"]
        for s in sets:
            args += ["--set", s]
        r = crossdyn(exe, args, d)
        check(r.returncode == 2 and key in r.stderr and
              len(r.stderr.strip().splitlines()) == 1 and
              not os.path.exists(out),
              "bad input %s: exit %s, one line naming %s, no file (%s)"
              % (sets, r.returncode, key, r.stderr.strip()[:160]))

    if FAILS:
        print("%d check(s) failed" % len(FAILS))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
