/* crossdyn settlement law "paper-gradual": the paper's law (eq. (40)-(47))
 * with the plastic part growing over cycles instead of at once,
 * s_T1 = c_P1 H (1 - exp(-N/N_1)) (issue #11; docs/settlement.md). The
 * viscoplastic part is the paper's, s_T2 = c_P1 H (1 - exp(c_P2 N))/3,
 * so the settled value is the paper's 4/3 c_P1 H. */
#include <math.h>

#include "settlement/law_impl.h"

static double plastic_factor(double N_1, double c) { return -expm1(-c / N_1); }
static double viscoplastic_factor(double c_P2, double c) {
  return -expm1(c_P2 * c) / 3.0;
}

/* at a fixed load: s(N) = c_P1 q ((1 - exp(-N/N_1)) + (1 - exp(c_P2 N))/3) */
static double closed_form(const xd_settlement_params *sp, double q, double N) {
  if (!(q > 0.0)) return 0.0;
  double s_P = sp->plastic_constant * q;
  return plastic_factor(sp->plastic_cycles, N) * s_P +
         viscoplastic_factor(sp->viscoplastic_constant, N) * s_P;
}

/* eq. (45) ratchet; s_T1, s_T2 explicit in N, like (46) */
static void settle(const xd_settlement_params *sp, xd_settlement_nodes *nd,
                   const double *q_0, double c_prev, double c) {
  (void)c_prev;
  double c_P1 = sp->plastic_constant;
  double f1 = plastic_factor(sp->plastic_cycles, c);
  double f2 = viscoplastic_factor(sp->viscoplastic_constant, c);
  for (size_t p = 0; p < nd->n; ++p) {
    if (q_0[p] > nd->H[p]) nd->H[p] = q_0[p];
    nd->s_T1[p] = f1 * c_P1 * nd->H[p];
    nd->s_T2[p] = f2 * c_P1 * nd->H[p];
    nd->s[p] = nd->s_T1[p] + nd->s_T2[p];
  }
}

/* as the paper's: a miss in H reaches c_P1 (4/3) |dH| in the end */
static double miss(const xd_settlement_params *sp, const xd_settlement_nodes *nd,
                   size_t i, double dN, double q_pred, double q_act) {
  (void)dN;
  double H = nd->H[i];
  return sp->plastic_constant * (4.0 / 3.0) *
         fabs(fmax(H, q_pred) - fmax(H, q_act));
}

/* one pass puts the settled plastic part's share 1 - exp(-1/N_1) */
static double one_pass(const xd_settlement_params *sp, double q) {
  return sp->plastic_constant * q * plastic_factor(sp->plastic_cycles, 1.0);
}

static int check(const xd_settlement_params *sp, xd_error *err) {
  return xd_law_check_positive(sp->plastic_cycles, "plastic_cycles", "", 0,
                               err);
}

const xd_settlement_law xd_settlement_law_paper_gradual = {
    .name = "paper-gradual",
    .reference = "the seed paper, eq. (40)-(47), with s_T1 (1 - exp(-N/N_1)) "
                 "(issue #11)",
    .history_state = 1,
    .n_fields = 0,
    .fields = NULL,
    .check = check,
    .closed_form = closed_form,
    .settle = settle,
    .miss = miss,
    .one_pass = one_pass};
