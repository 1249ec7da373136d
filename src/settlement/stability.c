/* crossdyn settlement: the linear stability of the coupling loop
 * (eq. (44)-(50), L5) for a settlement ripple on a uniform straight track.
 * The derivation and its check against the loop: docs/longterm.md, "Loop
 * stability"; validation/reports/longterm_straight. */
#include <math.h>

#include "crossdyn/settlement.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* F(z): the curvature the triweight parabola fit of half-width ell reads
 * from cos(kap x) at its centre, over the true curvature kap^2, z = kap ell
 * (curvature.c, continuous limit dx -> 0). The fit of a + c u^2 to cos(z u)
 * with weight (1 - u^2)^3 on [-1, 1] (the odd term decouples):
 * c = (m0 r2 - m2 r0)/(m0 m4 - m2^2), F = -2 c / z^2. Composite Simpson on
 * [0, 1] (the integrands are even). */
double xd_settlement_curvature_transfer(double z) {
  if (fabs(z) < 1e-3) return 1.0; /* F = 1 - O(z^2) */
  enum { NQ = 2048 };
  double m0 = 0.0, m2 = 0.0, m4 = 0.0, r0 = 0.0, r2 = 0.0;
  for (int i = 0; i <= NQ; ++i) {
    double u = (double)i / NQ, v = 1.0 - u * u, w = v * v * v;
    double f = (i == 0 || i == NQ) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    double cz = cos(z * u), u2 = u * u;
    m0 += f * w;
    m2 += f * w * u2;
    m4 += f * w * u2 * u2;
    r0 += f * w * cz;
    r2 += f * w * u2 * cz;
  }
  double c = (m0 * r2 - m2 * r0) / (m0 * m4 - m2 * m2);
  return -2.0 * c / (z * z);
}

/* T(kap): the support-load ripple over the stiffness ripple for a slow
 * point load on a Winkler beam (stiffness k, bending stiffness EI). With
 * q_max(x) = k(x) w(x; load at x) and the first-order change of w under
 * k (1 + eps cos kap x): T = 1 - (3/4) Ghat(kap)/Ghat(0), Ghat the cosine
 * transform of the Green's function squared,
 * int_0^inf e^{-2 beta u} (1 + sin 2 beta u) cos(kap u) du. T(0) = 1/4
 * (q_max = P beta/2 grows as k^(1/4)), T(inf) = 1. */
double xd_settlement_load_transfer(double kap, double k, double EI) {
  double b = pow(k / (4.0 * EI), 0.25), A = 2.0 * b, B = 2.0 * b;
  double g0 = 1.0 / A + 0.5 * (2.0 * B / (A * A + B * B));
  double g = A / (A * A + kap * kap) +
             0.5 * ((B + kap) / (A * A + (B + kap) * (B + kap)) +
                    (B - kap) / (A * A + (B - kap) * (B - kap)));
  return 1.0 - 0.75 * g / g0;
}

/* The uniform settled state of a new straight track under a wheel load P:
 * the fixed point s = s_1(P beta(k)/2), k = k_B0/(2 + (1 - s/s_T0)), with
 * s_1(q) the settlement the law puts in one pass (the law's one_pass; the
 * paper's: c_P1 q, eq. (41)). */
static void settled_state(const xd_settlement_params *sp, double EI, double P,
                          double *s, double *k) {
  const xd_settlement_law *law = xd_settlement_law_of(sp);
  double kk = sp->ballast_stiffness / 3.0, ss = 0.0;
  for (int it = 0; it < 60; ++it) {
    ss = law->one_pass(sp, P * pow(kk / (4.0 * EI), 0.25) / 2.0);
    kk = xd_settlement_stiffness_of(sp, ss, 0.0);
  }
  *s = ss;
  *k = kk;
}

/* The gain's maximum over z = kap ell in (0, 20] (it peaks at z of a few
 * units; F falls like z^-3 beyond); F depends on z only, tabulated once. */
enum { XD_GAIN_NZ = 400 };
static const double gain_dz = 0.05;

static double max_gain(const xd_settlement_params *sp, double EI, double s0,
                       double k, double ell, const double *F, double *lambda) {
  double g_max = 0.0, kap_max = 0.0;
  for (int i = 1; i <= XD_GAIN_NZ; ++i) {
    double kap = gain_dz * i / ell;
    double g = s0 / sp->curvature_limit * kap * kap * F[i - 1] *
               xd_settlement_load_transfer(kap, k, EI);
    if (g > g_max) g_max = g, kap_max = kap;
  }
  if (lambda) *lambda = kap_max > 0.0 ? 2.0 * M_PI / kap_max : INFINITY;
  return g_max;
}

int xd_settlement_loop_stability(const xd_settlement_params *sp, double EI,
                                 double wheel_load,
                                 xd_settlement_stability *out,
                                 xd_error *err) {
  if (!sp || !out || !(EI > 0.0) || !(wheel_load > 0.0))
    return xd_error_set(err, XD_ERR_INPUT,
                        "loop stability: expected parameters, EI > 0 and a "
                        "wheel load > 0");
  settled_state(sp, EI, wheel_load, &out->settlement, &out->stiffness);
  double F[XD_GAIN_NZ];
  for (int i = 1; i <= XD_GAIN_NZ; ++i)
    F[i - 1] = xd_settlement_curvature_transfer(gain_dz * i);
  out->gain = max_gain(sp, EI, out->settlement, out->stiffness,
                       sp->curvature_length, F, &out->wavelength);
  /* the smallest ell with gain <= XD_LOOP_GAIN_LIMIT, by bisection in
   * log(ell) (the gain falls monotonically with ell) */
  double lo = 1e-3, hi = 1e3;
  for (int it = 0; it < 80; ++it) {
    double mid = sqrt(lo * hi);
    if (max_gain(sp, EI, out->settlement, out->stiffness, mid, F, NULL) >
        XD_LOOP_GAIN_LIMIT)
      lo = mid;
    else
      hi = mid;
  }
  out->curvature_length_min = hi;
  return XD_OK;
}
