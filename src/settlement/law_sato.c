/* crossdyn settlement law "sato": Sato (1995),
 * s(N) = gamma (1 - exp(-alpha N)) + beta N, the initial compaction and
 * the linear settlement, scaled by the support load: gamma and beta hold at
 * the reference load q_ref and s grows in proportion to q (as the paper's
 * own law (41); Sato gives the form at one load). docs/settlement.md. */
#include <math.h>

#include "settlement/law_impl.h"

static const xd_settlement_field fields[] = {
    {"equivalent_cycles", "1",
     "sato: cycles N at the last load that give the settlement (equivalent "
     "cycles)"}};

/* s(N; q) = (q/q_ref) (gamma (1 - exp(-alpha N)) + beta N) */
static double S(const void *ctx, double q, double N) {
  const xd_settlement_params *sp = ctx;
  if (!(q > 0.0)) return 0.0;
  return q / sp->sato_reference_load *
         (-sp->sato_gamma * expm1(-sp->sato_alpha * N) + sp->sato_beta * N);
}

XD_CLOSED_FORM_LAW_OPS(S, NULL)

static int check(const xd_settlement_params *sp, xd_error *err) {
  XD_TRY(xd_law_check_positive(sp->sato_reference_load, "sato_reference_load",
                               "N/m", 0, err));
  XD_TRY(xd_law_check_positive(sp->sato_gamma, "sato_gamma", "m", 1, err));
  XD_TRY(xd_law_check_positive(sp->sato_alpha, "sato_alpha", "", 0, err));
  return xd_law_check_positive(sp->sato_beta, "sato_beta", "m", 1, err);
}

const xd_settlement_law xd_settlement_law_sato = {
    .name = "sato",
    .reference = "Sato (1995), Vehicle System Dynamics 24 sup. 1, 197-208",
    .history_state = 0,
    .n_fields = 1,
    .fields = fields,
    .check = check,
    .closed_form = closed_form,
    .settle = settle,
    .miss = miss,
    .one_pass = one_pass};
