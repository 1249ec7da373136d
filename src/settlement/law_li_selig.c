/* crossdyn settlement law "li-selig": Li & Selig (1996), the cumulative
 * plastic strain of a fine-grained subgrade layer,
 * eps_p (%) = a (sigma_d/sigma_s)^m N^b, s = eps_p/100 * h (h the layer
 * thickness). The deviator stress comes from the sleeper load Q = a_s q_0
 * spread 2:1 over the sleeper's bearing area B x L down to the depth z of
 * the layer's middle: sigma_d = Q / ((B + z)(L + z)). docs/settlement.md. */
#include <math.h>

#include "settlement/law_impl.h"

static const xd_settlement_field fields[] = {
    {"equivalent_cycles", "1",
     "li-selig: cycles N at the last load that give the settlement"},
    {"deviator_stress", "Pa",
     "li-selig: deviator stress sigma_d = a q_0 / ((B + z)(L + z)) in the "
     "subgrade layer, last pass"}};

/* sigma_d (Pa) of a support load q (N/m) */
static double load(const void *ctx, double q) {
  const xd_settlement_params *sp = ctx;
  double z = sp->li_selig_depth;
  return sp->sleeper_spacing * q /
         ((sp->sleeper_width + z) * (sp->sleeper_length + z));
}

/* s(N; q) = h a (sigma_d/sigma_s)^m N^b / 100 */
static double S(const void *ctx, double q, double N) {
  const xd_settlement_params *sp = ctx;
  if (!(q > 0.0)) return 0.0;
  double r = load(ctx, q) / sp->li_selig_strength;
  return sp->li_selig_thickness * 0.01 * sp->li_selig_a *
         pow(r, sp->li_selig_m) * pow(N, sp->li_selig_b);
}

XD_CLOSED_FORM_LAW_OPS(S, load)

static int check(const xd_settlement_params *sp, xd_error *err) {
  XD_TRY(xd_law_check_positive(sp->sleeper_spacing, "sleeper_spacing", "m", 0,
                               err));
  XD_TRY(xd_law_check_positive(sp->sleeper_width, "sleeper_width", "m", 0,
                               err));
  XD_TRY(xd_law_check_positive(sp->sleeper_length, "sleeper_length", "m", 0,
                               err));
  XD_TRY(xd_law_check_positive(sp->li_selig_a, "li_selig_a", "", 0, err));
  XD_TRY(xd_law_check_positive(sp->li_selig_b, "li_selig_b", "", 0, err));
  XD_TRY(xd_law_check_positive(sp->li_selig_m, "li_selig_m", "", 0, err));
  XD_TRY(xd_law_check_positive(sp->li_selig_strength, "li_selig_strength",
                               "Pa", 0, err));
  XD_TRY(xd_law_check_positive(sp->li_selig_depth, "li_selig_depth", "m", 1,
                               err));
  return xd_law_check_positive(sp->li_selig_thickness, "li_selig_thickness",
                               "m", 0, err);
}

const xd_settlement_law xd_settlement_law_li_selig = {
    .name = "li-selig",
    .reference = "Li & Selig (1996), J. Geotech. Eng. 122(12), 1006-1013",
    .history_state = 0,
    .n_fields = 2,
    .fields = fields,
    .check = check,
    .closed_form = closed_form,
    .settle = settle,
    .miss = miss,
    .one_pass = one_pass};
