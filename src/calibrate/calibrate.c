/* crossdyn calibrate: the least-squares fit of case keys to a measured
 * campaign (calibrate.h, docs/calibration.md). */
#include <cminpack.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "calibrate/calib_impl.h"
#include "calibrate/calibrate_impl.h"
#include "io/case_impl.h"

int xd_calib_key(const char *name, const xd_params *p, double *value,
                 const char **units, double *lo, double *hi, xd_error *err) {
  char sec[64];
  const char *dot = strchr(name, '.');
  if (!dot || (size_t)(dot - name) >= sizeof sec)
    return xd_error_set(err, XD_ERR_INPUT,
                        "--fit %s: expected section.key", name);
  snprintf(sec, sizeof sec, "%.*s", (int)(dot - name), name);
  /* the numerics and the lifecycle's schedule (which calibrate sets itself)
   * are no model parameters */
  if (strcmp(sec, "longterm") == 0 || strcmp(sec, "solver") == 0 ||
      strcmp(sec, "output") == 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "--fit %s: [%s] keys are the numerics or the "
                        "lifecycle's schedule, not model parameters; fit "
                        "keys of [track], [vehicle], [geometry] or "
                        "[settlement]",
                        name, sec);
  const xd_key *k = xd_case_find_key(sec, dot + 1);
  if (!k)
    return xd_error_set(err, XD_ERR_INPUT, "--fit %s: [%s] has no key '%s'",
                        name, sec, dot + 1);
  if (k->kind != XD_KIND_QUANTITY && k->kind != XD_KIND_REAL &&
      k->kind != XD_KIND_COUNT)
    return xd_error_set(err, XD_ERR_INPUT,
                        "--fit %s: [%s] %s is not a real number; only numeric "
                        "keys can be fitted", name, sec, dot + 1);
  *value = *(const double *)(const void *)((const char *)p + k->offset);
  *units = k->unit ? k->unit : "";
  *lo = -INFINITY, *hi = INFINITY;
  if (k->range == XD_RANGE_POSITIVE || k->range == XD_RANGE_NONNEG) *lo = 0.0;
  if (k->range == XD_RANGE_AT_LEAST) *lo = k->lo;
  if (k->range == XD_RANGE_CLOSED) *lo = k->lo, *hi = k->hi;
  return XD_OK;
}

int xd_calib_add_fixed(char ***list, size_t *n, const char *s, xd_error *err) {
  char **f = realloc(*list, (*n + 1) * sizeof *f);
  if (!f) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  *list = f;
  if (!(f[*n] = malloc(strlen(s) + 1)))
    return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  strcpy(f[(*n)++], s);
  return XD_OK;
}

int xd_calib_has_set(const char *const *sets, size_t n, const char *key) {
  size_t len = strlen(key);
  for (size_t i = 0; i < n; ++i)
    if (strncmp(sets[i], key, len) == 0 && sets[i][len] == '=') return 1;
  return 0;
}

int xd_calib_run_sweep(const xd_sweep *sw, const char *dir,
                       xd_sweep_runner run, void *ctx, xd_calib_sweep_fn fn,
                       void (*barrier)(void),
                       const volatile sig_atomic_t *stop,
                       xd_sweep_result *res, xd_error *err) {
  xd_sweep_options so = {dir, run, ctx, "calibrate", NULL, stop};
  int rc = (fn ? fn : xd_sweep_run)(sw, &so, res, err);
  if (barrier) barrier();
  size_t n = xd_sweep_num_cases(sw);
  for (size_t i = 0; rc == XD_OK && i < n; ++i) {
    if (res[i].status == XD_SWEEP_DONE) continue;
    xd_sweep_result r;
    memset(&r, 0, sizeof r); /* another rank's case: its status file */
    rc = xd_sweep_read_status(sw, dir, i, &r, err);
    if (rc == XD_OK && r.status != XD_SWEEP_DONE)
      rc = xd_error_set(err, r.code ? r.code : XD_ERR_SOLVER,
                        "%s/case-%04zu.h5 (%s): %s", dir, i,
                        xd_sweep_override(sw, i, 0),
                        r.message[0] ? r.message : "not run");
    if (rc == XD_OK) {
      free(res[i].snapshot_cycle), free(res[i].snapshot_nose_settlement);
      res[i] = r;
    } else {
      free(r.snapshot_cycle), free(r.snapshot_nose_settlement);
    }
  }
  return rc;
}

/* ---- the residual ---- */

/* The model side through the measured chain: a trajectory per campaign
 * from the run's snapshots, a campaign of them on the measured parameters. */
static int chain_campaign(xd_calibration *c, const char *life,
                          xd_campaign **sim, xd_error *err) {
  size_t n = c->camp->n_camp;
  char **paths = calloc(n, sizeof *paths);
  int rc = paths ? XD_OK : xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  for (size_t k = 0; rc == XD_OK && k < n; ++k) {
    size_t len = strlen(life) + 32;
    if (!(paths[k] = malloc(len))) {
      rc = xd_error_set(err, XD_ERR_NOMEM, "out of memory");
      break;
    }
    /* every MPI rank computes the residual from the shared run files:
     * the chain's own files are the process's (no two writers) */
    snprintf(paths[k], len, "%s.traj%zu.p%ld.h5", life, k, (long)getpid());
    rc = c->o.chain(c->o.chain_ctx, life, c->camp->tonnage[k] / c->axle_load,
                    &c->camp->in[0].band, paths[k], err);
  }
  if (rc == XD_OK)
    rc = xd_campaign_build((const char *const *)paths, n, &c->camp->p, sim,
                           err);
  for (size_t k = 0; paths && k < n; ++k) { /* intermediate: removed */
    if (paths[k]) {
      char xmf[XD_PATH_MAX + 64];
      snprintf(xmf, sizeof xmf, "%s.xmf", paths[k]);
      remove(paths[k]);
      remove(xmf);
    }
    free(paths[k]);
  }
  free(paths);
  return rc;
}

/* Simulated (or chained) minus measured, per campaign after the first,
 * whitened for the first campaign they share (xd_calib_whiten). */
static void residual_fill(const xd_calibration *c, const double *nose,
                          const double *growth, double *f) {
  const xd_campaign *m = c->camp;
  size_t r = 0;
  for (size_t k = 1; k < m->n_camp; ++k) {
    if (c->o.residual == XD_CALIB_NOSE) {
      f[r++] = nose[k] - m->nose_depth[k];
      continue;
    }
    for (size_t j = 0; j < m->n_x; ++j)
      if (m->x_rel[j] >= c->o.window_start && m->x_rel[j] <= c->o.window_end)
        f[r++] = growth[k * m->n_x + j] - m->growth[k * m->n_x + j];
  }
  if (m->n_camp > 1) xd_calib_whiten(f, m->n_camp - 1, r / (m->n_camp - 1));
}

static double rms_diff(const double *a, const double *b, size_t n) {
  double s = 0.0;
  for (size_t j = 0; j < n; ++j) s += (a[j] - b[j]) * (a[j] - b[j]);
  return n ? sqrt(s / (double)n) : 0.0;
}

/* The residual of one lifecycle file; its nose depths and RMS kept. */
static int residual_of(xd_calibration *c, const char *life, double *f,
                       xd_error *err) {
  xd_campaign *m = c->camp;
  size_t nc = m->n_camp, nx = m->n_x;
  if (!c->o.chain) {
    XD_TRY(xd_campaign_compare(m, life, err));
    residual_fill(c, m->sim->nose_depth, m->sim->growth, f);
    memcpy(c->nose_last, m->sim->nose_depth, nc * sizeof *f);
    memcpy(c->rms_last, m->sim->rms, nc * sizeof *f);
    return XD_OK;
  }
  xd_campaign *sim = NULL;
  XD_TRY(chain_campaign(c, life, &sim, err));
  int rc = XD_OK;
  if (sim->n_x != nx && c->o.residual == XD_CALIB_WINDOW)
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: the chained campaign has %zu nodes, the measured "
                      "%zu: calibrate.residual=window needs the same grid",
                      life, sim->n_x, nx);
  if (rc == XD_OK) {
    residual_fill(c, sim->nose_depth, sim->growth, f);
    memcpy(c->nose_last, sim->nose_depth, nc * sizeof *f);
    for (size_t k = 0; k < nc; ++k)
      c->rms_last[k] = sim->n_x == nx
          ? rms_diff(sim->growth + k * nx, m->growth + k * nx, nx) : NAN;
  }
  xd_campaign_destroy(&sim);
  return rc;
}

static int override_text(const xd_calibration *c, size_t j, double theta,
                         char *buf, size_t n) {
  return snprintf(buf, n, "%s=%.17g%s%s", c->o.fit[j], theta,
                  c->units[j][0] ? " " : "", c->units[j]);
}

static void theta_of(const xd_calibration *c, const double *u, double *t) {
  for (size_t j = 0; j < c->n; ++j) t[j] = xd_calib_to_theta(&c->map[j], u[j]);
}

/* Residuals F (npts x m) at the points U (npts x n): one sweep. */
int xd_calib_evaluate(xd_calibration *c, const double *U, size_t npts,
                      const char *tag, double *F, xd_error *err) {
  xd_sweep *sw = NULL;
  XD_TRY(xd_sweep_create(c->o.case_path, (const char *const *)c->fixed,
                         c->n_fixed, &sw, err));
  char ov[XD_CALIB_MAX_PARAMS][256];
  const char *ovp[XD_CALIB_MAX_PARAMS];
  int rc = XD_OK;
  for (size_t i = 0; rc == XD_OK && i < npts; ++i) {
    double t[XD_CALIB_MAX_PARAMS];
    theta_of(c, U + i * c->n, t);
    for (size_t j = 0; j < c->n; ++j)
      override_text(c, j, t[j], ov[j], sizeof ov[j]), ovp[j] = ov[j];
    rc = xd_sweep_add_case(sw, ovp, c->n, NULL, err);
  }
  char dir[XD_PATH_MAX];
  snprintf(dir, sizeof dir, "%s/%s-%03d", c->o.work_dir, tag, c->n_sweeps++);
  xd_sweep_result *res = rc == XD_OK ? xd_sweep_results_create(npts, err) : NULL;
  if (rc == XD_OK && !res) rc = XD_ERR_NOMEM;
  if (rc == XD_OK)
    rc = xd_calib_run_sweep(sw, dir, c->o.run, c->o.run_ctx, c->o.sweep,
                            c->o.barrier, c->o.stop, res, err);
  c->n_runs += rc == XD_OK ? npts : 0;
  for (size_t i = 0; rc == XD_OK && i < npts; ++i) {
    char path[XD_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/case-%04zu.h5", dir, i);
    rc = residual_of(c, path, F + i * c->m, err);
  }
  xd_sweep_results_free(&res, npts);
  xd_sweep_destroy(&sw);
  return rc;
}

double xd_calib_sumsq(const double *f, size_t m) {
  double s = 0.0;
  for (size_t i = 0; i < m; ++i) s += f[i] * f[i];
  return s;
}

static void record(xd_calibration *c, const double *u, double ssr,
                   int iteration) {
  if (c->n_hist == c->cap_hist) {
    size_t cap = c->cap_hist ? 2 * c->cap_hist : 32;
    double *v = realloc(c->hist_theta, cap * c->n * sizeof *v);
    double *s = realloc(c->hist_ssr, cap * sizeof *s);
    int *it = realloc(c->hist_iter, cap * sizeof *it);
    if (v) c->hist_theta = v;
    if (s) c->hist_ssr = s;
    if (it) c->hist_iter = it;
    if (!v || !s || !it) return;
    c->cap_hist = cap;
  }
  theta_of(c, u, c->hist_theta + c->n_hist * c->n);
  c->hist_ssr[c->n_hist] = ssr;
  c->hist_iter[c->n_hist++] = iteration;
}

/* u's scale: the forward-difference step is c->step times it. */
static double u_scale(const xd_calibration *c, size_t j, const double *u) {
  return c->map[j].log_scaled ? 1.0 : fmax(1.0, fabs(u[j]));
}

/* The Jacobian in u by forward differences: the n columns as one sweep. */
int xd_calib_jacobian(xd_calibration *c, const double *u, const double *f0,
                    double *J, size_t ldj, xd_error *err) {
  double U[XD_CALIB_MAX_PARAMS * XD_CALIB_MAX_PARAMS], h[XD_CALIB_MAX_PARAMS];
  for (size_t j = 0; j < c->n; ++j) {
    h[j] = c->step * u_scale(c, j, u);
    for (size_t i = 0; i < c->n; ++i) U[j * c->n + i] = u[i] + (i == j ? h[j] : 0.0);
    double t = xd_calib_to_theta(&c->map[j], U[j * c->n + j]);
    if (t != xd_calib_to_theta(&c->map[j], U[j * c->n + j] - 2 * h[j]) &&
        t == c->map[j].hi) /* at the upper bound: step down */
      U[j * c->n + j] = u[j] - h[j], h[j] = -h[j];
  }
  double *F = malloc(c->n * c->m * sizeof *F);
  if (!F) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  int rc = xd_calib_evaluate(c, U, c->n, "jacobian", F, err);
  for (size_t j = 0; rc == XD_OK && j < c->n; ++j)
    for (size_t i = 0; i < c->m; ++i)
      J[j * ldj + i] = (F[j * c->m + i] - f0[i]) / h[j];
  free(F);
  return rc;
}

static void progress(xd_calibration *c, const double *u, const double *f) {
  if (!c->o.progress) return;
  double t[XD_CALIB_MAX_PARAMS];
  theta_of(c, u, t);
  fprintf(c->o.progress, "calibrate: iteration %d: rms residual %.6g mm "
          "(%zu runs)", c->iteration,
          1e3 * sqrt(xd_calib_sumsq(f, c->m) / (double)c->m),
          c->n_runs);
  for (size_t j = 0; j < c->n; ++j)
    fprintf(c->o.progress, "  %s=%.6g%s%s", c->o.fit[j], t[j],
            c->units[j][0] ? " " : "", c->units[j]);
  fprintf(c->o.progress, "\n");
  fflush(c->o.progress);
}

double xd_calib_distance(const xd_calibration *c, const double *a,
                         const double *b) {
  double d = 0.0;
  for (size_t j = 0; j < c->n; ++j)
    d = fmax(d, fabs(a[j] - b[j]) / u_scale(c, j, a));
  return d;
}

int xd_calib_predicted_step(const xd_calibration *c, const double *J,
                            const double *u, const double *f, double *s,
                            double *offset) {
  double p[XD_CALIB_MAX_PARAMS];
  xd_error e;
  xd_error_clear(&e);
  *s = *offset = NAN;
  if (xd_calib_gauss_newton(J, c->m, c->n, c->m, f, p, &e) != XD_OK) return -1;
  *s = 0.0;
  for (size_t j = 0; j < c->n; ++j) {
    double t = xd_calib_to_theta(&c->map[j], u[j]);
    if (t == c->map[j].lo || t == c->map[j].hi) continue; /* held */
    *s = fmax(*s, fabs(p[j]) / u_scale(c, j, u));
  }
  /* the relative offset: |J p| / (sqrt(n) s), s^2 = sigma^2 or SSR/dof */
  size_t dof = c->m > c->n ? c->m - c->n : 0;
  double s2 = c->o.sigma > 0.0 ? c->o.sigma * c->o.sigma
              : dof ? xd_calib_sumsq(f, c->m) / (double)dof : NAN;
  double jp2 = 0.0;
  for (size_t k = 0; k < c->m; ++k) {
    double r = 0.0;
    for (size_t j = 0; j < c->n; ++j) r += J[j * c->m + k] * p[j];
    jp2 += r * r;
  }
  if (s2 > 0.0) *offset = sqrt(jp2 / ((double)c->n * s2));
  return 0;
}

/* The best point so far: its residual, nose depths and RMS kept, so the
 * solution's run is not repeated (lmder's x is its best point). */
static void keep_best(xd_calibration *c, const double *x, const double *f) {
  double ssr = xd_calib_sumsq(f, c->m);
  if (c->has_best && !(ssr < c->best_ssr)) return;
  c->has_best = 1, c->best_ssr = ssr;
  memcpy(c->best_u, x, c->n * sizeof *x);
  memcpy(c->best_f, f, c->m * sizeof *f);
  memcpy(c->best_nose, c->nose_last, c->camp->n_camp * sizeof *f);
  memcpy(c->best_rms, c->rms_last, c->camp->n_camp * sizeof *f);
}

static int lm_fcn(void *p, int m, int n, const double *x, double *fvec,
                  double *fjac, int ldfjac, int iflag) {
  xd_calibration *c = p;
  (void)m, (void)n;
  if (c->o.stop && *c->o.stop) {
    c->rc = xd_error_set(&c->err, XD_ERR_INTERRUPTED, "calibrate: stopped");
    return -1;
  }
  if (iflag == 1 && c->reuse_best) { /* the best starting point */
    c->reuse_best = 0;
    if (c->has_best && memcmp(x, c->best_u, c->n * sizeof *x) == 0) {
      memcpy(fvec, c->best_f, c->m * sizeof *fvec);
      return 0;
    }
  }
  if (iflag == 1) {
    c->rc = xd_calib_evaluate(c, x, 1, "eval", fvec, &c->err);
    if (c->rc == XD_OK) record(c, x, xd_calib_sumsq(fvec, c->m), c->iteration);
    if (c->rc == XD_OK) keep_best(c, x, fvec);
  } else if (iflag == 2) {
    progress(c, x, fvec);
    /* converged when the next Gauss-Newton step (with the last Jacobian,
     * from the point before) is negligible: no Jacobian more */
    double s, off;
    if (c->has_jac && xd_calib_predicted_step(c, c->J, x, fvec, &s, &off) == 0 &&
        s <= c->tol) {
      c->converged = 1, c->gn_step = s, c->gn_offset = off;
      return -2;
    }
    c->rc = xd_calib_jacobian(c, x, fvec, fjac, (size_t)ldfjac, &c->err);
    if (c->rc == XD_OK) {
      memcpy(c->u_jac, x, c->n * sizeof *x);
      memcpy(c->J, fjac, c->n * c->m * sizeof *fjac); /* ldfjac = m */
      c->has_jac = 1;
      if (++c->iteration > c->max_iter) return -2;
    }
  }
  return c->rc == XD_OK ? 0 : -1;
}

/* The radical inverse of i in base b: the Halton sequence's coordinate. */
static double halton(size_t i, unsigned b) {
  double r = 0.0, f = 1.0;
  for (; i; i /= b) f /= b, r += f * (double)(i % b);
  return r;
}

/* calibrate.starts: the start and K Halton points within +-spread of it in
 * u (clamped by the keys' bounds) as one sweep; LM starts from the point
 * of least SSR, whose evaluation it reuses (keep_best). */
static int multistart(xd_calibration *c, xd_error *err) {
  static const unsigned base[] = {2, 3, 5, 7, 11, 13, 17, 19};
  size_t k = c->o.starts, n = c->n, npts = k + 1;
  double spread = c->o.start_spread > 0 ? c->o.start_spread : log(2.0);
  double *U = calloc(npts * n, sizeof *U), *F = calloc(npts * c->m, sizeof *F);
  int rc = U && F ? XD_OK : xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  for (size_t i = 0; rc == XD_OK && i < npts; ++i)
    for (size_t j = 0; j < n; ++j) {
      /* from the second Halton point: the first of base 2 is the centre */
      double h = i ? 2.0 * halton(i + 1, base[j % 8]) - 1.0 : 0.0;
      double u = c->u[j] + h * spread * u_scale(c, j, c->u);
      /* within the bounds: through theta and back */
      U[i * n + j] = xd_calib_to_u(&c->map[j], xd_calib_to_theta(&c->map[j], u));
    }
  if (rc == XD_OK && c->o.progress)
    fprintf(c->o.progress, "calibrate: %zu starting points\n", npts);
  if (rc == XD_OK) rc = xd_calib_evaluate(c, U, npts, "start", F, err);
  size_t best = 0;
  double best_ssr = INFINITY;
  for (size_t i = 0; rc == XD_OK && i < npts; ++i) {
    double ssr = xd_calib_sumsq(F + i * c->m, c->m);
    record(c, U + i * n, ssr, 0);
    if (ssr < best_ssr) best = i, best_ssr = ssr;
  }
  if (rc == XD_OK) { /* its nose depths and RMS: from its run again */
    char path[XD_PATH_MAX + 48];
    snprintf(path, sizeof path, "%s/start-%03d/case-%04zu.h5", c->o.work_dir,
             c->n_sweeps - 1, best);
    rc = residual_of(c, path, F + best * c->m, err);
  }
  if (rc == XD_OK) {
    memcpy(c->u, U + best * n, n * sizeof *U);
    keep_best(c, c->u, F + best * c->m);
    c->reuse_best = 1;
  }
  free(U), free(F);
  return rc;
}

int xd_calib_lm(xd_calibration *c, xd_error *err) {
  if (c->o.starts) XD_TRY(multistart(c, err));
  int m = (int)c->m, n = (int)c->n, nfev = 0, njev = 0;
  int ipvt[XD_CALIB_MAX_PARAMS];
  double diag[XD_CALIB_MAX_PARAMS], qtf[XD_CALIB_MAX_PARAMS];
  double wa1[XD_CALIB_MAX_PARAMS], wa2[XD_CALIB_MAX_PARAMS];
  double wa3[XD_CALIB_MAX_PARAMS];
  double *fjac = malloc(c->m * c->n * sizeof *fjac);
  double *wa4 = malloc(c->m * sizeof *wa4);
  if (!fjac || !wa4) {
    free(fjac), free(wa4);
    return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  }
  c->info = lmder(lm_fcn, c, m, n, c->u, c->f, fjac, m, 1e-10, 1e-6, 0.0,
                  4 * c->max_iter + 10, diag, 1, 100.0, 0, &nfev, &njev,
                  ipvt, qtf, wa1, wa2, wa3, wa4);
  free(fjac), free(wa4);
  static const char *const why[] = {
      "lmder: improper input", "lmder: the sum of squares cannot fall by "
      "more than its tolerance (1e-10)", "lmder: the step fell below its "
      "tolerance (1e-6 of |u|)", "lmder: the sum of squares and the step "
      "fell below their tolerances", "lmder: the residual is orthogonal to "
      "the Jacobian's columns", "lmder: too many evaluations",
      "lmder: the sum of squares cannot fall further", "lmder: the step "
      "cannot fall further", "lmder: the residual cannot be more orthogonal"};
  if (c->converged)
    snprintf(c->stop, sizeof c->stop, "converged: the Gauss-Newton step "
             "predicted at the solution is %.3g in u (calibrate.tolerance "
             "%.3g)", c->gn_step, c->tol);
  else if (c->info == -2)
    snprintf(c->stop, sizeof c->stop, "calibrate.max_iter = %d Jacobians "
             "reached", c->max_iter);
  else if (c->info >= 0 && c->info <= 8)
    snprintf(c->stop, sizeof c->stop, "%s", why[c->info]);
  if (c->rc != XD_OK && c->info != -2) {
    *err = c->err;
    return c->rc;
  }
  return XD_OK;
}
