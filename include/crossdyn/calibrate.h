/* crossdyn: calibration of case keys to measured campaigns, and the
 * prediction of the tonnage at a maintenance limit (issue #13,
 * docs/calibration.md).
 *
 * A calibration fits n numeric case keys ("section.key") so that the
 * simulated campaign of a lifecycle (xd_campaign_compare, the same
 * band-pass as `campaign --compare`) matches the measured one (CAMP.h5,
 * rebuilt from its trajectory files) in least squares: Levenberg-Marquardt
 * (cminpack lmder) in internal coordinates u (u = log|theta| for a key of
 * one sign, theta / |theta_0| otherwise), bounds by clamping, each residual
 * evaluation a lifecycle run, the forward-difference Jacobian's columns one
 * sweep (include/crossdyn/sweep.h). All values SI. */
#ifndef CROSSDYN_CALIBRATE_H
#define CROSSDYN_CALIBRATE_H

#include "crossdyn/export.h"

#include <stddef.h>
#include <stdio.h>

#include "crossdyn/error.h"
#include "crossdyn/sweep.h"

#ifdef __cplusplus
extern "C" {
#endif

#define XD_CALIB_MAX_PARAMS 8

/* ---- the arithmetic (src/calibrate/calib_math.c) ---- */

/* One fitted key's internal coordinate: log-scaled (u = log(theta/sign))
 * or linear (u = theta / scale). */
typedef struct {
  int log_scaled;
  double sign;   /* +1 or -1 (log-scaled) */
  double scale;  /* > 0 (linear) */
  double lo, hi; /* bounds in theta (-inf/+inf when none) */
  double theta0, u0; /* the starting point: to_theta(u0) is theta0 exactly
                        (exp(log(theta0)) is not) */
} xd_calib_map;

/* The map of a key whose value is theta0 within [lo, hi]: log-scaled when
 * the interval has one sign (lo >= 0 or hi <= 0) and theta0 != 0. */
XD_API void xd_calib_map_init(xd_calib_map *m, double theta0, double lo, double hi);
XD_API double xd_calib_to_u(const xd_calib_map *m, double theta);
/* theta of u, clamped to [lo, hi]. */
XD_API double xd_calib_to_theta(const xd_calib_map *m, double u);
/* d theta / d u at u (the chain rule of the covariance). */
XD_API double xd_calib_dtheta_du(const xd_calib_map *m, double u);

/* Generalised least squares for residuals relative to a first campaign
 * (docs/calibration.md, "Statistics"): f holds m campaigns of per values
 * each (f[k per + j]); every column j over k is multiplied in place by
 * (I + 1 1^T)^(-1/2) = I + b 1 1^T, b = (1/sqrt(1 + m) - 1)/m. */
XD_API void xd_calib_whiten(double *f, size_t m, size_t per);

/* The normal matrix A = J^T J (n x n, row-major) of the Jacobian J
 * (column j at J + j ldj, m residuals). */
XD_API void xd_calib_jtj(const double *J, size_t m, size_t n, size_t ldj,
                         double *A);
/* cov = s2 (J^T J)^-1 of the m x n Jacobian J (column-major, leading
 * dimension ldj >= m); XD_ERR_SOLVER when J^T J is not positive definite
 * (the parameters cannot be told apart at all). */
XD_API int xd_calib_covariance(const double *J, size_t m, size_t n, size_t ldj,
                               double s2, double *cov, xd_error *err);
/* The Gauss-Newton step p = -(J^T J)^-1 J^T f of the residual f (m) with
 * the Jacobian J (as xd_calib_covariance's): the least-squares solution of
 * J p = -f. XD_ERR_SOLVER when J^T J is not positive definite. */
XD_API int xd_calib_gauss_newton(const double *J, size_t m, size_t n,
                                 size_t ldj, const double *f, double *p,
                                 xd_error *err);
/* corr_ij = cov_ij / sqrt(cov_ii cov_jj). */
XD_API void xd_calib_correlation(const double *cov, size_t n, double *corr);
/* Eigenvalues of the symmetric n x n matrix a (LAPACK dsyev), ascending;
 * NaN when a has a non-finite entry. */
XD_API void xd_calib_eigen_sym(const double *a, size_t n, double *lambda);
/* The 2-norm condition number of the symmetric positive definite a
 * (largest over smallest eigenvalue; inf when singular). */
XD_API double xd_calib_condition(const double *a, size_t n);
/* Lower Cholesky factor L of the symmetric n x n a (L L^T = a; LAPACK
 * dpotrf); XD_ERR_SOLVER when not positive definite, or when a pivot L_jj^2
 * is below 1e-14 a_jj (numerically singular). */
XD_API int xd_calib_cholesky(const double *a, size_t n, double *L, xd_error *err);

/* The first crossing of limit by y(x) over n points (x increasing),
 * linear in log(x) between points; 0 with *x_at = x there, or -1 when not
 * reached. A limit reached at the first point gives x[0]. */
XD_API int xd_calib_crossing(const double *x, const double *y, size_t n,
                             double limit, double *x_at);

/* The prediction band of S samples at the level (e.g. 0.9): the ranks
 * lo < hi (1-based, hi = S + 1 - lo) of the order statistics that bracket
 * a further draw of the same distribution with probability
 * (hi - lo) / (S + 1), whatever the distribution; lo = floor(level' (S + 1))
 * with level' = (1 - level) / 2, at least 1. Returns that coverage, below
 * the level when S + 1 < 2 / (1 - level) (fewer than 19 samples at 0.9);
 * 0 with lo = hi = 0 when S < 2. */
XD_API double xd_calib_band_ranks(size_t S, double level, size_t *lo,
                                  size_t *hi);

/* Standard normal deviates (Box-Muller on a 64-bit LCG seeded by *state). */
XD_API double xd_calib_normal(unsigned long long *state);

/* ---- the fit ---- */

typedef enum {
  XD_CALIB_NOSE = 0,   /* the nose depth series D_k, k >= 2 */
  XD_CALIB_WINDOW = 1  /* the in-band growth d_k(x), k >= 2, x from the nose
                          in [window_start, window_end] */
} xd_calib_residual;

/* Runs cases as a sweep: xd_sweep_run or xd_sweep_run_mpi. */
typedef int (*xd_calib_sweep_fn)(const xd_sweep *sw, const xd_sweep_options *o,
                                 xd_sweep_result *res, xd_error *err);

/* The measured chain applied to a run (calibrate.model=sensor): the pass
 * of the lifecycle file life at the snapshot nearest cycle through the
 * sensor and the trajectory (`crossdyn sensor`, `crossdyn trajectory`) in
 * band, the measured campaign's, written to traj. */
typedef int (*xd_calib_chain_fn)(void *ctx, const char *life, double cycle,
                                 const xd_trajectory_params *band,
                                 const char *traj, xd_error *err);

typedef struct {
  const char *case_path;          /* NULL: the embedded default case */
  const char *camp_path;          /* CAMP.h5 */
  size_t n_fit;
  const char *fit[XD_CALIB_MAX_PARAMS]; /* "section.key" */
  double lo[XD_CALIB_MAX_PARAMS], hi[XD_CALIB_MAX_PARAMS]; /* NaN: the
                                                              key's range */
  const char *const *sets;        /* overrides of every run */
  size_t n_sets;
  xd_calib_residual residual;
  double window_start, window_end; /* m from the nose (XD_CALIB_WINDOW) */
  const char *work_dir;           /* the sweeps' directories (created) */
  xd_sweep_runner run;            /* the path of `crossdyn run` */
  void *run_ctx;
  xd_calib_sweep_fn sweep;        /* NULL: xd_sweep_run */
  void (*barrier)(void);          /* after each sweep (MPI), or NULL */
  int max_iter;                   /* Jacobians (0: 20) */
  double step;                    /* forward-difference step in u (0: 0.05) */
  size_t starts;                  /* quasi-random starting points evaluated
                                     (one sweep, with the start) before LM,
                                     which starts from the best (0: none) */
  double start_spread;            /* their half-width in u (0: ln 2, a
                                     factor 2 for a log-scaled key) */
  double tolerance;               /* converged when the Gauss-Newton step
                                     predicted at an accepted point is below
                                     this in every u (0: 1e-4) */
  double sigma;                   /* the standard error of one campaign's
                                     measured value (m); 0: estimated from
                                     the residual, s^2 = SSR / (m - n) */
  xd_calib_chain_fn chain;        /* NULL: the simulated in-band growth
                                     (campaign --compare); else the model
                                     side through the measured chain */
  void *chain_ctx;
  int chain_auto;                 /* calibrate.model=auto: the chain only
                                     for a fixed-step solver (newmark-
                                     paper, whose wheel acceleration lacks
                                     the convective terms: its chain reads
                                     the nose growth 17.6 % low); the
                                     simulated growth for ida, cvode and
                                     arkode (round trip -1.0 %,
                                     validation/campaign_roundtrip.py) */
  FILE *progress;                 /* a line per iteration, or NULL */
  const volatile sig_atomic_t *stop;
} xd_calib_options;

typedef struct xd_calibration xd_calibration;

/* Check the options (keys known and numeric, bounds, the campaign file,
 * the base case): XD_ERR_INPUT naming the file and the key, or the dataset
 * and row. Nothing is run. */
XD_API int xd_calibration_create(const xd_calib_options *o, xd_calibration **out,
                                 xd_error *err);
XD_API void xd_calibration_destroy(xd_calibration **c);
/* The fit: LM to convergence, then the Jacobian at the solution and the
 * statistics. XD_ERR_SOLVER (exit 3) with the verdict in words when the
 * result is no fit: LM stopped short of a minimum, J^T J singular or
 * near-singular (condition number of the correlation above
 * XD_CALIB_COND_MAX), or a key at a bound of its range. */
XD_API int xd_calibration_run(xd_calibration *c, xd_error *err);
/* 1 when xd_calibration_run's result is no fit (its record may still be
 * written as FIT.h5, /fit attribute status = "refused", without FIT.ini). */
XD_API int xd_calibration_refused(const xd_calibration *c);
/* The largest condition number of the correlation matrix of a fit
 * (|correlation| about 0.99998 for two keys). */
#define XD_CALIB_COND_MAX 1e5
/* The summary (values, standard errors, correlation, identifiability). */
XD_API void xd_calibration_print(const xd_calibration *c, FILE *f);
/* FIT.h5 and the fitted case as INI (ini_path, or NULL), each written as
 * NAME.partial and renamed when both are written, FIT.h5 first; on failure
 * the .partial files are removed and the files there were stay. */
XD_API int xd_calibration_write(const xd_calibration *c, const char *path,
                                const char *ini_path, const char *cmdline,
                                xd_error *err);
XD_API size_t xd_calibration_num_params(const xd_calibration *c);
XD_API double xd_calibration_value(const xd_calibration *c, size_t j);
XD_API double xd_calibration_std_error(const xd_calibration *c, size_t j);
XD_API double xd_calibration_correlation(const xd_calibration *c, size_t i,
                                         size_t j);

/* ---- the prediction (src/calibrate/predict.c, `crossdyn predict`) ---- */

/** The largest nose-settlement limit (m): deeper than any ballast layer
 * under a crossing (docs/calibration.md, "Prediction"). */
#define XD_PREDICT_LIMIT_MAX 1.0

/** What a maintenance limit is set on. */
typedef enum {
  XD_PREDICT_NOSE_SETTLEMENT = 0 /**< settlement at the node nearest the
                                      nose (m), as a sweep's index */
} xd_predict_quantity;

/** Options of a prediction: a lifecycle of the fitted case (FIT.h5, or a
 * case without a band) long enough to reach the limit, and the same at
 * parameter samples drawn from the fit's covariance (in the fit's internal
 * coordinates u), all as one sweep. */
typedef struct {
  const char *fit_path;          /**< FIT.h5 of `calibrate`, or NULL */
  const char *case_path;         /**< without fit_path: a case (NULL: the
                                      embedded default case) */
  const char *const *sets;       /**< overrides of every run */
  size_t n_sets;
  xd_predict_quantity quantity;
  double limit;                  /**< SI (m) */
  double max_cycles;             /**< 0: 10 x the case's longterm.cycles,
                                      at least 1e6 */
  size_t samples;                /**< band samples (0: no band; ignored
                                      without a fit) */
  unsigned long long seed;       /**< of the samples (0: 1) */
  double daily_tonnage;          /**< kg/s (0: no years) */
  const char *work_dir;          /**< the sweep's directory (created) */
  xd_sweep_runner run;           /**< the path of `crossdyn run` */
  void *run_ctx;
  xd_calib_sweep_fn sweep;       /**< NULL: xd_sweep_run */
  void (*barrier)(void);         /**< after the sweep (MPI), or NULL */
  FILE *progress;                /**< a line when the runs start, or NULL */
  const volatile sig_atomic_t *stop;
} xd_predict_options;

typedef struct xd_prediction xd_prediction;

/** Read FIT.h5 (its /fit/case, values, covariance, bounds, campaigns) or the
 * case, check the limit and draw the samples: XD_ERR_INPUT naming the file
 * and dataset or key. Nothing is run. */
XD_API int xd_prediction_create(const xd_predict_options *o,
                                xd_prediction **out, xd_error *err);
XD_API void xd_prediction_destroy(xd_prediction **p);
/** The runs (one sweep) and the crossings of the limit. */
XD_API int xd_prediction_run(xd_prediction *p, xd_error *err);
/** The summary: the cycles, tonnage (and years) at the limit, the band. */
XD_API void xd_prediction_print(const xd_prediction *p, FILE *f);
/** PRED.h5 (as .partial, renamed). */
XD_API int xd_prediction_write(const xd_prediction *p, const char *path,
                               const char *cmdline, xd_error *err);
/** Cycles at the limit for the fitted parameters (NAN: not reached). */
XD_API double xd_prediction_cycles(const xd_prediction *p);
/** The band of the cycles at the limit: the order statistics of the
 * samples' crossings of xd_calib_band_ranks at 0.9 (with 20 samples their
 * smallest and largest: probability 19/21); hi = inf when that sample does
 * not reach the limit; both NAN without samples. */
XD_API void xd_prediction_band(const xd_prediction *p, double *lo,
                               double *hi);

#ifdef __cplusplus
}
#endif
#endif
