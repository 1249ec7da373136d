/* crossdyn CLI: calibrate (docs/calibration.md).
 *
 *   crossdyn calibrate CASE CAMP.h5 --fit KEY[,KEY...] [--set KEY=VALUE]...
 *                      -o FIT.h5 [--quiet]     (serial, or under mpirun)
 *
 * --set fit.KEY.min=V / fit.KEY.max=V (SI) bound a fitted key;
 * calibrate.residual=nose|window, calibrate.window_start/end (m from the
 * nose), calibrate.max_iter; every other --set goes to each run's case. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli/cli_impl.h"
#include "cli/measure_cmd.h"
#include "crossdyn/calibrate.h"

int xd_cli_calibrate(int argc, char **argv);

static const char calibrate_usage[] =
    "usage: crossdyn calibrate CASE|default CAMP.h5 --fit KEY[,KEY...] -o FIT.h5\n"
    "                          [--set KEY=VALUE]... [--quiet]\n"
    "Fit numeric case keys so that the simulated campaign (campaign\n"
    "--compare of a lifecycle) matches CAMP.h5 in least squares\n"
    "(Levenberg-Marquardt, cminpack; docs/calibration.md). Writes FIT.h5,\n"
    "the fitted case FIT.ini and the runs in FIT.h5.work/.\n"
    "  --set fit.KEY.min=V, fit.KEY.max=V   bounds (SI numbers)\n"
    "  --set calibrate.residual=nose|window   nose depth series (default) or\n"
    "        the in-band growth over calibrate.window_start..window_end (m)\n"
    "  --set calibrate.max_iter=N             Jacobians (default 20)\n"
    "  --set calibrate.model=auto|sensor|simulated   the model side through\n"
    "        sensor and trajectory as the measurements, or the simulated\n"
    "        growth (--compare); auto (default): sensor for newmark-paper,\n"
    "        simulated for ida, cvode and arkode\n"
    "  --set calibrate.step=H                 forward-difference step in u (0.05)\n"
    "  --set calibrate.tolerance=T            converged when the predicted\n"
    "        Gauss-Newton step is below T in every u (1e-4); else exit 3\n"
    "  --set calibrate.starts=K               K quasi-random starting points\n"
    "        within +-calibrate.start_spread (ln 2) in u, LM from the best\n"
    "  --set calibrate.sigma=\"2 um\"         the standard error of one campaign's\n"
    "        measured value (default: estimated from the residual)\n"
    "  --set section.key=value                any other: every run's case\n";

typedef struct {
  xd_calib_options o;
  const char *out;
  char fit_buf[1024];
  const char **sets;
  size_t n_sets;
  int quiet;
  char work[XD_PATH_MAX + 16];
} cal_args;

/* The runs of calibrate and predict: `crossdyn run` of the case afresh (a
 * stale PATH.partial is claimed and truncated by the output). */
int xd_cli_fresh_runner(void *ctx, const xd_case *c, xd_params *p,
                        const char *path, const char *cmdline, xd_error *err) {
  (void)ctx;
  xd_cli_case_run r = {c, NULL, NULL, path, cmdline, NULL, NULL, 1, 0};
  return xd_cli_run_case(&r, p, err);
}

/* calibrate.model=sensor: `crossdyn sensor` and `crossdyn trajectory` of
 * the run's snapshot, as the measured campaign was made. */
static int chain(void *ctx, const char *life, double cycle,
                 const xd_trajectory_params *band, const char *traj,
                 xd_error *err) {
  (void)ctx;
  char cyc[64], rec[XD_PATH_MAX + 48], b[5][96];
  snprintf(cyc, sizeof cyc, "%.15g", cycle);
  snprintf(rec, sizeof rec, "%s.rec.h5", traj);
  /* the measured campaign's band, not the case's [trajectory] */
  snprintf(b[0], sizeof b[0], "trajectory.lambda_min=%.17g m", band->lambda_min);
  snprintf(b[1], sizeof b[1], "trajectory.lambda_max=%.17g m", band->lambda_max);
  snprintf(b[2], sizeof b[2], "trajectory.order=%ld", band->order);
  snprintf(b[3], sizeof b[3], "trajectory.taper=%.17g", band->taper);
  snprintf(b[4], sizeof b[4], "trajectory.dx=%.17g m", band->dx);
  char *sa[] = {"crossdyn", "sensor", (char *)life, "--cycle", cyc, "-o", rec,
                "--quiet", NULL};
  char *ta[] = {"crossdyn", "trajectory", rec,   "-o",  (char *)traj,
                "--quiet",  "--set",      b[0],  "--set", b[1],
                "--set",    b[2],         "--set", b[3], "--set",
                b[4],       NULL};
  if (xd_cli_sensor(8, sa) != 0)
    return xd_error_set(err, XD_ERR_SOLVER, "calibrate.model=sensor: crossdyn "
                        "sensor %s --cycle %s failed", life, cyc);
  int code = xd_cli_trajectory(16, ta);
  remove(rec);
  if (code != 0)
    return xd_error_set(err, XD_ERR_SOLVER, "calibrate.model=sensor: crossdyn "
                        "trajectory of %s (cycle %s) failed", life, cyc);
  return XD_OK;
}

static int split_fit(cal_args *a, const char *s) {
  if (strlen(s) >= sizeof a->fit_buf)
    return xd_cli_usage("--fit: the key list is too long", NULL,
                        calibrate_usage);
  snprintf(a->fit_buf, sizeof a->fit_buf, "%s", s);
  for (char *t = a->fit_buf; t;) {
    char *comma = strchr(t, ',');
    if (comma) *comma = '\0';
    if (!*t) { /* "a,", ",a", "a,,b" */
      fprintf(stderr, "crossdyn: error: --fit %s: an empty key (a comma at "
              "an end or two in a row); expected KEY[,KEY...]\n", s);
      return XD_CLI_EXIT_USAGE;
    }
    if (a->o.n_fit == XD_CALIB_MAX_PARAMS)
      return xd_cli_usage("--fit: too many keys", s, calibrate_usage);
    a->o.lo[a->o.n_fit] = NAN, a->o.hi[a->o.n_fit] = NAN;
    a->o.fit[a->o.n_fit++] = t;
    t = comma ? comma + 1 : NULL;
  }
  return 0;
}

/* fit.KEY.min/max and calibrate.*: the command's own --set. */
/* --set s (its value v) as a positive number into *d; else usage. */
static int set_positive(const char *s, const char *v, double *d) {
  if (xd_cli_set_number(s, v, d)) return XD_CLI_EXIT_USAGE;
  if (*d > 0.0) return 0;
  fprintf(stderr, "crossdyn: error: --set %s: must be a positive number\n", s);
  return XD_CLI_EXIT_USAGE;
}

static int own_set(cal_args *a, const char *s, int *taken) {
  const char *eq = strchr(s, '=');
  *taken = 0;
  if (!eq) return xd_cli_usage("--set needs KEY=VALUE", s, calibrate_usage);
  if (strncmp(s, "calibrate.", 10) == 0) {
    *taken = 1;
    double x;
    const char *k = s + 10, *v = eq + 1;
    if (strncmp(k, "residual=", 9) == 0 && strcmp(v, "nose") == 0) a->o.residual = XD_CALIB_NOSE;
    else if (strncmp(k, "residual=", 9) == 0 && strcmp(v, "window") == 0) a->o.residual = XD_CALIB_WINDOW;
    else if (strncmp(k, "model=", 6) == 0 && strcmp(v, "sensor") == 0) a->o.chain = chain, a->o.chain_auto = 0;
    else if (strncmp(k, "model=", 6) == 0 && strcmp(v, "simulated") == 0) a->o.chain = NULL, a->o.chain_auto = 0;
    else if (strncmp(k, "model=", 6) == 0 && strcmp(v, "auto") == 0) a->o.chain = chain, a->o.chain_auto = 1;
    else if (strncmp(k, "starts=", 7) == 0) {
      if (xd_cli_set_whole(s, v, 0.0, &x)) return XD_CLI_EXIT_USAGE;
      a->o.starts = (size_t)fmin(x, 1e4);
    }
    else if (strncmp(k, "step=", 5) == 0) return set_positive(s, v, &a->o.step);
    else if (strncmp(k, "tolerance=", 10) == 0) return set_positive(s, v, &a->o.tolerance);
    else if (strncmp(k, "start_spread=", 13) == 0) return set_positive(s, v, &a->o.start_spread);
    else if (strncmp(k, "window_start=", 13) == 0) return xd_cli_set_number(s, v, &a->o.window_start);
    else if (strncmp(k, "window_end=", 11) == 0) return xd_cli_set_number(s, v, &a->o.window_end);
    else if (strncmp(k, "sigma=", 6) == 0) {
      if (xd_cli_set_quantity("calibrate.sigma", v, "m", &a->o.sigma))
        return XD_CLI_EXIT_USAGE;
      if (!(a->o.sigma > 0.0)) {
        fprintf(stderr, "crossdyn: error: --set %s: calibrate.sigma must be "
                "a positive length\n", s);
        return XD_CLI_EXIT_USAGE;
      }
    }
    else if (strncmp(k, "max_iter=", 9) == 0) {
      if (xd_cli_set_whole(s, v, 1.0, &x)) return XD_CLI_EXIT_USAGE;
      a->o.max_iter = (int)fmin(x, 1e6);
    } else {
      fprintf(stderr, "crossdyn: error: --set %s: [calibrate] knows residual "
              "(nose, window), window_start, window_end, max_iter, model (auto, "
              "simulated, sensor), step, tolerance, starts, start_spread, sigma\n", s);
      return XD_CLI_EXIT_USAGE;
    }
    return 0;
  }
  if (strncmp(s, "fit.", 4) != 0) return 0;
  *taken = 1;
  for (size_t j = 0; j < a->o.n_fit; ++j) {
    size_t n = strlen(a->o.fit[j]);
    const char *k = s + 4;
    if (strncmp(k, a->o.fit[j], n) != 0) continue;
    if (strncmp(k + n, ".min=", 5) == 0)
      return xd_cli_set_number(s, eq + 1, &a->o.lo[j]);
    if (strncmp(k + n, ".max=", 5) == 0)
      return xd_cli_set_number(s, eq + 1, &a->o.hi[j]);
  }
  fprintf(stderr, "crossdyn: error: --set %s: expected fit.KEY.min or "
          "fit.KEY.max of a key given to --fit (before it)\n", s);
  return XD_CLI_EXIT_USAGE;
}

static int parse(int argc, char **argv, cal_args *a) {
  const char *pos[2] = {NULL, NULL};
  int np = 0;
  for (int i = 2; i < argc; ++i) {
    const char *s = argv[i];
    int more = i + 1 < argc, taken = 0, code = 0;
    if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
      fputs(calibrate_usage, stdout);
      return -1;
    } else if (strcmp(s, "--fit") == 0 && more) {
      if ((code = split_fit(a, argv[++i]))) return code;
    } else if (strcmp(s, "-o") == 0 && more) {
      a->out = argv[++i];
    } else if (strcmp(s, "--set") == 0 && more) {
      if ((code = own_set(a, argv[++i], &taken))) return code;
      if (!taken) a->sets[a->n_sets++] = argv[i];
    } else if (strcmp(s, "--quiet") == 0) {
      a->quiet = 1;
    } else if (s[0] == '-' || np == 2) {
      return xd_cli_usage("unexpected argument", s, calibrate_usage);
    } else {
      pos[np++] = s;
    }
  }
  if (np < 2) return xd_cli_usage("give CASE (or 'default') and CAMP.h5", NULL, calibrate_usage);
  if (!a->o.n_fit) return xd_cli_usage("--fit KEY[,KEY...] is needed", NULL, calibrate_usage);
  if (!a->out) return xd_cli_usage("-o FIT.h5 is needed", NULL, calibrate_usage);
  a->o.case_path = strcmp(pos[0], "default") == 0 ? NULL : pos[0];
  a->o.camp_path = pos[1];
  return 0;
}

static void ini_name(const char *out, char *ini, size_t n) {
  snprintf(ini, n, "%s", out);
  size_t len = strlen(ini);
  if (len > 3 && strcmp(ini + len - 3, ".h5") == 0) ini[len - 3] = 0;
  strncat(ini, ".ini", n - strlen(ini) - 1);
}

static int calibrate(cal_args *a, char *cmdline, int rank) {
  xd_error err;
  xd_error_clear(&err);
  xd_calibration *c = NULL;
  char ini[XD_PATH_MAX + 8];
  ini_name(a->out, ini, sizeof ini);
  const xd_cli_input in[] = {{a->o.case_path, "is the case file itself"},
                             {a->o.camp_path, "is the campaign file"}};
  int rc = xd_cli_check_output_against(a->out, "-o", in, 2, &err);
  /* the fitted case beside it must not overwrite the case it starts from */
  if (rc == XD_OK)
    rc = xd_cli_check_output_against(ini, "-o, its fitted case (.ini)", in,
                                     2, &err);
  if (rc == XD_OK) rc = xd_calibration_create(&a->o, &c, &err);
  if (rc == XD_OK) {
    xd_cli_catch_signals();
    rc = xd_calibration_run(c, &err);
  }
  if (rc == XD_ERR_SOLVER && c && rank == 0 && xd_calibration_refused(c)) {
    /* where it stopped: FIT.h5 keeps the verdict (status "refused"), no
     * FIT.ini that `run` would take as a fit */
    if (!a->quiet) xd_calibration_print(c, stdout);
    xd_error e2;
    xd_error_clear(&e2);
    if (xd_calibration_write(c, a->out, NULL, cmdline, &e2) == XD_OK) {
      if (!a->quiet)
        printf("  wrote %s (the verdict, status 'refused'; no fit, no %s)\n",
               a->out, ini);
    } else {
      xd_error_context(&err, "%s", e2.msg);
    }
  }
  if (rc == XD_OK && rank == 0) {
    rc = xd_calibration_write(c, a->out, ini, cmdline, &err);
    if (!a->quiet) xd_calibration_print(c, stdout);
    if (rc == XD_OK && !a->quiet) printf("  wrote %s and %s\n", a->out, ini);
  }
  xd_calibration_destroy(&c);
  return rc == XD_OK ? 0 : (rank == 0 ? xd_cli_fail(&err) : xd_cli_exit_code(err.code));
}

int xd_cli_calibrate(int argc, char **argv) {
  cal_args a;
  memset(&a, 0, sizeof a);
  a.o.chain = chain, a.o.chain_auto = 1; /* calibrate.model=auto */
  a.sets = calloc((size_t)argc, sizeof *a.sets);
  if (!a.sets) return 1;
  int code = parse(argc, argv, &a);
  char *cmdline = code ? NULL : xd_cli_join_args(argc, argv);
  if (code == 0 && !cmdline) code = 1;
  if (code == 0) {
    snprintf(a.work, sizeof a.work, "%s.work", a.out);
    a.o.sets = a.sets, a.o.n_sets = a.n_sets, a.o.work_dir = a.work;
    a.o.run = xd_cli_fresh_runner, a.o.stop = xd_cli_stop_flag();
    int rank = 0, mpi = xd_cli_mpi_begin(&argc, &argv, &rank);
    if (mpi) a.o.sweep = xd_cli_mpi_sweep, a.o.barrier = xd_cli_mpi_barrier;
    a.o.progress = rank == 0 && !a.quiet ? stderr : NULL;
    code = calibrate(&a, cmdline, rank);
    xd_cli_mpi_end(mpi);
  }
  free(cmdline);
  free(a.sets);
  return code < 0 ? 0 : code;
}
