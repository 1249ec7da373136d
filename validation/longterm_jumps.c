/* Validation study: cycle jumping of the long-term loop (validation-anchors
 * section 6; docs/longterm.md "Cycle jumping").
 *
 * Part 1: cycle jumping against cycle-by-cycle (the brute force, one pass
 * per cycle, is the independent truth) over 10^4 cycles of
 * cases/validation-longterm-short.ini, at several tolerances, compared at
 * the snapshot cycles 10, 100, 1000, 3000, 10000 over the evaluated window.
 *
 * Part 2: the jump machinery on cases with a closed form in N.
 *  2a. A load that cannot change: settlement_limit below the first pass's
 *      settlement (so the homogeneous factor of (49) is clamped, a = 0) and a
 *      huge curvature_limit (b = 1 - O(1e-9)): from pass 2 on every pass runs
 *      on k_T = k_B0/2 and the envelope is a fixed q_2(x). Then
 *      s(N, x) = c_P1 max(q_1, q_2) (1 + (1 - exp(c_P2 N))/3) exactly (43),
 *      q_1, q_2 from single passes on uniform beds k_B0/3, k_B0/2 run here
 *      outside the loop; (43) implemented here.
 *  2b. The straight uniform track (no dip, no wear) with the stiffness
 *      coupled through the homogeneous settlement (the load creeps up as the
 *      viscoplastic part grows): at the window centre the loop reduces to a
 *      scalar recurrence s_c = c_P1 H_c (1 + (1 - exp(c_P2 c))/3),
 *      H_c = max(H_{c-1}, F(k_{c-1})), k_c = k_B0/(3 - s_c/s_T0) (49 with
 *      kappa = 0), where F(k) is the centre envelope of one pass on a uniform
 *      bed k, tabulated here from single passes (Chebyshev interpolation).
 *      The recurrence is checked against the loop's brute force (2e4
 *      passes), which also gives each jumped run's error directly.
 *
 * Usage: validate_longterm_jumps [output-dir]  (exit 1 when a tolerance is
 * missed) */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xdval.h"

#define CASE XD_SOURCE_DIR "/cases/validation-longterm-short.ini"
#define MAXSET 16

/* ---- running the loop and keeping its snapshots ------------------------ */
typedef struct {
  double cycle;
  long passes, rejected;
  double *s, *k, *H;
} snap;

typedef struct {
  size_t n, ns, cap;
  snap *v;
  long jump_rows, jump_rej;
  double err_acc; /* largest logged error of an accepted jump */
  FILE *jlog;
  const char *tag;
  double wall;
  long passes, rejected;
} rec;

static int on_snap(void *ctx, const xd_longterm_snapshot *s, xd_error *err) {
  rec *r = ctx;
  if (r->ns == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 16;
    snap *v = realloc(r->v, cap * sizeof *v);
    if (!v) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
    r->v = v, r->cap = cap;
  }
  snap *q = &r->v[r->ns];
  q->cycle = s->cycle, q->passes = s->passes, q->rejected = s->rejected;
  q->s = malloc(3 * r->n * sizeof(double));
  if (!q->s) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  q->k = q->s + r->n, q->H = q->k + r->n;
  memcpy(q->s, s->settlement, r->n * sizeof(double));
  memcpy(q->k, s->stiffness, r->n * sizeof(double));
  memcpy(q->H, s->history, r->n * sizeof(double));
  r->ns++;
  r->passes = s->passes, r->rejected = s->rejected;
  return XD_OK;
}

static int on_jump(void *ctx, const xd_longterm_jump *j, xd_error *err) {
  (void)err;
  rec *r = ctx;
  r->jump_rows++;
  r->jump_rej += !j->accepted;
  if (j->accepted) r->err_acc = fmax(r->err_acc, j->error);
  if (r->jlog)
    fprintf(r->jlog, "%s,%.0f,%.0f,%d,%.6e,%.6e,%.6e\n", r->tag, j->cycle,
            j->dN, j->accepted, j->predicted, j->actual, j->error);
  return XD_OK;
}

static void rec_free(rec *r) {
  for (size_t i = 0; i < r->ns; ++i) free(r->v[i].s);
  free(r->v);
  memset(r, 0, sizeof *r);
}

static const snap *at_cycle(const rec *r, double c) {
  for (size_t i = 0; i < r->ns; ++i)
    if (r->v[i].cycle == c) return &r->v[i];
  return NULL;
}

static int resolve(const char *const *sets, size_t n, xd_params *p) {
  return xdv_case_params(CASE, sets, n, p);
}

static int run_loop(const xd_params *p, const char *tag, FILE *jlog, rec *r) {
  memset(r, 0, sizeof *r);
  xd_beam *b = NULL;
  xd_geometry *g = NULL;
  xd_pass *pass = NULL;
  xd_error err;
  xd_error_clear(&err);
  double t0 = xdv_now();
  int rc = xd_beam_create_from_params(&p->track, &b, &err);
  if (rc == XD_OK) rc = xd_geometry_create(&p->geometry, CASE, &g, &err);
  if (rc == XD_OK) rc = xd_pass_create(xd_beam_num_nodes(b), &pass, &err);
  if (rc == XD_OK) {
    r->n = xd_beam_num_nodes(b), r->tag = tag, r->jlog = jlog;
    xd_longterm_sink sink = {on_snap, on_jump, r, NULL, NULL, NULL};
    rc = xd_longterm_run(p, b, g, pass, NULL, &sink, NULL, &err);
  }
  r->wall = xdv_now() - t0;
  if (rc != XD_OK) fprintf(stderr, "loop %s failed (%d): %s\n", tag, rc, err.msg);
  xd_pass_destroy(&pass);
  xd_geometry_destroy(&g);
  xd_beam_destroy(&b);
  return rc;
}

/* the evaluated window's nodes, as the loop's settlement state has them */
static int window_nodes(const xd_params *p, size_t *ia, size_t *ib) {
  xd_settlement *st = NULL;
  xd_error err;
  xd_error_clear(&err);
  if (xd_settlement_create_from_params(p, &st, &err) != XD_OK) {
    fprintf(stderr, "window: %s\n", err.msg);
    return -1;
  }
  xd_settlement_window_nodes(st, ia, ib);
  xd_settlement_destroy(&st);
  return 0;
}

/* ---- the closed form (43) and (49), written out here ------------------- */
static double cf43(double cP1, double cP2, double q, double N) {
  return q > 0.0 ? cP1 * q * (1.0 - expm1(cP2 * N) / 3.0) : 0.0;
}
static double k49_homogeneous(double kB0, double sT0, double s) {
  double a = fmin(fmax(1.0 - s / sT0, 0.0), 1.0);
  return fmin(kB0 / (2.0 + a), 0.5 * kB0);
}

/* the envelope of one pass on a uniform bed k (out of the loop) */
static int envelope_on(const xd_params *p0, double k, double *q, size_t n) {
  xd_params p = *p0;
  p.track.bed_stiffness = k;
  xdv_run r;
  if (xdv_run_pass(&p, &r) != XD_OK) return -1;
  memcpy(q, r.pass->support_load_max, n * sizeof(double));
  xdv_run_free(&r);
  return 0;
}

/* ---- part 1 ------------------------------------------------------------ */
#define P1_NTOL 5
static const double P1_TOL[P1_NTOL] = {1e-2, 3e-3, 1e-3, 3e-4, 1e-4};
#define P1_NC 5
static const double P1_CYC[P1_NC] = {10, 100, 1000, 3000, 10000};

typedef struct {
  double tol, wall;
  long passes, rejected, jumps;
  double es[P1_NC], ek[P1_NC]; /* per snapshot cycle */
  double es_max, ek_max;
} p1row;

static int part1(const char *dir, FILE *rep, FILE *jlog, double *wall_bf) {
  const char *base[] = {"longterm.cycles=10000", "longterm.snapshots=1",
                        "longterm.snapshot_cycles=10,100,1000,3000"};
  char sets[MAXSET][96];
  const char *sp[MAXSET];
  int fail = 0;
  xd_params pb;
  for (int i = 0; i < 3; ++i) sp[i] = base[i];
  sp[3] = "longterm.cycle_jump=off";
  if (resolve(sp, 4, &pb) != XD_OK) return 1;
  size_t ia, ib;
  if (window_nodes(&pb, &ia, &ib) != 0) return 1;
  const double kB0 = pb.settlement.ballast_stiffness, dx = pb.track.dx;
  printf("part 1: brute force, 10^4 passes ...\n");
  fflush(stdout);
  rec bf;
  if (run_loop(&pb, "off", NULL, &bf) != XD_OK) return 1;
  *wall_bf = bf.wall;
  printf("  brute force: %ld passes, %.1f s\n", bf.passes, bf.wall);
  p1row rows[P1_NTOL];
  rec ad[P1_NTOL];
  for (int t = 0; t < P1_NTOL; ++t) {
    p1row *w = &rows[t];
    memset(w, 0, sizeof *w);
    w->tol = P1_TOL[t];
    for (int i = 0; i < 3; ++i) sp[i] = base[i];
    sp[3] = "longterm.cycle_jump=settled"; /* the default controller */
    snprintf(sets[0], sizeof sets[0], "longterm.tolerance=%g", P1_TOL[t]);
    sp[4] = sets[0];
    xd_params pa;
    if (resolve(sp, 5, &pa) != XD_OK) return 1;
    char tag[32];
    snprintf(tag, sizeof tag, "p1_tol%g", P1_TOL[t]);
    if (run_loop(&pa, strdup(tag), jlog, &ad[t]) != XD_OK) return 1;
    w->wall = ad[t].wall, w->passes = ad[t].passes;
    w->rejected = ad[t].rejected, w->jumps = ad[t].jump_rows;
    for (int c = 0; c < P1_NC; ++c) {
      const snap *a = at_cycle(&ad[t], P1_CYC[c]), *b = at_cycle(&bf, P1_CYC[c]);
      if (!a || !b) {
        fprintf(stderr, "snapshot %g missing\n", P1_CYC[c]);
        return 1;
      }
      double smax = 0.0, ds = 0.0, dk = 0.0;
      for (size_t i = ia; i <= ib; ++i) {
        smax = fmax(smax, fabs(b->s[i]));
        ds = fmax(ds, fabs(a->s[i] - b->s[i]));
        dk = fmax(dk, fabs(a->k[i] - b->k[i]));
      }
      w->es[c] = ds / smax, w->ek[c] = dk / kB0;
      w->es_max = fmax(w->es_max, w->es[c]);
      w->ek_max = fmax(w->ek_max, w->ek[c]);
    }
    printf("  tol %-6g: %4ld passes, %3ld rejected, settlement err %.2e "
           "(max over snapshots %.2e), stiffness err %.2e, %.1f s\n",
           w->tol, w->passes, w->rejected, w->es[P1_NC - 1], w->es_max,
           w->ek[P1_NC - 1], w->wall);
    fflush(stdout);
  }
  /* profiles */
  FILE *fp = xdv_open(dir, "part1_profiles.csv");
  if (fp) {
    fprintf(fp, "run,cycle,x,settlement_mm,stiffness_kN_mm2\n");
    for (int c = 2; c < P1_NC; c += 2)
      for (int t = -1; t < P1_NTOL; ++t) {
        const snap *a = at_cycle(t < 0 ? &bf : &ad[t], P1_CYC[c]);
        char name[32];
        if (t < 0) snprintf(name, sizeof name, "off");
        else snprintf(name, sizeof name, "tol %g", P1_TOL[t]);
        for (size_t i = 0; i < bf.n; ++i)
          fprintf(fp, "%s,%.0f,%.4f,%.8e,%.8e\n", name, P1_CYC[c],
                  (double)i * dx, 1e3 * a->s[i], 1e-9 * a->k[i]);
      }
    fclose(fp);
  }
  FILE *fe = xdv_open(dir, "part1_errors.csv");
  if (fe) {
    fprintf(fe, "tolerance,cycle,settlement_err,stiffness_err,passes\n");
    for (int t = 0; t < P1_NTOL; ++t)
      for (int c = 0; c < P1_NC; ++c)
        fprintf(fe, "%g,%.0f,%.6e,%.6e,%ld\n", P1_TOL[t], P1_CYC[c],
                rows[t].es[c], rows[t].ek[c], at_cycle(&ad[t], P1_CYC[c])->passes);
    fclose(fe);
  }
  /* report */
  const snap *bl = at_cycle(&bf, 10000);
  double smax = 0.0;
  for (size_t i = ia; i <= ib; ++i) smax = fmax(smax, bl->s[i]);
  fprintf(rep,
          "## Part 1: cycle jumping against cycle-by-cycle, 10^4 cycles\n\n"
          "`cases/validation-longterm-short.ini` (24 m beam, dx = 50 mm, "
          "newmark-paper, nose at 8 m, dip 3 mm, default wear and Table 4's "
          "c_P2 = -3e-6) with `longterm.cycles=10000`, `snapshots=1`, "
          "`snapshot_cycles=10,100,1000,3000` (so every run snapshots cycles "
          "10, 100, 1000, 3000, 10000). Brute force: `cycle_jump=off`, %ld "
          "passes, %.1f s. Jumping: the default controller, "
          "`cycle_jump=settled` (`adaptive` is checked against the brute "
          "force in tests/test_longterm.c), at the tolerances below, default "
          "`max_change` %.2g. Errors are the largest "
          "difference over the evaluated window (nodes %zu..%zu, "
          "[%.2f, %.2f] m, from xd_settlement_window) at a snapshot cycle: "
          "settlement relative to the brute force's largest settlement in "
          "the window at that cycle (%.3f mm at 10^4), stiffness relative to "
          "k_B0 = %.4g N/m^2. \"max\" is the largest over the five snapshot "
          "cycles.\n\n"
          "| tolerance | passes | brute/passes | jumps logged | rejected | "
          "s err @10 | @100 | @1000 | @3000 | @10^4 | s err max | k err @10^4 "
          "| k err max | wall (s) |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
          bf.passes, bf.wall, pb.longterm.max_change, ia, ib,
          (double)ia * dx, (double)ib * dx, 1e3 * smax, kB0);
  for (int t = 0; t < P1_NTOL; ++t) {
    p1row *w = &rows[t];
    fprintf(rep,
            "| %g | %ld | %.1f | %ld | %ld | %.2e | %.2e | %.2e | %.2e | %.2e "
            "| %.2e | %.2e | %.2e | %.2f |\n",
            w->tol, w->passes, (double)bf.passes / (double)w->passes, w->jumps,
            w->rejected, w->es[0], w->es[1], w->es[2], w->es[3], w->es[4],
            w->es_max, w->ek[4], w->ek_max, w->wall);
  }
  /* checks */
  for (int r = 0; r <= 2; r += 2) { /* 1e-2 (the default) and 1e-3 */
    const p1row *d = &rows[r];
    int ok_acc = d->es_max <= 0.01;
    int ok_pass = 20 * d->passes <= bf.passes;
    fprintf(rep,
            "\nChecks at the tolerance %g%s:\n\n"
            "- largest settlement difference within 1 %% of the largest "
            "settlement, at every snapshot cycle: %.2e (max over 10..10^4) "
            "%s\n"
            "- at least 20x fewer passes than brute force: %ld vs %ld (%.1fx) "
            "%s\n",
            d->tol, r == 0 ? " (the default)" : "", d->es_max,
            ok_acc ? "**pass**" : "**FAIL**", d->passes, bf.passes,
            (double)bf.passes / (double)d->passes,
            ok_pass ? "**pass**" : "**FAIL**");
    fail |= !ok_acc || !ok_pass;
  }
  /* monotonicity: the error at 10^4 (and the max over snapshots) must not
   * grow by more than 50 % plus a noise floor from one tolerance to the
   * next smaller, and must fall by at least 5x from the largest to the
   * smallest tolerance (100x range) */
  const double grow = 1.5, floor_rel = 1e-5, drop = 5.0;
  int ok_mono = 1;
  for (int m = 0; m < 2; ++m) {
    for (int t = 1; t < P1_NTOL; ++t) {
      double e0 = m ? rows[t - 1].es_max : rows[t - 1].es[P1_NC - 1];
      double e1 = m ? rows[t].es_max : rows[t].es[P1_NC - 1];
      if (e1 > grow * e0 + floor_rel) ok_mono = 0;
    }
    double e0 = m ? rows[0].es_max : rows[0].es[P1_NC - 1];
    double e1 = m ? rows[P1_NTOL - 1].es_max : rows[P1_NTOL - 1].es[P1_NC - 1];
    if (!(e1 * drop <= e0 || e1 <= floor_rel)) ok_mono = 0;
  }
  fprintf(rep,
          "- the error shrinks with the tolerance: for both the settlement "
          "error at 10^4 and its max over the snapshots, from each tolerance "
          "to the next smaller one the error may not grow by more than a "
          "factor %.1f plus a noise floor of %.0e (relative), and from 1e-2 "
          "to 1e-4 it must fall by at least %.0fx (or below the floor) %s\n\n",
          grow, floor_rel, drop, ok_mono ? "**pass**" : "**FAIL**");
  fail |= !ok_mono;
  fprintf(rep, "![part 1](part1_errors.png)\n\n![profiles](part1_profiles.png)"
               "\n\n");
  printf("part 1: %s\n", fail ? "FAIL" : "pass");
  rec_free(&bf);
  for (int t = 0; t < P1_NTOL; ++t) rec_free(&ad[t]);
  return fail;
}

/* ---- part 2a: a fixed load --------------------------------------------- */
#define P2_NTOL 4
static const double P2_TOL[P2_NTOL] = {1e-2, 1e-3, 1e-4, 1e-5};

static int part2a(const char *dir, FILE *rep, FILE *jlog) {
  const char *base[] = {"longterm.cycles=20000",
                        "longterm.snapshots=25",
                        "geometry.wear_rate=0 mm",
                        "settlement.viscoplastic_constant=-3e-4",
                        "settlement.settlement_limit=1 mm",
                        "settlement.curvature_limit=1e6 1/m"};
  const size_t nb = sizeof base / sizeof *base;
  const char *sp[MAXSET];
  char tolset[64];
  int fail = 0;
  xd_params p;
  for (size_t i = 0; i < nb; ++i) sp[i] = base[i];
  if (resolve(sp, nb, &p) != XD_OK) return 1;
  size_t ia, ib;
  if (window_nodes(&p, &ia, &ib) != 0) return 1;
  const size_t n = (size_t)(p.track.length / p.track.dx + 0.5) + 1;
  const double kB0 = p.settlement.ballast_stiffness,
               sT0 = p.settlement.settlement_limit,
               cP1 = p.settlement.plastic_constant,
               cP2 = p.settlement.viscoplastic_constant;
  double *q1 = malloc(2 * n * sizeof *q1), *q2 = q1 + n;
  if (!q1 || envelope_on(&p, kB0 / 3.0, q1, n) || envelope_on(&p, kB0 / 2.0, q2, n))
    return 1;
  double s1min = INFINITY, qmax = 0.0;
  for (size_t i = ia; i <= ib; ++i) {
    s1min = fmin(s1min, cf43(cP1, cP2, q1[i], 1.0));
    qmax = fmax(qmax, fmax(q1[i], q2[i]));
  }
  fprintf(rep,
          "## Part 2a: a load that cannot change, against (43)\n\n"
          "The short case with the dip (3 mm) and no wear "
          "(`geometry.wear_rate=0 mm`), `viscoplastic_constant=-3e-4` (the "
          "exponential saturates within 2e4 cycles: exp(-6) = 0.25 %%), "
          "`settlement_limit=1 mm`, `curvature_limit=1e6 1/m`, 2e4 cycles, "
          "`snapshots=25`. Why: after the first pass the settlement is at "
          "least %.2f mm > s_T0 everywhere in the window, so (49)'s "
          "homogeneous factor is clamped (1 - s/s_T0 -> 0) and with kappa_0 "
          "huge the curvature factor is 1 - O(1e-9): every pass from the "
          "second on runs on k_T = k_B0/2, whatever the settlement, so the "
          "envelope q_2(x) and the load history H = max(q_1, q_2) are fixed "
          "and (43) holds exactly at every node for N >= 1. q_1, q_2 come "
          "from single passes on uniform beds k_B0/3 and k_B0/2 run by this "
          "program outside the loop (xd_pass_run); (43) is written out here. "
          "Compared: the settlement of every window node at every snapshot "
          "cycle. The tolerance (docs/cases.md) bounds the settlement the "
          "miss of one jump puts into the ratchet, relative to s_T0; the "
          "ratchet keeps the largest overshoot, not their sum, so the "
          "stated bound is |s - s_(43)| <= tolerance * s_T0.\n\n"
          "What is independent: the closed form's N-dependence and the "
          "fixed envelope (single passes outside the loop). What is not: "
          "the pass solver itself (the same newmark-paper), the case. What "
          "it exercises: the exact evaluation of (46) at N + dN, the "
          "ratchet under jumps, landing on snapshots, the step growth and "
          "the max_change limit (with s_T0 = 1 mm, 0.02 s_T0 = 20 um per "
          "jump), and the first jump's reaction to the q_1 -> q_2 step "
          "(a linear extrapolation of that step overshoots by ~10 %% per "
          "cycle and must be rejected). What it cannot exercise: the "
          "extrapolation error of a changing load (the prediction is exact "
          "when the load is fixed): see part 2b.\n\n"
          "| tolerance | passes | rejected | max abs err over window and "
          "snapshots (m) | / s_T0 | / largest s | bound tol*s_T0 | max "
          "abs(k_T - k_B0/2)/k_B0 | wall (s) | |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n",
          1e3 * s1min);
  FILE *fc = xdv_open(dir, "part2a_centre.csv");
  if (fc) fprintf(fc, "tolerance,cycle,settlement_mm,closed_form_mm\n");
  const size_t ic = (ia + ib) / 2;
  double errs[P2_NTOL];
  for (int t = 0; t < P2_NTOL; ++t) {
    for (size_t i = 0; i < nb; ++i) sp[i] = base[i];
    snprintf(tolset, sizeof tolset, "longterm.tolerance=%g", P2_TOL[t]);
    sp[nb] = tolset;
    xd_params pt;
    if (resolve(sp, nb + 1, &pt) != XD_OK) return 1;
    char tag[32];
    snprintf(tag, sizeof tag, "p2a_tol%g", P2_TOL[t]);
    rec r;
    if (run_loop(&pt, strdup(tag), jlog, &r) != XD_OK) return 1;
    double e = 0.0, smax = 0.0, ek = 0.0;
    for (size_t j = 0; j < r.ns; ++j) {
      const snap *a = &r.v[j];
      for (size_t i = ia; i <= ib; ++i) {
        double H = a->cycle >= 2.0 ? fmax(q1[i], q2[i]) : q1[i];
        double cf = cf43(cP1, cP2, H, a->cycle);
        e = fmax(e, fabs(a->s[i] - cf));
        smax = fmax(smax, a->s[i]);
        if (a->cycle >= 1.0) ek = fmax(ek, fabs(a->k[i] - 0.5 * kB0) / kB0);
      }
      if (fc)
        fprintf(fc, "%g,%.0f,%.8e,%.8e\n", P2_TOL[t], a->cycle, 1e3 * a->s[ic],
                1e3 * cf43(cP1, cP2, a->cycle >= 2.0 ? fmax(q1[ic], q2[ic]) : q1[ic],
                           a->cycle));
    }
    errs[t] = e;
    int ok = e <= P2_TOL[t] * sT0 && r.ns > 5;
    fail |= !ok;
    fprintf(rep, "| %g | %ld | %ld | %.2e | %.2e | %.2e | %.0e | %.1e | %.2f | %s |\n",
            P2_TOL[t], r.passes, r.rejected, e, e / sT0, e / smax,
            P2_TOL[t] * sT0, ek, r.wall, ok ? "pass" : "**FAIL**");
    printf("  2a tol %-6g: %4ld passes, %3ld rejected, err %.2e m (%.2e s_T0), "
           "|k-k_B0/2|/k_B0 %.1e, %.1f s\n",
           P2_TOL[t], r.passes, r.rejected, e, e / sT0, ek, r.wall);
    fflush(stdout);
    rec_free(&r);
  }
  if (fc) fclose(fc);
  fprintf(rep,
          "\nPass/fail per row: error within tolerance * s_T0. The error does "
          "not shrink with the tolerance here and is not expected to: at a "
          "fixed load the extrapolated envelope equals the computed one and "
          "(46) is evaluated exactly in N, so the jumped run equals (43) to "
          "rounding at every tolerance (errors %.1e .. %.1e m, of a largest "
          "settlement of %.2f mm): the observed order is undefined "
          "(rounding floor); the graded dependence is part 2b's.\n\n"
          "![part 2a](part2a.png)\n\n",
          errs[0], errs[P2_NTOL - 1], 1e3 * cf43(cP1, cP2, qmax, 2e4));
  free(q1);
  printf("part 2a: %s\n", fail ? "FAIL" : "pass");
  return fail;
}

/* ---- part 2b: straight track, homogeneous coupling --------------------- */
#define CHEB 9
#define P2B_NTOL 5
static const double P2B_TOL[P2B_NTOL] = {1e-2, 3e-3, 1e-3, 3e-4, 1e-4};

typedef struct {
  double lo, hi, xk[CHEB], fk[CHEB], wk[CHEB];
} cheb;

static double cheb_eval(const cheb *c, double k) { /* barycentric */
  double num = 0.0, den = 0.0;
  for (int j = 0; j < CHEB; ++j) {
    double d = k - c->xk[j];
    if (d == 0.0) return c->fk[j];
    num += c->wk[j] / d * c->fk[j];
    den += c->wk[j] / d;
  }
  return num / den;
}

static int part2b(const char *dir, FILE *rep, FILE *jlog) {
  const char *base[] = {"longterm.cycles=20000",
                        "longterm.snapshots=25",
                        "geometry.dip_depth=0 mm",
                        "geometry.wear_rate=0 mm",
                        "settlement.viscoplastic_constant=-3e-4"};
  const size_t nb = sizeof base / sizeof *base;
  const char *sp[MAXSET];
  char tolset[64];
  int fail = 0;
  xd_params p;
  for (size_t i = 0; i < nb; ++i) sp[i] = base[i];
  if (resolve(sp, nb, &p) != XD_OK) return 1;
  size_t ia, ib;
  if (window_nodes(&p, &ia, &ib) != 0) return 1;
  const size_t n = (size_t)(p.track.length / p.track.dx + 0.5) + 1,
               ic = (ia + ib) / 2;
  const double kB0 = p.settlement.ballast_stiffness,
               sT0 = p.settlement.settlement_limit,
               cP1 = p.settlement.plastic_constant,
               cP2 = p.settlement.viscoplastic_constant, dx = p.track.dx;
  /* F(k) at the centre node on [k_B0/3, k_B0/2.4] (s up to 9 mm) */
  double *q = malloc(n * sizeof *q);
  if (!q) return 1;
  cheb F;
  F.lo = kB0 / 3.0, F.hi = kB0 / 2.4;
  double t0 = xdv_now();
  for (int j = 0; j < CHEB; ++j) {
    double th = M_PI * (2.0 * j + 1.0) / (2.0 * CHEB);
    F.xk[j] = 0.5 * (F.lo + F.hi) + 0.5 * (F.hi - F.lo) * cos(th);
    F.wk[j] = (j % 2 ? -1.0 : 1.0) * sin(th);
    if (envelope_on(&p, F.xk[j], q, n)) return 1;
    F.fk[j] = q[ic];
  }
  /* interpolation check at the midpoints between nodes */
  double einterp = 0.0;
  for (int j = 0; j + 1 < CHEB; j += 2) {
    double k = 0.5 * (F.xk[j] + F.xk[j + 1]);
    if (envelope_on(&p, k, q, n)) return 1;
    einterp = fmax(einterp, fabs(cheb_eval(&F, k) - q[ic]) / q[ic]);
  }
  double wall_F = xdv_now() - t0;
  /* the recurrence, every cycle to 2e4 */
  const long NC = (long)p.longterm.cycles;
  double *sref = malloc((size_t)(NC + 1) * sizeof *sref);
  if (!sref) return 1;
  double H = 0.0, k = kB0 / 3.0, q2 = 0.0;
  sref[0] = 0.0;
  for (long c = 1; c <= NC; ++c) {
    double qc = cheb_eval(&F, k);
    if (c == 2) q2 = qc;
    H = fmax(H, qc);
    sref[c] = cf43(cP1, cP2, H, (double)c);
    k = k49_homogeneous(kB0, sT0, sref[c]);
  }
  /* the recurrence against the loop's brute force (one pass per cycle, 2e4
   * passes, the same snapshot cycles): what the reference model neglects
   * (the nonuniform edges) is its floor */
  const char *bfs[MAXSET];
  for (size_t i = 0; i < nb; ++i) bfs[i] = base[i];
  bfs[nb] = "longterm.cycle_jump=off";
  xd_params pb;
  if (resolve(bfs, nb + 1, &pb) != XD_OK) return 1;
  printf("part 2b: brute force, %ld passes ...\n", NC);
  fflush(stdout);
  rec bf;
  if (run_loop(&pb, "p2b_off", NULL, &bf) != XD_OK) return 1;
  double emodel = 0.0;
  for (size_t j = 0; j < bf.ns; ++j)
    emodel = fmax(emodel, fabs(bf.v[j].s[ic] - sref[(long)bf.v[j].cycle]));
  printf("  brute force %ld passes, %.1f s; |s_bf - s_ref| <= %.2e m\n",
         bf.passes, bf.wall, emodel);
  fprintf(rep,
          "## Part 2b: straight track, load coupled through the homogeneous "
          "settlement\n\n"
          "The short case with `geometry.dip_depth=0 mm`, "
          "`geometry.wear_rate=0 mm`, `viscoplastic_constant=-3e-4`, 2e4 "
          "cycles, `snapshots=25`, Table 3's s_T0 = 15 mm and kappa_0. Here "
          "the load is *not* fixed: k_T = k_B0/(3 - s/s_T0) grows as the "
          "viscoplastic part grows, and the envelope with it (the ratchet "
          "follows it), so (43) at a fixed load does not hold: with q fixed "
          "at the second pass's envelope, (43) at 2e4 cycles gives %.4f mm "
          "against %.4f mm of the reference below (%.2f %%). The reference "
          "at the window centre x = %.2f m is the scalar recurrence "
          "s_c = c_P1 H_c (1 + (1 - exp(c_P2 c))/3) (43 per cycle), "
          "H_c = max(H_(c-1), F(k_(c-1))), k_c = k_B0/(3 - s_c/s_T0) (49 "
          "with kappa = 0, written out here), k_0 = k_B0/3, every cycle to "
          "2e4. F(k), the centre envelope of one pass on a uniform bed k, is "
          "interpolated (Chebyshev, %d passes on [k_B0/3, k_B0/2.4], run "
          "outside the loop, %.1f s); at 4 midpoints it is within %.1e of "
          "a direct pass. Independent: the recurrence, (43), (49), the "
          "interpolated F. Not independent: the pass solver. Neglected by "
          "the reference: the nonuniform settlement near the window edges "
          "(a slightly different bed where the wheel enters, a small "
          "curvature at the centre); measured against the loop's brute "
          "force (`cycle_jump=off`, %ld passes, %.0f s) at the 25 snapshot "
          "cycles: largest |s_brute - s_ref| at the centre %.2e m "
          "(%.1e s_T0), the reference's floor. The table also gives each "
          "run's error against that brute force.\n\n"
          "Pass/fail: |s - s_ref| at the centre over all snapshot cycles "
          "<= tolerance * s_T0 + 2 * floor (the tolerance's meaning, as in "
          "2a). Order: the slope of log(err) against log(tolerance) by "
          "least squares over the rows with err > 4 * floor (err - floor "
          "used), and pairwise; the error must shrink: from each tolerance "
          "to the next smaller one it may grow by at most 1.5x + 2 * floor, "
          "and from 1e-2 to 1e-4 fall by at least 5x or to within 2 * "
          "floor.\n\n"
          "| tolerance | passes | rejected | max abs err at centre vs "
          "reference (m) | / s_T0 | err at 2e4 (m) | vs brute force: max "
          "abs err at centre (m) | vs brute force: max over window / max s "
          "| largest logged error of an accepted jump (per s_T0) | bound | "
          "wall (s) | |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|\n",
          1e3 * cf43(cP1, cP2, q2, (double)NC), 1e3 * sref[NC],
          100.0 * (cf43(cP1, cP2, q2, (double)NC) / sref[NC] - 1.0),
          (double)ic * dx, CHEB, wall_F, einterp, bf.passes, bf.wall, emodel,
          emodel / sT0);
  FILE *fc = xdv_open(dir, "part2b_centre.csv");
  if (fc) {
    fprintf(fc, "run,cycle,settlement_mm,reference_mm\n");
    for (size_t j = 0; j < bf.ns; ++j)
      fprintf(fc, "off,%.0f,%.8e,%.8e\n", bf.v[j].cycle, 1e3 * bf.v[j].s[ic],
              1e3 * sref[(long)bf.v[j].cycle]);
  }
  double errs[P2B_NTOL];
  for (int t = 0; t < P2B_NTOL; ++t) {
    for (size_t i = 0; i < nb; ++i) sp[i] = base[i];
    snprintf(tolset, sizeof tolset, "longterm.tolerance=%g", P2B_TOL[t]);
    sp[nb] = tolset;
    xd_params pt;
    if (resolve(sp, nb + 1, &pt) != XD_OK) return 1;
    char tag[32];
    snprintf(tag, sizeof tag, "p2b_tol%g", P2B_TOL[t]);
    rec r;
    if (run_loop(&pt, strdup(tag), jlog, &r) != XD_OK) return 1;
    double e = 0.0, elast = 0.0, ebc = 0.0, ebw = 0.0;
    for (size_t j = 0; j < r.ns; ++j) {
      const snap *a = &r.v[j];
      const snap *b = at_cycle(&bf, a->cycle);
      if (b) {
        double smax = 0.0, d = 0.0;
        for (size_t i = ia; i <= ib; ++i) {
          smax = fmax(smax, fabs(b->s[i]));
          d = fmax(d, fabs(a->s[i] - b->s[i]));
        }
        ebw = fmax(ebw, d / smax);
        ebc = fmax(ebc, fabs(a->s[ic] - b->s[ic]));
      }
      double d = fabs(a->s[ic] - sref[(long)a->cycle]);
      e = fmax(e, d);
      if (a->cycle == (double)NC) elast = d;
      if (fc)
        fprintf(fc, "tol %g,%.0f,%.8e,%.8e\n", P2B_TOL[t], a->cycle,
                1e3 * a->s[ic], 1e3 * sref[(long)a->cycle]);
    }
    errs[t] = e;
    double bound = P2B_TOL[t] * sT0 + 2.0 * emodel;
    int ok = e <= bound;
    fail |= !ok;
    fprintf(rep,
            "| %g | %ld | %ld | %.2e | %.2e | %.2e | %.2e | %.2e | %.2e | %.1e "
            "| %.2f | %s |\n",
            P2B_TOL[t], r.passes, r.rejected, e, e / sT0, elast, ebc, ebw,
            r.err_acc, bound, r.wall, ok ? "pass" : "**FAIL**");
    printf("  2b tol %-6g: %4ld passes, %3ld rejected, err %.2e m (%.2e s_T0), "
           "%.1f s\n",
           P2B_TOL[t], r.passes, r.rejected, e, e / sT0, r.wall);
    fflush(stdout);
    rec_free(&r);
  }
  if (fc) fclose(fc);
  /* order and monotonicity */
  const double fl = 2.0 * emodel;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  for (int t = 0; t < P2B_NTOL; ++t)
    if (errs[t] > 2.0 * fl) {
      double x = log(P2B_TOL[t]), y = log(errs[t] - 0.5 * fl);
      sx += x, sy += y, sxx += x * x, sxy += x * y, ++m;
    }
  double order = m >= 2 ? (m * sxy - sx * sy) / (m * sxx - sx * sx) : NAN;
  int ok_mono = 1;
  fprintf(rep, "\nPairwise orders log(e_i/e_(i+1))/log(tol_i/tol_(i+1)):");
  for (int t = 1; t < P2B_NTOL; ++t) {
    fprintf(rep, " %.2f", log(errs[t - 1] / errs[t]) /
                              log(P2B_TOL[t - 1] / P2B_TOL[t]));
    if (errs[t] > 1.5 * errs[t - 1] + fl) ok_mono = 0;
  }
  if (!(5.0 * errs[P2B_NTOL - 1] <= errs[0] || errs[P2B_NTOL - 1] <= fl))
    ok_mono = 0;
  fprintf(rep,
          ". Least-squares order over %d rows above the floor: %.2f. "
          "Shrinks with the tolerance: %s\n\n![part 2b](part2b.png)\n\n",
          m, order, ok_mono ? "**pass**" : "**FAIL**");
  fail |= !ok_mono;
  printf("part 2b: order %.2f, %s\n", order, fail ? "FAIL" : "pass");
  rec_free(&bf);
  free(q);
  free(sref);
  return fail;
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : XD_VALIDATION_DIR;
  if (xdv_mkdir_p(dir) != 0) return 2;
  double t0 = xdv_now();
  FILE *rep = xdv_open(dir, "report.md");
  FILE *jlog = xdv_open(dir, "jumps.csv");
  if (!rep || !jlog) return 2;
  fprintf(jlog, "run,cycle,dN,accepted,predicted,actual,error\n");
  fprintf(rep,
          "# Validation: cycle jumping of the long-term loop\n\n"
          "Anchor 6 of validation-anchors.md: a cycle-jump scheme must "
          "reproduce a brute-force cycle-by-cycle run, and on a law with a "
          "closed form its error must shrink with the tolerance. The jump "
          "controller is described in docs/longterm.md; the tolerance "
          "(docs/cases.md) bounds the settlement the miss of one jump's "
          "predicted envelope puts into the ratchet, relative to s_T0.\n\n"
          "Produced by `build/validation/validate_longterm_jumps` (ctest -R "
          "validation_longterm_jumps, labels validation slow), run with "
          "`nice` on a 2-core machine shared with other jobs.\n\n");
  double wall_bf = 0.0;
  int f1 = part1(dir, rep, jlog, &wall_bf);
  int f2 = part2a(dir, rep, jlog);
  int f3 = part2b(dir, rep, jlog);
  fclose(jlog);
  int fail = f1 || f2 || f3;
  double wall = xdv_now() - t0;
  fprintf(rep, "Total wall time %.0f s (of which the 10^4-pass brute force "
               "%.0f s). Result: part 1 %s, part 2a %s, part 2b %s: %s\n",
          wall, wall_bf, f1 ? "FAIL" : "pass", f2 ? "FAIL" : "pass",
          f3 ? "FAIL" : "pass", fail ? "**FAIL**" : "**all checks pass**");
  fclose(rep);
  xdv_plot(XD_SOURCE_DIR, "longterm_jumps", dir);
  printf("longterm_jumps: %s (%.0f s), report %s/report.md\n",
         fail ? "FAIL" : "pass", wall, dir);
  return fail ? 1 : 0;
}
