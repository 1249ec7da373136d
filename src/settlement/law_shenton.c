/* crossdyn settlement law "shenton": Shenton (1985),
 * s(N) = (Q/Q_ref)^5 (K1 N^0.2 + K2 N), Q = a q_0 the sleeper load (the
 * support load over one sleeper spacing a), K1 and K2 at the reference
 * sleeper load Q_ref. docs/settlement.md. */
#include <math.h>

#include "settlement/law_impl.h"

static const xd_settlement_field fields[] = {
    {"equivalent_cycles", "1",
     "shenton: cycles N at the last load that give the settlement"},
    {"sleeper_load", "N",
     "shenton: sleeper load Q = a q_0 of the last pass (a = sleeper_spacing)"}};

static double load(const void *ctx, double q) {
  const xd_settlement_params *sp = ctx;
  return sp->sleeper_spacing * q;
}

/* s(N; q) = (Q/Q_ref)^5 (K1 N^0.2 + K2 N) */
static double S(const void *ctx, double q, double N) {
  const xd_settlement_params *sp = ctx;
  if (!(q > 0.0)) return 0.0;
  double r = load(ctx, q) / sp->shenton_reference_load;
  double r2 = r * r;
  return r2 * r2 * r * (sp->shenton_k1 * pow(N, 0.2) + sp->shenton_k2 * N);
}

XD_CLOSED_FORM_LAW_OPS(S, load)

static int check(const xd_settlement_params *sp, xd_error *err) {
  XD_TRY(xd_law_check_positive(sp->sleeper_spacing, "sleeper_spacing", "m", 0,
                               err));
  XD_TRY(xd_law_check_positive(sp->shenton_reference_load,
                               "shenton_reference_load", "N", 0, err));
  XD_TRY(xd_law_check_positive(sp->shenton_k1, "shenton_k1", "m", 1, err));
  XD_TRY(xd_law_check_positive(sp->shenton_k2, "shenton_k2", "m", 1, err));
  if (sp->shenton_k1 + sp->shenton_k2 > 0.0) return XD_OK;
  return xd_error_set(err, XD_ERR_INPUT,
                      "settlement: [settlement] shenton_k1 and shenton_k2 "
                      "are both 0; expected a settlement");
}

const xd_settlement_law xd_settlement_law_shenton = {
    .name = "shenton",
    .reference = "Shenton (1985), Ballast deformation and track "
                 "deterioration, in Track Technology, Thomas Telford",
    .history_state = 0,
    .n_fields = 2,
    .fields = fields,
    .check = check,
    .closed_form = closed_form,
    .settle = settle,
    .miss = miss,
    .one_pass = one_pass};
