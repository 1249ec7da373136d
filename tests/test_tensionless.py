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
- without the hanging mass (hanging_mass = 0) the rail lifts off beyond
  the contact zone and the pinned ends 30 m away bring it back: the closed
  form of that finite track (weightless_pinned), to 1e-4 of the largest
  deflection, and its contact end to 1.5 cells.
- [track] gap_table (B6): the rectangular void hanging under its weight,
  given as a table whose steps lie within 1 um of the cell midpoints,
  against the same closed form (1e-4); a pass with a table reruns from its
  output alone, the table file moved away, bit for bit (the table is
  embedded); a negative gap in the table and a table on a bilateral bed
  exit 2 naming the key (and the table's line).
- the bilateral bed: with no gap and no lift-off (the reference case's rail
  hangs 0.29 mm under its weight, the wheel lifts it at most 0.09 mm) a
  tensionless pass and a static solve equal the bilateral ones to 1e-12 of
  each dataset's largest value (the law adds exactly 0.0 there).
- convergence in dx of a pass over a 3 m void 30 mm deep (IDA, Hertz,
  rtol 1e-8): the deflection envelope's error against 5 mm decreases from
  20 to 10 mm (order 1.37 measured), and the peak contact force agrees
  within 2e-3 (the impact's sampled peak over a void scatters at 1e-3).
- the static solve on the graded mesh: the wheel at 9 m (cells of 0.2 m)
  with a void 108 m away equals the bilateral bed to 1e-9 (4.7e-13).
- the regularised law's limit: a pass over a void with bed_smoothing 4 um
  and 0.25 um agree to 1e-4 in the support load (rtol 1e-8; measured
  2.7e-5) and to the scatter of the impact's sampled peak force (2e-3).
- newmark-paper's active set (the exact law, e = 0): on
  cases/paper-consistent.ini (no gap, no lift-off) every /pass dataset
  equals the bilateral bed's bit for bit; over a 4 m void 2 mm deep just
  past the nose it differs from IDA with rigid contact by not much more
  than the two solvers differ on the bilateral bed (the snapped wheel's
  own difference, measured alike: at most 2x it plus 1e-3 of the largest
  value); its static initial state over the void is `crossdyn static`'s
  (the exact law) bit for bit.
  A contact set that cycles (a lifecycle over a 2 mm void, whose pass at
  cycle 40 used to stop with exit 3) runs, the cycling node held at the
  bed's surface for the step and counted; its --restart with another gap
  table's content exits 2 naming the key.
- bad input: `gap` without `tensionless`, a negative hanging mass or void
  depth, a void outside the track, a void on a bilateral bed exit 2 naming
  the key and write nothing. (Every registered solver runs on the
  tensionless bed, so none is left to refuse it.)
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


def read_pass(path):
    with h5py.File(path, "r") as f:
        p = f["/pass"]
        out = {k: p[k][()] for k in ("x", "x_contact", "contact_force",
                                     "rail_displacement", "deflection_max",
                                     "deflection_min", "support_load_max")}
        out["stats"] = {k: int(p["solver_stats/" + k][()])
                        for k in ("steps", "nonlin_iters", "lin_setups")}
    return out


def differences(a, b, lo, hi):
    """newmark (a) against IDA (b) over the wheel's x_c and the nodes x in
    [lo, hi]: the series at newmark's contact points (IDA's interpolated),
    the envelopes node by node. Returns {name: (max |a - b|, scale)}."""
    xc = a["x_contact"]
    m = (xc >= lo) & (xc <= hi)
    x = a["x"]
    n = (x >= lo) & (x <= hi)
    out = {}
    for k in ("rail_displacement", "contact_force"):
        v = np.interp(xc, b["x_contact"], b[k])
        out[k] = (np.max(np.abs(a[k] - v)[m]), np.max(np.abs(v[m])))
    for k in ("deflection_max", "deflection_min", "support_load_max"):
        out[k] = (np.max(np.abs(a[k] - b[k])[n]), np.max(np.abs(b[k][n])))
    return out


def newmark_paper(exe, src, d):
    """newmark-paper on the tensionless bed (docs/model.md, the active set)."""
    case = os.path.join(src, "cases", "paper-consistent.ini")
    same = os.path.join(src, "scripts", "same_results.py")

    # (1) no gap, no lift-off: the bilateral bed's pass, bit for bit
    outs = []
    for bed in ("bilateral", "tensionless"):
        name = "nm-%s.h5" % bed
        r = crossdyn(exe, ["run", case, "-o", name, "--quiet", "--set",
                           "track.bed=" + bed], d)
        check(r.returncode == 0, "newmark-paper on the %s bed runs (%s)"
              % (bed, r.stderr.strip()[:160]))
        outs.append(os.path.join(d, name))
    r = subprocess.run([sys.executable, same] + outs, capture_output=True,
                       text=True, timeout=120)
    check(r.returncode == 0,
          "newmark-paper, paper-consistent.ini: tensionless = bilateral bit "
          "for bit (%s)" % r.stdout.strip().splitlines()[-1][:160])

    # a contact set that cycles (damping in contact only makes the law jump
    # at d = 0): in this lifecycle over a 2 mm void the pass at cycle 40
    # had one node flip for 50 solves and the run stopped (exit 3); the
    # node is now held at the bed's surface for that step: the lifecycle
    # runs, every position finite, and the held node is counted
    with open(os.path.join(d, "nm-void.txt"), "w") as t:
        t.write("0 0\n16 0\n17 0.002\n18 0\n40 0\n")
    r = crossdyn(exe, ["run", case, "-o", "nm-cycle.h5", "--quiet", "--set",
                       "track.bed=tensionless", "--set",
                       "track.gap_table=" + os.path.join(d, "nm-void.txt"),
                       "--set", "longterm.cycles=40", "--stats"], d)
    ok = r.returncode == 0
    held = -1
    for line in r.stdout.splitlines():
        if line.strip().startswith("nodes held at the bed"):
            held = int(line.split("=")[1])
    if ok:
        with h5py.File(os.path.join(d, "nm-cycle.h5"), "r") as f:
            ok = bool(np.all(np.isfinite(f["/longterm/settlement"][()])))
    check(ok and held >= 1, "newmark-paper, a cycling contact set: the "
          "lifecycle runs (exit %d), finite, %d node(s) held at the bed in "
          "its last pass (%s)" % (r.returncode, held, r.stderr.strip()[:160]))

    # --restart compares the table's content: the same lifecycle continued
    # with another gap table is refused (exit 2, naming the key), nothing
    # written
    with open(os.path.join(d, "nm-void.txt"), "w") as t:
        t.write("0 0\n16 0\n17 0.003\n18 0\n40 0\n")
    r = crossdyn(exe, ["run", case, "-o", "nm-cycle2.h5", "--quiet", "--set",
                       "track.bed=tensionless", "--set",
                       "track.gap_table=" + os.path.join(d, "nm-void.txt"),
                       "--set", "longterm.cycles=50", "--restart",
                       "nm-cycle.h5"], d)
    check(r.returncode == 2 and "[track] gap_table" in r.stderr and
          not os.path.exists(os.path.join(d, "nm-cycle2.h5")) and
          not os.path.exists(os.path.join(d, "nm-cycle2.h5.partial")),
          "--restart with another gap table's content: exit %d, naming the "
          "key, nothing written (%s)" % (r.returncode, r.stderr.strip()[:200]))

    # newmark-paper takes the exact law (XD_SOLVER_EXACT_BED): the case's
    # bed_smoothing changes none of its results over a void, and the
    # pass's support load takes e = 0 too: in the snapshots, a node off the
    # bed within 50 um of it (where e = 50 um would give it a force) has
    # the support load k (0 - w_s) exactly (w_s = w - z of `crossdyn
    # static`)
    void = ["track.void_start=18m", "track.void_end=22m",
            "track.void_depth=2mm", "track.bed=tensionless"]
    vargs = []
    for s in void:
        vargs += ["--set", s]
    outs = []
    for e in ("1um", "50um"):
        name = "nm-smooth-%s.h5" % e
        r = crossdyn(exe, ["run", case, "-o", name, "--quiet", "--set",
                           "output.field_interval=1ms", "--set",
                           "track.bed_smoothing=" + e] + vargs, d)
        check(r.returncode == 0, "newmark-paper over a void, bed_smoothing "
              "%s, runs (%s)" % (e, r.stderr.strip()[:160]))
        outs.append(os.path.join(d, name))
    r = subprocess.run([sys.executable, same] + outs, capture_output=True,
                       text=True, timeout=120)
    check(r.returncode == 0,
          "newmark-paper over a void: bed_smoothing 1 um and 50 um give the "
          "same results bit for bit (%s)"
          % r.stdout.strip().splitlines()[-1][:160])
    r = crossdyn(exe, ["static", case, "-o", "nm-ws.h5", "--quiet"] + vargs,
                 d)
    check(r.returncode == 0, "static over the void runs")
    with h5py.File(os.path.join(d, "nm-ws.h5"), "r") as f:
        ws = f["/static/rail_position"][()] - f["/static/deflection"][()]
        gap = f["/static/gap"][()]
    with h5py.File(outs[1], "r") as f:
        z, q = f["/pass/fields/z"][()], f["/pass/fields/support_load"][()]
    dd = z + ws - gap
    near = (dd < 0.0) & (dd > -50e-6)
    near[:, 0] = near[:, -1] = False
    kb = 0.016e6 / 1e-3  # N/m^2: the case's 0.016 kN/mm^2
    err = np.max(np.abs(q + kb * ws)[near]) / np.max(np.abs(q)) \
        if near.any() else np.inf
    check(near.sum() > 100 and err <= 1e-12,
          "newmark-paper's support load off the bed: %d snapshot nodes "
          "within 50 um of it carry -k w_s to %.1e of the largest (the "
          "exact law; tolerance 1e-12)" % (near.sum(), err))

    # (2) a void of 4 m, 2 mm deep (cosine), 1 m past the nose (17 m),
    # against IDA with rigid contact. The wheel runs from 17.5 m: the rigid
    # wheel's impulse at the nose kink costs IDA ~30 s at this tolerance
    # and is no part of the bed. IDA at atol_velocity 1e-6 m/s, where its
    # rigid contact force is smooth (tests/test_solvers.c). On the
    # bilateral bed the two differ by the snapped wheel's own error
    # (newmark-paper's contact force runs ~2.5 % above IDA's here, its
    # deflection with it): the tensionless difference may be at most twice
    # that, plus 1e-3 of the largest value (measured: 1.1-1.3 times it).
    void = void[:3]
    window = ["vehicle.x_start=17.5m", "vehicle.x_end=25m"]
    ida = ["solver.method=ida", "solver.contact=rigid",
           "solver.atol_velocity=1e-6m/s"]
    res = {}
    for bed, extra in (("bilateral", []), ("tensionless", void)):
        for solver, sets in (("newmark", []), ("ida", ida)):
            name = "void-%s-%s.h5" % (solver, bed)
            args = ["run", case, "-o", name, "--quiet"]
            for s in window + ["track.bed=" + bed] + extra + sets:
                args += ["--set", s]
            r = crossdyn(exe, args, d)
            check(r.returncode == 0, "%s on the %s bed, 17.5-25 m, runs (%s)"
                  % (solver, bed, r.stderr.strip()[:160]))
            res[(solver, bed)] = read_pass(os.path.join(d, name))
    bil = differences(res[("newmark", "bilateral")],
                      res[("ida", "bilateral")], 18.0, 24.5)
    ten = differences(res[("newmark", "tensionless")],
                      res[("ida", "tensionless")], 18.0, 24.5)
    for k in bil:
        db, scale = bil[k]
        dt = ten[k][0]
        check(dt <= 2.0 * db + 1e-3 * scale,
              "void pass, newmark-paper against IDA rigid, %s over 18-24.5 "
              "m: %.3g on the tensionless bed, %.3g on the bilateral one "
              "(ratio %.2f; tolerance 2x + %.3g)"
              % (k, dt, db, dt / db, 1e-3 * scale))
    st = res[("newmark", "tensionless")]["stats"]
    check(st["nonlin_iters"] > 0 and st["lin_setups"] > 0,
          "void pass: newmark-paper's active set changes contact: %d steps, "
          "%d repeated solves (%.3f solves per step), %d refactorisations"
          % (st["steps"], st["nonlin_iters"],
             1.0 + st["nonlin_iters"] / st["steps"], st["lin_setups"]))

    # (3) the static initial state is `crossdyn static`'s (the exact law),
    # bit for bit: with the wheel over the void's centre (the void closed
    # under it) and 4 m before the void (the rail hanging over it, open)
    for x0, closed in ((20.0, True), (14.0, False)):
        args = []
        for s in void + ["vehicle.x_start=%gm" % x0,
                         "vehicle.x_end=%gm" % (x0 + 0.5),
                         "track.bed=tensionless"]:
            args += ["--set", s]
        r1 = crossdyn(exe, ["run", case, "-o", "nm-init.h5", "--quiet",
                            "--set", "output.field_interval=1ms"] + args, d)
        r2 = crossdyn(exe, ["static", case, "-o", "nm-static.h5",
                            "--quiet"] + args, d)
        check(r1.returncode == 0 and r2.returncode == 0,
              "newmark-paper from %g m and its static state run (%s%s)"
              % (x0, r1.stderr.strip()[:80], r2.stderr.strip()[:80]))
        with h5py.File(os.path.join(d, "nm-init.h5"), "r") as a, \
                h5py.File(os.path.join(d, "nm-static.h5"), "r") as b:
            t0 = a["/pass/fields/t_field"][0]
            z0 = a["/pass/fields/z"][0]
            zs = b["/static/deflection"][()]
            x = b["/static/x"][()]
            w, g = b["/static/rail_position"][()], b["/static/gap"][()]
        e = np.max(np.abs(z0 - zs)) / np.max(np.abs(zs))
        inside = (x > 18.0) & (x < 22.0)
        n_open = int(np.sum(w[inside] < g[inside]))
        check(t0 == 0.0 and e <= 1e-12 and (n_open == 0) == closed,
              "newmark-paper's static initial state, wheel at %g m = "
              "crossdyn static: %.1e of the largest (tolerance 1e-12); the "
              "void %s (%d of its %d nodes open)"
              % (x0, e, "closed" if closed else "open", n_open,
                 int(np.sum(inside))))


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

    # no weight (hanging_mass = 0): only the load holds the rail down, it
    # lifts off beyond a and the pinned ends bring it back to zero: the
    # closed form of the whole 60 m track, pinned at both ends
    P = 1e5
    sol = cf.weightless_pinned(EI, K, P, L / 2)
    x, w, f = static(exe, d, "weightless", 0, P)
    compare("weightless rail, pinned ends 30 m away", x, w, sol.w, L / 2 + 1)
    ends = contact_ends(x, f)
    check(len(ends) >= 1 and abs(ends[0] - sol.a) <= 1.5 * DX,
          "weightless: contact ends at %s m, closed form a = %.4f m "
          "(tolerance 1.5 dx)" % (np.round(ends[:1], 4), sol.a))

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

    # [track] gap_table (B6): the rectangular void above as a measured gap,
    # its steps 2 um wide at the cell midpoints (linear between points, so
    # every node sees 0 or g0), against the same closed form
    table = os.path.join(d, "gap.txt")
    with open(table, "w") as t:
        t.write("# units: m mm\n0 0\n")
        for xe, inside in ((X0 - c, False), (X0 + c, True)):
            a, b = (0.0, g0 * 1e3) if not inside else (g0 * 1e3, 0.0)
            t.write("%.6f %g\n%.6f %g\n" % (xe - 1e-6, a, xe + 1e-6, b))
        t.write("%g 0\n" % L)
    gap = "gap_table = %s\n" % table
    x, w, f = static(exe, d, "gap_table", 480, 1.0, x0=5.0, void=gap)
    compare("gap table: void hanging under its weight", x, w,
            cf.void_hanging(EI, K, q, c, g0).w, 12.0)
    # embedded: a pass made with the table reruns from its file alone,
    # the table deleted, to the same datasets bit for bit
    small = CASE % dict(L=20, dx=0.02, EI=EI, k=K, m=480, P=1e5, x0=5.0,
                        x1=15.0, g=G,
                        void="gap_table = %s\n" % table.replace(
                            "gap.txt", "gap-small.txt"))
    with open(os.path.join(d, "gap-small.txt"), "w") as t:
        t.write("0 0\n9 0\n10 0.002\n11 0\n20 0\n")
    with open(os.path.join(d, "gap-small.ini"), "w") as t:
        t.write(small)
    r = crossdyn(exe, ["run", "gap-small.ini", "-o", "gap-pass.h5",
                       "--quiet"], d)
    check(r.returncode == 0, "a pass with a gap table runs (%s)"
          % r.stderr.strip()[-200:])
    os.rename(os.path.join(d, "gap-small.txt"),
              os.path.join(d, "gap-small.moved"))
    r = crossdyn(exe, ["rerun", "gap-pass.h5", "-o", "gap-rerun.h5",
                       "--quiet"], d)
    same, n = r.returncode == 0, 0
    if same:
        with h5py.File(os.path.join(d, "gap-pass.h5"), "r") as a, \
                h5py.File(os.path.join(d, "gap-rerun.h5"), "r") as b:
            for k in ("rail_displacement", "contact_force", "support_load_max",
                      "deflection_max"):
                same = same and np.array_equal(a["/pass/" + k][()],
                                               b["/pass/" + k][()])
                n += 1
            same = same and a["/input/gap_table"][()] == \
                b["/input/gap_table"][()]
    check(same and n == 4, "gap table embedded: rerun without the file "
          "gives the pass bit for bit (exit %d, %s)"
          % (r.returncode, r.stderr.strip()[-200:]))
    os.rename(os.path.join(d, "gap-small.moved"),
              os.path.join(d, "gap-small.txt"))
    # a negative gap in the table, and a table on a bilateral bed: exit 2,
    # one line naming the key (and the line of the table), nothing written
    neg = os.path.join(d, "gap-neg.txt")
    with open(neg, "w") as t:
        t.write("0 0\n9 0\n10 -0.001\n11 0\n20 0\n")
    for sets, want in ((["track.gap_table=" + neg], ["[track] gap_table",
                                                      "line 3"]),
                       (["track.gap_table=" + table, "track.bed=bilateral"],
                        ["[track] gap_table", "tensionless"])):
        args = ["run", "gap-small.ini", "-o", "bad.h5"]
        for s in sets:
            args += ["--set", s]
        r = crossdyn(exe, args, d)
        check(r.returncode == 2 and all(s in r.stderr for s in want) and
              len(r.stderr.strip().splitlines()) == 1 and
              not os.path.exists(os.path.join(d, "bad.h5")),
              "bad input %s: exit %s, one line naming %s, no file (%s)"
              % ([s.replace(d, "DIR") for s in sets], r.returncode, want,
                 r.stderr.strip()[:200]))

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

    # convergence in dx of a pass over a void (IDA, Hertz; the default
    # case at rtol 1e-8): a void 3 m long and 30 mm deep at the nose, over
    # which the rail hangs through the wheel's impact at the nose (over a
    # void the wheel closes there, the sampled peak scatters by 1e-3 with
    # rtol and atol: docs/model.md); the peak contact force at dx 20, 10,
    # 5 mm, its change 10 -> 5 mm, and the wheel's path's error norm
    r = crossdyn(exe, ["converge", "--dx", "0.02,0.01,0.005", "--set",
                       "track.bed=tensionless", "--set",
                       "track.void_start=118.5m", "--set",
                       "track.void_end=121.5m", "--set",
                       "track.void_depth=30mm", "--set", "solver.rtol=1e-8",
                       "-o", "conv"], d)
    check(r.returncode == 0, "converge over the void runs (%s)"
          % r.stderr.strip()[-200:])
    import csv
    with open(os.path.join(d, "conv.csv")) as f:
        rows = [row for row in csv.DictReader(f) if row["param"] == "dx"]
    if len(rows) == 3:
        F = [float(row["peak_contact_force"]) for row in rows]
        dw = [float(row["w_max"]) for row in rows[:2]]
        spread = (max(F) - min(F)) / min(F)
        check(dw[1] < dw[0] and spread <= 2e-3,
              "pass over the void: the deflection envelope's error against "
              "5 mm %.3g, %.3g m at 20, 10 mm (decreasing; order %.2f), the "
              "peak contact force %.3f, %.3f, %.3f kN within 2e-3 (the "
              "impact's sampled peak over a void scatters at that level, "
              "docs/model.md): %.1e"
              % (dw[0], dw[1], np.log2(dw[0] / dw[1]), 1e-3 * F[0],
                 1e-3 * F[1], 1e-3 * F[2], spread))
    else:
        check(False, "converge wrote three dx rows (%d)" % len(rows))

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
    check(dF <= 2e-3 and dq <= 1e-4,
          "bed_smoothing 4 um against 0.25 um: peak contact force %.1e "
          "(tolerance 2e-3: the impact's sampled peak over a closing void "
          "scatters by 1.3e-3, docs/model.md), support load envelope %.1e of "
          "its largest (tolerance 1e-4)" % (dF, dq))

    newmark_paper(exe, src, d)

    # the static solve on the graded mesh: the default case with the wheel
    # at 9 m, where the cells are 0.2 m (row weights about 20, M3), with a
    # void 108 m away at the nose, against the bilateral bed (the void
    # cannot reach the wheel: e^(-beta 108) = 1e-30): the rail under the
    # wheel to 1e-9 (a residual that dropped the row weights solved the
    # wrong equation there and launched the measuring run's wheel)
    ws = []
    for sets in ([], ["--set", "track.bed=tensionless", "--set",
                      "track.void_start=117m", "--set", "track.void_end=123m",
                      "--set", "track.void_depth=3mm"]):
        name = "graded-%d.h5" % len(sets)
        r = crossdyn(exe, ["static", "--set", "vehicle.x_start=9m", "-o",
                           name, "--quiet"] + sets, d)
        check(r.returncode == 0, "static at 9 m runs (%s)" % r.stderr.strip())
        with h5py.File(os.path.join(d, name), "r") as f:
            x, z = f["/static/x"][()], f["/static/deflection"][()]
        ws.append(z[(x > 4.0) & (x < 14.0)])
    e = np.max(np.abs(ws[0] - ws[1])) / np.max(np.abs(ws[0]))
    check(e <= 1e-9, "static on the graded mesh, wheel at 9 m, 108 m from a "
          "void: tensionless against bilateral %.1e (tolerance 1e-9)" % e)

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
