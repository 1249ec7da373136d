/* crossdyn CLI: `crossdyn trajectory REC.h5|REC.csv -o TRAJ.h5 [--case
 * CASE] [--set trajectory.KEY=VALUE] [--set record.KEY=VALUE]`: the wheel
 * trajectory of an axle-box record, aligned to the crossing
 * (docs/measurements.md). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli_impl.h"
#include "cli/measure_cmd.h"
#include "crossdyn/trajectory_io.h"

static const char trajectory_usage[] =
    "usage: crossdyn trajectory REC.h5|REC.csv -o TRAJ.h5 [--case CASE]\n"
    "                           [--set KEY=VALUE]...\n"
    "\n"
    "The wheel trajectory z_W(x) of an axle-box record by band-limited\n"
    "double integration (docs/measurements.md). Aligned to the crossing by\n"
    "the record's nose_position, or with --case by cross-correlation with\n"
    "that case's design dip (the shift is reported).\n"
    "\n"
    "  --set trajectory.KEY=VALUE  lambda_min, lambda_max, order, taper, dx\n"
    "  --set record.KEY=VALUE      crossing, tonnage, date, nose_position\n"
    "                              (CSV records carry no attributes)\n"
    "  --case CASE                 its [trajectory] keys and its crossing\n"
    "  -o TRAJ.h5                  the trajectory (written as .partial)\n"
    "  --quiet                     no summary\n";

typedef struct {
  xd_case *c;
  xd_params p;
  xd_record *r;
  xd_trajectory *t;
} traj_state;

static int run(const xd_cli_measure_args *a, traj_state *S, xd_error *err) {
  const char *in = a->inputs[0];
  XD_TRY(a->case_path ? xd_case_load_file(a->case_path, &S->c, err)
                      : xd_case_load_default(&S->c, err));
  const char *sections[] = {"trajectory", "record", NULL};
  XD_TRY(xd_cli_apply_sets(S->c, a, sections, err));
  XD_TRY(xd_case_resolve(S->c, &S->p, NULL, err));
  const xd_cli_input inputs[] = {{in, "is the record file"},
                                 {a->case_path, "is the case file itself"}};
  XD_TRY(xd_cli_check_output_against(a->out, "-o", inputs, 2, err));
  XD_TRY(xd_record_read(in, &S->p.record, &S->r, err));
  XD_TRY(xd_trajectory_compute(S->r, &S->p.trajectory, &S->t, err));
  xd_trajectory_meta m;
  memset(&m, 0, sizeof m);
  m.command_line = a->cmdline;
  m.nose_position = S->r->nose_position;
  snprintf(m.alignment, sizeof m.alignment, "none (the record's x)");
  if (a->case_path) {
    XD_TRY(xd_trajectory_align(S->t, &S->p.geometry, &S->p.trajectory,
                               0.5 * S->p.geometry.dip_length, &m.shift, err));
    m.nose_position = S->p.geometry.nose_position;
    snprintf(m.alignment, sizeof m.alignment,
             "cross-correlation with the design dip of the case");
    if (!a->quiet && isfinite(S->r->nose_position))
      printf("trajectory: aligned by the design dip: shift %+.4f m (the "
             "record's nose_position gives %+.4f m)\n",
             m.shift, S->p.geometry.nose_position - S->r->nose_position);
    else if (!a->quiet)
      printf("trajectory: aligned by the design dip: shift %+.4f m\n",
             m.shift);
  } else if (isfinite(S->r->nose_position)) {
    snprintf(m.alignment, sizeof m.alignment, "the record's nose_position");
  } else {
    fprintf(stderr,
            "crossdyn: warning: %s has no nose_position and no --case was "
            "given: the trajectory stays in the record's x\n",
            in);
  }
  XD_TRY(xd_trajectory_write(a->out, S->t, S->r, &m, err));
  if (!a->quiet)
    printf("trajectory: %zu points, dx %.4g m, x %.3f .. %.3f m, band %.4g .. "
           "%.4g m (%.4g .. %.4g Hz at %.4g m/s), wrote %s\n",
           S->t->n, S->t->dx, S->t->x[0] + m.shift,
           S->t->x[S->t->n - 1] + m.shift, S->t->lambda_min,
           S->t->lambda_max, S->t->f_lo, S->t->f_hi, S->t->v_mean, a->out);
  return XD_OK;
}

int xd_cli_trajectory(int argc, char **argv) {
  xd_cli_measure_args a;
  int code = xd_cli_measure_parse(argc, argv, trajectory_usage, &a);
  if (code == 0 && a.n_inputs != 1)
    code = xd_cli_usage("trajectory takes one record", NULL, trajectory_usage);
  if (code == 0 && !(a.cmdline = xd_cli_join_args(argc, argv))) code = 1;
  if (code == 0) {
    xd_error err;
    xd_error_clear(&err);
    traj_state S;
    memset(&S, 0, sizeof S);
    int rc = run(&a, &S, &err);
    xd_trajectory_destroy(&S.t);
    xd_record_destroy(&S.r);
    xd_case_destroy(&S.c);
    code = rc == XD_OK ? 0 : xd_cli_fail(&err);
  }
  xd_cli_measure_free(&a);
  return code < 0 ? 0 : code;
}
