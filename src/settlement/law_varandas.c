/* crossdyn settlement law "varandas": Varandas, Hoelscher & Silva (2014),
 * the settlement of cycle n under a sleeper load F after n - 1 cycles of at
 * least that load, u_n = gamma/M int_0^F f^alpha (1/n)^beta df, with
 * M = F_0^(alpha+1)/(alpha+1) sum_{n=1}^{N_0} n^-beta; at a fixed load
 * s(N) = gamma (F/F_0)^(alpha+1) P(N)/P(N_0), P(N) = sum_{n=1}^N n^-beta.
 * F = a q_0, the sleeper load. docs/settlement.md. */
#include <math.h>

#include "settlement/law_impl.h"

static const xd_settlement_field fields[] = {
    {"equivalent_cycles", "1",
     "varandas: cycles N at the last load that give the settlement"},
    {"sleeper_load", "N",
     "varandas: sleeper load F = a q_0 of the last pass (a = sleeper_spacing)"}};

enum { XD_P_EXACT = 32 }; /* terms summed exactly */

typedef struct {
  const xd_settlement_params *sp;
  double P_M;  /* P(XD_P_EXACT) */
  double P_N0; /* P(N_0) */
} varandas_ctx;

/* P(N) for real N >= XD_P_EXACT: P(M) + the Euler-Maclaurin tail of
 * f(x) = x^-beta from M to N (to the f''''' term: |error| < 1e-14). */
static double tail(double beta, double P_M, double N) {
  const double M = XD_P_EXACT;
  double i1 = fabs(1.0 - beta) < 1e-12 ? log(N / M)
                                       : (pow(N, 1.0 - beta) -
                                          pow(M, 1.0 - beta)) / (1.0 - beta);
  double fN = pow(N, -beta), fM = pow(M, -beta);
  double d1 = -beta * (fN / N - fM / M); /* f'(N) - f'(M) */
  double b3 = beta * (beta + 1.0) * (beta + 2.0);
  double d3 = -b3 * (fN / (N * N * N) - fM / (M * M * M));
  double b5 = b3 * (beta + 3.0) * (beta + 4.0);
  double d5 = -b5 * (fN / pow(N, 5.0) - fM / pow(M, 5.0));
  return P_M + i1 + 0.5 * (fN - fM) + d1 / 12.0 - d3 / 720.0 + d5 / 30240.0;
}

/* P(N), real N >= 0: exact partial sums below XD_P_EXACT (linear between
 * whole cycles), the Euler-Maclaurin form above */
static double partial_sum(double beta, double P_M, double N) {
  if (N >= XD_P_EXACT) return tail(beta, P_M, N);
  double k = floor(N), P = 0.0;
  for (double n = 1.0; n <= k; n += 1.0) P += pow(n, -beta);
  return P + (N - k) * pow(k + 1.0, -beta);
}

static varandas_ctx context(const xd_settlement_params *sp) {
  double beta = sp->varandas_beta, P_M = 0.0;
  for (int n = 1; n <= XD_P_EXACT; ++n) P_M += pow((double)n, -beta);
  varandas_ctx c = {sp, P_M, 0.0};
  c.P_N0 = partial_sum(beta, P_M, sp->varandas_reference_cycles);
  return c;
}

static double load(const void *ctx, double q) {
  const varandas_ctx *c = ctx;
  return c->sp->sleeper_spacing * q;
}

/* s(N; q) = gamma (F/F_0)^(alpha+1) P(N)/P(N_0) */
static double S(const void *ctx, double q, double N) {
  const varandas_ctx *c = ctx;
  const xd_settlement_params *sp = c->sp;
  if (!(q > 0.0)) return 0.0;
  double r = load(ctx, q) / sp->varandas_reference_load;
  return sp->varandas_gamma * pow(r, sp->varandas_alpha + 1.0) *
         partial_sum(sp->varandas_beta, c->P_M, N) / c->P_N0;
}

static double closed_form(const xd_settlement_params *sp, double q, double N) {
  varandas_ctx c = context(sp);
  return S(&c, q, N);
}

static void settle(const xd_settlement_params *sp, xd_settlement_nodes *nd,
                   const double *q, double c_prev, double c) {
  varandas_ctx ctx = context(sp);
  xd_law_curve cv = {S, &ctx, load};
  xd_law_settle_cycles(&cv, nd, q, c - c_prev);
}

static double miss(const xd_settlement_params *sp, const xd_settlement_nodes *nd,
                   size_t i, double dN, double q_pred, double q_act) {
  varandas_ctx ctx = context(sp);
  xd_law_curve cv = {S, &ctx, load};
  return xd_law_miss_cycles(&cv, nd, i, dN, q_pred, q_act);
}

static double one_pass(const xd_settlement_params *sp, double q) {
  return closed_form(sp, q, 1.0);
}

static int check(const xd_settlement_params *sp, xd_error *err) {
  XD_TRY(xd_law_check_positive(sp->sleeper_spacing, "sleeper_spacing", "m", 0,
                               err));
  XD_TRY(xd_law_check_positive(sp->varandas_alpha, "varandas_alpha", "", 1,
                               err));
  XD_TRY(xd_law_check_positive(sp->varandas_beta, "varandas_beta", "", 1,
                               err));
  XD_TRY(xd_law_check_positive(sp->varandas_gamma, "varandas_gamma", "m", 0,
                               err));
  XD_TRY(xd_law_check_positive(sp->varandas_reference_load,
                               "varandas_reference_load", "N", 0, err));
  if (sp->varandas_reference_cycles >= 1.0 &&
      isfinite(sp->varandas_reference_cycles))
    return XD_OK;
  return xd_error_set(err, XD_ERR_INPUT,
                      "settlement: [settlement] varandas_reference_cycles = "
                      "%.6g; expected a finite count >= 1",
                      sp->varandas_reference_cycles);
}

const xd_settlement_law xd_settlement_law_varandas = {
    .name = "varandas",
    .reference = "Varandas, Hoelscher & Silva (2014), Proc. IMechE F 228(3), "
                 "242-259",
    .history_state = 0,
    .n_fields = 2,
    .fields = fields,
    .check = check,
    .closed_form = closed_form,
    .settle = settle,
    .miss = miss,
    .one_pass = one_pass};
