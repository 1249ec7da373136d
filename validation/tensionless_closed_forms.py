#!/usr/bin/python3
"""Exact continuum solutions of an infinite Euler-Bernoulli beam on a
tensionless Winkler bed (the bed pushes, never pulls): the independent
truth for crossdyn's finite-difference static solver (numpy only).

Conventions
-----------
x along the beam (m); w(x) downward positive (m), measured from the
weightless rail's rest position, which is where the bed's surface is when
the gap is zero.  The equation is

    EI w'''' + k max(0, w - g(x)) = q + P delta(x)

EI bending stiffness (N m^2), k bed stiffness (N/m^2), q >= 0 the hanging
self weight (N/m, downward), P >= 0 a point load at x = 0 (N, downward),
g(x) >= 0 the gap between the rail's rest position and the bed surface.
beta = (k / (4 EI))^(1/4).  Far from the load and the gap w = q/k.  All
solutions are symmetric: w'(0) = 0 and the shear jump gives
w'''(0+) = P / (2 EI).  Every returned w(x) uses |x|.

Inside, each solution is written in xi = beta x and u = w / W with the
scale W = (q + P beta) / k, where the equation becomes

    u'''' + 4 H (u - g/W) = 4 Q,   u'''(0+) = 2 Pb,
    Q = q / (k W),  Pb = P beta / (k W),

H = 1 in contact, 0 where the rail hangs free.  In contact regions the
homogeneous solutions are Re, Im of exp((+-1 + i) xi); in free spans
u = Q t^4 / 6 + cubic.  For a given set of region boundaries the constants
come from one linear system (continuity of u .. u''' at every boundary
plus the two conditions at x = 0); the boundaries themselves are roots of
the remaining conditions "contact pressure zero at the contact's end".

Functions
---------
bilateral_point(EI, k, q, P, x)     classical bilateral (pulling) bed
weitsman(EI, k, q, P)               lift-off on either side of the load
void_hanging(EI, k, q, c, g0, P)    void |x| < c of depth g0, rail hanging
void_closed(EI, k, q, c, g0, P)     the same void closed by P for |x| < a
weightless_pinned(EI, k, P, half)   q = 0: contact near the load only, the
                                    rest lifted up to pinned ends at +-half

The Weitsman root (Weitsman 1970, J. Appl. Mech. 37, "On foundations that
react in compression only"), with p = P beta / q (lift-off exists only for
p > 2 e^pi = 46.2814); `python3 tensionless_closed_forms.py` prints it:

        p       a beta      b beta
      46.5     3.07295     3.21353
      60       2.64165     3.89507
     100       2.32461     4.95251
     135.13    2.20814     5.62880   (q = 48 * 9.81 N/m, P = 1e5 N, crossdyn's EI, k)
     324.32    1.98840     7.99931   (q = 20 * 9.81 N/m)
    1000       1.83082    12.26771
   10000       1.68005    28.09916

a, b -> pi as p -> 2 e^pi (both within ~sqrt(p/(2 e^pi) - 1) of pi, like
the bilateral solution's zeros); as p -> infinity a beta falls slowly to
pi/2 (the weightless beam's contact end, where w = w'' = w''' = 0) and b
grows like p^(1/3) (the lifted span's own weight against the rotation at
the contact zone).  The lifted zone is wider than the bilateral solution's
negative zone on both sides (p = 135: bilateral zeros 2.48 and 4.43).
"""

import numpy as np

_L_GROW = 1.0 + 1.0j      # exp((1+i) xi): growing contact solution
_L_DECAY = -1.0 + 1.0j    # exp((-1+i) xi): decaying contact solution
_TOL = 1e-13
_SLACK = 1e-10            # sign tolerance, relative to the scale W


def beta_of(EI, k):
    """beta = (k / (4 EI))^(1/4), 1/m."""
    return (k / (4.0 * EI)) ** 0.25


def bilateral_point(EI, k, q, P, x):
    """Bilateral bed: w = q/k + P beta/(2k) e^(-beta|x|) (cos + sin)(beta|x|)."""
    b = beta_of(EI, k)
    s = b * np.abs(np.asarray(x, dtype=float))
    return q / k + P * b / (2.0 * k) * np.exp(-s) * (np.cos(s) + np.sin(s))


class _Exp:
    """Contact region: u = const + sum Re/Im of c exp(lam (xi - x0))."""

    def __init__(self, x0, lams, const):
        self.x0, self.lams, self.const = x0, lams, const
        self.n = 2 * len(lams)

    def row(self, xi, m):
        t = np.asarray(xi, dtype=float) - self.x0
        cols = []
        for lam in self.lams:
            e = lam ** m * np.exp(lam * t)
            cols += [e.real, e.imag]
        return np.stack(cols, axis=-1), (self.const if m == 0 else 0.0) + 0.0 * t


class _Poly:
    """Free span: u = sum_j fixed[j] t^j + sum_{j in powers} d_j t^j, t = xi - x0."""

    def __init__(self, x0, powers, fixed):
        self.x0, self.powers, self.fixed = x0, powers, fixed
        self.n = len(powers)

    @staticmethod
    def _dpow(t, j, m):
        if m > j:
            return 0.0 * t
        f = 1.0
        for i in range(m):
            f *= j - i
        return f * t ** (j - m)

    def row(self, xi, m):
        t = np.asarray(xi, dtype=float) - self.x0
        cols = [self._dpow(t, j, m) for j in self.powers]
        part = sum(c * self._dpow(t, j, m) for j, c in self.fixed.items())
        return np.stack(cols, axis=-1), part + 0.0 * t


class Solution:
    """A piecewise solution.  w(x, m=0) gives d^m w / dx^m (m), symmetric:
    w(-x) = w(x), odd derivatives use sign(x).  `ends` are the region
    boundaries in beta x, `gaps` the g/W of each region; diagnostics
    (a, b, lifted, w0, ...) are attributes."""

    def __init__(self, EI, k, q, P, W, segs, coefs, ends, gaps, **diag):
        self.EI, self.k, self.q, self.P = EI, k, q, P
        self.beta, self.W = beta_of(EI, k), W
        self.segs, self.coefs, self.ends, self.gaps = segs, coefs, ends, gaps
        self.__dict__.update(diag)

    def u(self, xi, m=0):
        xi = np.asarray(xi, dtype=float)
        out = np.empty(xi.shape)
        lo = 0.0
        for seg, c, hi in zip(self.segs, self.coefs, list(self.ends) + [np.inf]):
            sel = (xi >= lo) & (xi <= hi)
            r, p = seg.row(xi[sel], m)
            out[sel] = r @ c + p
            lo = hi
        return out

    def w(self, x, m=0):
        x = np.asarray(x, dtype=float)
        val = self.W * self.beta ** m * self.u(self.beta * np.abs(x), m)
        return val * np.sign(x) ** m if m % 2 else val

    __call__ = w

    def check(self, signs, n=4001):
        """signs[i] = +1: u >= gap on region i (contact), -1: u <= gap
        (free).  Raise ValueError naming the region that violates it."""
        lo = 0.0
        for i, (hi, s) in enumerate(zip(list(self.ends) + [self.ends[-1] + 40.0],
                                        signs)):
            xi = np.linspace(lo, hi, n)
            d = s * (self.u(xi) - self.gaps[i])
            if d.min() < -_SLACK:
                kind = "contact" if s > 0 else "free span"
                raise ValueError("region %d (%s, beta x in [%.4g, %.4g]): "
                                 "w - g has the wrong sign (%.3g W at beta x = %.4g)"
                                 % (i, kind, lo, hi, s * d.min(), xi[d.argmin()]))
            lo = hi


def _solve(segs, ends, Pb, at_zero=True):
    """Constants for u'(0) = 0, u'''(0+) = 2 Pb (unless at_zero is False:
    the first segment has them built in) and continuity of u..u''' at
    every boundary ends[i] between segs[i] and segs[i+1]."""
    off = np.cumsum([0] + [s.n for s in segs])
    A = np.zeros((off[-1], off[-1]))
    rhs = np.zeros(off[-1])
    r = 0
    for m, val in ((1, 0.0), (3, 2.0 * Pb)) if at_zero else ():
        row, p = segs[0].row(0.0, m)
        A[r, off[0]:off[1]] = row
        rhs[r] = val - p
        r += 1
    for i, xe in enumerate(ends):
        for m in range(4):
            ra, pa = segs[i].row(xe, m)
            rb, pb = segs[i + 1].row(xe, m)
            A[r, off[i]:off[i + 1]] = ra
            A[r, off[i + 1]:off[i + 2]] = -rb
            rhs[r] = pb - pa
            r += 1
    c = np.linalg.solve(A, rhs)
    return [c[off[i]:off[i + 1]] for i in range(len(segs))]


def _scale(k, q, P, beta):
    W = (q + P * beta) / k
    if not W > 0:
        raise ValueError("no load: q + P beta must be > 0")
    return W, q / (k * W), P * beta / (k * W)


def _weitsman_uab(A, B, Q, Pb):
    segs = [_Exp(0.0, [_L_GROW, _L_DECAY], Q),
            _Poly(A, [0, 1, 2, 3], {4: Q / 6.0}),
            _Exp(B, [_L_DECAY], Q)]
    c = _solve(segs, [A, B], Pb)
    return segs, c, np.array([segs[0].row(A, 0)[0] @ c[0] + Q,
                              segs[2].row(B, 0)[0] @ c[2] + Q])


def _bisect(f, lo, hi, tol=_TOL):
    """Root of f in [lo, hi] (f(lo), f(hi) of opposite signs) by bisection."""
    flo = f(lo)
    if flo * f(hi) > 0:
        raise ValueError("bisection: no sign change in [%g, %g]" % (lo, hi))
    while hi - lo > tol * max(1.0, abs(lo)):
        mid = 0.5 * (lo + hi)
        fm = f(mid)
        if fm == 0:
            return mid
        if (fm > 0) == (flo > 0):
            lo, flo = mid, fm
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _newton2(f, x, tol=_TOL, maxit=100):
    """Damped Newton in 2-D with a central finite-difference Jacobian."""
    F = f(x)
    for _ in range(maxit):
        J = np.empty((2, 2))
        for j in range(2):
            h = 1e-7 * max(1.0, abs(x[j]))
            e = np.zeros(2)
            e[j] = h
            J[:, j] = (f(x + e) - f(x - e)) / (2 * h)
        dx = np.linalg.solve(J, -F)
        lam = 1.0
        while True:
            xn = x + lam * dx
            Fn = f(xn)
            if np.linalg.norm(Fn) < (1 - 0.5 * lam) * np.linalg.norm(F) or lam < 1e-4:
                break
            lam *= 0.5
        x, F = xn, Fn
        if np.max(np.abs(lam * dx)) <= tol * np.max(np.abs(x)):
            return x
    raise ValueError("Newton did not converge (last step %s)" % (lam * dx))


def _weitsman_root(p):
    """(beta a, beta b) for p = P beta / q > 2 e^pi.  Up to p = 100 Newton
    starts from the zeros of the bilateral solution (the lifted zone of the
    tensionless bed is a little wider); beyond, by continuation in p
    (ratio <= 1.5, secant extrapolation in log p), since b grows like
    p^(1/3) and a falls toward pi/2 (the weightless beam's contact end)."""
    def f(pp):
        return lambda z: _weitsman_uab(z[0], z[1], 1 / (1 + pp), pp / (1 + pp))[2]
    p0 = min(p, 100.0)
    z1, z2 = (_bisect(lambda t: 1 + p0 / 2 * np.exp(-t) * (np.cos(t) + np.sin(t)),
                      lo, hi) for lo, hi in ((0.75 * np.pi, np.pi), (np.pi, 1.75 * np.pi)))
    z = _newton2(f(p0), np.array([z1 - 0.1 * (z2 - z1), z2 + 0.1 * (z2 - z1)]))
    if not z[1] - z[0] > 0.5 * (z2 - z1):
        raise ValueError("Weitsman: Newton fell on the degenerate root a = b")
    path = [(np.log(p0), z)]
    while path[-1][0] < np.log(p) - 1e-15:
        lp = min(path[-1][0] + np.log(1.5), np.log(p))
        g = path[-1][1]
        if len(path) > 1:
            (l0, z0), (l1, z1) = path[-2], path[-1]
            g = z1 + (z1 - z0) * (lp - l1) / (l1 - l0)
        path.append((lp, _newton2(f(np.exp(lp)), g)))
    A, B = path[-1][1]
    if not 0 < A < B:
        raise ValueError("Weitsman root out of order: beta a = %g, beta b = %g" % (A, B))
    return A, B


def weitsman(EI, k, q, P):
    """Infinite beam with self weight q under P on a tensionless bed.

    If the bilateral solution stays >= 0 (q/k >= P beta/(2k) e^-pi) it is
    the answer (lifted False, a = b = inf).  Otherwise, for x >= 0:
      0 <= x < a : contact, w = q/k + homogeneous (4 constants),
                   w'(0) = 0, w'''(0+) = P / (2 EI);
      a <  x < b : lifted, EI w'''' = q, w <= 0 (quartic, 4 constants);
      x >  b     : contact, w = q/k + e^-beta(x-b) (D cos + E sin).
    w .. w''' continuous at a and b; the two extra conditions w(a) = 0 and
    w(b) = 0 fix (a, b), found by damped Newton in (beta a, beta b) to
    1e-13 (see _weitsman_root for the start).  F(a, b) also vanishes on
    the degenerate line a = b at the bilateral solution's zeros; that root
    is refused.  Raises ValueError if the root found violates w >= 0 in
    contact or w <= 0 lifted.  A root that satisfies them is the solution:
    the energy (EI w''^2 + k max(0, w - g)^2)/2 - q w is strictly convex,
    so the tensionless problem has exactly one.
    """
    beta = beta_of(EI, k)
    W, Q, Pb = _scale(k, q, P, beta)
    if q / k - P * beta / (2 * k) * np.exp(-np.pi) >= 0:
        segs = [_Exp(0.0, [_L_DECAY], Q)]
        c = [np.array([Pb / 2.0, Pb / 2.0])]
        return Solution(EI, k, q, P, W, segs, c, [], [0.0], lifted=False,
                        a=np.inf, b=np.inf)
    if q <= 0:
        raise ValueError("q = 0 and P > 0: the lifted zone is unbounded")
    A, B = _weitsman_root(P * beta / q)
    segs, c, _ = _weitsman_uab(A, B, Q, Pb)
    s = Solution(EI, k, q, P, W, segs, c, [A, B], [0.0, 0.0, 0.0],
                 lifted=True, a=A / beta, b=B / beta)
    s.check([+1, -1, +1])
    return s


def _weightless_pinned_solution(A, H, Pb):
    """Constants for the weightless rail on [0, H] (beta x): contact on
    [0, A] (4 constants), free span on [A, H] (cubic, 4 constants),
    u'(0) = 0, u'''(0+) = 2 Pb, u..u''' continuous at A, u = u'' = 0 at the
    pinned end H; and u(A), the contact's end condition."""
    segs = [_Exp(0.0, [_L_GROW, _L_DECAY], 0.0), _Poly(A, [0, 1, 2, 3], {})]
    M = np.zeros((8, 8))
    rhs = np.zeros(8)
    for r, m, val in ((0, 1, 0.0), (1, 3, 2.0 * Pb)):
        M[r, :4] = segs[0].row(0.0, m)[0]
        rhs[r] = val
    for m in range(4):
        M[2 + m, :4] = segs[0].row(A, m)[0]
        M[2 + m, 4:] = -segs[1].row(A, m)[0]
    for r, m in ((6, 0), (7, 2)):
        M[r, 4:] = segs[1].row(H, m)[0]
    c = np.linalg.solve(M, rhs)
    coefs = [c[:4], c[4:]]
    return segs, coefs, float(segs[0].row(A, 0)[0] @ coefs[0])


def weightless_pinned(EI, k, P, half):
    """A weightless rail (q = 0) under P at the middle of a track 2 half
    long, pinned at both ends (w = w'' = 0 at |x| = half), on a tensionless
    bed: crossdyn's `simply-supported` track with hanging_mass = 0.  With no
    weight nothing holds the rail down away from the load, so it lifts off
    for a < |x| < half (Weitsman's weightless beam: contact only near the
    load), the free span a cubic that the pinned end brings back to w = 0:

      0 <= x < a    : contact, w = homogeneous (4 constants), w'(0) = 0,
                      w'''(0+) = P / (2 EI), w >= 0;
      a <  x < half : free span, EI w'''' = 0 (cubic), w <= 0,
                      w(half) = w''(half) = 0.

    w .. w''' continuous at a; w(a) = 0 (the contact's end) fixes a, by
    bisection on [pi/4, pi] / beta to 1e-13.  Everything scales with P (the
    problem is linear once a is fixed, and a does not depend on P).  As
    half -> infinity the span's resistance to the contact zone's rotation
    vanishes and beta a -> pi/2, the infinite weightless beam's contact end
    (w = w'' = w''' = 0 there).  Diagnostics: a, w0 = w(0), lift = the
    largest upward displacement (m, > 0) and where it is (x_lift)."""
    beta = beta_of(EI, k)
    if not (P > 0 and half * beta > np.pi):
        raise ValueError("weightless_pinned: needs P > 0 and beta half > pi")
    W, Pb, H = P * beta / k, 1.0, beta * half
    A = _bisect(lambda t: _weightless_pinned_solution(t, H, Pb)[2],
                0.25 * np.pi, np.pi)
    segs, coefs, _ = _weightless_pinned_solution(A, H, Pb)
    s = Solution(EI, k, 0.0, P, W, segs, coefs, [A], [0.0, 0.0], a=A / beta,
                 half=half)
    for lo, hi, sign, kind in ((0.0, A, 1, "contact"), (A, H, -1, "free span")):
        xi = np.linspace(lo, hi, 8001)
        d = sign * s.u(xi)
        if d.min() < -_SLACK:
            raise ValueError("weightless_pinned: %s, w has the wrong sign "
                             "(%.3g W at beta x = %.4g)"
                             % (kind, d.min(), xi[d.argmin()]))
    xi = np.linspace(A, H, 20001)
    u = s.u(xi)
    s.w0, s.lift = float(s.w(0.0)), float(-W * u.min())
    s.x_lift = float(xi[u.argmin()] / beta)
    return s


def _outer_minimum(D, E, Q):
    """Exact minimum over t >= 0 of Q + e^-t (D cos t + E sin t): at t = 0
    or at a stationary point, tan t = (E - D) / (D + E), t = t0 + n pi
    (the amplitude falls by e^-pi per n, so n < 4 is enough)."""
    t0 = np.arctan2(E - D, D + E) % np.pi
    t = np.concatenate([[0.0], t0 + np.pi * np.arange(4)])
    return np.min(Q + np.exp(-t) * (D * np.cos(t) + E * np.sin(t)))


def _void_hanging_solution(EI, k, q, c, g0, P):
    beta = beta_of(EI, k)
    W, Q, Pb = _scale(k, q, P, beta)
    C, G = beta * c, g0 / W
    segs = [_Poly(0.0, [0, 2], {4: Q / 6.0, 3: Pb / 3.0}), _Exp(C, [_L_DECAY], Q)]
    coefs = _solve(segs, [C], Pb, at_zero=False)
    return Solution(EI, k, q, P, W, segs, coefs, [C], [G, 0.0], c=c, g0=g0,
                    Q=Q, Pb=Pb)


def void_closing_load(EI, k, q, c, g0):
    """The centre load P at which the hanging rail's w(0) reaches g0 (from
    the linearity in P of void_hanging's solution; not itself checked)."""
    w_q = _void_hanging_solution(EI, k, q, c, g0, 0.0).w(0.0) if q > 0 else 0.0
    P1 = max(q, 1.0) * c
    w_1 = _void_hanging_solution(EI, k, q, c, g0, P1).w(0.0)
    return P1 * (g0 - w_q) / (w_1 - w_q)


def void_hanging(EI, k, q, c, g0, P=0.0):
    """A void of depth g0 (g = g0 for |x| < c, 0 outside) under self weight
    q and a point load P at its centre, the rail hanging free over it:

      |x| < c : w = q x^4/(24 EI) + P |x|^3/(12 EI) + c2 x^2 + c0  (< g0)
                (the |x|^3 term gives w'''(0+) = P/(2 EI), w'(0) = 0);
      |x| > c : w = q/k + e^-s (D cos s + E sin s), s = beta(|x| - c)  (>= 0)

    with w .. w''' continuous at |x| = c (4 linear equations for c0, c2,
    D, E).  Diagnostics: w0 = w(0), wc = w(c), sag = w0 - wc, and
    P_close = void_closing_load(...), the centre load at which w(0) = g0.
    Raises ValueError if the rail touches the bottom (w >= g0 for some
    |x| < c) or lifts off outside (w < 0 for some |x| > c), checked at the
    quartic's stationary points, at the decaying solution's extrema and on
    a fine sampling.  At P = 0 the edges lift off once beta c > 2.985
    (c > 4.69 m at EI = 2.44e7, k = 1.6e7): the hogging moment at the
    edges outgrows the shear, so the clamped-clamped limit k -> infinity
    lies outside this regime.

    Example (EI = 2.44e7 N m^2, k = 1.6e7 N/m^2, q = 480 * 9.81 N/m,
    c = 2 m, g0 = 5 mm, P = 0): w(0) = 1.678503 mm, w(c) = 1.056497 mm,
    sag = 0.622006 mm; P_close = 36477.70 N."""
    s = _void_hanging_solution(EI, k, q, c, g0, P)
    (c0, c2), (D, E) = s.coefs
    Q, Pb, C, G = s.Q, s.Pb, s.ends[0], s.gaps[0]
    # u' = xi (2Q/3 xi^2 + Pb xi + 2 c2): stationary points of the quartic
    r = np.roots([2 * Q / 3, Pb, 2 * c2] if Q > 0 else [Pb, 2 * c2])
    xs = [0.0, C] + [z.real for z in np.atleast_1d(r)
                     if abs(z.imag) < 1e-12 and 0 < z.real < C]
    umax = max(s.u(np.array(xs)))
    if umax >= G:
        raise ValueError("void_hanging: the rail touches the void's bottom "
                         "(max w = %.6g m >= g0 = %.6g m)" % (umax * s.W, g0))
    umin = _outer_minimum(D, E, Q)
    if umin < -_SLACK:
        raise ValueError("void_hanging: the rail lifts off outside the void "
                         "(min w = %.6g m < 0 for |x| > c)" % (umin * s.W))
    s.check([-1, +1])
    s.w0, s.wc = float(s.w(0.0)), float(s.w(c))
    s.sag = s.w0 - s.wc
    s.P_close = void_closing_load(EI, k, q, c, g0)
    return s


def _void_closed_solution(A, C, G, Q, Pb):
    segs = [_Exp(0.0, [_L_GROW, _L_DECAY], Q + G),
            _Poly(A, [0, 1, 2, 3], {4: Q / 6.0}),
            _Exp(C, [_L_DECAY], Q)]
    coefs = _solve(segs, [A, C], Pb)
    return segs, coefs, segs[1].row(A, 0)[0] @ coefs[1] - G


def void_closed(EI, k, q, c, g0, P):
    """The void of void_hanging closed by P: for x >= 0

      0 <= x < a : contact with the void's bottom, pressure k (w - g0):
                   w = g0 + q/k + homogeneous (4 constants), w'(0) = 0,
                   w'''(0+) = P/(2 EI), w >= g0;
      a <  x < c : free span, EI w'''' = q (quartic, 4 constants), w <= g0;
      x >  c     : contact with the bed, w = q/k + decaying (2 constants),
                   w >= 0.

    w .. w''' continuous at a and at c (at c the gap jumps from g0 to 0;
    the bed pressure jumps there from 0 to k w(c); no condition is put on
    w(c) itself).  The last condition w(a) = g0 (pressure zero at the
    contact's end) fixes a: sign changes of w(a) - g0 on a grid of [0, c]
    are refined by bisection and the first root whose solution satisfies
    all the inequalities is returned (diagnostics a, w0).  Raises
    ValueError when there is none (P too small to close the void, or the
    rail lifts off outside)."""
    beta = beta_of(EI, k)
    W, Q, Pb = _scale(k, q, P, beta)
    C, G = beta * c, g0 / W

    def f(A):
        return _void_closed_solution(A, C, G, Q, Pb)[2]

    grid = np.linspace(0.0, C, 401)
    fg = np.array([f(A) for A in grid])
    if fg[0] < 0 and fg[-1] < 0:
        why = "w(a) = g0 has no root: the load does not close the void"
    elif fg[-1] > 0:
        why = "w(a) = g0 has no root: a would pass c (the void is closed all over)"
    else:
        why = "w(a) = g0 has no root in 0 < a < c"
    for i in np.nonzero(np.sign(fg[:-1]) != np.sign(fg[1:]))[0]:
        A = _bisect(f, grid[i], grid[i + 1])
        segs, coefs, _ = _void_closed_solution(A, C, G, Q, Pb)
        s = Solution(EI, k, q, P, W, segs, coefs, [A, C], [G, G, 0.0],
                     a=A / beta, c=c, g0=g0)
        try:
            if _outer_minimum(*coefs[2], Q) < -_SLACK:
                raise ValueError("the rail lifts off outside the void")
            s.check([+1, -1, +1])
        except ValueError as e:
            why = "root beta a = %.6g: %s" % (A, e)
            continue
        s.w0 = float(s.w(0.0))
        return s
    raise ValueError("void_closed: " + why)


if __name__ == "__main__":
    EI, k = 2.44e7, 1.6e7
    beta = beta_of(EI, k)
    print("Weitsman lift-off, EI = %g N m^2, k = %g N/m^2, beta = %.6f 1/m,"
          " P = 1e5 N" % (EI, k, beta))
    print("lift-off for P beta / q > 2 e^pi = %.4f" % (2 * np.exp(np.pi)))
    print("%12s %10s %14s %14s %10s %10s" % ("P beta/q", "q N/m", "a beta", "b beta",
                                             "a m", "b m"))
    for p in (46.5, 60.0, 100.0, 1e5 * beta / (48 * 9.81), 1e5 * beta / (20 * 9.81),
              1e3, 1e4):
        q = 1e5 * beta / p
        s = weitsman(EI, k, q, 1e5)
        print("%12.4f %10.3f %14.10f %14.10f %10.5f %10.5f"
              % (p, q, s.a * beta, s.b * beta, s.a, s.b))
    q = 480 * 9.81
    print("\nvoid, q = %g N/m, hanging (P = 0) and closed by P:" % q)
    for c, g0 in ((1.0, 2e-3), (2.0, 5e-3), (3.0, 5e-3)):
        s = void_hanging(EI, k, q, c, g0)
        P = 1.5 * s.P_close
        t = void_closed(EI, k, q, c, g0, P)
        print("c = %g m, g0 = %g mm: w(0) = %.6f mm, w(c) = %.6f mm, sag = %.6f mm;"
              " closes at P = %.2f N; P = %.2f N: a = %.6f m"
              % (c, g0 * 1e3, s.w0 * 1e3, s.wc * 1e3, s.sag * 1e3, s.P_close, P, t.a))
