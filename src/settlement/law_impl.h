/* crossdyn settlement laws: what the rows share (private).
 *
 * The laws other than the paper's are closed forms S(N; q) at a fixed
 * support load q, increasing in N from S(0) = 0. Under a load that changes
 * from pass to pass they advance by equivalent cycles (strain hardening):
 * node i at settlement s under the load q is where S(N_eq; q) = s, and dN
 * cycles later it is at S(N_eq + dN; q). At a fixed load this is the closed
 * form exactly; docs/settlement.md, "Settlement laws". */
#ifndef CROSSDYN_SETTLEMENT_LAW_IMPL_H
#define CROSSDYN_SETTLEMENT_LAW_IMPL_H

#include "crossdyn/settlement.h"

/* A closed form with its precomputed constants. */
typedef struct {
  double (*S)(const void *ctx, double q, double N); /* m */
  const void *ctx;
  /* the law's own load measure of q for its second field (NULL: none) */
  double (*load)(const void *ctx, double q);
} xd_law_curve;

/* N_eq >= 0 with S(N_eq; q) = s (bisection to the last bit). */
double xd_law_cycles_of(const xd_law_curve *cv, double q, double s);

/* Node by node: s <- S(N_eq(s; q) + dN; q) where q > 0 (else s stays);
 * s_T1 = s, s_T2 = 0 (no split); field[0] = N_eq + dN, field[1] = the
 * load measure if cv->load. */
void xd_law_settle_cycles(const xd_law_curve *cv, xd_settlement_nodes *nd,
                          const double *q, double dN);

/* |S(N_eq(s; q_pred) + dN; q_pred) - S(N_eq(s; q_act) + dN; q_act)| at
 * node i: the closed form's answer to the jump check. */
double xd_law_miss_cycles(const xd_law_curve *cv, const xd_settlement_nodes *nd,
                          size_t i, double dN, double q_pred, double q_act);

/* A key check: finite and > 0 (or >= 0 with nonneg), naming the key. */
int xd_law_check_positive(double v, const char *key, const char *unit,
                          int nonneg, xd_error *err);

/* The operations of a closed-form law whose curve context is the
 * parameters themselves: closed_form, settle, miss and one_pass from its
 * S(ctx, q, N) and load measure LOAD (or NULL). */
#define XD_CLOSED_FORM_LAW_OPS(S, LOAD)                                        \
  static double closed_form(const xd_settlement_params *sp, double q,          \
                            double N) {                                        \
    return S(sp, q, N);                                                        \
  }                                                                            \
  static void settle(const xd_settlement_params *sp, xd_settlement_nodes *nd,  \
                     const double *q, double c_prev, double c) {               \
    xd_law_curve cv = {S, sp, LOAD};                                           \
    xd_law_settle_cycles(&cv, nd, q, c - c_prev);                              \
  }                                                                            \
  static double miss(const xd_settlement_params *sp,                           \
                     const xd_settlement_nodes *nd, size_t i, double dN,       \
                     double q_pred, double q_act) {                            \
    xd_law_curve cv = {S, sp, LOAD};                                           \
    return xd_law_miss_cycles(&cv, nd, i, dN, q_pred, q_act);                  \
  }                                                                            \
  static double one_pass(const xd_settlement_params *sp, double q) {           \
    return S(sp, q, 1.0);                                                      \
  }

/* The rows (one file each). */
extern const xd_settlement_law xd_settlement_law_paper;
extern const xd_settlement_law xd_settlement_law_paper_gradual;
extern const xd_settlement_law xd_settlement_law_sato;
extern const xd_settlement_law xd_settlement_law_shenton;
extern const xd_settlement_law xd_settlement_law_li_selig;
extern const xd_settlement_law xd_settlement_law_varandas;

#endif
