/* crossdyn CLI: the measurement commands (docs/measurements.md).
 *
 *   crossdyn sensor SIM.h5 -o REC.h5 [--cycle N] [--set sensor.KEY=VALUE]...
 *
 * `sensor` reruns the pass that SIM.h5 records (a single pass, or the pass
 * at the snapshot of a lifecycle nearest cycle N, from that snapshot's bed
 * stiffness, settlement and wear), with the adaptive solvers sampling at the
 * sensor's rate (their own dense output), and writes what the virtual
 * axle-box sensor would record. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli_impl.h"
#include "cli/measure_cmd.h"
#include "core/number_impl.h"
#include "core/sysmem_impl.h"

static const char sensor_usage[] =
    "usage: crossdyn sensor SIM.h5 -o REC.h5 [--cycle N] [--set KEY=VALUE]...\n"
    "\n"
    "Turn the pass that SIM.h5 records (a single pass; for a lifecycle the\n"
    "pass at the snapshot nearest cycle N, default the last) into an\n"
    "axle-box record like a measured one (docs/measurements.md).\n"
    "\n"
    "  --set sensor.KEY=VALUE   sample_rate, noise, bias, scale_error,\n"
    "                           anti_alias, speed_error, seed, x_start,\n"
    "                           x_end (the measuring run), runs (records of\n"
    "                           independent runs: -o REC-%d.h5)\n"
    "  --set record.KEY=VALUE   crossing, date (attributes of the record)\n"
    "  --cycle N                the snapshot nearest load cycle N\n"
    "  -o REC.h5                the record (written as REC.h5.partial)\n"
    "  --quiet                  no summary\n";

int xd_cli_measure_parse(int argc, char **argv, const char *usage,
                         xd_cli_measure_args *a) {
  memset(a, 0, sizeof *a);
  a->cycle = NAN;
  a->sets = calloc((size_t)argc, sizeof *a->sets);
  a->inputs = calloc((size_t)argc, sizeof *a->inputs);
  if (!a->sets || !a->inputs) {
    fprintf(stderr, "crossdyn: error: out of memory\n");
    return 1;
  }
  for (int i = 2; i < argc; ++i) {
    const char *s = argv[i];
    int last = i + 1 >= argc;
    if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
      fputs(usage, stdout);
      return -1;
    } else if (strcmp(s, "--set") == 0 || strcmp(s, "-s") == 0) {
      if (last) return xd_cli_usage("--set needs section.key=value", NULL, usage);
      a->sets[a->n_sets++] = argv[++i];
    } else if (strcmp(s, "-o") == 0) {
      if (last) return xd_cli_usage("-o needs a file name", NULL, usage);
      a->out = argv[++i];
    } else if (strcmp(s, "--case") == 0) {
      if (last) return xd_cli_usage("--case needs a case file", NULL, usage);
      a->case_path = argv[++i];
    } else if (strcmp(s, "--compare") == 0) {
      if (last) return xd_cli_usage("--compare needs a long-term file", NULL, usage);
      a->compare = argv[++i];
    } else if (strcmp(s, "--cycle") == 0) {
      if (last) return xd_cli_usage("--cycle needs a number", NULL, usage);
      if (xd_number_parse(argv[++i], &a->cycle) != 0 || !(a->cycle >= 0.0))
        return xd_cli_usage("--cycle: expected a cycle count >= 0", argv[i],
                            usage);
    } else if (strcmp(s, "--quiet") == 0 || strcmp(s, "-q") == 0) {
      a->quiet = 1;
    } else if (s[0] == '-' && s[1]) {
      return xd_cli_usage("unknown option", s, usage);
    } else {
      a->inputs[a->n_inputs++] = s;
    }
  }
  if (!a->out) return xd_cli_usage("-o FILE is required", NULL, usage);
  if (a->n_inputs == 0) return xd_cli_usage("no input file given", NULL, usage);
  return 0;
}

void xd_cli_measure_free(xd_cli_measure_args *a) {
  free(a->sets);
  free(a->inputs);
  free(a->cmdline);
}

/* --set of the given sections only (the rest is the file's). */
int xd_cli_apply_sets(xd_case *c, const xd_cli_measure_args *a,
                      const char *const *sections, xd_error *err) {
  for (int i = 0; i < a->n_sets; ++i) {
    const char *s = a->sets[i];
    int ok = 0;
    for (size_t k = 0; sections[k]; ++k) {
      size_t n = strlen(sections[k]);
      ok |= strncmp(s, sections[k], n) == 0 && s[n] == '.';
    }
    if (!ok)
      return xd_error_set(err, XD_ERR_INPUT,
                          "--set '%s': this command takes only the keys of "
                          "[%s%s%s]",
                          s, sections[0], sections[1] ? "] and [" : "",
                          sections[1] ? sections[1] : "");
    XD_TRY(xd_case_set(c, s, err));
  }
  return XD_OK;
}

typedef struct {
  xd_input_record rec;
  xd_case *c;
  xd_params p;
  xd_beam *beam;
  xd_geometry *geom;
  xd_pass *pass;
  double *k, *s;
  xd_record *r;
} sensor_state;

static void sensor_free(sensor_state *S) {
  xd_input_free(&S->rec);
  xd_case_destroy(&S->c);
  xd_beam_destroy(&S->beam);
  xd_geometry_destroy(&S->geom);
  xd_pass_destroy(&S->pass);
  free(S->k);
  xd_record_destroy(&S->r);
}

/* The state of the snapshot nearest the wanted cycle (a lifecycle). */
static int from_snapshot(sensor_state *S, const char *path, double wanted,
                         double *cycle, xd_error *err) {
  size_t n = xd_beam_num_nodes(S->beam);
  S->k = xd_calloc(2 * n, sizeof *S->k, err);
  if (!S->k) return XD_ERR_NOMEM;
  S->s = S->k + n;
  XD_TRY(xd_output_read_snapshot(path, isnan(wanted) ? INFINITY : wanted, n,
                                 cycle, S->k, S->s, err));
  memcpy(xd_beam_stiffness(S->beam), S->k, n * sizeof *S->k);
  xd_geometry_set_cycles(S->geom, *cycle);
  if (S->p.settlement.settlement_in_geometry == XD_SETTLEMENT_GEOMETRY_OFF)
    return XD_OK;
  /* the wheel's path as the lifecycle's pass had it (L7) */
  xd_settlement *st = NULL;
  size_t i_a, i_b;
  XD_TRY(xd_settlement_create_from_params(&S->p, &st, err));
  xd_settlement_window_nodes(st, &i_a, &i_b);
  xd_settlement_destroy(&st);
  double *zp = xd_calloc(n, sizeof *zp, err);
  if (!zp) return XD_ERR_NOMEM;
  int rc = xd_settlement_path(&S->p.settlement, S->beam, i_a, i_b, S->s,
                              zp, err);
  if (rc == XD_OK && xd_beam_is_tensionless(S->beam)) /* B5 */
    rc = xd_settlement_gap(&S->p.settlement, &S->p.track, S->beam, i_a, i_b,
                           S->s, err);
  if (rc == XD_OK)
    rc = xd_geometry_set_settlement(S->geom, n, xd_beam_nodes(S->beam), zp,
                                    err);
  free(zp);
  return rc;
}

/* The pass at the sensor's rate and the record (t, acceleration,
 * position and the resampler's work: about 8 doubles a sample) against 3/4
 * of the machine's memory, before anything is allocated. */
static int check_sensor_memory(const char *sim, const xd_params *p,
                               xd_error *err) {
  const double T = (p->sensor.x_end - p->sensor.x_start) / p->vehicle.speed;
  const double need = xd_params_memory_estimate(p) +
                      (T * p->sensor.sample_rate + 1.0) * 8.0 * sizeof(double);
  const double avail = xd_memory_budget();
  if (need <= avail) return XD_OK;
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s: [sensor] sample_rate = %g Hz over the pass's %g s "
                      "needs about %.3g GiB, more than 3/4 of this machine's "
                      "%.3g GiB; expected a lower rate",
                      sim, p->sensor.sample_rate, T, need / 1073741824.0,
                      avail / 0.75 / 1073741824.0);
}

/* The record of run r: -o itself for one run, else -o with its one %d
 * replaced by r. */
static void run_name(const char *tmpl, long runs, long r, char *out) {
  if (runs <= 1) {
    snprintf(out, XD_PATH_MAX, "%s", tmpl);
    return;
  }
  const char *d = strstr(tmpl, "%d");
  snprintf(out, XD_PATH_MAX, "%.*s%ld%s", (int)(d - tmpl), tmpl, r, d + 2);
}

static int check_run_names(const char *tmpl, long runs, xd_error *err) {
  const char *d = strchr(tmpl, '%'); /* the first %: "%d", and no other */
  if (runs <= 1 || (d && d[1] == 'd' && !strchr(d + 2, '%'))) return XD_OK;
  return xd_error_set(err, XD_ERR_INPUT,
                      "-o %s: [sensor] runs = %ld records need a name with "
                      "one %%d (the run number, e.g. rec-%%d.h5) and no "
                      "other %%",
                      tmpl, runs);
}

static int run_sensor(const xd_cli_measure_args *a, sensor_state *S,
                      xd_error *err) {
  const char *sim = a->inputs[0];
  XD_TRY(xd_input_read(sim, &S->rec, err));
  XD_TRY(xd_case_load_string(S->rec.case_name[0] ? S->rec.case_name : "sim",
                             S->rec.case_text, ".", &S->c, err));
  const char *sections[] = {"sensor", "record", NULL};
  XD_TRY(xd_cli_apply_sets(S->c, a, sections, err));
  XD_TRY(xd_case_resolve(S->c, &S->p, NULL, err));
  const xd_cli_input in[] = {{sim, "is the simulation file"}};
  xd_params *p = &S->p;
  XD_TRY(check_run_names(a->out, p->sensor.runs, err));
  for (long r = 1; r <= p->sensor.runs; ++r) {
    char out[XD_PATH_MAX];
    run_name(a->out, p->sensor.runs, r, out);
    XD_TRY(xd_cli_check_output_against(out, "-o", in, 1, err));
  }
  /* the adaptive solvers sample at the sensor's rate (dense output) */
  const xd_solver_type *type = xd_solver_of(p);
  const int fixed = type && (type->caps & XD_SOLVER_FIXED_STEP);
  if (!fixed) p->solver.output_interval = 1.0 / p->sensor.sample_rate;
  XD_TRY(check_sensor_memory(sim, p, err));
  XD_TRY(xd_beam_create_from_params(&p->track, &S->beam, err));
  XD_TRY(xd_beam_load_gap_table(S->beam, &p->track, sim, S->rec.gap_text,
                                S->rec.gap_len, err));
  XD_TRY(xd_geometry_create_text(&p->geometry, sim, S->rec.table_text,
                                 S->rec.table_len, &S->geom, err));
  double cycle = p->geometry.wear_cycles;
  xd_geometry_set_cycles(S->geom, cycle);
  if (S->rec.cycles_reached >= 0.0)
    XD_TRY(from_snapshot(S, sim, a->cycle, &cycle, err));
  else if (!isnan(a->cycle))
    return xd_error_set(err, XD_ERR_INPUT,
                        "--cycle %g: %s is a single pass, not a lifecycle",
                        a->cycle, sim);
  /* the measuring run (docs/measurements.md; the vehicle's by default),
   * set after the snapshot's path, whose window is the lifecycle's */
  p->vehicle.x_start = p->sensor.x_start;
  p->vehicle.x_end = p->sensor.x_end;
  XD_TRY(xd_pass_create(xd_beam_num_nodes(S->beam), &S->pass, err));
  S->pass->stop = xd_cli_stop_flag();
  XD_TRY(xd_pass_run(p, S->beam, S->geom, S->pass, err));
  xd_sensor_frame fr;
  memset(&fr, 0, sizeof fr);
  fr.dt = fixed ? p->solver.dt * (double)p->output.every
                : p->solver.output_interval;
  fr.x_start = p->vehicle.x_start;
  fr.speed = p->vehicle.speed;
  fr.nose_position = p->geometry.nose_position;
  fr.tonnage = cycle * p->settlement.axle_load;
  snprintf(fr.crossing, sizeof fr.crossing, "%s",
           p->record.crossing[0] ? p->record.crossing : p->name);
  for (long r = 1; r <= p->sensor.runs; ++r) {
    char out[XD_PATH_MAX];
    run_name(a->out, p->sensor.runs, r, out);
    xd_sensor_params sp = p->sensor;
    sp.seed = p->sensor.seed + (r - 1);
    xd_record_destroy(&S->r);
    XD_TRY(xd_sensor_record(S->pass, &sp, &fr, &S->r, err));
    if (p->record.date[0])
      snprintf(S->r->date, sizeof S->r->date, "%s", p->record.date);
    XD_TRY(xd_record_write(out, S->r, a->cmdline, err));
    if (!a->quiet)
      printf("sensor: %zu samples at %.6g Hz, cycle %.0f (%.4g Mt), run %ld "
             "(seed %ld), wrote %s\n",
             S->r->n, S->r->fs, cycle, fr.tonnage / 1e9, r, sp.seed, out);
  }
  return XD_OK;
}

int xd_cli_sensor(int argc, char **argv) {
  xd_cli_measure_args a;
  int code = xd_cli_measure_parse(argc, argv, sensor_usage, &a);
  if (code == 0 && a.n_inputs != 1)
    code = xd_cli_usage("sensor takes one simulation file", NULL, sensor_usage);
  if (code == 0 && !(a.cmdline = xd_cli_join_args(argc, argv))) code = 1;
  if (code == 0) {
    xd_error err;
    xd_error_clear(&err);
    xd_cli_catch_signals();
    sensor_state S;
    memset(&S, 0, sizeof S);
    int rc = run_sensor(&a, &S, &err);
    sensor_free(&S);
    code = rc == XD_OK ? 0 : xd_cli_fail(&err);
  }
  xd_cli_measure_free(&a);
  return code < 0 ? 0 : code;
}
