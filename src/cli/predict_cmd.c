/* crossdyn CLI: predict (docs/calibration.md, "Prediction").
 *
 *   crossdyn predict FIT.h5|CASE|default --limit nose_settlement=VALUE
 *                    [-o PRED.h5] [--set predict.KEY=VALUE]...
 *                    [--set KEY=VALUE]... [--quiet]   (serial, or mpirun)
 *
 * FIT.h5 (crossdyn calibrate): the fitted case and a band from its
 * covariance; a case: the prediction alone. */
#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli/cli_impl.h"
#include "crossdyn/calibrate.h"
#include "io/h5util_impl.h"
#include "io/units_impl.h"

int xd_cli_predict(int argc, char **argv);

static const char predict_usage[] =
    "usage: crossdyn predict FIT.h5|CASE|default --limit nose_settlement=VALUE\n"
    "                        [-o PRED.h5] [--set KEY=VALUE]... [--quiet]\n"
    "The cycles, tonnage (and years) at which the settlement at the nose\n"
    "reaches VALUE (a length, e.g. \"20 mm\"): a lifecycle of the fitted case\n"
    "of FIT.h5 (crossdyn calibrate) or of CASE, and a band from the fit's\n"
    "covariance (lifecycles at parameter samples, one sweep; docs/\n"
    "calibration.md). Writes PRED.h5 and the runs in PRED.h5.work/.\n"
    "  --set predict.cycles=N           length of the lifecycles (default 10 x\n"
    "        the case's longterm.cycles, at least 1e6)\n"
    "  --set predict.samples=S          parameter samples of the band (20; 0:\n"
    "        none)\n"
    "  --set predict.seed=K             seed of the samples (1)\n"
    "  --set predict.daily_tonnage=Q    traffic, e.g. \"60000 t/day\": years\n"
    "  --set section.key=value          any other: every run's case\n"
    "  --quiet                          no summary\n";

typedef struct {
  xd_predict_options o;
  const char *in, *out, *limit;
  const char **sets;
  size_t n_sets;
  int quiet;
  char work[XD_PATH_MAX + 16];
} pred_args;

static int usage_error(const char *fmt, const char *arg) {
  fprintf(stderr, "crossdyn: error: ");
  fprintf(stderr, fmt, arg);
  fprintf(stderr, "\n");
  return XD_CLI_EXIT_USAGE;
}

/* predict.*: the command's own --set. */
static int own_set(pred_args *a, const char *s, int *taken) {
  const char *eq = strchr(s, '=');
  *taken = 0;
  if (!eq) return xd_cli_usage("--set needs KEY=VALUE", s, predict_usage);
  if (strncmp(s, "predict.", 8) != 0) return 0;
  *taken = 1;
  const char *k = s + 8, *v = eq + 1;
  size_t kl = (size_t)(eq - k);
  double x;
  if (kl == 6 && strncmp(k, "cycles", 6) == 0)
    return xd_cli_set_whole(s, v, 1.0, &a->o.max_cycles);
  if (kl == 7 && strncmp(k, "samples", 7) == 0) {
    if (xd_cli_set_whole(s, v, 0.0, &x)) return XD_CLI_EXIT_USAGE;
    a->o.samples = (size_t)x;
    return 0;
  }
  if (kl == 4 && strncmp(k, "seed", 4) == 0) {
    if (xd_cli_set_whole(s, v, 0.0, &x)) return XD_CLI_EXIT_USAGE;
    a->o.seed = (unsigned long long)x;
    return 0;
  }
  if (kl == 13 && strncmp(k, "daily_tonnage", 13) == 0) {
    if (xd_cli_set_quantity("predict.daily_tonnage", v, "kg/s", &a->o.daily_tonnage))
      return XD_CLI_EXIT_USAGE;
    if (!(a->o.daily_tonnage > 0.0))
      return usage_error("--set %s: expected a traffic > 0", s);
    return 0;
  }
  return usage_error("--set %s: [predict] knows cycles, samples, seed, "
                     "daily_tonnage", s);
}

static int parse_limit(pred_args *a) {
  const char *eq = strchr(a->limit, '=');
  if (!eq || (size_t)(eq - a->limit) != 15 ||
      strncmp(a->limit, "nose_settlement", 15) != 0)
    return usage_error("--limit %s: expected nose_settlement=VALUE (a length)",
                       a->limit);
  a->o.quantity = XD_PREDICT_NOSE_SETTLEMENT;
  if (xd_cli_set_quantity("--limit nose_settlement", eq + 1, "m", &a->o.limit))
    return XD_CLI_EXIT_USAGE;
  if (!(a->o.limit > 0.0))
    return usage_error("--limit %s: expected a length > 0", a->limit);
  return 0;
}

static int parse(int argc, char **argv, pred_args *a) {
  a->o.samples = 20;
  for (int i = 2; i < argc; ++i) {
    const char *s = argv[i];
    int more = i + 1 < argc, taken = 0, code = 0;
    if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
      fputs(predict_usage, stdout);
      return -1;
    } else if (strcmp(s, "--limit") == 0 && more) {
      a->limit = argv[++i];
    } else if (strncmp(s, "--limit=", 8) == 0) {
      a->limit = s + 8;
    } else if (strcmp(s, "-o") == 0 && more) {
      a->out = argv[++i];
    } else if (strncmp(s, "--output=", 9) == 0) {
      a->out = s + 9;
    } else if ((strcmp(s, "--set") == 0 && more) || strncmp(s, "--set=", 6) == 0) {
      const char *v = s[5] == '=' ? s + 6 : argv[++i];
      if ((code = own_set(a, v, &taken))) return code;
      if (!taken) a->sets[a->n_sets++] = v;
    } else if (strcmp(s, "--quiet") == 0 || strcmp(s, "-q") == 0) {
      a->quiet = 1;
    } else if (s[0] == '-' || a->in) {
      return xd_cli_usage("unexpected argument", s, predict_usage);
    } else {
      a->in = s;
    }
  }
  if (!a->in)
    return xd_cli_usage("give FIT.h5, a case or 'default'", NULL, predict_usage);
  if (!a->limit)
    return xd_cli_usage("--limit nose_settlement=VALUE is needed", NULL,
                        predict_usage);
  return parse_limit(a);
}

/* FIT.h5 (an HDF5 file), a case, or the embedded default case. */
static int classify(pred_args *a) {
  if (strcmp(a->in, "default") == 0) return 0;
  struct stat st;
  if (stat(a->in, &st) != 0)
    return usage_error("%s: no such file", a->in);
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  int h5 = H5Fis_hdf5(a->in) > 0;
  xd_h5_quiet_end(&q);
  if (h5) a->o.fit_path = a->in;
  else a->o.case_path = a->in;
  return 0;
}

static int predict(pred_args *a, const char *cmdline, int rank) {
  xd_error err;
  xd_error_clear(&err);
  xd_prediction *p = NULL;
  const xd_cli_input in[] = {{a->in, "is the input file (FIT.h5 or CASE)"}};
  int rc = a->out ? xd_cli_check_output_against(a->out, "-o", in, 1, &err)
                  : XD_OK;
  if (rc == XD_OK) rc = xd_prediction_create(&a->o, &p, &err);
  if (rc == XD_OK) {
    xd_cli_catch_signals();
    rc = xd_prediction_run(p, &err);
  }
  if (rc == XD_OK && rank == 0) {
    if (a->out) rc = xd_prediction_write(p, a->out, cmdline, &err);
    if (!a->quiet) xd_prediction_print(p, stdout);
    if (rc == XD_OK && a->out && !a->quiet) printf("  wrote %s\n", a->out);
  }
  xd_prediction_destroy(&p);
  return rc == XD_OK ? 0
                     : (rank == 0 ? xd_cli_fail(&err) : xd_cli_exit_code(err.code));
}

int xd_cli_predict(int argc, char **argv) {
  pred_args a;
  memset(&a, 0, sizeof a);
  a.sets = calloc((size_t)argc, sizeof *a.sets);
  if (!a.sets) return 1;
  int code = parse(argc, argv, &a);
  if (code == 0) code = classify(&a);
  char *cmdline = code ? NULL : xd_cli_join_args(argc, argv);
  if (code == 0 && !cmdline) code = 1;
  if (code == 0) {
    snprintf(a.work, sizeof a.work, "%s.work", a.out ? a.out : "predict");
    a.o.sets = a.sets, a.o.n_sets = a.n_sets, a.o.work_dir = a.work;
    a.o.run = xd_cli_fresh_runner, a.o.stop = xd_cli_stop_flag();
    int rank = 0, mpi = xd_cli_mpi_begin(&argc, &argv, &rank);
    if (mpi) a.o.sweep = xd_cli_mpi_sweep, a.o.barrier = xd_cli_mpi_barrier;
    a.o.progress = rank == 0 && !a.quiet ? stderr : NULL;
    code = predict(&a, cmdline, rank);
    xd_cli_mpi_end(mpi);
  }
  free(cmdline);
  free(a.sets);
  return code < 0 ? 0 : code;
}
