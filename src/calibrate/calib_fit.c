/* crossdyn calibrate: the calibration object, its statistics and FIT.h5. */
#include <errno.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "calibrate/calibrate_impl.h"
#include "crossdyn/solver.h"
#include "crossdyn/case.h"
#include "core/partial_impl.h"
#include "io/h5util_impl.h"

static int has_set(const xd_calib_options *o, const char *key) {
  return xd_calib_has_set(o->sets, o->n_sets, key);
}

static int add_fixed(xd_calibration *c, const char *s, xd_error *err) {
  return xd_calib_add_fixed(&c->fixed, &c->n_fixed, s, err);
}

/* The lifecycle of every run: to the last campaign, snapshots at each. */
static int lifecycle_overrides(xd_calibration *c, xd_error *err) {
  for (size_t i = 0; i < c->o.n_sets; ++i) XD_TRY(add_fixed(c, c->o.sets[i], err));
  const xd_campaign *m = c->camp;
  double last = m->tonnage[m->n_camp - 1] / c->axle_load;
  char buf[4096];
  /* a fixed jump schedule: the residual smooth in the parameters, not
   * broken by the adaptive control's decisions (docs/longterm.md) */
  if (!has_set(&c->o, "longterm.cycle_jump"))
    XD_TRY(add_fixed(c, "longterm.cycle_jump=geometric", err));
  if (!has_set(&c->o, "longterm.tolerance")) /* when adaptive is asked for */
    XD_TRY(add_fixed(c, "longterm.tolerance=1e-3", err));
  if (!has_set(&c->o, "longterm.cycles")) { /* the last snapshot: the end */
    snprintf(buf, sizeof buf, "longterm.cycles=%.15g", ceil(last));
    XD_TRY(add_fixed(c, buf, err));
  }
  /* no log-spaced snapshots: they would be jump limits that move with the
   * end, and the jump sequence (so the state at a campaign) with them */
  if (!has_set(&c->o, "longterm.snapshots"))
    XD_TRY(add_fixed(c, "longterm.snapshots=1", err));
  if (!has_set(&c->o, "longterm.snapshot_cycles")) {
    size_t len = (size_t)snprintf(buf, sizeof buf, "longterm.snapshot_cycles=");
    for (size_t k = 0; k < m->n_camp && len < sizeof buf - 40; ++k)
      len += (size_t)snprintf(buf + len, sizeof buf - len, "%s%.15g",
                              k ? "," : "", m->tonnage[k] / c->axle_load);
    XD_TRY(add_fixed(c, buf, err));
  }
  return XD_OK;
}

static int base_params(const xd_calib_options *o, xd_params *p,
                       xd_error *err) {
  xd_case *cs = NULL;
  int rc = o->case_path ? xd_case_load_file(o->case_path, &cs, err)
                        : xd_case_load_default(&cs, err);
  for (size_t i = 0; rc == XD_OK && i < o->n_sets; ++i)
    rc = xd_case_set(cs, o->sets[i], err);
  if (rc == XD_OK) rc = xd_case_resolve(cs, p, NULL, err);
  xd_case_destroy(&cs);
  return rc;
}

static int init_params(xd_calibration *c, const xd_params *p, xd_error *err) {
  for (size_t j = 0; j < c->n; ++j) {
    double lo, hi;
    XD_TRY(xd_calib_key(c->o.fit[j], p, &c->theta0[j], &c->units[j], &lo,
                        &hi, err));
    if (!isnan(c->o.lo[j])) lo = c->o.lo[j];
    if (!isnan(c->o.hi[j])) hi = c->o.hi[j];
    if (!(lo < hi) || c->theta0[j] < lo || c->theta0[j] > hi)
      return xd_error_set(err, XD_ERR_INPUT,
                          "fit.%s.min/max: [%.6g, %.6g] %s does not hold the "
                          "starting value %.6g", c->o.fit[j], lo, hi,
                          c->units[j], c->theta0[j]);
    for (size_t i = 0; i < j; ++i)
      if (strcmp(c->o.fit[i], c->o.fit[j]) == 0)
        return xd_error_set(err, XD_ERR_INPUT, "--fit %s: given twice",
                            c->o.fit[j]);
    xd_calib_map_init(&c->map[j], c->theta0[j], lo, hi);
    c->u[j] = xd_calib_to_u(&c->map[j], c->theta0[j]);
  }
  return XD_OK;
}

static int count_residuals(xd_calibration *c, xd_error *err) {
  const xd_campaign *m = c->camp;
  size_t per = 1;
  if (c->o.residual == XD_CALIB_WINDOW) {
    per = 0;
    for (size_t j = 0; j < m->n_x; ++j)
      per += m->x_rel[j] >= c->o.window_start && m->x_rel[j] <= c->o.window_end;
  }
  c->m = per * (m->n_camp - 1);
  if (c->m < c->n)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: %zu residuals (%zu campaigns after the first%s) "
                        "for %zu parameters: give more campaigns or a wider "
                        "calibrate.window", c->o.camp_path, c->m,
                        m->n_camp - 1, per ? "" : ", no node in the window",
                        c->n);
  c->f = calloc(c->m, sizeof *c->f);
  c->J = calloc(c->m * c->n, sizeof *c->J);
  c->rms = calloc(m->n_camp, sizeof *c->rms);
  c->nose_fit = calloc(m->n_camp, sizeof *c->nose_fit);
  c->nose_last = calloc(m->n_camp, sizeof *c->nose_last);
  c->rms_last = calloc(m->n_camp, sizeof *c->rms_last);
  c->best_f = calloc(c->m, sizeof *c->best_f);
  c->best_nose = calloc(m->n_camp, sizeof *c->best_nose);
  c->best_rms = calloc(m->n_camp, sizeof *c->best_rms);
  if (!c->f || !c->J || !c->rms || !c->nose_fit || !c->nose_last ||
      !c->rms_last || !c->best_f || !c->best_nose || !c->best_rms)
    return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  return XD_OK;
}

static int create(xd_calibration *c, xd_error *err) {
  if (c->n < 1 || c->n > XD_CALIB_MAX_PARAMS)
    return xd_error_set(err, XD_ERR_INPUT, "--fit: %zu keys (1 to %d)", c->n,
                        XD_CALIB_MAX_PARAMS);
  xd_params *p = calloc(1, sizeof *p);
  if (!p) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  int rc = base_params(&c->o, p, err);
  if (rc == XD_OK) rc = init_params(c, p, err);
  c->axle_load = p->settlement.axle_load;
  if (rc == XD_OK && c->o.chain_auto) { /* the comparison unbiased for it */
    const xd_solver_type *type = xd_solver_of(p);
    if (!(type && (type->caps & XD_SOLVER_FIXED_STEP))) c->o.chain = NULL;
  }
  free(p);
  XD_TRY(rc);
  XD_TRY(xd_calib_campaign_read(c->o.camp_path, &c->camp, err));
  XD_TRY(count_residuals(c, err));
  XD_TRY(lifecycle_overrides(c, err));
  xd_sweep *sw = NULL; /* every run resolves: checked before anything runs */
  XD_TRY(xd_sweep_create(c->o.case_path, (const char *const *)c->fixed,
                         c->n_fixed, &sw, err));
  xd_sweep_destroy(&sw);
  if (mkdir(c->o.work_dir, 0777) != 0 && errno != EEXIST)
    return xd_error_set(err, XD_ERR_IO, "cannot create directory '%s': %s",
                        c->o.work_dir, strerror(errno));
  return XD_OK;
}

int xd_calibration_create(const xd_calib_options *o, xd_calibration **out,
                          xd_error *err) {
  *out = NULL;
  xd_calibration *c = calloc(1, sizeof *c);
  if (!c) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  c->o = *o;
  c->n = o->n_fit;
  c->step = o->step > 0 ? o->step : 0.05;
  c->max_iter = o->max_iter > 0 ? o->max_iter : 20;
  c->tol = o->tolerance > 0 ? o->tolerance : 1e-4;
  c->gn_step = c->gn_offset = NAN;
  int rc = create(c, err);
  if (rc != XD_OK) xd_calibration_destroy(&c);
  *out = c;
  return rc;
}

void xd_calibration_destroy(xd_calibration **cp) {
  xd_calibration *c = *cp;
  if (!c) return;
  xd_campaign_destroy(&c->camp);
  xd_calib_free_paths(c->fixed, c->n_fixed);
  free(c->f), free(c->J), free(c->rms), free(c->nose_fit), free(c->nose_init);
  free(c->nose_last), free(c->rms_last);
  free(c->best_f), free(c->best_nose), free(c->best_rms);
  free(c->hist_theta), free(c->hist_ssr), free(c->hist_iter);
  free(c);
  *cp = NULL;
}

/* ---- the statistics at the solution ---- */

static void verdict(xd_calibration *c) {
  size_t len = 0;
  c->verdict[0] = 0;
  if (!c->has_cov) {
    snprintf(c->verdict, sizeof c->verdict,
             "J^T J is singular: the campaigns do not determine these "
             "parameters (at least one has no effect on the residual, or two "
             "act alike); fix all but one of them");
    return;
  }
  for (size_t i = 0; i < c->n; ++i)
    for (size_t j = i + 1; j < c->n; ++j)
      if (fabs(c->corr[i * c->n + j]) > 0.98 && len < sizeof c->verdict - 300)
        len += (size_t)snprintf(
            c->verdict + len, sizeof c->verdict - len,
            "%s%s and %s cannot be told apart by these campaigns "
            "(correlation %+.4f): only a combination of them is determined; "
            "fix one of them", len ? "; " : "", c->o.fit[i], c->o.fit[j],
            c->corr[i * c->n + j]);
  if (!len)
    snprintf(c->verdict, sizeof c->verdict,
             "every parameter is identifiable (largest |correlation| <= "
             "0.98, condition number %.3g)", c->cond);
}

static int statistics(xd_calibration *c, xd_error *err) {
  /* the solution's residual, per-campaign RMS and nose depths: of its
   * evaluation during the fit, or of one more run */
  size_t nc = c->camp->n_camp;
  if (c->has_best && memcmp(c->best_u, c->u, c->n * sizeof *c->u) == 0) {
    memcpy(c->f, c->best_f, c->m * sizeof *c->f);
    memcpy(c->rms, c->best_rms, nc * sizeof *c->rms);
    memcpy(c->nose_fit, c->best_nose, nc * sizeof *c->nose_fit);
  } else {
    XD_TRY(xd_calib_evaluate(c, c->u, 1, "solution", c->f, err));
    memcpy(c->rms, c->rms_last, nc * sizeof *c->rms);
    memcpy(c->nose_fit, c->nose_last, nc * sizeof *c->nose_fit);
  }
  /* LM's last Jacobian serves when its base point lies within a tenth of
   * the difference step of the solution (inside its own stencil) */
  if (!c->has_jac || xd_calib_distance(c, c->u, c->u_jac) > 0.1 * c->step) {
    if (c->o.progress)
      fprintf(c->o.progress, "calibrate: the Jacobian at the solution\n");
    XD_TRY(xd_calib_jacobian(c, c->u, c->f, c->J, c->m, err));
    memcpy(c->u_jac, c->u, c->n * sizeof *c->u);
    c->has_jac = 1;
  }
  if (!c->converged) { /* LM's own stop, or max_iter: test the solution */
    double s, off;
    int ok = xd_calib_predicted_step(c, c->J, c->u, c->f, &s, &off) == 0;
    c->gn_step = s, c->gn_offset = off;
    /* a singular J^T J (said in the verdict): lmder's own convergence */
    c->converged = ok ? s <= c->tol || off <= XD_CALIB_OFFSET_TOL
                      : c->info >= 1 && c->info <= 4;
    if (ok && c->converged && s > c->tol) {
      size_t len = strlen(c->stop);
      snprintf(c->stop + len, sizeof c->stop - len, "; converged: the "
               "Gauss-Newton step is %.3g standard errors (at most %.3g)",
               off, XD_CALIB_OFFSET_TOL);
    }
  }
  size_t dof = c->m > c->n ? c->m - c->n : 0;
  double ssr = xd_calib_sumsq(c->f, c->m);
  c->s2 = c->o.sigma > 0.0 ? c->o.sigma * c->o.sigma
                           : ssr / (double)(dof ? dof : c->m);
  for (size_t j = 0; j < c->n; ++j)
    c->theta[j] = xd_calib_to_theta(&c->map[j], c->u[j]);
  double cov_u[XD_CALIB_NMAX * XD_CALIB_NMAX];
  xd_error e2;
  xd_error_clear(&e2);
  c->has_cov = xd_calib_covariance(c->J, c->m, c->n, c->m, c->s2, cov_u, &e2) == XD_OK;
  for (size_t i = 0; i < c->n; ++i)
    for (size_t j = 0; j < c->n; ++j)
      c->cov[i * c->n + j] = c->has_cov ? cov_u[i * c->n + j] *
          xd_calib_dtheta_du(&c->map[i], c->u[i]) *
          xd_calib_dtheta_du(&c->map[j], c->u[j]) : NAN;
  for (size_t j = 0; j < c->n; ++j) c->se[j] = sqrt(c->cov[j * c->n + j]);
  if (c->has_cov) xd_calib_correlation(c->cov, c->n, c->corr);
  c->cond = c->has_cov ? xd_calib_condition(c->corr, c->n) : INFINITY;
  verdict(c);
  return XD_OK;
}

/* A result that is no fit: J^T J singular or near-singular (the correlation
 * matrix's condition number above XD_CALIB_COND_MAX), a key at a bound of
 * its range (a linear key clamped to it; a log-scaled one six decades or
 * more from its start, where no campaign sees it), or a standard error that
 * is not finite. Fills c->refusal in words ("" when it is a fit). */
static void refusal(xd_calibration *c) {
  size_t len = 0, n = c->n;
  c->refusal[0] = 0;
  /* J^T J scaled to a unit diagonal: its condition number is the
   * correlation's, whatever s^2 (a fit with zero residual included) */
  double A[XD_CALIB_NMAX * XD_CALIB_NMAX], d[XD_CALIB_NMAX];
  xd_calib_jtj(c->J, c->m, n, c->m, A);
  int zero = 0;
  for (size_t i = 0; i < n; ++i) zero |= !((d[i] = sqrt(A[i * n + i])) > 0.0);
  double cond = INFINITY;
  if (!zero) {
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < n; ++j) A[i * n + j] /= d[i] * d[j];
    cond = xd_calib_condition(A, n);
  }
  if (!c->has_cov || !(cond <= XD_CALIB_COND_MAX))
    len += (size_t)snprintf(
        c->refusal, sizeof c->refusal,
        "J^T J is %s (condition number of the scaled J^T J %.3g, at most "
        "%.0e): the campaigns do not determine these keys together",
        c->has_cov && !zero ? "near-singular" : "singular", cond,
        XD_CALIB_COND_MAX);
  for (size_t j = 0; j < c->n && len < sizeof c->refusal - 300; ++j) {
    const xd_calib_map *m = &c->map[j];
    double t = c->theta[j], r = fabs(t / c->theta0[j]);
    const char *why = NULL;
    if (t >= m->hi)
      why = "at its upper bound";
    else if (t <= m->lo) /* a log-scaled key's natural bound 0: below */
      why = "at its lower bound";
    else if (m->log_scaled && !(r > 1e-6 && r < 1e6))
      why = r <= 1e-6 ? "at its bound 0 (six decades below its start)"
                      : "six decades above its start";
    else if (!isfinite(c->se[j]))
      why = "without a finite standard error";
    if (why)
      len += (size_t)snprintf(c->refusal + len, sizeof c->refusal - len,
                              "%s%s = %.6g %s ended %s", len ? "; " : "",
                              c->o.fit[j], t, c->units[j], why);
  }
}

int xd_calibration_run(xd_calibration *c, xd_error *err) {
  XD_TRY(xd_calib_lm(c, err));
  XD_TRY(statistics(c, err));
  refusal(c);
  char at[512];
  size_t len = 0;
  at[0] = 0;
  for (size_t j = 0; j < c->n && len < sizeof at - 100; ++j)
    len += (size_t)snprintf(at + len, sizeof at - len, "%s%s=%.6g%s%s",
                            j ? ", " : "", c->o.fit[j], c->theta[j],
                            c->units[j][0] ? " " : "", c->units[j]);
  /* keys the campaigns cannot tell apart: the reason, said first */
  int flagged = !c->has_cov || strstr(c->verdict, "cannot be told apart");
  if (c->converged && c->refusal[0])
    return xd_error_set(err, XD_ERR_SOLVER,
                        "calibrate: no fit: %s%s%s. At %s the residual is "
                        "flat or the fit left the keys' range, so these "
                        "values and their standard errors mean nothing; "
                        "FIT.h5 keeps this verdict, no FIT.ini is written. "
                        "Fix a key (--set KEY=VALUE and fewer --fit keys), "
                        "give campaigns over the whole life, or bound the "
                        "keys (fit.KEY.min/max; docs/calibration.md,"
                        " \"When the fit does not converge\")",
                        c->refusal, flagged ? "; " : "",
                        flagged ? c->verdict : "", at);
  if (c->converged) return XD_OK;
  if (!c->refusal[0])
    snprintf(c->refusal, sizeof c->refusal, "not converged (%s)", c->stop);
  return xd_error_set(err, XD_ERR_SOLVER,
                      "calibrate: the fit did not converge (%s): at %s the "
                      "Gauss-Newton step is still %.3g in u (calibrate."
                      "tolerance %.3g) and %.3g standard errors (at most "
                      "%.3g), so this is not a minimum of the residual and "
                      "its standard errors mean nothing%s%s; FIT.h5 keeps "
                      "this verdict, no FIT.ini is written. "
                      "Start elsewhere (--set KEY=VALUE, calibrate.starts), "
                      "give more campaigns, or fix a key (docs/calibration.md,"
                      " \"When the fit does not converge\")", c->stop, at,
                      c->gn_step, c->tol, c->gn_offset, XD_CALIB_OFFSET_TOL,
                      flagged ? "; " : "", flagged ? c->verdict : "");
}

int xd_calibration_refused(const xd_calibration *c) {
  return c && c->refusal[0];
}

size_t xd_calibration_num_params(const xd_calibration *c) { return c->n; }
double xd_calibration_value(const xd_calibration *c, size_t j) {
  return c->theta[j];
}
double xd_calibration_std_error(const xd_calibration *c, size_t j) {
  return c->se[j];
}
double xd_calibration_correlation(const xd_calibration *c, size_t i,
                                  size_t j) {
  return c->corr[i * c->n + j];
}

void xd_calibration_print(const xd_calibration *c, FILE *f) {
  fprintf(f, "calibrate: %zu parameters, %zu residuals, %zu lifecycle runs, "
          "%d iterations (lmder info %d)\n  %s\n", c->n, c->m, c->n_runs,
          c->iteration, c->info, c->stop);
  for (size_t j = 0; j < c->n; ++j)
    fprintf(f, "  %-40s %.8g +- %.3g %s (start %.6g)\n", c->o.fit[j],
            c->theta[j], c->se[j], c->units[j], c->theta0[j]);
  fprintf(f, "  residual rms %.4g mm (s = %.4g mm, %s)\n",
          1e3 * sqrt(xd_calib_sumsq(c->f, c->m) / (double)c->m),
          1e3 * sqrt(c->s2),
          c->o.sigma > 0.0 ? "calibrate.sigma" : "estimated");
  if (c->n > 1 && c->has_cov) {
    fprintf(f, "  correlation (condition number %.4g):\n", c->cond);
    for (size_t i = 0; i < c->n; ++i) {
      fprintf(f, "   ");
      for (size_t j = 0; j < c->n; ++j) fprintf(f, " %+.4f", c->corr[i * c->n + j]);
      fprintf(f, "\n");
    }
  }
  fprintf(f, "  %s\n", c->verdict);
}

/* The fitted case: the base case, the runs' overrides, the fitted values. */
static int fitted_ini(const xd_calibration *c, char **text, xd_error *err) {
  xd_case *cs = NULL;
  xd_params *p = calloc(1, sizeof *p);
  if (!p) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  int rc = c->o.case_path ? xd_case_load_file(c->o.case_path, &cs, err)
                          : xd_case_load_default(&cs, err);
  for (size_t i = 0; rc == XD_OK && i < c->n_fixed; ++i)
    rc = xd_case_set(cs, c->fixed[i], err);
  for (size_t j = 0; rc == XD_OK && j < c->n; ++j) {
    char buf[256];
    snprintf(buf, sizeof buf, "%s=%.17g%s%s", c->o.fit[j], c->theta[j],
             c->units[j][0] ? " " : "", c->units[j]);
    rc = xd_case_set(cs, buf, err);
  }
  if (rc == XD_OK) rc = xd_case_resolve(cs, p, NULL, err);
  if (rc == XD_OK) rc = xd_case_resolved_text(cs, p, text, err);
  xd_case_destroy(&cs);
  free(p);
  return rc;
}

/* v with its non-finite values (a singular fit: no covariance) as the
 * _FillValue, never NaN or inf (docs/calibration.md). */
static int vec_filled(hid_t f, const char *path, const double *v, size_t r,
                      size_t cols, const char *units, const char *long_name) {
  /* cols 0: a vector of r; else an r x cols matrix (also 1 x 1) */
  double w[XD_CALIB_NMAX * XD_CALIB_NMAX], fv = XD_FILL_VALUE;
  int any = 0;
  const size_t nv = cols ? r * cols : r;
  for (size_t i = 0; i < nv; ++i) {
    w[i] = isfinite(v[i]) ? v[i] : fv;
    any |= !isfinite(v[i]);
  }
  int bad = (cols ? xd_calib_h5_mat(f, path, w, r, cols, units, long_name)
                  : xd_calib_h5_vec(f, path, w, r, units, long_name)) < 0;
  if (any) bad |= H5LTset_attribute_double(f, path, "_FillValue", &fv, 1) < 0;
  return bad ? -1 : 0;
}

/* The units of the covariance's entries, row by row, joined by ",": the
 * products of the keys' SI units ("1" where both are dimensionless). */
static void cov_units(const xd_calibration *c, char *buf, size_t size) {
  buf[0] = '\0';
  for (size_t i = 0; i < c->n; ++i)
    for (size_t j = 0; j < c->n; ++j) {
      const char *a = c->units[i][0] ? c->units[i] : "1";
      const char *b = c->units[j][0] ? c->units[j] : "1";
      const size_t k = strlen(buf);
      const char *sep = i + j ? "," : "";
      if (strcmp(a, "1") == 0 || strcmp(b, "1") == 0)
        snprintf(buf + k, size - k, "%s%s", sep, strcmp(a, "1") ? a : b);
      else if (strcmp(a, b) == 0)
        snprintf(buf + k, size - k, "%s(%s)^2", sep, a);
      else
        snprintf(buf + k, size - k, "%s(%s)*(%s)", sep, a, b);
    }
}

static int write_fit(const xd_calibration *c, hid_t f, const char *ini) {
  size_t n = c->n, nc = c->camp->n_camp;
  char keys[1024] = "", units[1024] = "";
  double lg[XD_CALIB_NMAX], t0[XD_CALIB_NMAX], lo[XD_CALIB_NMAX],
      hi[XD_CALIB_NMAX];
  for (size_t j = 0; j < n; ++j) {
    size_t a = strlen(keys), b = strlen(units);
    snprintf(keys + a, sizeof keys - a, "%s%s", j ? "," : "", c->o.fit[j]);
    snprintf(units + b, sizeof units - b, "%s%s", j ? "," : "", c->units[j]);
    lg[j] = c->map[j].log_scaled, t0[j] = c->theta0[j];
    lo[j] = c->map[j].lo, hi[j] = c->map[j].hi;
  }
  int bad = H5Gclose(H5Gcreate2(f, "/fit", H5P_DEFAULT, H5P_DEFAULT,
                                H5P_DEFAULT)) < 0;
  bad |= H5LTset_attribute_string(f, "/fit", "keys", keys) < 0;
  bad |= H5LTset_attribute_string(f, "/fit", "units", units) < 0;
  bad |= H5LTset_attribute_string(f, "/fit", "identifiability", c->verdict) < 0;
  bad |= H5LTset_attribute_string(f, "/fit", "status",
                                  c->refusal[0] ? "refused" : "fit") < 0;
  bad |= H5LTset_attribute_string(f, "/fit", "refusal", c->refusal) < 0;
  bad |= H5LTset_attribute_string(f, "/fit", "residual",
                                  c->o.residual == XD_CALIB_NOSE
                                      ? "nose_depth" : "window") < 0;
  double cond = isfinite(c->cond) ? c->cond : XD_FILL_VALUE;
  bad |= H5LTset_attribute_double(f, "/fit", "condition_number", &cond, 1) < 0;
  bad |= H5LTset_attribute_double(f, "/fit", "s2", &c->s2, 1) < 0;
  const double sig = c->o.sigma > 0.0 ? c->o.sigma : XD_FILL_VALUE;
  bad |= H5LTset_attribute_double(f, "/fit", "sigma", &sig, 1) < 0;
  bad |= H5LTset_attribute_double(f, "/fit", "axle_load", &c->axle_load, 1) < 0;
  bad |= H5LTset_attribute_int(f, "/fit", "lmder_info", &c->info, 1) < 0;
  bad |= H5LTset_attribute_string(f, "/fit", "stop", c->stop) < 0;
  const double gn = isfinite(c->gn_step) ? c->gn_step : XD_FILL_VALUE;
  bad |= H5LTset_attribute_double(f, "/fit", "gauss_newton_step", &gn, 1) < 0;
  bad |= H5LTset_attribute_double(f, "/fit", "tolerance", &c->tol, 1) < 0;
  const double ro = isfinite(c->gn_offset) ? c->gn_offset : XD_FILL_VALUE;
  bad |= H5LTset_attribute_double(f, "/fit", "relative_offset", &ro, 1) < 0;
  bad |= xd_calib_h5_vec(f, "/fit/value", c->theta, n, units, "fitted values (SI, units attribute of /fit per key)");
  bad |= xd_calib_h5_vec(f, "/fit/initial", t0, n, units, "starting values");
  bad |= vec_filled(f, "/fit/standard_error", c->se, n, 0, units, "standard errors, sqrt(diag(s^2 (J^T J)^-1)) (_FillValue: singular)");
  bad |= xd_calib_h5_vec(f, "/fit/log_scaled", lg, n, "1", "1: fitted in log|value|");
  double fv = XD_FILL_VALUE; /* no bound: the _FillValue, never inf */
  for (size_t j = 0; j < n; ++j) {
    if (!isfinite(lo[j])) lo[j] = fv;
    if (!isfinite(hi[j])) hi[j] = fv;
  }
  bad |= xd_calib_h5_vec(f, "/fit/min", lo, n, units, "lower bounds (_FillValue: none)");
  bad |= xd_calib_h5_vec(f, "/fit/max", hi, n, units, "upper bounds (_FillValue: none)");
  bad |= H5LTset_attribute_double(f, "/fit/min", "_FillValue", &fv, 1) < 0;
  bad |= H5LTset_attribute_double(f, "/fit/max", "_FillValue", &fv, 1) < 0;
  double corr[XD_CALIB_NMAX * XD_CALIB_NMAX];
  for (size_t i = 0; i < n * n; ++i) corr[i] = c->has_cov ? c->corr[i] : NAN;
  char cu[XD_CALIB_NMAX * XD_CALIB_NMAX * 140]; /* "(u_i)*(u_j)," each */
  cov_units(c, cu, sizeof cu);
  bad |= vec_filled(f, "/fit/covariance", c->cov, n, n, cu, "covariance of the values (units: the products of the keys' SI units, row by row; _FillValue: singular)");
  bad |= vec_filled(f, "/fit/correlation", corr, n, n, "1", "correlation matrix (_FillValue: singular)");
  bad |= H5LTmake_dataset_string(f, "/fit/case", ini) < 0;
  bad |= xd_calib_h5_vec(f, "/fit/tonnage", c->camp->tonnage, nc, "kg", "campaign tonnage");
  bad |= xd_calib_h5_vec(f, "/fit/nose_depth_measured", c->camp->nose_depth, nc, "m", "measured nose depth growth D_k");
  bad |= xd_calib_h5_vec(f, "/fit/nose_depth_fitted", c->nose_fit, nc, "m", "simulated nose depth growth at the fit");
  bad |= xd_calib_h5_vec(f, "/fit/rms", c->rms, nc, "m", "RMS over x of measured minus fitted growth, per campaign");
  bad |= xd_calib_h5_vec(f, "/fit/residual", c->f, c->m, "m", "residual vector at the fit (simulated minus measured)");
  if (c->n_hist) {
    bad |= H5Gclose(H5Gcreate2(f, "/history", H5P_DEFAULT, H5P_DEFAULT,
                               H5P_DEFAULT)) < 0;
    double *it = malloc(c->n_hist * sizeof *it);
    for (size_t i = 0; it && i < c->n_hist; ++i) it[i] = c->hist_iter[i];
    bad |= !it || xd_calib_h5_vec(f, "/history/iteration", it, c->n_hist, "1", "LM iteration of each evaluation");
    free(it);
    bad |= xd_calib_h5_mat(f, "/history/value", c->hist_theta, c->n_hist, n, units, "parameters of each evaluation");
    bad |= xd_calib_h5_vec(f, "/history/ssr", c->hist_ssr, c->n_hist, "m^2", "sum of squared residuals");
  }
  return bad || xd_calib_fit_scales(f, c->n, c->m, c->n_hist, keys) < 0 ? -1 : 0;
}

/* FIT.ini: the command line as comment lines of at most 150 characters (a
 * case line is at most 198), then the fitted case. */
static int write_ini(FILE *fp, const char *cmdline, const char *ini) {
  size_t n = strlen(cmdline);
  int bad = fprintf(fp, "; fitted by:\n") < 0;
  for (size_t i = 0; i < n; i += 150)
    bad |= fprintf(fp, ";   %.150s\n", cmdline + i) < 0;
  bad |= fprintf(fp, "%s", ini) < 0;
  return bad ? -1 : 0;
}

/* FIT.ini into partial (claimed); a write error the stream buffered shows
 * at fclose. */
static int write_ini_file(const char *partial, const char *cmdline,
                          const char *ini, xd_error *err) {
  FILE *fp = fopen(partial, "w");
  if (!fp) return xd_error_set(err, XD_ERR_IO, "%s: cannot write", partial);
  int bad = write_ini(fp, cmdline, ini) < 0;
  bad |= fclose(fp) != 0;
  if (!bad) return XD_OK;
  return xd_error_set(err, XD_ERR_IO, "%s: cannot write", partial);
}

/* FIT.h5 into partial (claimed). */
static int write_h5_file(const xd_calibration *c, const char *partial,
                         const char *cmdline, const char *ini, xd_error *err) {
  xd_h5_quiet q; /* crossdyn's message, not HDF5's error stack */
  xd_h5_quiet_begin(&q);
  xd_h5_ctx hc = {partial, err};
  hid_t f = xd_h5_create_partial(&hc, partial, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) {
    xd_h5_quiet_end(&q);
    return XD_ERR_IO;
  }
  int bad = xd_h5_attr_cf(&hc, f, "crossdyn calibrate: case keys fitted to "
                          "measured campaigns", cmdline) != XD_OK;
  H5LTset_attribute_string(f, "/", "command_line", cmdline ? cmdline : "");
  H5LTset_attribute_string(f, "/", "campaign_file", c->o.camp_path);
  bad |= write_fit(c, f, ini) < 0;
  bad |= H5Fclose(f) < 0;
  xd_h5_quiet_end(&q);
  if (!bad) return XD_OK;
  return xd_error_set(err, XD_ERR_IO, "%s: write failed", partial);
}

int xd_calibration_write(const xd_calibration *c, const char *path,
                         const char *ini_path, const char *cmdline,
                         xd_error *err) {
  char *ini = NULL;
  XD_TRY(fitted_ini(c, &ini, err));
  xd_partial h5, in;
  in.fd = -1;
  int rc = xd_partial_begin(&h5, path, 0, err);
  if (rc != XD_OK) {
    free(ini);
    return rc;
  }
  if (ini_path) rc = xd_partial_begin(&in, ini_path, 0, err);
  if (rc == XD_OK && ini_path)
    rc = write_ini_file(in.path, cmdline ? cmdline : "calibrate", ini, err);
  /* nothing renamed before both are written, so a failed run leaves the
   * FIT.h5 and FIT.ini there were; FIT.h5 first, the fit's record (only
   * a failing rename of FIT.ini, an I/O error, leaves a new FIT.h5 beside
   * an old FIT.ini) */
  if (rc == XD_OK) rc = write_h5_file(c, h5.path, cmdline, ini, err);
  rc = xd_partial_end(&h5, rc, err);
  rc = xd_partial_end(&in, rc, err);
  free(ini);
  return rc;
}
