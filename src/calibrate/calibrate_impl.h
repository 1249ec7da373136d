/* crossdyn calibrate (private): the calibration object. */
#ifndef CROSSDYN_CALIBRATE_OBJ_IMPL_H
#define CROSSDYN_CALIBRATE_OBJ_IMPL_H

#include "calibrate/calib_impl.h"

#define XD_CALIB_NMAX XD_CALIB_MAX_PARAMS

struct xd_calibration {
  xd_calib_options o;
  size_t n, m;                 /* parameters, residuals */
  const char *units[XD_CALIB_NMAX];
  xd_calib_map map[XD_CALIB_NMAX];
  double theta0[XD_CALIB_NMAX], u[XD_CALIB_NMAX];
  xd_campaign *camp;
  double axle_load;
  char **fixed;
  size_t n_fixed;
  double step, tol;
  int max_iter, iteration, n_sweeps, info, rc, has_jac;
  int converged;               /* the predicted Gauss-Newton step <= tol */
  double gn_step, gn_offset;   /* its largest scaled component, and in
                                  standard errors (NaN: none) */
  char stop[256];              /* why the fit stopped, in words */
  /* the best point evaluated (the solution's run, not repeated) */
  int has_best, reuse_best;
  double best_u[XD_CALIB_NMAX], best_ssr;
  double *best_f, *best_nose, *best_rms;
  size_t n_runs;
  xd_error err;
  double *f, *J;               /* m; m x n column-major, in u */
  double u_jac[XD_CALIB_NMAX];
  double theta[XD_CALIB_NMAX], se[XD_CALIB_NMAX];
  double cov[XD_CALIB_NMAX * XD_CALIB_NMAX], corr[XD_CALIB_NMAX * XD_CALIB_NMAX];
  double cond, s2;
  int has_cov;
  char verdict[1024];
  char refusal[1024];          /* why the result is no fit ("" = a fit) */
  double *rms;                 /* n_camp: per campaign, fitted */
  double *nose_last, *rms_last; /* n_camp: of the last run evaluated */
  double *nose_fit, *nose_init;
  double *hist_theta, *hist_ssr;
  int *hist_iter;
  size_t n_hist, cap_hist;
};

int xd_calib_evaluate(xd_calibration *c, const double *U, size_t npts,
                      const char *tag, double *F, xd_error *err);

int xd_calib_jacobian(xd_calibration *c, const double *u, const double *f0,
                      double *J, size_t ldj, xd_error *err);
int xd_calib_lm(xd_calibration *c, xd_error *err);
/* The sum of squares of f (m). */
double xd_calib_sumsq(const double *f, size_t m);
/* The largest |u_j - v_j| over u's scale (the forward-difference step is
 * calibrate.step times it). */
double xd_calib_distance(const xd_calibration *c, const double *u,
                         const double *v);
/* The Gauss-Newton step p at u (residual f, the Jacobian J): s its
 * largest component over u's scale, of the parameters not held at a
 * bound; offset = |J p| / (sqrt(n) sigma), the relative offset of Bates
 * and Watts (the step in standard errors; sigma^2 = calibrate.sigma^2 or
 * SSR/(m - n); NaN when neither). -1 (both NaN) when J^T J is singular. */
int xd_calib_predicted_step(const xd_calibration *c, const double *J,
                            const double *u, const double *f, double *s,
                            double *offset);
/* A fit converges when s <= calibrate.tolerance, or at LM's own stop when
 * the relative offset is at most this: a remaining step of a quarter of
 * a standard error (on noisy data the forward-difference Jacobian leaves
 * s above 1e-4 at a minimum; part B's fits stopped at offsets of at most
 * 0.044, part C's stalled fit at 0.657: docs/calibration.md). */
#define XD_CALIB_OFFSET_TOL 0.25

#endif
