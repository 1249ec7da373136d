/* crossdyn CLI: the compare command (docs/compare.md).
 *
 *   crossdyn compare REF.h5 OTHER [-o CMP.h5] [--tolerance KEY=VALUE]...
 *                    [--window X0,X1] [--no-plot] [--quiet]
 *
 * REF a crossdyn output, OTHER another one or a CSV table; the norms of
 * every quantity both hold on stdout, with -o in CMP.h5, CMP.md and
 * CMP.png. Exit 0, 1 when a --tolerance is exceeded, 2 for bad input. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/cli_impl.h"
#include "cli/compare_cmd.h"
#include "crossdyn/compare.h"
#include "io/units_impl.h"
#include "core/number_impl.h"

static const char compare_usage[] =
    "usage: crossdyn compare REF.h5 OTHER [-o CMP.h5] [--tolerance "
    "KEY=VALUE]...\n"
    "                        [--window X0,X1] [--no-plot] [--quiet]\n"
    "\n"
    "Compare a pass with a reference: REF.h5 a crossdyn output, OTHER\n"
    "another one or a CSV table ('t [s], contact_force [kN], z@15 m [mm]'\n"
    "or 'x [m], support_load_max [kN/m]'). Every quantity both hold, on\n"
    "REF's samples within the overlap, OTHER linear onto them: L2, max,\n"
    "both relative to max |REF|, peak value and position errors, the lag\n"
    "by cross-correlation (docs/compare.md).\n"
    "\n"
    "  -o CMP.h5              the norms and common-axis curves (HDF5), also\n"
    "                         CMP.md and the figure CMP.png\n"
    "  --tolerance KEY=VALUE  exit 1 when a norm exceeds VALUE; KEY is\n"
    "                         QUANTITY.NORM, NORM one of l2 l2_rel max\n"
    "                         max_rel peak peak_rel peak_pos lag, e.g.\n"
    "                         contact_force.l2_rel=1e-3, contact_force.lag=\"0.1 ms\"\n"
    "  --window X0,X1         the envelopes' x range (default: REF's\n"
    "                         [vehicle] x_start, x_end), e.g. \"5 m,25 m\"\n"
    "  --no-plot              no PNG (postprocess/plot_compare.py)\n"
    "  --quiet                no table on stdout\n"
    "\n"
    "exit status: 0 ok, 1 a tolerance exceeded (or an internal error), 2 bad\n"
    "input, 4 a file could not be written\n";

typedef struct {
  const char *ref, *other, *out, *window;
  const char **tol;
  int n_tol, plot, quiet;
} cmp_args;

static int parse(int argc, char **argv, cmp_args *a) {
  a->plot = 1;
  for (int i = 2; i < argc; ++i) {
    const char *s = argv[i];
    const char **dst = NULL;
    if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
      fputs(compare_usage, stdout);
      return -1;
    }
    if (strcmp(s, "-o") == 0 || strcmp(s, "--output") == 0) dst = &a->out;
    else if (strcmp(s, "--window") == 0) dst = &a->window;
    else if (strcmp(s, "--tolerance") == 0) dst = &a->tol[a->n_tol++];
    else if (strcmp(s, "--no-plot") == 0) a->plot = 0;
    else if (strcmp(s, "--quiet") == 0 || strcmp(s, "-q") == 0) a->quiet = 1;
    else if (s[0] == '-' && s[1])
      return xd_cli_usage("unknown option", s, compare_usage);
    else if (!a->ref) a->ref = s;
    else if (!a->other) a->other = s;
    else return xd_cli_usage("more than two files given", s, compare_usage);
    if (dst && i + 1 >= argc)
      return xd_cli_usage("option needs a value", s, compare_usage);
    if (dst) *dst = argv[++i];
  }
  if (!a->ref || !a->other)
    return xd_cli_usage("compare needs REF.h5 and OTHER", NULL, compare_usage);
  return 0;
}

/* "X0,X1": two lengths (a bare number is in m). */
static int parse_window(const char *text, xd_compare_options *o,
                        xd_error *err) {
  xd_units *u = NULL;
  XD_TRY(xd_units_create(&u, err));
  char buf[256], why[512];
  snprintf(buf, sizeof buf, "%s", text);
  char *comma = strchr(buf, ',');
  int rc = comma ? XD_OK
                 : xd_error_set(err, XD_ERR_INPUT,
                                "--window %s: expected X0,X1, e.g. 5,25 or "
                                "\"5 m,25 m\"",
                                text);
  double *v[2] = {&o->window_lo, &o->window_hi};
  if (comma) *comma = '\0';
  const char *part[2] = {buf, comma ? comma + 1 : ""};
  for (int k = 0; rc == XD_OK && k < 2; ++k) {
    if (xd_number_parse(part[k], v[k]) != 0 &&
        xd_units_parse_quantity(u, part[k], "m", v[k], why, sizeof why) !=
            XD_OK)
      rc = xd_error_set(err, XD_ERR_INPUT, "--window %s: %s", text, why);
    else if (!isfinite(*v[k]))
      rc = xd_error_set(err, XD_ERR_INPUT, "--window %s: not finite", text);
  }
  xd_units_destroy(&u);
  return rc;
}

/* -o: not a directory, not one of the inputs. */
static int check_out(const cmp_args *a, xd_error *err) {
  char label[XD_PATH_MAX + 8];
  snprintf(label, sizeof label, "-o %s", a->out);
  const xd_cli_input in[] = {{a->ref, "is the reference input itself"},
                             {a->other, "is the compared input itself"}};
  return xd_cli_check_output_against(a->out, label, in, 2, err);
}

/* CMP.h5 -> CMP<ext> */
static void sibling(const char *out, const char *ext, char *buf, size_t n) {
  size_t len = strlen(out);
  if (len > 3 && strcmp(out + len - 3, ".h5") == 0) len -= 3;
  snprintf(buf, n, "%.*s%s", (int)len, out, ext);
}

/* postprocess/plot_compare.py (xd_cli_find_script); run by
 * /usr/bin/python3. */
static void plot(const char *h5, const char *png, int quiet) {
  char script[XD_PATH_MAX];
  if (!xd_cli_find_script("plot_compare.py", script, sizeof script)) {
    fprintf(stderr, "crossdyn: warning: postprocess/plot_compare.py not found "
                    "(set CROSSDYN_POSTPROCESS); no PNG\n");
    return;
  }
  const char *py = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3"
                                                         : "python3";
  fflush(NULL);
  pid_t pid = fork();
  if (pid == 0) {
    execlp(py, py, script, h5, "-o", png, (char *)NULL);
    _exit(127);
  }
  int st = 0;
  if (pid < 0 || waitpid(pid, &st, 0) != pid || !WIFEXITED(st) ||
      WEXITSTATUS(st) != 0)
    fprintf(stderr, "crossdyn: warning: %s %s failed; no PNG\n", py, script);
  else if (!quiet)
    printf("wrote %s\n", png);
}

static int write_outputs(const cmp_args *a, const xd_compare *c,
                         const char *cmdline, xd_error *err) {
  char md[XD_PATH_MAX], png[XD_PATH_MAX];
  sibling(a->out, ".md", md, sizeof md);
  sibling(a->out, ".png", png, sizeof png);
  XD_TRY(xd_compare_write_h5(c, a->out, cmdline, err));
  XD_TRY(xd_compare_write_markdown(c, md, cmdline, err));
  if (!a->quiet) printf("wrote %s, %s\n", a->out, md);
  if (a->plot) plot(a->out, png, a->quiet);
  return XD_OK;
}

/* Returns the exit status. */
static int run(const cmp_args *a, const char *cmdline) {
  xd_error err;
  xd_error_clear(&err);
  xd_compare_options o = {NAN, NAN};
  xd_compare *c = NULL;
  int rc = a->window ? parse_window(a->window, &o, &err) : XD_OK;
  if (rc == XD_OK && a->out) rc = check_out(a, &err);
  if (rc == XD_OK) rc = xd_compare_create(a->ref, a->other, &o, &c, &err);
  for (int i = 0; rc == XD_OK && i < a->n_tol; ++i)
    rc = xd_compare_add_tolerance(c, a->tol[i], &err);
  if (rc == XD_OK && !a->quiet) xd_compare_print(c, stdout);
  if (rc == XD_OK && a->out) rc = write_outputs(a, c, cmdline, &err);
  int code = rc == XD_OK ? 0 : xd_cli_fail(&err);
  if (rc == XD_OK) {
    size_t bad = xd_compare_check(c, stderr);
    if (bad) {
      fprintf(stderr, "crossdyn: %zu tolerance%s exceeded\n", bad,
              bad > 1 ? "s" : "");
      code = 1;
    } else if (a->n_tol && !a->quiet) {
      printf("all %d tolerances met\n", a->n_tol);
    }
  }
  xd_compare_destroy(&c);
  return code;
}

int xd_cli_compare(int argc, char **argv) {
  cmp_args a;
  memset(&a, 0, sizeof a);
  a.tol = calloc((size_t)argc, sizeof *a.tol);
  char *cmdline = xd_cli_join_args(argc, argv);
  int code = a.tol && cmdline ? parse(argc, argv, &a) : 1;
  if (code == 0) code = run(&a, cmdline);
  free(a.tol);
  free(cmdline);
  return code < 0 ? 0 : code;
}
