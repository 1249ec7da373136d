/* crossdyn settlement law "paper": the seed paper's law, eq. (40)-(47),
 * model-notes L1-L4 (the default row). The state is the load history. */
#include <math.h>

#include "settlement/law_impl.h"

/* The viscoplastic factor (1 - exp(c_P2 c))/3 of eq. (42), (46). */
static double viscoplastic_factor(double c_P2, double c) {
  return -expm1(c_P2 * c) / 3.0;
}

/* eq. (43): s(c) = c_P1 q (1 + (1 - exp(c_P2 c))/3) at a fixed load */
static double closed_form(const xd_settlement_params *sp, double q, double c) {
  if (!(q > 0.0)) return 0.0;
  double s_T1 = sp->plastic_constant * q;
  return s_T1 + viscoplastic_factor(sp->viscoplastic_constant, c) * s_T1;
}

/* eq. (45) ratchet, (41) plastic, (46) viscoplastic, (47) total */
static void settle(const xd_settlement_params *sp, xd_settlement_nodes *nd,
                   const double *q_0, double c_prev, double c) {
  (void)c_prev; /* explicit in c */
  double c_P1 = sp->plastic_constant;
  double f2 = viscoplastic_factor(sp->viscoplastic_constant, c);
  for (size_t p = 0; p < nd->n; ++p) {
    if (q_0[p] > nd->H[p]) nd->H[p] = q_0[p]; /* (45): H never decreases */
    nd->s_T1[p] = c_P1 * nd->H[p];            /* (41) */
    nd->s_T2[p] = f2 * nd->s_T1[p];           /* (46) */
    nd->s[p] = nd->s_T1[p] + nd->s_T2[p];     /* (47) */
  }
}

/* A miss of the ratchet input stays in H for good and reaches its full
 * effect c_P1 (1 + 1/3) |max(H, q_pred) - max(H, q)| as s_T2 saturates
 * (eq. (41)-(47)); H the history before the jump. */
static double miss(const xd_settlement_params *sp, const xd_settlement_nodes *nd,
                   size_t i, double dN, double q_pred, double q_act) {
  (void)dN;
  double H = nd->H[i];
  return sp->plastic_constant * (4.0 / 3.0) *
         fabs(fmax(H, q_pred) - fmax(H, q_act));
}

/* the ratchet follows a load at once: s_T1 = c_P1 q (41) */
static double one_pass(const xd_settlement_params *sp, double q) {
  return sp->plastic_constant * q;
}

/* c_P1 > 0 and c_P2 <= 0 are checked for every law (settlement.c) */
static int check(const xd_settlement_params *sp, xd_error *err) {
  (void)sp, (void)err;
  return XD_OK;
}

const xd_settlement_law xd_settlement_law_paper = {
    .name = "paper",
    .reference = "the seed paper, eq. (40)-(47); model-notes L1-L4",
    .history_state = 1,
    .n_fields = 0,
    .fields = NULL,
    .check = check,
    .closed_form = closed_form,
    .settle = settle,
    .miss = miss,
    .one_pass = one_pass};
