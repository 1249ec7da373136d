#!/usr/bin/python3
"""Self-test of tensionless_closed_forms.py against properties that do not
come from the module's own formulas: `python3 test_tensionless_closed_forms.py`
prints one line per check and exits 0 if all pass, 1 otherwise.

Every derivative here is a finite difference of the returned w(x) with
weights from a Taylor (Vandermonde) system built below; the gap g(x) and
the bed law k max(0, w - g) are this file's own.

  ode       EI w'''' + k max(0, w - g) - q (9-point central stencil, O(h^6)):
            on a grid, h = 0.05/beta, at least 5 h from every region
            boundary, and at each region's midpoint, h = min(0.05/beta,
            width/10): max |residual| <= 1e-5 q
  cont      w .. w''' from one-sided stencils either side of every boundary
            (10 points, h = 0.02/beta; 7 points over a region narrower than
            0.21/beta): |jump in w^(m)| <= 1e-6 W beta^m, W = (q + P beta)/k;
            the shear jump at 0: |(w'''(0+) - w'''(0-)) EI/P - 1| <= 1e-6
  equil     int over |x| < L of (k max(0, w - g) - q) dx = P, L = 30/beta past
            the last boundary, trapezoid split at the kinks (h = 2e-4/beta):
            |error| <= 1e-8 (P + 2 q c)
  limits    see the messages: bilateral case, Weitsman near 2 e^pi and for
            p -> infinity (weightless contact end beta a = pi/2), void with
            c -> 0, the clamped-clamped limit, the closure load.
  weightless  weightless_pinned (q = 0, pinned ends): ode, cont, the shear
            jump, w = w'' = 0 at the pinned end, equilibrium with the end
            reactions, and beta a -> pi/2 as the track grows.
  fd        a brute-force finite-difference active-set solve (this file's
            own) converges to the module's w at O(h^2): max error <= 3e-4 W
            at h = 0.03/beta, error ratio 4 +- 1 on halving h.
"""

import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tensionless_closed_forms as T  # noqa: E402

EI, K = 2.44e7, 1.6e7
BETA = (K / (4 * EI)) ** 0.25
FAILED = []


def check(name, value, tol, ok=None):
    ok = (abs(value) <= tol) if ok is None else ok
    print("%s  %-58s %11.3e  (tol %.1e)" % ("PASS" if ok else "FAIL", name, value, tol))
    if not ok:
        FAILED.append(name)


def weights(offsets, m):
    """Finite-difference weights: sum_j w_j f(x + s_j h) = h^m f^(m)(x) + ..."""
    s = np.asarray(offsets, dtype=float)
    V = np.array([s ** i / math.factorial(i) for i in range(len(s))])
    e = np.zeros(len(s))
    e[m] = 1.0
    return s, np.linalg.solve(V, e)


def deriv(w, x, m, offsets, h):
    s, c = weights(offsets, m)
    return (w(x[..., None] + s * h) @ c) / h ** m


def gap_of(c, g0):
    return lambda x: np.where(np.abs(x) < c, g0, 0.0)


def cases():
    """(name, w, q, P, gap, boundaries x > 0, void half length c)"""
    out = []
    qb = 480 * 9.81
    out.append(("bilateral q=4709 P=1e5", lambda x: T.bilateral_point(EI, K, qb, 1e5, x),
                qb, 1e5, gap_of(0, 0), [], 0.0))
    for q, P in ((48 * 9.81, 1e5), (20 * 9.81, 1e5), (1e5 * BETA / 46.5, 1e5)):
        s = T.weitsman(EI, K, q, P)
        out.append(("weitsman p=%.1f" % (P * BETA / q), s.w, q, P, gap_of(0, 0),
                    [s.a, s.b], 0.0))
    q = 480 * 9.81
    for c, g0, P in ((1.0, 2e-3, 0.0), (2.0, 5e-3, 2e4), (3.0, 5e-3, 0.0)):
        s = T.void_hanging(EI, K, q, c, g0, P)
        out.append(("void_hanging c=%g g0=%gmm P=%g" % (c, g0 * 1e3, P), s.w, q, P,
                    gap_of(c, g0), [c], c))
    for c, g0, f in ((1.0, 2e-3, 1.5), (2.0, 5e-3, 1.5), (3.0, 5e-3, 2.5)):
        P = f * T.void_closing_load(EI, K, q, c, g0)
        s = T.void_closed(EI, K, q, c, g0, P)
        out.append(("void_closed c=%g g0=%gmm P=%.0f" % (c, g0 * 1e3, P), s.w, q, P,
                    gap_of(c, g0), [s.a, c], c))
    return out


def check_solution(name, w, q, P, gap, ends, c):
    W = (q + P * BETA) / K
    # --- ODE residual away from the boundaries: a grid with h = 0.05/beta,
    # plus every region's midpoint with h = min(0.05/beta, width/10)
    h = 0.05 / BETA
    L = (max(ends) if ends else 0.0) + 12 / BETA
    x = np.linspace(-L, L, 4001)
    kinks = np.array([0.0] + list(ends) + [-e for e in ends])
    x = x[np.min(np.abs(x[:, None] - kinks[None, :]), axis=1) > 5 * h]
    marks = [0.0] + sorted(ends)
    mids = [0.5 * (x0 + x1) for x0, x1 in zip(marks[:-1], marks[1:])]
    hm = [min(h, 0.1 * (x1 - x0)) for x0, x1 in zip(marks[:-1], marks[1:])]
    res = []
    for xs, hh in [(x, h)] + [(np.array([xm]), hh) for xm, hh in zip(mids, hm)]:
        d4 = deriv(w, xs, 4, np.arange(-4, 5), hh)
        res.append(EI * d4 + K * np.maximum(0.0, w(xs) - gap(xs)) - q)
    check("%s: ode max|res|/q" % name, np.max(np.abs(np.concatenate(res))) / q, 1e-5)
    # --- continuity at every boundary, shear jump at 0; each one-sided
    # stencil stays inside its region: 10 points h = 0.02/beta, or in a region
    # narrower than 0.21/beta 7 points spread over it (roundoff ~ 1/h^3)
    marks = [0.0] + sorted(ends) + [np.inf]
    width = [x1 - x0 for x0, x1 in zip(marks[:-1], marks[1:])]
    ns = [10 if d * BETA >= 0.21 else 7 for d in width]
    hs = [min(0.02 / BETA, d / (n + 0.5)) for d, n in zip(width, ns)]
    one = [np.arange(n) + 0.5 for n in ns]
    worst = 0.0
    for i, xb in enumerate(marks[1:-1]):
        for m in range(4):
            lft = deriv(w, np.array([xb]), m, -one[i], hs[i])[0]
            rgt = deriv(w, np.array([xb]), m, one[i + 1], hs[i + 1])[0]
            worst = max(worst, abs(rgt - lft) / (W * BETA ** m))
    if ends:
        check("%s: cont max|jump w^(m)|/(W beta^m), h beta >= %.3g"
              % (name, min(hs) * BETA), worst, 1e-6)
    if P > 0:
        d3 = [deriv(w, np.array([0.0]), 3, sg * one[0], hs[0])[0] for sg in (1, -1)]
        check("%s: shear jump (w'''+ - w'''-)EI/P - 1" % name,
              (d3[0] - d3[1]) * EI / P - 1, 1e-6)
    # --- equilibrium
    L = (max(ends) if ends else 0.0) + 30 / BETA
    pts = np.unique(np.array([-L, L, 0.0] + list(ends) + [-e for e in ends]))
    total = 0.0
    for x0, x1 in zip(pts[:-1], pts[1:]):
        n = int(np.ceil((x1 - x0) * BETA / 2e-4)) + 1
        xs = np.linspace(x0, x1, n)
        g = gap(np.array([0.5 * (x0 + x1)]))[0]   # the gap is constant between kinks
        f = K * np.maximum(0.0, w(xs) - g) - q
        total += (xs[1] - xs[0]) * (f.sum() - 0.5 * (f[0] + f[-1]))
    check("%s: equil (int - P)/(P + 2qc)" % name, (total - P) / (P + 2 * q * c), 1e-8)


def check_limits():
    q = 480 * 9.81
    x = np.linspace(-20, 20, 2001)
    s = T.weitsman(EI, K, q, 1e5)
    d = np.max(np.abs(s.w(x) - T.bilateral_point(EI, K, q, 1e5, x))) / (q / K)
    check("weitsman p=13.5: lifted False, max|w - bilateral|/(q/k)", d, 1e-14,
          ok=(not s.lifted) and d <= 1e-14)
    pth = 2 * np.exp(np.pi)
    s = T.weitsman(EI, K, 1e5 * BETA / (pth * (1 - 1e-9)), 1e5)
    check("weitsman p = 2e^pi (1 - 1e-9): no lift-off", float(s.lifted), 0.0)
    prev = np.inf
    for eps in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6):
        s = T.weitsman(EI, K, 1e5 * BETA / (pth * (1 + eps)), 1e5)
        A, B = s.a * BETA, s.b * BETA
        dev = max(abs(A - np.pi), abs(B - np.pi)) / math.sqrt(eps)
        print("      p = 2e^pi (1 + %g): a beta = %.10f, b beta = %.10f" % (eps, A, B))
        check("weitsman eps=%g: max|beta a,b - pi|/sqrt(eps), (b-a) falls" % eps,
              dev, 2.0, ok=dev <= 2.0 and B - A < prev and A < np.pi < B)
        prev = B - A
    # weightless limit: the contact end tends to pi/2 (w = w'' = w''' = 0 there)
    prev, bs = np.inf, []
    for p in (1e4, 1e5, 1e6):
        s = T.weitsman(EI, K, 1e5 * BETA / p, 1e5)
        d = s.a * BETA - np.pi / 2
        bs.append(s.b * BETA)
        print("      p = %g: a beta = %.8f, b beta = %.6f" % (p, s.a * BETA, s.b * BETA))
        check("weitsman p=%g: beta a - pi/2 > 0 and falling" % p, d, 0.15,
              ok=0 < d < prev and d <= 0.15)
        prev = d
    slope = math.log(bs[2] / bs[1]) / math.log(10.0)
    check("weitsman b ~ p^(1/3): d ln b / d ln p (1e5..1e6) - 1/3", slope - 1 / 3, 0.02)
    # void: c -> 0 with a deep gap gives q/k, w(0) k/q - 1 -> beta c (the missing
    # support 2 q c acting as a centre load on the bilateral beam)
    for c in (1e-2, 1e-3, 1e-4):
        s = T.void_hanging(EI, K, q, c, 0.1)
        r = (s.w0 * K / q - 1) / (BETA * c)
        check("void c=%g: (w(0) k/q - 1)/(beta c) - 1" % c, r - 1, 2 * BETA * c)
    # clamped-clamped limit, k -> infinity: span 2c with end moment M and the
    # semi-infinite beam's end rotation M/(beta EI) gives
    # sag = q (2c)^4/(384 EI) (1 + 4/(beta c) + O((beta c)^-2)).  The tensionless
    # regime fails there (edges lift off for beta c > ~3.2), so this checks the
    # linear solution behind void_hanging, and that void_hanging refuses it.
    for k in (1e16, 1e20):
        bc = (k / (4 * EI)) ** 0.25
        s = T._void_hanging_solution(EI, k, q, 1.0, 1.0, 0.0)
        r = (s.w(0.0) - s.w(1.0)) / (q * 2.0 ** 4 / (384 * EI))
        print("      k = %g: beta c = %.2f, sag / (q (2c)^4/(384 EI)) = %.8f" % (k, bc, r))
        check("clamped limit beta c=%.0f: ratio - (1 + 4/(beta c))" % bc,
              r - 1 - 4 / bc, 5 / bc ** 2)
    for args, what in (((EI, 1e12, q, 1.0, 1.0), "lifts off"),
                       ((EI, K, q, 1.0, 0.5e-3), "touches")):
        try:
            T.void_hanging(*args)
            raised = False
        except ValueError as e:
            raised = what in str(e)
        check("void_hanging raises ValueError (%s)" % what, 0.0, 0.0, ok=raised)
    # closure start: void_closed just above the closing load ~ void_hanging at it
    for c, g0 in ((1.0, 2e-3), (2.0, 5e-3), (3.0, 5e-3)):
        Pc = T.void_closing_load(EI, K, q, c, g0)
        h = T.void_hanging(EI, K, q, c, g0, Pc * (1 - 1e-12))
        t = T.void_closed(EI, K, q, c, g0, Pc * (1 + 1e-8))
        xs = np.linspace(-3 * c, 3 * c, 601)
        d = np.max(np.abs(t.w(xs) - h.w(xs))) / g0
        print("      c = %g, g0 = %g mm: P_close = %.4f N, hanging w(0) - g0 = %.2e m,"
              " closed a = %.3e m" % (c, g0 * 1e3, Pc, h.w0 - g0, t.a))
        check("closure start c=%g: beta a (P = P_close (1 + 1e-8))" % c, t.a * BETA, 1e-3)
        check("closure start c=%g: max|w_closed - w_hanging|/g0" % c, d, 1e-6)
        try:
            T.void_closed(EI, K, q, c, g0, Pc * 0.99)
            raised = False
        except ValueError as e:
            raised = "does not close" in str(e)
        check("void_closed raises ValueError below P_close (c=%g)" % c, 0.0, 0.0, ok=raised)


def fd_tensionless(q, P, c, g0, L, N):
    """Brute force: central differences (EI/h^4)(1, -4, 6, -4, 1) on N nodes
    of [-L, L], w = q/k on the two end nodes each side, P/h at the centre
    node, the bed by active sets (iterated until the set of pushing springs
    repeats).  The gap step at |x| = c sits on a node, which gets half a
    spring with gap g0 and half with gap 0 (midpoint rule: O(h^2))."""
    x = np.linspace(-L, L, N)
    h, n, xi = x[1] - x[0], N - 4, x[2:-2]
    A = sum(np.diag(np.full(n - abs(o), s * EI / h ** 4), o)
            for o, s in zip(range(-2, 3), (1, -4, 6, -4, 1)))
    rhs = np.full(n, q)
    rhs[[0, -1]] += 3 * EI / h ** 4 * q / K
    rhs[[1, -2]] -= EI / h ** 4 * q / K
    rhs[n // 2] += P / h
    wi = np.where(np.abs(xi) < c - h / 2, 1.0, np.where(np.abs(xi) < c + h / 2, 0.5, 0.0))
    springs = [(wi, g0), (1 - wi, 0.0)]
    act = [np.ones(n, bool), np.ones(n, bool)]
    for _ in range(50):
        D = sum(K * s * a for (s, g), a in zip(springs, act))
        R = sum(K * s * a * g for (s, g), a in zip(springs, act))
        w = np.linalg.solve(A + np.diag(D), rhs + R)
        new = [w - g > 0 for s, g in springs]
        if all((a == b).all() for a, b in zip(new, act)):
            return xi, w
        act = new
    raise RuntimeError("active set did not settle")


def check_fd():
    """The energy (EI w''^2 + k max(0, w - g)^2)/2 - q w is strictly convex,
    so the tensionless solution is unique: a brute-force finite-difference
    solve must converge to the module's solution at O(h^2)."""
    q = 480 * 9.81
    c, g0 = 2.0, 5e-3
    Pc = 1.5 * T.void_closing_load(EI, K, q, c, g0)
    for name, qq, P, cc, gg, s, L in (
            ("weitsman p=135", 48 * 9.81, 1e5, 0.0, 0.0, T.weitsman(EI, K, 48 * 9.81, 1e5), 24.0),
            ("void_hanging c=2 P=2e4", q, 2e4, c, g0, T.void_hanging(EI, K, q, c, g0, 2e4), 20.0),
            ("void_closed c=2 P=%.0f" % Pc, q, Pc, c, g0,
             T.void_closed(EI, K, q, c, g0, Pc), 20.0)):
        W = (qq + P * BETA) / K
        err = []
        for N in (501, 1001):
            x, w = fd_tensionless(qq, P, cc, gg, L, N)
            err.append(np.max(np.abs(w - s.w(x))) / W)
        print("      FD %s: max|w_fd - w|/W = %.3e (h = %.3f m), %.3e (h = %.3f m)"
              % (name, err[0], 2 * L / 500, err[1], 2 * L / 1000))
        check("FD %s: max|w_fd - w|/W at h beta = %.3f" % (name, 2 * L / 1000 * BETA),
              err[1], 3e-4)
        check("FD %s: error ratio h -> h/2 (O(h^2): 4)" % name, err[0] / err[1] - 4, 1.0)


def check_weightless():
    """weightless_pinned: the ODE, continuity and the shear jump as for the
    other solutions, the pinned end (w = w'' = 0 at half, one-sided
    stencils), equilibrium with the end reactions (int k max(0, w) dx +
    2 EI w'''(half-) = P, the span's shear the end's reaction), and the
    limit beta a -> pi/2 as half -> infinity (|beta a - pi/2| falls like
    1/half: below 3e-3 at 1 km, 3e-4 at 10 km)."""
    P, half = 1e5, 30.0
    s = T.weightless_pinned(EI, K, P, half)
    W, a = P * BETA / K, s.a
    h = 0.05 / BETA
    x = np.linspace(-half + 5 * h, half - 5 * h, 6001)
    x = x[np.min(np.abs(x[:, None] - np.array([0.0, a, -a])[None, :]), axis=1)
          > 5 * h]
    res = EI * deriv(s.w, x, 4, np.arange(-4, 5), h) + K * np.maximum(0.0, s.w(x))
    check("weightless half=30: ode max|res|/(P beta)", np.max(np.abs(res)) / (P * BETA),
          1e-6)
    one = np.arange(10) + 0.5
    hs = 0.02 / BETA
    jump = max(abs(deriv(s.w, np.array([a]), m, one, hs)[0]
                   - deriv(s.w, np.array([a]), m, -one, hs)[0]) / (W * BETA ** m)
               for m in range(4))
    check("weightless half=30: cont max|jump w^(m)|/(W beta^m)", jump, 1e-6)
    d3 = [deriv(s.w, np.array([0.0]), 3, sg * one, hs)[0] for sg in (1, -1)]
    check("weightless half=30: shear jump (w'''+ - w'''-)EI/P - 1",
          (d3[0] - d3[1]) * EI / P - 1, 1e-6)
    end = np.array([half])
    check("weightless half=30: pinned end |w|/W", abs(s.w(end)[0]) / W, 1e-12)
    check("weightless half=30: pinned end |w''|/(W beta^2)",
          abs(deriv(s.w, end, 2, -one, hs)[0]) / (W * BETA ** 2), 1e-6)
    # the span is a cubic: a wide stencil is exact but for rounding, which
    # a narrow one amplifies (3.5e-8 of R at h = 0.02/beta)
    R = EI * deriv(s.w, end, 3, -one, 0.5 / BETA)[0]   # the end's reaction
    n = int(np.ceil(a * BETA / 2e-5)) + 1
    xs = np.linspace(0.0, a, n)
    f = K * np.maximum(0.0, s.w(xs))
    bed = 2 * (xs[1] - xs[0]) * (f.sum() - 0.5 * (f[0] + f[-1]))
    check("weightless half=30: equil (bed + 2 R - P)/P", (bed + 2 * R - P) / P, 1e-8)
    prev = None
    for hl, tol in ((1e3, 3e-3), (1e4, 3e-4)):
        e = abs(T.weightless_pinned(EI, K, P, hl).a * BETA - np.pi / 2)
        check("weightless half=%g: |beta a - pi/2|" % hl, e, tol,
              ok=e <= tol and (prev is None or e < prev))
        prev = e


if __name__ == "__main__":
    for case in cases():
        check_solution(*case)
    check_limits()
    check_weightless()
    check_fd()
    print("%d failed" % len(FAILED) if FAILED else "all checks passed")
    sys.exit(1 if FAILED else 0)
