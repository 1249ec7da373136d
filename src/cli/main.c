/* crossdyn: the command line.
 *
 *   crossdyn run    [CASE] [--set section.key=value]... [-o FILE] [--quiet]
 *                   [--restart FILE] [--stats]
 *   crossdyn check  [CASE] [--set ...] [--quiet]
 *   crossdyn static [CASE] [--set ...] [-o FILE] [--quiet]
 *   crossdyn case   FILE.h5
 *   crossdyn rerun  FILE.h5 -o NEW.h5 [--quiet] [--stats]
 *   crossdyn converge [CASE] --dx|--dt|--rtol LIST [...] (src/cli/converge.c)
 *   crossdyn sweep SWEEP.ini -o DIR [--list] [--case N] (src/cli/sweep_cmd.c)
 *   crossdyn keys
 *   crossdyn --help | --version | -V | COMMAND --help
 *   every --option VALUE may be written --option=VALUE (--output=FILE)
 *   a usage error prints the command's own usage (exit 2); --quiet is
 *   accepted by every command
 *
 * Exit codes (cli_impl.h): 0 ok, 1 internal error, 2 bad input or usage,
 * 3 solver failure, 4 I/O failure, 130/143 after SIGINT/SIGTERM. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli/compare_cmd.h"
#include "cli/converge.h"
#include "cli/measure_cmd.h"
#include "core/clock_impl.h"
#include "cli/cli_impl.h"
#include "crossdyn/crossdyn.h"


static const char usage_text[] =
    "usage: crossdyn <command> [options]\n"
    "\n"
    "commands:\n"
    "  run [CASE]     run one wheel pass and write HDF5 (default case: the\n"
    "                 embedded reference.ini); with [longterm]\n"
    "                 cycles > 0 the settlement loop over the cycles\n"
    "  check [CASE]   validate the case and print the resolved SI parameters\n"
    "  static [CASE]  static deflection under the wheel load at x_start\n"
    "  case FILE      print the resolved case that FILE (an output) was run\n"
    "                 with, as a case file\n"
    "  rerun FILE -o NEW\n"
    "                 run FILE's case again from FILE alone (its geometry\n"
    "                 table is embedded): NEW's datasets equal FILE's\n"
    "  converge [CASE] --dx|--dt|--rtol LIST\n"
    "                 one pass per value; CSV, Markdown and PNG of the\n"
    "                 differences and observed orders (converge --help)\n"
    "  sensor SIM.h5 -o REC.h5 [--cycle N]\n"
    "                 the virtual axle-box sensor: a pass as a measured\n"
    "                 record (sensor --help)\n"
    "  campaign TRAJ1.h5 TRAJ2.h5 ... -o CAMP.h5 [--compare LIFE.h5]\n"
    "                 settlement growth over tonnage (campaign --help)\n"
    "  trajectory REC.h5|REC.csv -o TRAJ.h5 [--case CASE]\n"
    "                 the wheel trajectory of an axle-box record\n"
    "  compare REF.h5 OTHER [-o CMP.h5] [--tolerance KEY=VALUE]...\n"
    "                 norms of a pass (crossdyn HDF5 or CSV) against a\n"
    "                 reference (compare --help)\n"
    "  sweep SWEEP.ini -o DIR [--list] [--case N]\n"
    "                 many cases from a sweep file, serial or under mpirun\n"
    "                 (sweep --help; docs/sweeps.md)\n"
    "  calibrate CASE CAMP.h5 --fit KEY[,KEY...] -o FIT.h5\n"
    "                 fit case keys to measured campaigns (calibrate --help)\n"
    "  predict FIT.h5|CASE --limit nose_settlement=VALUE [-o PRED.h5]\n"
    "                 cycles and tonnage at a maintenance limit, with a band\n"
    "                 (predict --help)\n"
    "  keys           print the Markdown reference of every case key\n"
    "\n"
    "options (run, check, static; rerun takes -o, --quiet and --stats):\n"
    "  --set section.key=value   override a key (repeatable), e.g.\n"
    "                            --set \"vehicle.speed=120 km/h\"\n"
    "  -o FILE, --output=FILE    output file (default: output.file of the "
    "case);\n"
    "                            written as FILE.partial, renamed on success\n"
    "  --restart FILE            run: continue a long-term run (FILE.partial\n"
    "                            of an interrupted one, or FILE itself to\n"
    "                            more cycles); the case must be FILE's\n"
    "  --stats                   run: the solver's counters after the run\n"
    "  --quiet                   no summary on stdout, no progress on stderr\n"
    "                            (progress is drawn on a terminal only;\n"
    "                            every command takes it)\n"
    "  --help, --version, -V     (COMMAND --help: that command's usage)\n"
    "  every --option VALUE is also accepted as --option=VALUE\n"
    "\n"
    "exit status: 0 ok, 1 internal error, 2 bad input or usage, 3 solver\n"
    "failure, 4 I/O failure, 130 after SIGINT, 143 after SIGTERM\n";

/* `crossdyn COMMAND --help` of the commands main.c runs itself. */
static const char run_usage[] =
    "usage: crossdyn run [CASE] [--set section.key=value]... [-o FILE]\n"
    "                    [--restart FILE] [--stats] [--quiet]\n"
    "\n"
    "One wheel pass of CASE (default: the embedded reference.ini) to\n"
    "HDF5; with [longterm] cycles > 0 the settlement loop over the cycles.\n"
    "\n"
    "  --set section.key=value   override a key (repeatable; crossdyn keys)\n"
    "  -o FILE, --output=FILE    output (default: [output] file), written as\n"
    "                            FILE.partial and renamed on success\n"
    "  --restart FILE            continue a long-term run (FILE.partial of an\n"
    "                            interrupted one, or FILE to more cycles)\n"
    "  --stats                   after the run, the integrator's counters\n"
    "                            (steps, residual and Jacobian evaluations,\n"
    "                            nonlinear iterations, failures; a lifecycle:\n"
    "                            of its last pass, and its passes and jumps)\n"
    "  --quiet                   no summary on stdout, no progress on stderr\n"
    "                            (warnings and errors stay on stderr)\n"
    "\n"
    "Progress is drawn on standard error when it is a terminal. Exit status:\n"
    "0 ok, 1 internal, 2 bad input, 3 solver, 4 I/O, 130/143 signals.\n";
static const char check_usage[] =
    "usage: crossdyn check [CASE] [--set section.key=value]... [--quiet]\n"
    "\n"
    "Validate CASE and print the resolved parameters in SI units and the\n"
    "derived quantities (cells, critical speed, time steps, memory). Exit\n"
    "status 0 when the case is valid, 2 otherwise. --quiet: print nothing\n"
    "but warnings and errors (on stderr); the exit status tells.\n";
static const char static_usage[] =
    "usage: crossdyn static [CASE] [--set section.key=value]... [-o FILE]\n"
    "                       [--quiet]\n"
    "\n"
    "The static deflection under the wheel load at x_start, to FILE's\n"
    "/static/deflection (-o FILE or --output=FILE; default [output] file).\n";
static const char case_usage[] =
    "usage: crossdyn case FILE.h5 [--quiet]\n"
    "\n"
    "Print the resolved case FILE (a crossdyn output) was run with, as a\n"
    "case file, on standard output (also with --quiet: it is the output).\n";
static const char rerun_usage[] =
    "usage: crossdyn rerun FILE.h5 -o NEW.h5 [--stats] [--quiet]\n"
    "\n"
    "Run FILE's case again from FILE alone (its geometry table is embedded);\n"
    "NEW's datasets equal FILE's. -o NEW.h5 or --output=NEW.h5; --stats and\n"
    "--quiet as for run.\n";
static const char keys_usage[] =
    "usage: crossdyn keys [--quiet]\n"
    "\n"
    "Print the Markdown reference of every case key (docs/cases.md): kind,\n"
    "SI unit, default, range and meaning (also with --quiet: it is the\n"
    "output).\n";

static const char *command_usage(const char *cmd) {
  static const char *const names[] = {"run",  "check", "static",
                                      "case", "rerun", "keys"};
  static const char *const texts[] = {run_usage,  check_usage, static_usage,
                                      case_usage, rerun_usage, keys_usage};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i)
    if (strcmp(cmd, names[i]) == 0) return texts[i];
  return usage_text;
}

typedef struct {
  const char *command;
  const char *case_path; /* NULL = embedded default; rerun/case: FILE.h5 */
  const char *out_path;  /* -o */
  const char **sets;
  int n_sets;
  int quiet, stats;
  const char *restart; /* --restart FILE */
} cli_args;

static int option_value(int argc, char **argv, int *i, const char *what,
                        const char *usage, const char **dst) {
  if (*i + 1 >= argc) return xd_cli_usage(what, NULL, usage);
  *dst = argv[++*i];
  return 0;
}

/* Parse options after the command; returns 0 or an exit code. */
static int parse_args(int argc, char **argv, cli_args *a) {
  const char *usage = command_usage(a->command);
  for (int i = 2; i < argc; ++i) {
    const char *s = argv[i];
    int code = 0;
    if (strcmp(s, "--set") == 0 || strcmp(s, "-s") == 0) {
      code = option_value(argc, argv, &i, "--set needs section.key=value",
                          usage, &a->sets[a->n_sets]);
      if (!code) a->n_sets++;
    } else if (strncmp(s, "--set=", 6) == 0) {
      a->sets[a->n_sets++] = s + 6;
    } else if (strcmp(s, "-o") == 0 || strcmp(s, "--output") == 0) {
      code = option_value(argc, argv, &i, "-o needs a file name", usage,
                          &a->out_path);
    } else if (strcmp(s, "--restart") == 0) {
      code = option_value(argc, argv, &i, "--restart needs a file", usage,
                          &a->restart);
    } else if (strcmp(s, "--quiet") == 0 || strcmp(s, "-q") == 0) {
      a->quiet = 1;
    } else if (strcmp(s, "--stats") == 0) {
      a->stats = 1;
    } else if (s[0] == '-' && s[1]) {
      code = xd_cli_usage("unknown option", s, usage);
    } else if (!a->case_path) {
      a->case_path = s;
    } else {
      code = xd_cli_usage(strcmp(a->command, "case") == 0 ||
                                  strcmp(a->command, "rerun") == 0
                              ? "more than one file given"
                              : "more than one case file given",
                          s, usage);
    }
    if (code) return code;
  }
  return 0;
}

/* What each command accepts. */
static int check_args(const cli_args *a) {
  const char *cmd = a->command;
  int is_run = strcmp(cmd, "run") == 0, is_rerun = strcmp(cmd, "rerun") == 0,
      is_case = strcmp(cmd, "case") == 0;
  const char *usage = command_usage(cmd);
  if (a->restart && !is_run)
    return xd_cli_usage("--restart is for run only", NULL, usage);
  if (strcmp(cmd, "check") == 0 && a->out_path)
    return xd_cli_usage("check writes no file: -o is not accepted", NULL,
                        usage);
  if ((is_rerun || is_case) && !a->case_path)
    return xd_cli_usage(is_case ? "case needs an output file (HDF5)"
                                : "rerun needs an output file (HDF5)",
                        NULL, usage);
  if ((is_rerun || is_case) && a->n_sets)
    return xd_cli_usage("--set is not accepted: the case is the file's", NULL,
                        usage);
  if (is_case && a->out_path)
    return xd_cli_usage("case prints to stdout: -o is not accepted", NULL,
                        usage);
  if (a->stats && !is_run && !is_rerun)
    return xd_cli_usage("--stats is for run and rerun (static solves one "
                        "linear system, with no integrator to count)",
                        NULL, usage);
  if (is_rerun && !a->out_path)
    return xd_cli_usage("rerun needs -o NEW.h5", NULL, usage);
  return 0;
}


/* What one run builds: the beam, the geometry, the pass, the file. */
typedef struct {
  xd_beam *beam;
  xd_geometry *geom;
  xd_pass *pass;
  xd_output *out;
} run_objs;

typedef struct {
  xd_case *c;
  xd_input_record rec; /* rerun: what the file records */
  run_objs o;
  double *z;
  char *cmdline;
} cli_state;

/* rerun: the record whose embedded tables the run takes; NULL otherwise
 * (the tables are read from the files the case names). */
static const xd_input_record *rerun_rec(const cli_state *s) {
  return s->rec.case_text ? &s->rec : NULL;
}

/* load -> --set -> resolve (warnings to stderr); rerun: the file's case. */
static int load_case(const cli_args *a, cli_state *s, xd_params *p,
                     xd_error *err) {
  int rc;
  if (strcmp(a->command, "rerun") == 0) {
    XD_TRY(xd_input_read(a->case_path, &s->rec, err));
    char source[XD_PATH_MAX + 16];
    snprintf(source, sizeof source, "%s:/input/case", a->case_path);
    rc = xd_case_load_string(s->rec.case_name[0] ? s->rec.case_name : "rerun",
                             s->rec.case_text, ".", &s->c, err);
    if (rc == XD_OK) xd_case_set_source(s->c, source);
  } else {
    rc = a->case_path ? xd_case_load_file(a->case_path, &s->c, err)
                      : xd_case_load_default(&s->c, err);
  }
  for (int i = 0; rc == XD_OK && i < a->n_sets; ++i)
    rc = xd_case_set(s->c, a->sets[i], err);
  if (rc == XD_OK) rc = xd_case_resolve(s->c, p, stderr, err);
  return rc;
}

static void print_summary(const xd_pass *pass, const xd_beam *beam,
                          double wall, const char *path) {
  size_t i_f = 0, i_q = 0;
  for (size_t i = 1; i < pass->n_t; ++i)
    if (pass->contact_force[i] > pass->contact_force[i_f]) i_f = i;
  for (size_t p = 1; p < pass->n_nodes; ++p)
    if (pass->support_load_max[p] > pass->support_load_max[i_q]) i_q = p;
  if (pass->n_t)
    printf("peak contact force  %.2f kN at x = %.3f m (t = %.4f s)\n",
           1e-3 * pass->contact_force[i_f], pass->x_contact[i_f],
           pass->t[i_f]);
  if (pass->n_nodes)
    printf("max support load    %.2f kN/m at x = %.3f m\n",
           1e-3 * pass->support_load_max[i_q], xd_beam_x(beam, i_q));
  printf("time steps          %ld\n", pass->n_steps);
  printf("wall time           %.3f s\n", wall);
  printf("wrote %s\n", path);
}

static void objs_free(run_objs *o) {
  xd_output_abort(&o->out, 0); /* only a failed run still has it open */
  xd_pass_destroy(&o->pass);
  xd_geometry_destroy(&o->geom);
  xd_beam_destroy(&o->beam);
}

static void cleanup(cli_state *s) {
  objs_free(&s->o);
  xd_case_destroy(&s->c);
  xd_input_free(&s->rec);
  free(s->z);
  free(s->cmdline);
}

static int create_output(cli_state *s, const xd_params *p, const char *path,
                         xd_error *err) {
  return xd_cli_create_output(path, s->c, s->rec.case_file, p, s->o.beam,
                              s->o.geom, s->cmdline, &s->o.out, err);
}

static int run_pass(const xd_cli_case_run *r, const xd_params *p,
                    run_objs *o, xd_error *err) {
  XD_TRY(xd_pass_create(xd_beam_num_nodes(o->beam), &o->pass, err));
  o->pass->stop = xd_cli_stop_flag();
  XD_TRY(xd_pass_set_probes(o->pass, o->beam, p->output.probe_x,
                            p->output.n_probes, err));
  XD_TRY(xd_pass_set_field_interval(o->pass, p->output.field_interval, err));
  XD_TRY(xd_cli_create_output(r->path, r->c, r->case_file, p, o->beam,
                              o->geom, r->cmdline, &o->out, err));
  double t0 = xd_wall_seconds(), c0 = xd_cpu_seconds();
  xd_cli_progress pr = {"pass", t0};
  if (xd_cli_progress_wanted(r->quiet)) {
    o->pass->progress = xd_cli_progress_line;
    o->pass->progress_ctx = &pr;
  }
  int rc = xd_pass_run(p, o->beam, o->geom, o->pass, err);
  if (o->pass->progress) xd_cli_progress_end();
  XD_TRY(rc);
  double wall = xd_wall_seconds() - t0, c1 = xd_cpu_seconds();
  xd_validity v; /* the range of validity: warned and flagged in the file */
  xd_validity_init(&v);
  xd_validity_check_pass(&v, p, o->beam, o->pass, 0.0);
  xd_validity_warn(&v, stderr);
  XD_TRY(xd_output_write_pass(o->out, "/pass", o->pass, err));
  XD_TRY(xd_output_write_validity(o->out, &v, err));
  XD_TRY(xd_output_close(&o->out, err));
  if (!r->quiet) print_summary(o->pass, o->beam, wall, r->path);
  if (r->stats) {
    xd_cli_print_stats(stdout, "solver statistics", &o->pass->stats,
                       xd_solver_of(p));
    /* where the process's CPU time went (the load of other processes
     * does not enter it): before the solve (the loader, the case, the
     * grid, the output's provenance), the solve, the output after it */
    const double c2 = xd_cpu_seconds();
    printf("process CPU time:\n"
           "  before the solve             = %.4f s\n"
           "  the solve                    = %.4f s\n"
           "  the output after it          = %.4f s\n"
           "  whole process / solve        = %.3f\n",
           c0, c1 - c0, c2 - c1, c1 > c0 ? c2 / (c1 - c0) : 0.0);
  }
  return XD_OK;
}

/* The tensionless bed's static state (B1-B5): the rail's position from
 * its weightless rest (w = z + w_s), the gap and the bed's force per
 * length k max(0, w - g), self weight included. */
static int write_static_bed(cli_state *s, const xd_beam *beam,
                            const double *ws, xd_error *err) {
  const size_t n = xd_beam_num_nodes(beam);
  const double *k = xd_beam_stiffness_c(beam), *g = xd_beam_gap_c(beam);
  double *buf = xd_calloc(2 * n, sizeof *buf, err);
  if (!buf) return XD_ERR_NOMEM;
  double *w = buf, *f = buf + n;
  for (size_t i = 0; i < n; ++i) {
    w[i] = s->z[i] + ws[i];
    f[i] = k[i] * (w[i] - g[i] > 0.0 ? w[i] - g[i] : 0.0);
  }
  int rc = xd_output_write_field(s->o.out, "/static", "rail_position", w, "m",
                                 "the rail's position below its weightless "
                                 "rest, w = deflection + self-weight line",
                                 err);
  if (rc == XD_OK)
    rc = xd_output_write_field(s->o.out, "/static", "gap", g, "m",
                               "the gap between the rail's rest and the bed",
                               err);
  if (rc == XD_OK)
    rc = xd_output_write_field(s->o.out, "/static", "support_force", f, "N/m",
                               "the bed's force per length, k max(0, w - g)",
                               err);
  free(buf);
  return rc;
}

static int run_static(cli_state *s, const xd_params *p, const char *path,
                      int quiet, xd_error *err) {
  xd_beam *beam = s->o.beam;
  size_t n = xd_beam_num_nodes(beam);
  s->z = xd_calloc(n, sizeof *s->z, err);
  if (!s->z) return XD_ERR_NOMEM;
  size_t node = xd_beam_nearest_node(beam, p->vehicle.x_start);
  double w = 1.0;
  const int tensionless = xd_beam_is_tensionless(beam);
  double *ws = NULL;
  if (tensionless) { /* B1-B4, the exact law (eps = 0) */
    ws = xd_calloc(n, sizeof *ws, err);
    if (!ws) return XD_ERR_NOMEM;
  }
  int rc = xd_beam_static_bed(beam, 1, &node, &w, p->vehicle.wheel_load, 0.0,
                              s->z, ws, err);
  if (rc != XD_OK) {
    free(ws);
    return rc;
  }
  size_t i_max = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!isfinite(s->z[i]))
      return xd_error_set(err, XD_ERR_SOLVER,
                          "static: the deflection is not finite at x = %.6g m",
                          xd_beam_x(beam, i));
    if (s->z[i] > s->z[i_max]) i_max = i;
  }
  rc = create_output(s, p, path, err);
  if (rc == XD_OK)
    rc = xd_output_write_field(s->o.out, "/static", "deflection", s->z, "m",
                               tensionless
                                   ? "static deflection under the wheel load, "
                                     "from the rail's self-weight line"
                                   : "static deflection under the wheel load",
                               err);
  if (rc == XD_OK && tensionless) rc = write_static_bed(s, beam, ws, err);
  free(ws);
  XD_TRY(rc);
  XD_TRY(xd_output_close(&s->o.out, err));
  if (!quiet) {
    printf("w0 = %.4f mm (max static deflection, at x = %.3f m; load %.2f kN "
           "at x = %.3f m)\n",
           1e3 * s->z[i_max], xd_beam_x(beam, i_max),
           1e-3 * p->vehicle.wheel_load, xd_beam_x(beam, node));
    printf("wrote %s\n", path);
  }
  return XD_OK;
}

static void print_derived(const xd_params *p) {
  printf("# derived\n");
  if (xd_track_mesh_is_uniform(&p->track)) {
    const size_t cells = xd_track_mesh_cells(&p->track);
    printf("#   cells = %zu, nodes = %zu\n", cells, cells + 1);
    printf("#   spacing = %.6g m (uniform)\n", p->track.dx);
  } else { /* the mesh once: its cells and its finest and coarsest cell */
    double *x = NULL, hmin = INFINITY, hmax = 0.0;
    size_t n = 0;
    xd_error e;
    xd_error_clear(&e);
    if (xd_track_mesh(&p->track, &x, &n, &e) == XD_OK)
      for (size_t i = 0; i < n; ++i) {
        hmin = fmin(hmin, x[i + 1] - x[i]);
        hmax = fmax(hmax, x[i + 1] - x[i]);
      }
    free(x);
    printf("#   cells = %zu, nodes = %zu\n", n, n + 1);
    printf("#   spacing = %.6g m to %.6g m (graded; fine zone [%.6g m, "
           "%.6g m], grading %.4g; the uniform grid would have %.0f cells)\n",
           hmin, hmax, p->track.fine_start, p->track.fine_end,
           p->track.grading, p->track.length / p->track.dx);
  }
  printf("#   critical speed (4 k EI / m^2)^(1/4) = %.6g m/s\n",
         xd_critical_speed(&p->track));
  if (p->vehicle.suspension_frequency > 0.0)
    printf("#   sprung mass F_0/g - m_U = %.6g kg\n",
           p->vehicle.wheel_load / p->vehicle.gravity -
               p->vehicle.unsprung_mass);
  printf("#   time steps = %.0f\n",
         (p->vehicle.x_end - p->vehicle.x_start) / p->vehicle.speed /
             p->solver.dt);
  printf("#   memory estimate = %.3g MiB\n",
         xd_params_memory_estimate(p) / 1048576.0);
}

/* `crossdyn case FILE`: the resolved case the file was run with. */
static int print_case(const cli_args *a) {
  xd_error err;
  xd_error_clear(&err);
  xd_input_record rec;
  if (xd_input_read(a->case_path, &rec, &err) != XD_OK)
    return xd_cli_fail(&err);
  fputs(rec.case_text, stdout);
  if (rec.table_text)
    printf("; [geometry] table: embedded as /input/geometry_table, sha256\n"
           "; %s\n",
           rec.table_sha256);
  if (rec.gap_text)
    printf("; [track] gap_table: embedded as /input/gap_table, sha256\n"
           "; %s\n",
           rec.gap_sha256);
  xd_input_free(&rec);
  return 0;
}


/* The beam with its gap table and the geometry with its table: from the
 * files the case names, or (rerun) from rec, the tables the file embeds. */
static int build_run(const xd_case *c, const xd_input_record *rec,
                     xd_params *p, run_objs *o, xd_error *err) {
  const char *src = xd_case_source(c);
  XD_TRY(xd_beam_create_from_params(&p->track, &o->beam, err));
  XD_TRY(xd_beam_load_gap_table(o->beam, &p->track, src,
                                rec ? rec->gap_text : NULL,
                                rec ? rec->gap_len : 0, err));
  XD_TRY(xd_geometry_create_text(&p->geometry, src,
                                 rec ? rec->table_text : NULL,
                                 rec ? rec->table_len : 0, &o->geom, err));
  xd_geometry_set_cycles(o->geom, p->geometry.wear_cycles);
  return XD_OK;
}

/* The path of `crossdyn run` (and rerun, and each case of a sweep): one
 * pass, or the long-term loop (cli_impl.h). */
int xd_cli_run_case(const xd_cli_case_run *r, xd_params *p, xd_error *err) {
  run_objs o;
  memset(&o, 0, sizeof o);
  int rc = build_run(r->c, r->rec, p, &o, err);
  if (rc == XD_OK && (p->longterm.cycles > 0 || r->restart_path)) {
    xd_cli_run lt = {p,       o.beam,     o.geom,          r->c,
                     r->case_file, r->path, r->cmdline, r->restart_path,
                     r->case_path, r->quiet, r->stats};
    rc = xd_cli_run_longterm(&lt, err);
  } else if (rc == XD_OK) {
    rc = run_pass(r, p, &o, err);
  }
  objs_free(&o);
  return rc;
}

static int do_command(const cli_args *a, int argc, char **argv) {
  cli_state s;
  memset(&s, 0, sizeof s);
  xd_error err;
  xd_error_clear(&err);
  xd_params p;
  int rc = load_case(a, &s, &p, &err);
  /* check builds what run builds (the grid, the geometry and its table),
   * so that it refuses what run refuses */
  if (rc == XD_OK && strcmp(a->command, "check") == 0)
    rc = build_run(s.c, rerun_rec(&s), &p, &s.o, &err);
  if (rc == XD_OK && strcmp(a->command, "check") == 0) {
    if (!a->quiet) { /* --quiet: the exit status is the answer */
      printf("# source %s\n", xd_case_source(s.c));
      xd_params_print(stdout, &p);
      print_derived(&p);
    }
    cleanup(&s);
    return 0;
  }
  const char *path = a->out_path ? a->out_path
                                 : (a->restart ? a->restart : p.output.file);
  if (rc == XD_OK && (!a->restart || a->out_path)) {
    char label[2 * XD_PATH_MAX + 64];
    if (a->out_path)
      snprintf(label, sizeof label, "-o %s", path);
    else
      snprintf(label, sizeof label, "%s: [output] file = '%s'",
               xd_case_source(s.c), path);
    const int rerun = strcmp(a->command, "rerun") == 0;
    const xd_cli_input in[] = {
        {a->case_path, "is the case file itself"},
        {rerun ? NULL : p.geometry.table, "is the [geometry] table file"},
        {rerun ? NULL : p.track.gap_table, "is the [track] gap_table file"}};
    rc = xd_cli_check_output_against(path, label, in, 3, &err);
  }
  if (rc == XD_OK && !(s.cmdline = xd_cli_join_args(argc, argv)))
    rc = xd_error_set(&err, XD_ERR_NOMEM, "out of memory");
  if (rc == XD_OK) {
    xd_cli_catch_signals();
    if (strcmp(a->command, "static") != 0) {
      xd_cli_case_run r = {s.c,       s.rec.case_file, rerun_rec(&s),
                           path,      s.cmdline,
                           a->restart, a->case_path,   a->quiet,
                           a->stats};
      rc = xd_cli_run_case(&r, &p, &err);
    } else {
      rc = build_run(s.c, rerun_rec(&s), &p, &s.o, &err);
      if (rc == XD_OK) rc = run_static(&s, &p, path, a->quiet, &err);
    }
  }
  cleanup(&s);
  return rc == XD_OK ? 0 : xd_cli_fail(&err);
}

static int xd_cli_exit(int code);
int xd_cli_calibrate(int argc, char **argv);
int xd_cli_predict(int argc, char **argv);

static int is_help(const char *s) {
  return strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0;
}

int main(int argc, char **argv) {
  if (xd_cli_split_long_options(&argc, &argv) != 0) {
    fprintf(stderr, "crossdyn: error: out of memory\n");
    return 1;
  }
  if (argc < 2) return xd_cli_usage("no command given", NULL, usage_text);
  const char *cmd = argv[1];
  if (is_help(cmd) || strcmp(cmd, "help") == 0) {
    fputs(usage_text, stdout);
    return 0;
  }
  if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0 ||
      strcmp(cmd, "version") == 0) {
    printf("crossdyn %s (git %s)\n", xd_version(), xd_git_commit());
    return 0;
  }
  if (strcmp(cmd, "keys") == 0) {
    if (argc > 2 && is_help(argv[2])) {
      fputs(keys_usage, stdout);
      return 0;
    }
    for (int i = 2; i < argc; ++i) /* --quiet: the reference is the output */
      if (strcmp(argv[i], "--quiet") != 0 && strcmp(argv[i], "-q") != 0)
        return xd_cli_usage("keys takes no arguments", argv[i], keys_usage);
    xd_case_keys_markdown(stdout);
    return 0;
  }
  if (strcmp(cmd, "converge") == 0) return xd_cli_exit(xd_cli_converge(argc, argv));
  if (strcmp(cmd, "sensor") == 0) return xd_cli_exit(xd_cli_sensor(argc, argv));
  if (strcmp(cmd, "sweep") == 0) return xd_cli_exit(xd_cli_sweep(argc, argv));
  if (strcmp(cmd, "calibrate") == 0) return xd_cli_exit(xd_cli_calibrate(argc, argv));
  if (strcmp(cmd, "predict") == 0) return xd_cli_exit(xd_cli_predict(argc, argv));
  if (strcmp(cmd, "compare") == 0) return xd_cli_exit(xd_cli_compare(argc, argv));
  if (strcmp(cmd, "campaign") == 0)
    return xd_cli_exit(xd_cli_campaign(argc, argv));
  if (strcmp(cmd, "trajectory") == 0)
    return xd_cli_exit(xd_cli_trajectory(argc, argv));
  static const char *const commands[] = {"run", "check", "static", "case",
                                         "rerun", NULL};
  int known = 0;
  for (size_t i = 0; commands[i]; ++i) known |= strcmp(cmd, commands[i]) == 0;
  if (!known) return xd_cli_usage("unknown command", cmd, usage_text);
  for (int i = 2; i < argc; ++i)
    if (is_help(argv[i])) {
      fputs(command_usage(cmd), stdout);
      return 0;
    }
  cli_args a;
  memset(&a, 0, sizeof a);
  a.command = cmd;
  a.sets = calloc((size_t)argc, sizeof *a.sets);
  if (!a.sets) {
    fprintf(stderr, "crossdyn: error: out of memory\n");
    return 1;
  }
  int code = parse_args(argc, argv, &a);
  if (code == 0) code = check_args(&a);
  if (code == 0)
    code = strcmp(cmd, "case") == 0 ? print_case(&a)
                                    : do_command(&a, argc, argv);
  free(a.sets);
  return xd_cli_exit(code);
}

/* The process's end: after an I/O failure without HDF5's exit handler. */
static int xd_cli_exit(int code) {
  if (code == XD_CLI_EXIT_IO) {
    /* after a failed write HDF5 may still hold a file it could not close;
     * its exit handler would flush it again (and HDF5 1.10 crashes there):
     * the files are already closed or abandoned, so end without it */
    fflush(NULL);
    _exit(code);
  }
  return code;
}
