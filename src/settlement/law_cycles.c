/* crossdyn settlement laws: the equivalent-cycle advance shared by the
 * closed-form laws (law_impl.h; docs/settlement.md, "Settlement laws"). */
#include <math.h>

#include "settlement/law_impl.h"

double xd_law_cycles_of(const xd_law_curve *cv, double q, double s) {
  if (!(s > 0.0) || !(q > 0.0)) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (cv->S(cv->ctx, q, hi) < s && hi < 1e18) lo = hi, hi *= 4.0;
  for (int it = 0; it < 200; ++it) {
    double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (cv->S(cv->ctx, q, mid) < s)
      lo = mid;
    else
      hi = mid;
  }
  return hi;
}

/* One node: the settlement dN cycles on from s under q, and N_eq + dN. */
static double advance(const xd_law_curve *cv, double q, double s, double dN,
                      double *N_after) {
  double N = xd_law_cycles_of(cv, q, s) + dN;
  if (N_after) *N_after = N;
  double s1 = cv->S(cv->ctx, q, N);
  return s1 > s ? s1 : s; /* settlement never decreases */
}

void xd_law_settle_cycles(const xd_law_curve *cv, xd_settlement_nodes *nd,
                          const double *q, double dN) {
  for (size_t p = 0; p < nd->n; ++p) {
    if (q[p] > nd->H[p]) nd->H[p] = q[p]; /* eq. (45), kept for output */
    if (q[p] > 0.0 && dN > 0.0)
      nd->s[p] = advance(cv, q[p], nd->s[p], dN, &nd->field[0][p]);
    nd->s_T1[p] = nd->s[p];
    nd->s_T2[p] = 0.0;
    if (cv->load) nd->field[1][p] = cv->load(cv->ctx, q[p]);
  }
}

double xd_law_miss_cycles(const xd_law_curve *cv, const xd_settlement_nodes *nd,
                          size_t i, double dN, double q_pred, double q_act) {
  double s = nd->s[i];
  double a = q_pred > 0.0 ? advance(cv, q_pred, s, dN, NULL) : s;
  double b = q_act > 0.0 ? advance(cv, q_act, s, dN, NULL) : s;
  return fabs(a - b);
}

int xd_law_check_positive(double v, const char *key, const char *unit,
                          int nonneg, xd_error *err) {
  if (isfinite(v) && (v > 0.0 || (nonneg && v == 0.0))) return XD_OK;
  return xd_error_set(err, XD_ERR_INPUT,
                      "settlement: [settlement] %s = %.6g%s%s; expected a "
                      "finite value %s 0",
                      key, v, unit[0] ? " " : "", unit, nonneg ? ">=" : ">");
}
