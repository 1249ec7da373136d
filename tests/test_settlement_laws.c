/* crossdyn tests: the settlement-law table (src/settlement/law_*.c,
 * docs/settlement.md "Settlement laws"). Each law's closed form is written
 * here again from its published equation with its published (or
 * documented) default numbers typed in by hand; the table path of the
 * paper's law is compared with eq. (41)-(47) written out directly. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/case.h"
#include "crossdyn/settlement.h"
#include "xd_test_util.h"

/* The embedded default case with [settlement] law = word (and one more
 * override, or NULL). */
static xd_settlement_params case_sp(const char *word, const char *extra) {
  xd_error err;
  xd_error_clear(&err);
  xd_case *c = NULL;
  char set[128];
  snprintf(set, sizeof set, "settlement.law=%s", word);
  if (xd_case_load_file(XD_PAPER_CASE, &c, &err) != XD_OK ||
      xd_case_set(c, set, &err) != XD_OK ||
      (extra && xd_case_set(c, extra, &err) != XD_OK))
    fail_msg("case: %s", err.msg);
  static xd_params p; /* large: not on the stack */
  if (xd_case_resolve(c, &p, NULL, &err) != XD_OK)
    fail_msg("resolve: %s", err.msg);
  xd_case_destroy(&c);
  return p.settlement;
}

/* ---- the closed forms, from the published equations ------------------ */

#define C_P1 1.6e-7  /* m^2/N, Table 4 */
#define C_P2 (-3e-6) /* per cycle, Table 4 */
#define A_S 0.6      /* sleeper spacing (m) */

/* paper, eq. (43) */
static double cf_paper(double q, double N) {
  return C_P1 * q * (1.0 + (1.0 - exp(C_P2 * N)) / 3.0);
}
/* paper-gradual: c_P1 q ((1 - e^(-N/N_1)) + (1 - e^(c_P2 N))/3) */
static double cf_gradual(double q, double N) {
  return C_P1 * q * ((1.0 - exp(-N / 4744.0)) + (1.0 - exp(C_P2 * N)) / 3.0);
}
/* Sato (1995): gamma (1 - e^(-alpha N)) + beta N at q_ref, times q/q_ref */
static double cf_sato(double q, double N) {
  return q / 3.0e4 * (5e-3 * (1.0 - exp(-1e-4 * N)) + 1e-8 * N);
}
/* Shenton (1985): (Q/Q_ref)^5 (K1 N^0.2 + K2 N), Q = a q */
static double cf_shenton(double q, double N) {
  return pow(A_S * q / 2.0e4, 5.0) * (1e-3 * pow(N, 0.2) + 1e-9 * N);
}
/* Li & Selig (1996): eps (%) = a (sigma_d/sigma_s)^m N^b over h, CL soil,
 * sigma_d = a_s q / ((B + z)(L + z)) */
static double cf_li_selig(double q, double N) {
  double sd = A_S * q / ((0.3 + 0.75) * (1.3 + 0.75));
  return 0.5 * 1.1 * pow(sd / 1e5, 2.0) * pow(N, 0.16) / 100.0;
}
/* Varandas et al. (2014): sum_{n<=N} gamma/M F^(a+1)/(a+1) n^-b,
 * M = F_0^(a+1)/(a+1) sum_{n<=N_0} n^-b; whole N only */
static double harmonic_sum(double beta, double N) {
  double s = 0.0;
  for (double n = N; n >= 1.0; n -= 1.0) s += pow(n, -beta); /* small first */
  return s;
}
/* the same, remembered (the sums to 2e6 are asked for many times) */
static double harmonic(double beta, double N) {
  static double memo_N[64], memo_s[64];
  static size_t n_memo;
  for (size_t i = 0; i < n_memo; ++i)
    if (memo_N[i] == N) return memo_s[i];
  double s = harmonic_sum(beta, N);
  if (n_memo < 64) memo_N[n_memo] = N, memo_s[n_memo++] = s;
  return s;
}
static double cf_varandas(double q, double N) {
  double F = A_S * q, a = 0.6, F0 = 5e4;
  double M = pow(F0, a + 1.0) / (a + 1.0) * harmonic(0.82, 1e6);
  return 1e-2 / M * pow(F, a + 1.0) / (a + 1.0) * harmonic(0.82, N);
}

typedef struct {
  const char *word;
  double (*cf)(double q, double N);
} law_case;

static const law_case laws[] = {
    {"paper", cf_paper},       {"paper-gradual", cf_gradual},
    {"sato", cf_sato},         {"shenton", cf_shenton},
    {"li-selig", cf_li_selig}, {"varandas", cf_varandas}};
enum { N_LAWS = sizeof laws / sizeof laws[0] };

/* the rows and the words of the key agree; every law is tested here */
static void test_table(void **state) {
  (void)state;
  size_t n = 0;
  while (xd_settlement_laws[n]) {
    assert_string_equal(xd_settlement_laws[n]->name, xd_settlement_law_words[n]);
    ++n;
  }
  assert_null(xd_settlement_law_words[n]);
  assert_int_equal(n, xd_settlement_num_laws);
  assert_int_equal(n, N_LAWS);
  for (size_t i = 0; i < N_LAWS; ++i) {
    xd_settlement_params sp = case_sp(laws[i].word, NULL);
    assert_string_equal(xd_settlement_law_of(&sp)->name, laws[i].word);
  }
  xd_settlement_params sp = case_sp("paper", NULL);
  assert_int_equal(sp.law, XD_SETTLEMENT_LAW_PAPER);
}

/* the law's closed form at a fixed load: against the equation above */
static void test_closed_forms(void **state) {
  (void)state;
  const double N[] = {1, 2, 10, 31, 32, 33, 1000, 1e4, 123457, 1e6, 2e6};
  const double q[] = {1.5e4, 3.18e4, 6.0e4};
  for (size_t l = 0; l < N_LAWS; ++l) {
    xd_settlement_params sp = case_sp(laws[l].word, NULL);
    for (size_t i = 0; i < sizeof q / sizeof q[0]; ++i)
      for (size_t k = 0; k < sizeof N / sizeof N[0]; ++k)
        XD_ASSERT_REL(xd_settlement_closed_form(&sp, q[i], N[k]),
                      laws[l].cf(q[i], N[k]), 1e-12);
    assert_true(xd_settlement_closed_form(&sp, 0.0, 1e4) == 0.0);
    assert_true(xd_settlement_closed_form(&sp, -1e4, 1e4) == 0.0);
  }
}

/* Through the state: constant loads per node, one cycle at a time, then
 * jumps of many cycles: s(N) is the closed form at every step. */
static void test_state_follows_closed_form(void **state) {
  (void)state;
  const size_t n = 101;
  const double dx = 0.1; /* 10 m, window = the beam */
  double q[101];
  for (size_t p = 0; p < n; ++p) q[p] = 2.0e4 + 400.0 * (double)p;
  const double steps[] = {1, 2, 3, 4, 5, 10, 33, 100, 1000, 4321, 1e4,
                          2e5, 1e6, 2e6};
  for (size_t l = 0; l < N_LAWS; ++l) {
    xd_settlement_params sp = case_sp(laws[l].word, NULL);
    xd_error err;
    xd_error_clear(&err);
    xd_settlement *st = NULL;
    if (xd_settlement_create(&sp, n, dx, 0.0, 10.0, &st, &err) != XD_OK)
      fail_msg("create: %s", err.msg);
    for (size_t k = 0; k < sizeof steps / sizeof steps[0]; ++k) {
      if (xd_settlement_update(st, q, n, steps[k], &err) != XD_OK)
        fail_msg("update: %s", err.msg);
      const double *s = xd_settlement_total(st);
      for (size_t p = 0; p < n; p += 10)
        XD_ASSERT_REL(s[p], laws[l].cf(q[p], steps[k]), 1e-10);
    }
    xd_settlement_destroy(&st);
  }
}

/* The paper's row is eq. (41)-(47) to the last bit, under a varying load. */
static void test_paper_row_is_the_paper(void **state) {
  (void)state;
  const size_t n = 201;
  xd_settlement_params sp = case_sp("paper", NULL);
  xd_error err;
  xd_error_clear(&err);
  xd_settlement *st = NULL;
  if (xd_settlement_create(&sp, n, 0.05, 0.0, 10.0, &st, &err) != XD_OK)
    fail_msg("create: %s", err.msg);
  double q[201], H[201];
  for (size_t p = 0; p < n; ++p) H[p] = 0.0;
  const double c[] = {1, 2, 3, 50, 51, 1e3, 7e4, 7e4 + 1, 2e6};
  for (size_t k = 0; k < sizeof c / sizeof c[0]; ++k) {
    for (size_t p = 0; p < n; ++p)
      q[p] = 3e4 + 8e3 * sin(0.07 * (double)p + 1.3 * (double)k);
    if (xd_settlement_update(st, q, n, c[k], &err) != XD_OK)
      fail_msg("update: %s", err.msg);
    double f2 = -expm1(sp.viscoplastic_constant * c[k]) / 3.0;
    for (size_t p = 0; p < n; ++p) {
      if (q[p] > H[p]) H[p] = q[p];
      double s1 = sp.plastic_constant * H[p], s2 = f2 * s1;
      assert_true(xd_settlement_history(st)[p] == H[p]);
      assert_true(xd_settlement_plastic(st)[p] == s1);
      assert_true(xd_settlement_viscoplastic(st)[p] == s2);
      assert_true(xd_settlement_total(st)[p] == s1 + s2);
    }
    /* the jump check: c_P1 (4/3) |max(H, q_pred) - max(H, q)| exactly */
    for (size_t p = 0; p < n; p += 7) {
      double qp = 0.9 * H[p] + 5e3, qa = 1.1 * H[p] - 2e3;
      double want = sp.plastic_constant * (4.0 / 3.0) *
                    fabs(fmax(H[p], qp) - fmax(H[p], qa));
      assert_true(xd_settlement_jump_miss(st, p, 10.0, qp, qa) == want);
    }
  }
  xd_settlement_destroy(&st);
}

/* A closed-form law's jump check is its closed form from the state:
 * li-selig, whose inverse is explicit, N = (s/C)^(1/b). */
static void test_cycle_law_miss(void **state) {
  (void)state;
  const size_t n = 101;
  xd_settlement_params sp = case_sp("li-selig", NULL);
  xd_error err;
  xd_error_clear(&err);
  xd_settlement *st = NULL;
  if (xd_settlement_create(&sp, n, 0.1, 0.0, 10.0, &st, &err) != XD_OK)
    fail_msg("create: %s", err.msg);
  double q[101];
  for (size_t p = 0; p < n; ++p) q[p] = 3e4;
  if (xd_settlement_update(st, q, n, 5e3, &err) != XD_OK)
    fail_msg("update: %s", err.msg);
  double s = xd_settlement_total(st)[50];
  double qp = 2.5e4, qa = 4e4, dN = 3e3;
  double Cp = cf_li_selig(qp, 1.0), Ca = cf_li_selig(qa, 1.0);
  double Np = pow(s / Cp, 1.0 / 0.16), Na = pow(s / Ca, 1.0 / 0.16);
  double want = fabs(cf_li_selig(qp, Np + dN) - cf_li_selig(qa, Na + dN));
  XD_ASSERT_REL(xd_settlement_jump_miss(st, 50, dN, qp, qa), want, 1e-9);
  /* and the field: N_eq + dN = 5e3 at the constant load */
  XD_ASSERT_REL(xd_settlement_law_field(st, 0)[50], 5e3, 1e-12);
  double sd = A_S * 3e4 / ((0.3 + 0.75) * (1.3 + 0.75));
  XD_ASSERT_REL(xd_settlement_law_field(st, 1)[50], sd, 1e-14);
  xd_settlement_destroy(&st);
}

/* A lower load after a higher one: equivalent cycles (docs/settlement.md):
 * s stays, then grows by S(N_eq + dN; q_low) - s < what q_high would add. */
static void test_equivalent_cycles_memory(void **state) {
  (void)state;
  const size_t n = 101;
  xd_settlement_params sp = case_sp("sato", NULL);
  xd_error err;
  xd_error_clear(&err);
  xd_settlement *st = NULL;
  if (xd_settlement_create(&sp, n, 0.1, 0.0, 10.0, &st, &err) != XD_OK)
    fail_msg("create: %s", err.msg);
  double hi[101], lo[101];
  for (size_t p = 0; p < n; ++p) hi[p] = 4e4, lo[p] = 2e4;
  if (xd_settlement_update(st, hi, n, 1e4, &err) != XD_OK ||
      xd_settlement_update(st, lo, n, 2e4, &err) != XD_OK)
    fail_msg("update: %s", err.msg);
  /* by hand: s1 = S(1e4; hi); N_eq solves S(N; lo) = s1 */
  double s1 = cf_sato(4e4, 1e4), lo_N = 0.0, hi_N = 1e9;
  for (int it = 0; it < 200; ++it) {
    double m = 0.5 * (lo_N + hi_N);
    if (cf_sato(2e4, m) < s1) lo_N = m; else hi_N = m;
  }
  XD_ASSERT_REL(xd_settlement_total(st)[3], cf_sato(2e4, lo_N + 1e4), 1e-10);
  assert_true(xd_settlement_total(st)[3] < cf_sato(4e4, 2e4));
  xd_settlement_destroy(&st);
}

/* Keys of a law not selected change nothing. */
static void test_unselected_keys(void **state) {
  (void)state;
  const char *others[] = {"settlement.sato_gamma=9 mm",
                          "settlement.shenton_k1=3 mm",
                          "settlement.varandas_beta=0.5",
                          "settlement.li_selig_a=0.64",
                          "settlement.plastic_cycles=10"};
  xd_settlement_params ref = case_sp("paper", NULL);
  for (size_t i = 0; i < sizeof others / sizeof others[0]; ++i) {
    xd_settlement_params sp = case_sp("paper", others[i]);
    for (double N = 1.0; N <= 2e6; N *= 7.0)
      assert_true(xd_settlement_closed_form(&sp, 3e4, N) ==
                  xd_settlement_closed_form(&ref, 3e4, N));
  }
  xd_settlement_params a = case_sp("sato", NULL);
  xd_settlement_params b = case_sp("sato", "settlement.varandas_gamma=1 mm");
  assert_true(xd_settlement_closed_form(&a, 3e4, 5e5) ==
              xd_settlement_closed_form(&b, 3e4, 5e5));
}

/* paper-gradual's default: 2/3 of the settlement at 2e6 cycles within the
 * first 1e4 (the paper's section 4), at a fixed load */
static void test_gradual_two_thirds(void **state) {
  (void)state;
  xd_settlement_params sp = case_sp("paper-gradual", NULL);
  double r = xd_settlement_closed_form(&sp, 3e4, 1e4) /
             xd_settlement_closed_form(&sp, 3e4, 2e6);
  XD_ASSERT_REL(r, 2.0 / 3.0, 1e-4);
}

/* A restart of a law whose state is s continues as if never stopped. */
static void test_restore(void **state) {
  (void)state;
  const size_t n = 101;
  xd_settlement_params sp = case_sp("varandas", NULL);
  xd_error err;
  xd_error_clear(&err);
  xd_settlement *a = NULL, *b = NULL;
  if (xd_settlement_create(&sp, n, 0.1, 0.0, 10.0, &a, &err) != XD_OK ||
      xd_settlement_create(&sp, n, 0.1, 0.0, 10.0, &b, &err) != XD_OK)
    fail_msg("create: %s", err.msg);
  double q[101];
  for (size_t p = 0; p < n; ++p) q[p] = 3e4 + 50.0 * (double)p;
  if (xd_settlement_update(a, q, n, 1e3, &err) != XD_OK ||
      xd_settlement_restore(b, xd_settlement_history(a),
                            xd_settlement_total(a), n, 1e3, &err) != XD_OK ||
      xd_settlement_update(a, q, n, 5e4, &err) != XD_OK ||
      xd_settlement_update(b, q, n, 5e4, &err) != XD_OK)
    fail_msg("%s", err.msg);
  for (size_t p = 0; p < n; ++p)
    assert_true(xd_settlement_total(a)[p] == xd_settlement_total(b)[p]);
  xd_settlement_destroy(&a);
  xd_settlement_destroy(&b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_table),
      cmocka_unit_test(test_closed_forms),
      cmocka_unit_test(test_state_follows_closed_form),
      cmocka_unit_test(test_paper_row_is_the_paper),
      cmocka_unit_test(test_cycle_law_miss),
      cmocka_unit_test(test_equivalent_cycles_memory),
      cmocka_unit_test(test_unselected_keys),
      cmocka_unit_test(test_gradual_two_thirds),
      cmocka_unit_test(test_restore),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
