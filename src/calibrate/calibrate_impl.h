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
  double step;
  int max_iter, iteration, n_sweeps, info, rc, has_jac;
  size_t n_runs;
  xd_error err;
  double *f, *J;               /* m; m x n column-major, in u */
  double u_jac[XD_CALIB_NMAX];
  double theta[XD_CALIB_NMAX], se[XD_CALIB_NMAX];
  double cov[XD_CALIB_NMAX * XD_CALIB_NMAX], corr[XD_CALIB_NMAX * XD_CALIB_NMAX];
  double cond, s2;
  int has_cov;
  char verdict[1024];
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

#endif
