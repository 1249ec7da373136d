/* Validation study: the long-term loop on a straight track (model-notes K8,
 * K3-K7, L1-L5; docs/longterm.md, docs/settlement.md).
 *
 * Part A (K8). A straight track with no geometry error (dip_depth = 0,
 * wear_rate = 0) must keep a uniform settlement and stiffness over the
 * evaluated window. Cases: cases/validation-longterm-short.ini (24 m beam,
 * dx = 50 mm) and a 40 m beam (x_start 3 m, x_end 37 m), default
 * curvature_length (4 m), adaptive cycle jumps to 1e4 and 2e6 cycles.
 * Checked over the window: (max - min)/mean of the settlement, (max - min)/
 * k_B0 of k_T; the window mean of s and k_T against the fixed point
 *   s = c_P1 q0(k) (1 + (1 - exp(c_P2 N))/3),  k = k_B0 / (3 - s/s_T0)
 * (eq. (43), (49) with kappa = 0), solved here, with q0 either the static
 * Hetenyi bed pressure P beta/2 or the maximum over the steady moving-load
 * solution (validation-anchors 2, xdval.c) of the support load
 * k w + eta w_t (eq. (44)).
 *
 * Part B (loop stability). For a ripple eps cos(kap x) on a uniform settled
 * straight track the map settlement -> curvature -> k_T -> support load ->
 * settlement has the linear gain
 *   G(kap) = (s0/kappa_0) kap^2 F(kap ell) T(kap),
 * F the transfer of the triweight parabola fit (by quadrature here), T the
 * stiffness-to-support-load transfer of a quasi-static load on a Winkler
 * beam (closed form, Green's function squared). The loop's multiplier is
 * -G; the ratchet H = max over passes clips it. Predictions (the lead's
 * rule max G < 3 stable, and a reduced ratchet map iterated here) against
 * runs of the loop for several curvature_length.
 *
 * Usage: validate_longterm_straight [output-dir]   (exit 1 on a failed check) */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xdval.h"

#define SHORT_CASE XD_SOURCE_DIR "/cases/validation-longterm-short.ini"
#define TOL_S_LONG 1e-2   /* settlement spread / mean, 40 m beam */
#define TOL_S_SHORT 2.5e-2 /* 24 m beam: its first pass already varies 1.8 % */
#define TOL_K 1e-2        /* k_T spread / k_B0 */
#define TOL_MOVING 5e-3   /* window mean against the moving-load fixed point */
#define N_FIRST 30        /* plain passes before the adaptive jumps (part B) */
#define G_LO 2.0          /* marginal band of the prediction (not checked) */
#define G_HI 4.0

/* ---------------------------------------------------------------- cases */

static int resolve(const char *const *sets, size_t n, xd_params *p) {
  return xdv_case_params(SHORT_CASE, sets, n, p);
}

/* ------------------------------------------------------- a run's record */

typedef struct {
  size_t n, i_a, i_b;
  double dx, k_B0;
  size_t ns, cap;
  double *cyc, *passes, *smean, *sspread, *kmean, *kspread, *kmin, *kmax;
  /* the last snapshot, as a restart */
  xd_longterm_restart last;
  double *s_last, *k_last, *kappa_last;
  double *s_first, *k_first, *s_mark, *k_mark; /* pass 1, cycle N_FIRST */
  double wall;
} run_rec;

static int rec_init(run_rec *r, size_t n, size_t i_a, size_t i_b, double dx,
                    double k_B0) {
  memset(r, 0, sizeof *r);
  r->n = n, r->i_a = i_a, r->i_b = i_b, r->dx = dx, r->k_B0 = k_B0;
  r->cap = 256;
  double **ser[] = {&r->cyc, &r->passes, &r->smean, &r->sspread,
                    &r->kmean, &r->kspread, &r->kmin, &r->kmax};
  for (size_t i = 0; i < sizeof ser / sizeof ser[0]; ++i)
    if (!(*ser[i] = calloc(r->cap, sizeof(double)))) return -1;
  double **arr[] = {&r->last.history, &r->last.q_last, &r->last.q_prev,
                    &r->s_last, &r->k_last, &r->kappa_last, &r->s_first,
                    &r->k_first, &r->s_mark, &r->k_mark};
  for (size_t i = 0; i < sizeof arr / sizeof arr[0]; ++i)
    if (!(*arr[i] = calloc(n, sizeof(double)))) return -1;
  r->last.n_nodes = n;
  return 0;
}

static void rec_free(run_rec *r) {
  double *p[] = {r->cyc, r->passes, r->smean, r->sspread, r->kmean,
                 r->kspread, r->kmin, r->kmax, r->s_last, r->k_last,
                 r->kappa_last, r->s_first, r->k_first, r->s_mark, r->k_mark};
  for (size_t i = 0; i < sizeof p / sizeof p[0]; ++i) free(p[i]);
  xd_longterm_restart_free(&r->last);
}

static int on_snapshot(void *ctx, const xd_longterm_snapshot *s, xd_error *err) {
  run_rec *r = ctx;
  if (r->ns == r->cap) {
    size_t cap = 2 * r->cap;
    double **ser[] = {&r->cyc, &r->passes, &r->smean, &r->sspread,
                      &r->kmean, &r->kspread, &r->kmin, &r->kmax};
    for (size_t i = 0; i < sizeof ser / sizeof ser[0]; ++i) {
      double *q = realloc(*ser[i], cap * sizeof(double));
      if (!q) return xd_error_set(err, XD_ERR_NOMEM, "snapshot series");
      *ser[i] = q;
    }
    r->cap = cap;
  }
  double smin = INFINITY, smax = -INFINITY, kmin = INFINITY, kmax = -INFINITY,
         ssum = 0.0, ksum = 0.0;
  for (size_t i = r->i_a; i <= r->i_b; ++i) {
    smin = fmin(smin, s->settlement[i]), smax = fmax(smax, s->settlement[i]);
    kmin = fmin(kmin, s->stiffness[i]), kmax = fmax(kmax, s->stiffness[i]);
    ssum += s->settlement[i], ksum += s->stiffness[i];
  }
  const double nw = (double)(r->i_b - r->i_a + 1);
  size_t j = r->ns++;
  r->cyc[j] = s->cycle, r->passes[j] = (double)s->passes;
  r->smean[j] = ssum / nw, r->sspread[j] = smax - smin;
  r->kmean[j] = ksum / nw, r->kspread[j] = kmax - kmin;
  r->kmin[j] = kmin, r->kmax[j] = kmax;
  const size_t b = r->n * sizeof(double);
  memcpy(r->last.history, s->history, b);
  memcpy(r->last.q_last, s->support_load, b);
  memcpy(r->last.q_prev, s->q_prev, b);
  memcpy(r->s_last, s->settlement, b);
  memcpy(r->k_last, s->stiffness, b);
  memcpy(r->kappa_last, s->curvature, b);
  if (j == 0) memcpy(r->s_first, s->settlement, b), memcpy(r->k_first, s->stiffness, b);
  if (s->cycle == (double)N_FIRST)
    memcpy(r->s_mark, s->settlement, b), memcpy(r->k_mark, s->stiffness, b);
  r->last.cycle = s->cycle, r->last.N_prev = s->N_prev, r->last.dN = s->dN;
  r->last.passes = s->passes, r->last.rejected = s->rejected;
  r->last.jumps = s->jumps;
  return XD_OK;
}

/* Run the loop of p (from the record's last snapshot when restart); the
 * record must have been initialised for p's grid and window. */
static int run_loop(const xd_params *p, run_rec *r, int restart) {
  xd_beam *b = NULL;
  xd_geometry *g = NULL;
  xd_pass *pass = NULL;
  xd_error err;
  xd_error_clear(&err);
  double t0 = xdv_now();
  int rc = xd_beam_create_from_params(&p->track, &b, &err);
  if (rc == XD_OK) rc = xd_geometry_create(&p->geometry, "validation", &g, &err);
  if (rc == XD_OK) rc = xd_pass_create(xd_beam_num_nodes(b), &pass, &err);
  xd_longterm_sink sink = {on_snapshot, NULL, r, NULL, NULL, NULL};
  if (rc == XD_OK)
    rc = xd_longterm_run(p, b, g, pass, restart ? &r->last : NULL, &sink, NULL,
                         &err);
  if (rc != XD_OK) fprintf(stderr, "long-term loop failed (%d): %s\n", rc, err.msg);
  xd_pass_destroy(&pass);
  xd_geometry_destroy(&g);
  xd_beam_destroy(&b);
  r->wall += xdv_now() - t0;
  return rc;
}

/* Set up the record for p: grid and window from the library (the window is
 * the object under test only through the results). */
static int rec_for(const xd_params *p, run_rec *r) {
  xd_settlement *st = NULL;
  xd_error err;
  xd_error_clear(&err);
  if (xd_settlement_create_from_params(p, &st, &err) != XD_OK) {
    fprintf(stderr, "window: %s\n", err.msg);
    return -1;
  }
  size_t i_a, i_b;
  xd_settlement_window_nodes(st, &i_a, &i_b);
  size_t n = xd_settlement_num_nodes(st);
  xd_settlement_destroy(&st);
  return rec_init(r, n, i_a, i_b, p->track.dx, p->settlement.ballast_stiffness);
}

static void write_series(const char *dir, const char *tag, const run_rec *r) {
  char name[128];
  snprintf(name, sizeof name, "series_%s.csv", tag);
  FILE *f = xdv_open(dir, name);
  if (!f) return;
  fprintf(f, "cycle,passes,s_mean,s_spread,k_mean,k_spread,k_min,k_max\n");
  for (size_t j = 0; j < r->ns; ++j)
    fprintf(f, "%.0f,%.0f,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e\n", r->cyc[j],
            r->passes[j], r->smean[j], r->sspread[j], r->kmean[j],
            r->kspread[j], r->kmin[j], r->kmax[j]);
  fclose(f);
}

static void write_profile(const char *dir, const char *tag, const run_rec *r,
                          int with_mark) {
  char name[128];
  snprintf(name, sizeof name, "profile_%s.csv", tag);
  FILE *f = xdv_open(dir, name);
  if (!f) return;
  fprintf(f, "x,in_window,s_first,k_first,s_mark,k_mark,s_last,k_last,"
             "kappa_last\n");
  for (size_t i = 0; i < r->n; ++i)
    fprintf(f, "%.4f,%d,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e\n",
            (double)i * r->dx, i >= r->i_a && i <= r->i_b, r->s_first[i],
            r->k_first[i], with_mark ? r->s_mark[i] : NAN,
            with_mark ? r->k_mark[i] : NAN, r->s_last[i], r->k_last[i],
            r->kappa_last[i]);
  fclose(f);
}

/* ------------------------------------------------- part A: closed forms */

/* Maximum over s of the steady support load (k w + eta w_t)/(k w0) under a
 * constant force at speed v on a damped Winkler beam (anchor 2): with
 * s = beta (x - v t), w_t = -v beta w0 w'(s), so the ratio is
 * w(s) - (eta v beta / k) w'(s). */
static double moving_support_amplification(double k, double EI, double m,
                                           double eta, double v) {
  xdv_moving mv;
  double alpha = v / xdv_vcr(k, EI, m), bb = eta / (2.0 * sqrt(k * m));
  if (xdv_moving_init(alpha, bb, &mv) != 0) return NAN;
  const double c = eta * v * xdv_beta(k, EI) / k, h = 1e-5;
  double best = -INFINITY, sb = 0.0;
  for (double s = -3.0; s <= 3.0; s += 1e-3) {
    double q = xdv_moving_w(&mv, s) -
               c * (xdv_moving_w(&mv, s + h) - xdv_moving_w(&mv, s - h)) / (2.0 * h);
    if (q > best) best = q, sb = s;
  }
  for (double s = sb - 1e-3; s <= sb + 1e-3; s += 1e-6) {
    double q = xdv_moving_w(&mv, s) -
               c * (xdv_moving_w(&mv, s + h) - xdv_moving_w(&mv, s - h)) / (2.0 * h);
    best = fmax(best, q);
  }
  return best;
}

typedef struct {
  double s, s_plastic, k, beta, q0, amp, P_eff;
  int iterations;
} fixed_point;

/* W''(0) of the steady moving-load profile (normalised by w0, in s). */
static double moving_curvature0(double k, double EI, double m, double eta,
                                double v) {
  xdv_moving mv;
  if (xdv_moving_init(v / xdv_vcr(k, EI, m), eta / (2.0 * sqrt(k * m)), &mv))
    return NAN;
  const double h = 1e-3;
  return (xdv_moving_w(&mv, h) - 2.0 * xdv_moving_w(&mv, 0.0) +
          xdv_moving_w(&mv, -h)) / (h * h);
}

/* s = c_P1 q0(k(s)) (1 + (1 - exp(c_P2 N))/3), k = k_B0/(3 - s/s_T0);
 * q0 = amp(k) P_eff beta(k)/2 with amp = 1 (static, Hetenyi; moving = 0) or
 * the moving-load amplification (moving = 1, P_eff = P); moving = 2 adds
 * what the paper's node-snapped scheme does with the wheel mass (S5): m_U
 * rides on the contact node and feels its acceleration z_tt = v^2 z_xx
 * without the convective terms that cancel it for a contact point moving
 * along the bowl, so the beam gets F = P - m_U z_tt, z_tt = v^2 beta^3 F
 * W''(0)/(2k): P_eff = P/(1 + m_U v^2 beta^3 W''(0)/(2k)) (W'' ~ -2).
 * Plain iteration (the map's slope is about 0.04). */
static fixed_point solve_fixed_point(const xd_params *p, double N, int moving) {
  const xd_settlement_params *sp = &p->settlement;
  const double EI = p->track.bending_stiffness, P = p->vehicle.wheel_load;
  const double vp = (1.0 - exp(sp->viscoplastic_constant * N)) / 3.0;
  fixed_point f = {0};
  double s = 0.0;
  for (int it = 0; it < 200; ++it) {
    double k = sp->ballast_stiffness / (3.0 - s / sp->settlement_limit);
    double amp = moving ? moving_support_amplification(
                              k, EI, p->track.mass_per_length,
                              p->track.bed_viscosity, p->vehicle.speed)
                        : 1.0;
    double beta = xdv_beta(k, EI), Pe = P;
    if (moving == 2) {
      const double v = p->vehicle.speed;
      double W2 = moving_curvature0(k, EI, p->track.mass_per_length,
                                    p->track.bed_viscosity, v);
      Pe = P / (1.0 + p->vehicle.unsprung_mass * v * v * beta * beta * beta *
                          W2 / (2.0 * k));
    }
    double q0 = amp * Pe * beta / 2.0;
    double s_new = sp->plastic_constant * q0 * (1.0 + vp);
    f = (fixed_point){s_new, sp->plastic_constant * q0, k, beta, q0, amp, Pe,
                      it + 1};
    if (fabs(s_new - s) < 1e-15) break;
    s = s_new;
  }
  f.k = sp->ballast_stiffness / (3.0 - f.s / sp->settlement_limit);
  return f;
}

typedef struct {
  const char *tag, *what;
  double cycles;
  double s_rel, k_rel, s_mean, k_mean;
  fixed_point fs, fm, fn;
  double err_static, err_moving, err_nodal, err_k;
  long passes;
  double wall;
  int ok;
} partA;

static int run_partA(const char *dir, const char *tag, const char *what,
                     const char *const *extra, size_t n_extra, double cycles,
                     double tol_s, partA *a) {
  memset(a, 0, sizeof *a);
  a->tag = tag, a->what = what, a->cycles = cycles;
  const char *base[16];
  size_t n = 0;
  char cyc[64];
  snprintf(cyc, sizeof cyc, "longterm.cycles=%.0f", cycles);
  base[n++] = "geometry.dip_depth=0 mm";
  base[n++] = "geometry.wear_rate=0 mm";
  base[n++] = "longterm.cycle_jump=adaptive";
  base[n++] = "longterm.snapshots=25";
  base[n++] = cyc;
  for (size_t i = 0; i < n_extra && n < 16; ++i) base[n++] = extra[i];
  xd_params p;
  if (resolve(base, n, &p) != XD_OK) return -1;
  run_rec r;
  if (rec_for(&p, &r) != 0) return -1;
  int rc = run_loop(&p, &r, 0);
  if (rc == XD_OK && r.ns > 0) {
    size_t j = r.ns - 1;
    a->s_mean = r.smean[j], a->k_mean = r.kmean[j];
    a->s_rel = r.sspread[j] / r.smean[j];
    a->k_rel = r.kspread[j] / r.k_B0;
    for (size_t q = 0; q < r.ns; ++q) { /* the worst over the run */
      a->s_rel = fmax(a->s_rel, r.sspread[q] / r.smean[q]);
      a->k_rel = fmax(a->k_rel, r.kspread[q] / r.k_B0);
    }
    a->fs = solve_fixed_point(&p, r.cyc[j], 0);
    a->fm = solve_fixed_point(&p, r.cyc[j], 1);
    a->fn = solve_fixed_point(&p, r.cyc[j], 2);
    a->err_static = a->s_mean / a->fs.s - 1.0;
    a->err_moving = a->s_mean / a->fm.s - 1.0;
    a->err_nodal = a->s_mean / a->fn.s - 1.0;
    a->err_k = a->k_mean / a->fn.k - 1.0;
    a->passes = (long)r.passes[j];
    /* checked against what the scheme computes (moving load + nodal wheel
     * inertia, S5); the physical moving-load and the static values are
     * reported beside it */
    a->ok = xdv_nonfinite(r.s_last, r.n) == 0 && a->s_rel <= tol_s &&
            a->k_rel <= TOL_K && fabs(a->err_nodal) <= TOL_MOVING &&
            fabs(a->err_k) <= TOL_MOVING;
    write_series(dir, tag, &r);
    write_profile(dir, tag, &r, 0);
  }
  a->wall = r.wall;
  rec_free(&r);
  printf("  A %-10s %8.0f cycles: s spread/mean %.2e, k spread/k_B0 %.2e, "
         "s %.4f mm (nodal fp %.4f, moving fp %.4f, static fp %.4f), %ld "
         "passes, %.1f s %s\n",
         tag, cycles, a->s_rel, a->k_rel, 1e3 * a->s_mean, 1e3 * a->fn.s,
         1e3 * a->fm.s, 1e3 * a->fs.s, a->passes, a->wall, a->ok ? "ok" : "FAIL");
  fflush(stdout);
  return rc == XD_OK ? 0 : -1;
}

/* ------------------------------------------------ part B: the gain G(kap) */

/* F(z): the fitted -2c/z^2 of the triweight WLS parabola a + b u + c u^2 on
 * u in [-1, 1] to cos(z u); F(0) = 1. Gauss-Legendre would do as well; a
 * composite Simpson rule with 4000 panels is exact to ~1e-12 here. */
static double fit_transfer(double z) {
  const int n = 4000;
  double m0 = 0, m2 = 0, m4 = 0, r0 = 0, r2 = 0;
  for (int i = 0; i <= n; ++i) {
    double u = -1.0 + 2.0 * i / n, v = 1.0 - u * u, w = v * v * v;
    double c = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    double y = cos(z * u);
    m0 += c * w, m2 += c * w * u * u, m4 += c * w * u * u * u * u;
    r0 += c * w * y, r2 += c * w * u * u * y;
  }
  if (fabs(z) < 1e-4) return 1.0; /* the limit z -> 0 */
  double cc = (m0 * r2 - m2 * r0) / (m0 * m4 - m2 * m2);
  return -2.0 * cc / (z * z);
}

/* Ghat(kap) = int_0^inf e^{-2 beta u} (1 + sin 2 beta u) cos(kap u) du */
static double ghat(double kap, double beta) {
  const double A = 2.0 * beta, B = 2.0 * beta;
  return A / (A * A + kap * kap) +
         0.5 * ((B + kap) / (A * A + (B + kap) * (B + kap)) +
                (B - kap) / (A * A + (B - kap) * (B - kap)));
}

/* T(kap) = 1 - (3/4) Ghat(kap)/Ghat(0): support-load ripple per stiffness
 * ripple, quasi-static load on a Winkler beam. */
static double load_transfer(double kap, double beta) {
  return 1.0 - 0.75 * ghat(kap, beta) / ghat(0.0, beta);
}

typedef struct {
  double s0, kappa_0, s_T0, a, beta; /* a = 1 - s0/s_T0 */
} gain_ctx;

/* The lead's G: curvature term only. */
static double gain(const gain_ctx *g, double ell, double kap) {
  return g->s0 / g->kappa_0 * kap * kap * fit_transfer(kap * ell) *
         load_transfer(kap, g->beta);
}
/* With the homogeneous stiffening (37) as well: a deeper settlement stiffens
 * (d ln k/ds = 1/(s_T0 (2 + a))), which opposes the curvature term. */
static double gain_full(const gain_ctx *g, double ell, double kap) {
  return g->s0 *
         (kap * kap * fit_transfer(kap * ell) / g->kappa_0 -
          1.0 / (g->s_T0 * (2.0 + g->a))) *
         load_transfer(kap, g->beta);
}

static double max_gain(const gain_ctx *g, double ell, double *kap_max) {
  double best = -INFINITY, kb = 0.0;
  for (double kap = 0.01; kap <= 30.0; kap += 0.005) {
    double G = gain(g, ell, kap);
    if (G > best) best = G, kb = kap;
  }
  /* refine by golden section on [kb - h, kb + h] */
  double a = kb - 0.005, c = kb + 0.005;
  const double r = 0.5 * (sqrt(5.0) - 1.0);
  for (int it = 0; it < 50; ++it) {
    double x1 = c - r * (c - a), x2 = a + r * (c - a);
    if (gain(g, ell, x1) > gain(g, ell, x2)) c = x2;
    else a = x1;
  }
  *kap_max = 0.5 * (a + c);
  return gain(g, ell, *kap_max);
}

/* The reduced ratchet map on a periodic line of length Lp (M points): h is
 * the load history's deviation from the uniform fixed point, q = M[h] the
 * next pass's load deviation (each Fourier mode multiplied by -G_full(kap),
 * the mean by +s0 T(0)/(s_T0 (2 + a)), the homogeneous stiffening), and
 * h <- max(h, q). Seed: cos(kap_max x) on Lp = 8 wavelengths. Returns the amplification of
 * the spread max_n S_n / S_0 (log10) and the per-pass factor over the last
 * 50 of `iters` passes. The map is positively homogeneous of degree 1, so
 * h is rescaled when large. */
static void ratchet_map(const gain_ctx *g, double ell, double Lp, size_t M,
                        int iters, double *log10_amp, double *rho_late,
                        int *n_peak) {
  const size_t K = M / 2 + 1;
  double *h = calloc(M, sizeof *h), *q = calloc(M, sizeof *q);
  double *mult = calloc(K, sizeof *mult), *cs = calloc(M, sizeof *cs),
         *sn = calloc(M, sizeof *sn), *re = calloc(K, sizeof *re),
         *im = calloc(K, sizeof *im), *logS = calloc((size_t)iters + 1, sizeof *logS);
  if (!h || !q || !mult || !cs || !sn || !re || !im || !logS) {
    *log10_amp = *rho_late = NAN;
    goto out;
  }
  for (size_t i = 0; i < M; ++i) {
    cs[i] = cos(2.0 * M_PI * (double)i / (double)M);
    sn[i] = sin(2.0 * M_PI * (double)i / (double)M);
    h[i] = cos(16.0 * M_PI * (double)i / (double)M);
  }
  mult[0] = g->s0 * load_transfer(0.0, g->beta) / (g->s_T0 * (2.0 + g->a));
  for (size_t j = 1; j < K; ++j)
    mult[j] = -gain_full(g, ell, 2.0 * M_PI * (double)j / Lp);
  double lscale = 0.0; /* log10 of the accumulated rescaling */
  for (int n = 0; n <= iters; ++n) {
    double mn = INFINITY, mx = -INFINITY;
    for (size_t i = 0; i < M; ++i) mn = fmin(mn, h[i]), mx = fmax(mx, h[i]);
    logS[n] = log10(mx - mn) + lscale;
    if (n == iters) break;
    if (mx - mn > 1e50) {
      for (size_t i = 0; i < M; ++i) h[i] *= 1e-50;
      lscale += 50.0;
    }
    for (size_t j = 0; j < K; ++j) { /* real DFT */
      double a = 0.0, b = 0.0;
      for (size_t i = 0; i < M; ++i) {
        size_t t = (j * i) % M;
        a += h[i] * cs[t], b -= h[i] * sn[t];
      }
      re[j] = a * mult[j], im[j] = b * mult[j];
    }
    for (size_t i = 0; i < M; ++i) { /* inverse */
      double v = re[0];
      for (size_t j = 1; j < K; ++j) {
        size_t t = (j * i) % M;
        double w = (2 * j == M) ? 1.0 : 2.0;
        v += w * (re[j] * cs[t] - im[j] * sn[t]);
      }
      q[i] = v / (double)M;
    }
    for (size_t i = 0; i < M; ++i) h[i] = fmax(h[i], q[i]);
  }
  double best = logS[0];
  *n_peak = 0;
  for (int n = 1; n <= iters; ++n)
    if (logS[n] > best + 1e-9) best = logS[n], *n_peak = n;
  *log10_amp = best - logS[0];
  *rho_late = pow(10.0, (logS[iters] - logS[iters - 50]) / 50.0);
out:
  free(h), free(q), free(mult), free(cs), free(sn), free(re), free(im),
      free(logS);
}

typedef struct {
  const char *preset;
  double ell, Gmax, lambda, Gfull;
  double map_log10_amp, map_rho;
  int map_npeak;
  const char *pred, *map_pred;
  double S1, S30, S_end, S_max, growth5, k_min_end, k_max_end;
  double cycles_end;
  long passes;
  const char *meas;
  int checked, agree, map_agree;
  double wall;
} partB;

static const char *measured_verdict(double amp) {
  return amp >= 3.0 ? "unstable" : amp < 1.5 ? "stable" : "weak growth";
}

static int run_partB(const char *dir, const char *preset, int literal,
                     double ell, const gain_ctx *g, partB *b) {
  memset(b, 0, sizeof *b);
  b->preset = preset, b->ell = ell;
  double kap = 0.0;
  b->Gmax = max_gain(g, ell, &kap);
  b->lambda = 2.0 * M_PI / kap;
  b->Gfull = gain_full(g, ell, kap);
  b->pred = b->Gmax < 3.0 ? "stable" : "unstable";
  b->checked = b->Gmax < G_LO || b->Gmax > G_HI;
  ratchet_map(g, ell, 8.0 * b->lambda, 512, 200, &b->map_log10_amp, &b->map_rho,
              &b->map_npeak);
  double amp_map = pow(10.0, b->map_log10_amp);
  b->map_pred = b->map_rho > 1.01 ? "unstable" : measured_verdict(amp_map);
  char sell[64], tag[64];
  snprintf(sell, sizeof sell, "settlement.curvature_length=%.6g m", ell);
  snprintf(tag, sizeof tag, "%s_ell%.1f", preset, ell);
  const char *sets[16];
  size_t n = 0;
  sets[n++] = "geometry.dip_depth=0 mm";
  sets[n++] = "geometry.wear_rate=0 mm";
  sets[n++] = "track.length=40 m";
  sets[n++] = "vehicle.x_start=3 m";
  sets[n++] = "vehicle.x_end=37 m";
  sets[n++] = sell;
  if (literal) {
    sets[n++] = "settlement.ballast_stiffness=0.012 kN/mm^2";
    sets[n++] = "track.bed_stiffness=0.004 kN/mm^2";
  }
  const size_t n_base = n;
  static char snaps[XD_NAME_MAX];
  snaps[0] = '\0';
  for (int c = 1; c <= N_FIRST; ++c) {
    size_t l = strlen(snaps);
    snprintf(snaps + l, sizeof snaps - l, c > 1 ? ",%d" : "%d", c);
  }
  char snapset[XD_NAME_MAX + 64], cyc1[64];
  snprintf(snapset, sizeof snapset, "longterm.snapshot_cycles=%s", snaps);
  snprintf(cyc1, sizeof cyc1, "longterm.cycles=%d", N_FIRST);
  sets[n++] = "longterm.cycle_jump=off";
  sets[n++] = "longterm.snapshots=1";
  sets[n++] = snapset;
  sets[n++] = cyc1;
  xd_params p1, p2;
  if (resolve(sets, n, &p1) != XD_OK) return -1;
  n = n_base;
  sets[n++] = "longterm.cycle_jump=adaptive";
  sets[n++] = "longterm.snapshots=30";
  sets[n++] = "longterm.cycles=1e4";
  if (resolve(sets, n, &p2) != XD_OK) return -1;
  run_rec r;
  if (rec_for(&p1, &r) != 0) return -1;
  int rc = run_loop(&p1, &r, 0);
  if (rc == XD_OK) rc = run_loop(&p2, &r, 1);
  if (rc == XD_OK && r.ns > N_FIRST) {
    size_t j = r.ns - 1;
    b->S1 = r.sspread[0], b->S30 = r.sspread[N_FIRST - 1];
    b->S_end = r.sspread[j], b->cycles_end = r.cyc[j];
    b->passes = (long)r.passes[j];
    b->S_max = 0.0;
    for (size_t q = 0; q < r.ns; ++q) b->S_max = fmax(b->S_max, r.sspread[q]);
    b->growth5 = pow(r.sspread[4] / r.sspread[0], 0.25);
    b->k_min_end = r.kmin[j], b->k_max_end = r.kmax[j];
    b->meas = measured_verdict(b->S_max / b->S1);
    b->agree = strcmp(b->meas, b->pred) == 0;
    b->map_agree = strcmp(b->meas, b->map_pred) == 0;
    write_series(dir, tag, &r);
    write_profile(dir, tag, &r, 1);
  } else {
    b->meas = "run failed";
  }
  b->wall = r.wall;
  rec_free(&r);
  printf("  B %-22s max G %6.2f (lambda %.2f m, with (37) %.2f), map: amp "
         "10^%.1f rho %.2f -> %s; measured S1 %.2e S_max %.2e S_end %.2e m, "
         "growth5 %.2f -> %s; %ld passes %.1f s\n",
         tag, b->Gmax, b->lambda, b->Gfull, b->map_log10_amp, b->map_rho,
         b->map_pred, b->S1, b->S_max, b->S_end, b->growth5, b->meas,
         b->passes, b->wall);
  fflush(stdout);
  return rc == XD_OK ? 0 : -1;
}

/* self-checks of the closed forms of part B */
static int gain_self_checks(FILE *rep, double beta) {
  double T0 = load_transfer(0.0, beta), Tinf = load_transfer(1e6, beta);
  double F0 = fit_transfer(1e-3);
  /* Ghat against a direct quadrature at kap = beta */
  double sum = 0.0, hq = 1e-4 / beta;
  for (int i = 0; i <= 400000; ++i) {
    double u = i * hq, w = (i == 0 || i == 400000) ? 0.5 : 1.0;
    sum += w * exp(-2.0 * beta * u) * (1.0 + sin(2.0 * beta * u)) * cos(beta * u);
  }
  double e_gh = fabs(sum * hq / ghat(beta, beta) - 1.0);
  /* F of a parabola-exact fit: for small z, cos(zu) ~ 1 - z^2u^2/2 +
   * z^4 u^4/24: F = 1 - z^2 (m0 m6 - m2 m4)/(12 (m0 m4 - m2^2)) + ...;
   * the triweight moments give 0.0385 (docs/settlement.md) */
  double z = 0.05, bias = (1.0 - fit_transfer(z)) / (z * z);
  int ok = fabs(T0 - 0.25) < 1e-12 && fabs(Tinf - 1.0) < 1e-5 &&
           fabs(F0 - 1.0) < 1e-6 && e_gh < 1e-6 && fabs(bias - 0.0385) < 5e-4;
  fprintf(rep,
          "Self-checks of the part-B closed forms: T(0) = %.12f (1/4: q0 ~ "
          "k^(1/4), the Hetenyi P beta/2), T(1e6 1/m) = %.8f (1), F(1e-3) = "
          "%.8f (1), Ghat(beta) against a direct quadrature %.1e, small-z bias "
          "(1 - F)/z^2 = %.5f (0.0385, the triweight moment ratio of "
          "docs/settlement.md). %s\n\n",
          T0, Tinf, F0, e_gh, bias, ok ? "**pass**" : "**FAIL**");
  printf("self-checks: T0 %.6f Tinf %.6f F0 %.6f ghat %.1e bias %.5f %s\n", T0,
         Tinf, F0, e_gh, bias, ok ? "ok" : "FAIL");
  return !ok;
}

static void write_gain_curves(const char *dir, const char *preset,
                              const gain_ctx *g, const double *ells,
                              size_t n_ell, FILE *f) {
  (void)dir;
  for (size_t e = 0; e < n_ell; ++e)
    for (double lam = 0.3; lam <= 12.0 + 1e-9; lam *= 1.02) {
      double kap = 2.0 * M_PI / lam;
      fprintf(f, "%s,%.3f,%.5f,%.6e,%.6e\n", preset, ells[e], lam,
              gain(g, ells[e], kap), gain_full(g, ells[e], kap));
    }
}

/* ------------------------------------------------------------------ main */

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : XD_VALIDATION_DIR;
  if (xdv_mkdir_p(dir) != 0) return 2;
  double t0 = xdv_now();
  FILE *rep = xdv_open(dir, "report.md");
  if (!rep) return 2;
  int fail = 0;
  fprintf(rep,
          "# Validation: the long-term loop on a straight track\n\n"
          "Model-notes K8 (a straight track without geometry error keeps a "
          "uniform settlement and stiffness over the evaluated window) and "
          "the stability of the coupled map settlement -> curvature -> k_T -> "
          "support load -> settlement (docs/longterm.md, open work). All runs: "
          "`cases/validation-longterm-short.ini` with `geometry.dip_depth=0 "
          "mm`, `geometry.wear_rate=0 mm` (paper-consistent track, 100 km/h, "
          "newmark-paper, dx = 50 mm), driven through `xd_longterm_run` with a "
          "snapshot sink; closed forms in validation/longterm_straight.c.\n\n"
          "Produced by `build/validation/validate_longterm_straight` (ctest -R "
          "validation_longterm_straight).\n\n");

  /* ---- part A */
  fprintf(rep, "## A. K8: uniform settlement and stiffness\n\n");
  const char *long40[] = {"track.length=40 m", "vehicle.x_start=3 m",
                          "vehicle.x_end=37 m"};
  partA A[3];
  int okA = 1;
  okA &= run_partA(dir, "A_short", "24 m (short case)", NULL, 0, 1e4,
                   TOL_S_SHORT, &A[0]) == 0 && A[0].ok;
  okA &= run_partA(dir, "A_40m_1e4", "40 m", long40, 3, 1e4, TOL_S_LONG,
                   &A[1]) == 0 && A[1].ok;
  okA &= run_partA(dir, "A_40m_2e6", "40 m", long40, 3, 2e6, TOL_S_LONG,
                   &A[2]) == 0 && A[2].ok;
  fail |= !okA;
  fprintf(rep,
          "Fixed point (solved in the validation code): s = c_P1 q0 (1 + (1 - "
          "exp(c_P2 N))/3), k_T = k_B0/(3 - s/s_T0) (eq. (43), (49) with "
          "kappa = 0), q0 = A P_eff beta/2, beta = (k_T/(4 EI))^(1/4). "
          "*static*: A = 1, P_eff = P (Hetenyi). *moving*: A = max over the "
          "steady moving-load solution (anchor 2, xdv_moving_*) of the support "
          "load (k w + eta w_t)/(k w0) = W(s) - (eta v beta/k) W'(s), P_eff = "
          "P; at 100 km/h alpha = v/v_cr = %.3f, b = %.2f, A = %.4f (the "
          "viscous term, about (eta v beta/k)^2 = %.3f, is most of it). This "
          "is the physical value (a contact point moving along the steady bowl "
          "has zero acceleration). *nodal*: what the paper's scheme computes "
          "(newmark-paper, S5): the wheel mass sits on the contact node and "
          "feels that node's acceleration z_tt = v^2 z_xx only (the convective "
          "terms 2 v z_xt + v^2 z_xx of S4 are dropped), so the beam carries "
          "F = P - m_U z_tt, P_eff = P/(1 + m_U v^2 beta^3 W''(0)/(2k)) = "
          "%.4f P (W''(0) = -2 statically). Checked: against *nodal*, %.1f %% "
          "(the FD error (beta dx)^2/4 is 3e-4; the one-pass support load is "
          "the same at dx = 50, 25, 12.5 mm: 33.47 kN/m, and 32.64 kN/m, the "
          "*moving* value, with m_U = 1 kg). Settlement (max - min)/mean over "
          "the window, the worst snapshot of the run: %.0f %% on the 40 m "
          "beam, %.1f %% on the 24 m beam (its window edge is 3.6 m from the "
          "simply supported beam end, and the first pass's envelope there is "
          "already 1.8 %% high, measured with one pass, against 0.2 %% with "
          "5 m to the end: the beam end, not the loop; the spread does not "
          "grow over the run); k_T (max - min)/k_B0 %.0f %%.\n\n",
          27.7778 / xdv_vcr(A[1].fm.k, 2.44e7, 480.0),
          1.67e5 / (2.0 * sqrt(A[1].fm.k * 480.0)), A[1].fm.amp,
          pow(1.67e5 * 27.7778 * A[1].fm.beta / A[1].fm.k, 2.0),
          A[1].fn.P_eff / 1e5, 100 * TOL_MOVING, 100 * TOL_S_LONG,
          100 * TOL_S_SHORT, 100 * TOL_K);
  fprintf(rep,
          "| case | cycles | passes | s spread/mean (worst) | k_T spread/k_B0 "
          "(worst) | s mean (mm) | s nodal fp (mm) | err | s moving fp (mm) | "
          "err | s static fp (mm) | err | k_T mean (kN/mm^2) | k_T nodal fp | "
          "err | wall (s) | |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int i = 0; i < 3; ++i)
    fprintf(rep,
            "| %s | %.0e | %ld | %.2e | %.2e | %.4f | %.4f | %+.1e | %.4f | "
            "%+.1e | %.4f | %+.1e | %.6f | %.6f | %+.1e | %.1f | %s |\n",
            A[i].what, A[i].cycles, A[i].passes, A[i].s_rel, A[i].k_rel,
            1e3 * A[i].s_mean, 1e3 * A[i].fn.s, A[i].err_nodal,
            1e3 * A[i].fm.s, A[i].err_moving, 1e3 * A[i].fs.s,
            A[i].err_static, 1e-9 * A[i].k_mean, 1e-9 * A[i].fn.k,
            A[i].err_k, A[i].wall, A[i].ok ? "pass" : "**FAIL**");
  fprintf(rep, "\n![K8 profiles](partA_profiles.png)\n\n");

  /* ---- part B */
  fprintf(rep, "## B. Loop stability\n\n");
  xd_params pc, pl;
  {
    const char *s1[] = {"geometry.dip_depth=0 mm"};
    const char *s2[] = {"geometry.dip_depth=0 mm",
                        "settlement.ballast_stiffness=0.012 kN/mm^2",
                        "track.bed_stiffness=0.004 kN/mm^2"};
    if (resolve(s1, 1, &pc) != XD_OK || resolve(s2, 3, &pl) != XD_OK) return 2;
  }
  fixed_point fc = solve_fixed_point(&pc, 1.0, 2), fl = solve_fixed_point(&pl, 1.0, 2);
  gain_ctx gc = {fc.s_plastic, pc.settlement.curvature_limit,
                 pc.settlement.settlement_limit,
                 1.0 - fc.s_plastic / pc.settlement.settlement_limit, fc.beta};
  gain_ctx gl = {fl.s_plastic, pl.settlement.curvature_limit,
                 pl.settlement.settlement_limit,
                 1.0 - fl.s_plastic / pl.settlement.settlement_limit, fl.beta};
  fail |= gain_self_checks(rep, fc.beta);
  const double ells_c[] = {0.6, 1.5, 2.0, 2.5, 3.0, 4.0};
  const double ells_l[] = {1.0, 1.5, 3.0, 4.0};
  FILE *fg = xdv_open(dir, "gain_curves.csv");
  if (fg) {
    fprintf(fg, "preset,ell,lambda,G,G_with_37\n");
    write_gain_curves(dir, "consistent", &gc, ells_c, 6, fg);
    write_gain_curves(dir, "literal", &gl, ells_l, 4, fg);
    fclose(fg);
  }
  partB B[10];
  size_t nb = 0;
  for (size_t e = 0; e < 6; ++e, ++nb)
    if (run_partB(dir, "consistent", 0, ells_c[e], &gc, &B[nb]) != 0) fail = 1;
  for (size_t e = 0; e < 4; ++e, ++nb)
    if (run_partB(dir, "literal", 1, ells_l[e], &gl, &B[nb]) != 0) fail = 1;
  int okB = 1, okMap = 1;
  for (size_t i = 0; i < nb; ++i) {
    if (B[i].checked && !B[i].agree) okB = 0;
    if (!B[i].map_agree) okMap = 0;
  }
  fail |= !okB;
  FILE *ft = xdv_open(dir, "table_B.csv");
  if (ft) {
    fprintf(ft, "preset,ell,Gmax,lambda,Gfull,pred,map_log10_amp,map_rho,"
                "map_pred,S1,S30,S_max,S_end,growth5,k_min_end,k_max_end,"
                "measured,passes,wall\n");
    for (size_t i = 0; i < nb; ++i)
      fprintf(ft, "%s,%.2f,%.4f,%.4f,%.4f,%s,%.3f,%.4f,%s,%.6e,%.6e,%.6e,%.6e,"
                  "%.4f,%.6e,%.6e,%s,%ld,%.2f\n",
              B[i].preset, B[i].ell, B[i].Gmax, B[i].lambda, B[i].Gfull,
              B[i].pred, B[i].map_log10_amp, B[i].map_rho, B[i].map_pred,
              B[i].S1, B[i].S30, B[i].S_max, B[i].S_end, B[i].growth5,
              B[i].k_min_end, B[i].k_max_end, B[i].meas, B[i].passes,
              B[i].wall);
    fclose(ft);
  }
  fprintf(rep,
          "s0 for the gain: the plastic part c_P1 q0 of the nodal fixed "
          "point after one pass: %.3f mm (consistent, beta = %.4f 1/m), %.3f "
          "mm (literal, beta = %.4f 1/m). Runs: 40 m beam, x_start 3 m, x_end "
          "37 m, %d plain passes (`cycle_jump=off`, a snapshot each), then "
          "adaptive jumps to 1e4 cycles (restart from the last snapshot). "
          "S_n = max - min of the settlement over the window after cycle n. "
          "Measured verdict from the amplification S_max/S_1 over the whole "
          "run: >= 3 unstable, < 1.5 stable, else weak growth. Prediction "
          "(lead's rule): max G < 3 stable, > 3 unstable; checked where max "
          "G is outside [%.0f, %.0f]. growth5 = (S_5/S_1)^(1/4). 'G with (37)' "
          "adds the homogeneous stiffening term at the same wavenumber. The "
          "reduced ratchet map is described below.\n\n",
          1e3 * gc.s0, gc.beta, 1e3 * gl.s0, gl.beta, N_FIRST, G_LO, G_HI);
  fprintf(rep,
          "| preset | ell (m) | max G | lambda (m) | G with (37) | prediction "
          "| ratchet map: amplification, rho | map prediction | S_1 (um) | "
          "S_30 (um) | S_max (um) | S at 1e4 (um) | growth5 | k_T min..max "
          "at 1e4 (kN/mm^2) | measured | checked | passes | wall (s) |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < nb; ++i)
    fprintf(rep,
            "| %s | %.1f | %.2f | %.2f | %.2f | %s | 10^%.1f, %.2f | %s | %.2f "
            "| %.2f | %.1f | %.1f | %.2f | %.4f..%.4f | %s | %s | %ld | %.1f |\n",
            B[i].preset, B[i].ell, B[i].Gmax, B[i].lambda, B[i].Gfull,
            B[i].pred, B[i].map_log10_amp, B[i].map_rho, B[i].map_pred,
            1e6 * B[i].S1, 1e6 * B[i].S30, 1e6 * B[i].S_max, 1e6 * B[i].S_end,
            B[i].growth5, 1e-9 * B[i].k_min_end, 1e-9 * B[i].k_max_end,
            B[i].meas,
            B[i].checked ? (B[i].agree ? "agrees" : "**DISAGREES**")
                         : "marginal",
            B[i].passes, B[i].wall);
  fprintf(rep, "\nPrediction check (lead's rule, outside the marginal band): "
               "%s. Reduced ratchet map against the measured verdict, every "
               "ell: %s (reported, not a pass/fail criterion).\n\n",
          okB ? "**pass**" : "**FAIL**", okMap ? "agrees" : "disagrees somewhere");
  fprintf(rep,
          "**The ratchet, derived.** Let h = H - H* be the load history's "
          "deviation from the uniform fixed point and the next pass's load "
          "deviation q = M[h] (mode kap multiplied by -G(kap); the mean by the "
          "small homogeneous stiffening +s0 T(0)/(s_T0 (2 + a)) = %.3f, so the "
          "mean load stays at the fixed point while the ratchet raises the "
          "mean of H). With h = a cos(kap x): h' = max(h, -G h) = a cos on "
          "cos > 0 and G a |cos| on cos < 0 = a [(1 - G)/2 cos + (1 + G)/2 "
          "|cos|]. Its fundamental is (1 - G)/2 a: the lead's multiplier "
          "|1 - G|/2 and threshold G = 3 are right for the *first* pass. But "
          "the |cos| part raises the mean of H by (1 + G)/pi a, which the load "
          "(pinned at the fixed point) must then overcome: iterating h <- "
          "max(h, M[h]) with the fundamental alone, the spread freezes after "
          "one to three passes for any G (G = 5: 2 -> 5 -> 10 -> 12.5, then "
          "constant). Sustained growth needs the harmonics 2 kap, 3 kap, ... "
          "to be unstable as well. The column *ratchet map* iterates h <- "
          "max(h, M[h]) with the full multiplier -G(kap) (with (37)) on a "
          "periodic line of 8 wavelengths of the max-G wavenumber, seeded with "
          "that cosine, 200 passes: amplification of the spread (max over the "
          "passes / initial) and the per-pass factor rho over the last 50 "
          "(rho > 1.01: unstable; else the amplification classified like the "
          "measurement). So: max G < 3 is sufficient for stability, max G > 3 "
          "gives at least a transient growth, and the growth is unbounded (in "
          "the linear model; the clamps of K5 bound it at void/cap) only when "
          "G stays large over the harmonics (here ell <= 1.5 m).\n\n",
          gc.s0 * load_transfer(0.0, gc.beta) / (gc.s_T0 * (2.0 + gc.a)));
  fprintf(rep, "![gain curves](gain_curves.png)\n\n"
               "![spread per pass](spread.png)\n\n"
               "![profiles](partB_profiles.png)\n\n");
  double wall = xdv_now() - t0;
  fprintf(rep, "Total wall time %.0f s. Result: %s\n", wall,
          fail ? "**FAIL**" : "**all checks pass**");
  fclose(rep);
  xdv_plot(XD_SOURCE_DIR, "longterm_straight", dir);
  printf("longterm_straight: %s (%.0f s), report %s/report.md\n",
         fail ? "FAIL" : "pass", wall, dir);
  return fail ? 1 : 0;
}
