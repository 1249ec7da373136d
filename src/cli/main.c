/* crossdyn: the command line.
 *
 *   crossdyn run    [CASE] [--set section.key=value]... [-o FILE] [--quiet]
 *   crossdyn check  [CASE] [--set ...]
 *   crossdyn static [CASE] [--set ...] [-o FILE] [--quiet]
 *   crossdyn converge [CASE] --dx|--dt|--rtol LIST [...] (src/cli/converge.c)
 *   crossdyn keys
 *   crossdyn --help | --version
 *
 * Exit codes: 0 ok, 2 bad input or usage, 1 any other failure. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli/converge.h"
#include "cli/cli_impl.h"
#include "crossdyn/crossdyn.h"


static const char usage_text[] =
    "usage: crossdyn <command> [options]\n"
    "\n"
    "commands:\n"
    "  run [CASE]     run one wheel pass and write HDF5 (default case: the\n"
    "                 embedded paper-consistent.ini); with [longterm]\n"
    "                 cycles > 0 the settlement loop over the cycles\n"
    "  check [CASE]   validate the case and print the resolved SI parameters\n"
    "  static [CASE]  static deflection under the wheel load at x_start\n"
    "  converge [CASE] --dx|--dt|--rtol LIST\n"
    "                 one pass per value; CSV, Markdown and PNG of the\n"
    "                 differences and observed orders (converge --help)\n"
    "  keys           print the Markdown reference of every case key\n"
    "\n"
    "options (run, check, static):\n"
    "  --set section.key=value   override a key (repeatable), e.g.\n"
    "                            --set \"vehicle.speed=120 km/h\"\n"
    "  -o FILE                   output file (default: output.file of the "
    "case)\n"
    "  --restart FILE            run: continue an interrupted long-term run\n"
    "                            from the last snapshot in FILE (same case)\n"
    "  --quiet                   no summary or progress on stdout\n"
    "  --help, --version\n"
    "\n"
    "exit status: 0 ok, 2 bad input or usage, 1 other failures\n";

typedef struct {
  const char *command;
  const char *case_path; /* NULL = embedded default */
  const char *out_path;  /* -o */
  const char **sets;
  int n_sets;
  int quiet;
  const char *restart; /* --restart FILE */
} cli_args;

/* Parse options after the command; returns 0 or an exit code. */
static int parse_args(int argc, char **argv, cli_args *a) {
  for (int i = 2; i < argc; ++i) {
    const char *s = argv[i];
    if (strcmp(s, "--set") == 0 || strcmp(s, "-s") == 0) {
      if (i + 1 >= argc)
        return xd_cli_usage("--set needs section.key=value", NULL, usage_text);
      a->sets[a->n_sets++] = argv[++i];
    } else if (strncmp(s, "--set=", 6) == 0) {
      a->sets[a->n_sets++] = s + 6;
    } else if (strcmp(s, "-o") == 0 || strcmp(s, "--output") == 0) {
      if (i + 1 >= argc) return xd_cli_usage("-o needs a file name", NULL, usage_text);
      a->out_path = argv[++i];
    } else if (strcmp(s, "--restart") == 0) {
      if (i + 1 >= argc) return xd_cli_usage("--restart needs a file", NULL, usage_text);
      a->restart = argv[++i];
    } else if (strcmp(s, "--quiet") == 0 || strcmp(s, "-q") == 0) {
      a->quiet = 1;
    } else if (s[0] == '-' && s[1]) {
      return xd_cli_usage("unknown option", s, usage_text);
    } else if (!a->case_path) {
      a->case_path = s;
    } else {
      return xd_cli_usage("more than one case file given", s, usage_text);
    }
  }
  return 0;
}

static char *join_args(int argc, char **argv) {
  size_t n = 1;
  for (int i = 0; i < argc; ++i) n += strlen(argv[i]) + 1;
  char *s = calloc(n, 1);
  if (!s) return NULL;
  for (int i = 0; i < argc; ++i) {
    if (i) strcat(s, " ");
    strcat(s, argv[i]);
  }
  return s;
}

/* load -> --set -> resolve (warnings to stderr) */
static int load_case(const cli_args *a, xd_case **c, xd_params *p,
                     xd_error *err) {
  int rc = a->case_path ? xd_case_load_file(a->case_path, c, err)
                        : xd_case_load_default(c, err);
  for (int i = 0; rc == XD_OK && i < a->n_sets; ++i)
    rc = xd_case_set(*c, a->sets[i], err);
  if (rc == XD_OK) rc = xd_case_resolve(*c, p, stderr, err);
  return rc;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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

typedef struct {
  xd_case *c;
  xd_beam *beam;
  xd_geometry *geom;
  xd_pass *pass;
  xd_output *out;
  double *z;
  char *cmdline;
} cli_state;

static void cleanup(cli_state *s) {
  xd_error ignore;
  xd_error_clear(&ignore);
  if (s->out) xd_output_close(&s->out, &ignore);
  xd_pass_destroy(&s->pass);
  xd_geometry_destroy(&s->geom);
  xd_beam_destroy(&s->beam);
  xd_case_destroy(&s->c);
  free(s->z);
  free(s->cmdline);
}

static int run_pass(cli_state *s, const xd_params *p, const char *path,
                    int quiet, xd_error *err) {
  XD_TRY(xd_pass_create(xd_beam_num_nodes(s->beam), &s->pass, err));
  XD_TRY(xd_output_create(path, xd_case_text(s->c), p, s->beam, s->cmdline,
                          &s->out, err));
  double t0 = now_s();
  XD_TRY(xd_pass_run(p, s->beam, s->geom, s->pass, err));
  double wall = now_s() - t0;
  XD_TRY(xd_output_write_pass(s->out, "/pass", s->pass, err));
  XD_TRY(xd_output_close(&s->out, err));
  if (!quiet) print_summary(s->pass, s->beam, wall, path);
  return XD_OK;
}

static int run_static(cli_state *s, const xd_params *p, const char *path,
                      int quiet, xd_error *err) {
  size_t n = xd_beam_num_nodes(s->beam);
  s->z = xd_calloc(n, sizeof *s->z, err);
  if (!s->z) return XD_ERR_NOMEM;
  size_t node = xd_beam_nearest_node(s->beam, p->vehicle.x_start);
  double w = 1.0;
  XD_TRY(xd_beam_static(s->beam, 1, &node, &w, p->vehicle.wheel_load, s->z,
                        err));
  XD_TRY(xd_output_create(path, xd_case_text(s->c), p, s->beam, s->cmdline,
                          &s->out, err));
  XD_TRY(xd_output_write_field(s->out, "/static", "deflection", s->z, "m",
                               "static deflection under the wheel load", err));
  XD_TRY(xd_output_close(&s->out, err));
  size_t i_max = 0;
  for (size_t i = 1; i < n; ++i)
    if (s->z[i] > s->z[i_max]) i_max = i;
  if (!quiet) {
    printf("w0 = %.4f mm (max static deflection, at x = %.3f m; load %.2f kN "
           "at x = %.3f m)\n",
           1e3 * s->z[i_max], xd_beam_x(s->beam, i_max),
           1e-3 * p->vehicle.wheel_load, xd_beam_x(s->beam, node));
    printf("wrote %s\n", path);
  }
  return XD_OK;
}

static void print_derived(const xd_params *p) {
  printf("# derived\n");
  printf("#   cells = %.0f, nodes = %.0f\n", p->track.length / p->track.dx,
         p->track.length / p->track.dx + 1.0);
  printf("#   critical speed (4 k EI / m^2)^(1/4) = %.6g m/s\n",
         xd_critical_speed(&p->track));
  if (p->vehicle.suspension_frequency > 0.0)
    printf("#   sprung mass F_0/g - m_U = %.6g kg\n",
           p->vehicle.wheel_load / p->vehicle.gravity -
               p->vehicle.unsprung_mass);
  printf("#   time steps = %.0f\n",
         (p->vehicle.x_end - p->vehicle.x_start) / p->vehicle.speed /
             p->solver.dt);
}

static int do_command(const cli_args *a, int argc, char **argv) {
  cli_state s;
  memset(&s, 0, sizeof s);
  xd_error err;
  xd_error_clear(&err);
  xd_params p;
  int rc = load_case(a, &s.c, &p, &err);
  if (rc != XD_OK) {
    cleanup(&s);
    return xd_cli_fail(&err);
  }
  if (strcmp(a->command, "check") == 0) {
    printf("# source %s\n", xd_case_source(s.c));
    xd_params_print(stdout, &p);
    print_derived(&p);
    cleanup(&s);
    return 0;
  }
  const char *path = a->out_path ? a->out_path : p.output.file;
  {
    s.cmdline = join_args(argc, argv);
    if (!s.cmdline) rc = xd_error_set(&err, XD_ERR_NOMEM, "out of memory");
  }
  if (rc == XD_OK) rc = xd_beam_create_from_params(&p.track, &s.beam, &err);
  if (rc == XD_OK)
    rc = xd_geometry_create(&p.geometry, xd_case_source(s.c), &s.geom, &err);
  if (rc == XD_OK) {
    xd_geometry_set_cycles(s.geom, p.geometry.wear_cycles);
    if (strcmp(a->command, "run") == 0 && (p.longterm.cycles > 0 || a->restart)) {
      xd_cli_run r = {&p, s.beam, s.geom, xd_case_text(s.c), path, s.cmdline,
                      a->restart, a->quiet};
      rc = xd_cli_run_longterm(&r, &err);
    } else if (strcmp(a->command, "run") == 0)
      rc = run_pass(&s, &p, path, a->quiet, &err);
    else
      rc = run_static(&s, &p, path, a->quiet, &err);
  }
  cleanup(&s);
  return rc == XD_OK ? 0 : xd_cli_fail(&err);
}

int main(int argc, char **argv) {
  if (argc < 2) return xd_cli_usage("no command given", NULL, usage_text);
  const char *cmd = argv[1];
  if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 ||
      strcmp(cmd, "help") == 0) {
    fputs(usage_text, stdout);
    return 0;
  }
  if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "version") == 0) {
    printf("crossdyn %s (git %s)\n", xd_version(), xd_git_commit());
    return 0;
  }
  if (strcmp(cmd, "keys") == 0) {
    if (argc > 2) return xd_cli_usage("keys takes no arguments", argv[2], usage_text);
    xd_case_keys_markdown(stdout);
    return 0;
  }
  if (strcmp(cmd, "converge") == 0) return xd_cli_converge(argc, argv);
  if (strcmp(cmd, "run") && strcmp(cmd, "check") && strcmp(cmd, "static"))
    return xd_cli_usage("unknown command", cmd, usage_text);
  cli_args a;
  memset(&a, 0, sizeof a);
  a.command = cmd;
  a.sets = calloc((size_t)argc, sizeof *a.sets);
  if (!a.sets) {
    fprintf(stderr, "crossdyn: error: out of memory\n");
    return 1;
  }
  for (int i = 2; i < argc; ++i)
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      fputs(usage_text, stdout);
      free(a.sets);
      return 0;
    }
  int code = parse_args(argc, argv, &a);
  if (code == 0) {
    if (strcmp(cmd, "check") == 0 && a.out_path) {
      free(a.sets);
      return xd_cli_usage("check writes no file: -o is not accepted", NULL, usage_text);
    }
    code = do_command(&a, argc, argv);
  }
  free(a.sets);
  return code;
}
