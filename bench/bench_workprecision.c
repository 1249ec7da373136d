/* Work-precision of the pass solvers (issue #3 item 6; docs/convergence.md).
 *
 * The default case (paper-consistent) at dx = 10 mm, Hertz contact. The
 * reference is ida at rtol 1e-9 (atol 1e-12 m, atol_velocity 1e-7 m/s).
 * Against it: ida (hertz) at rtol 1e-4 .. 1e-8 with atol and atol_velocity
 * scaled with rtol (1e-9 m and 1e-4 m/s at rtol 1e-6), at max_order 2
 * (and 5 with --order5: slow) and with atol_velocity x 0.1 and x 10; cvode
 * (max_order 2) and arkode (esdirk3) at the same rtol; and newmark-paper at dt = dx/v,
 * /2, /4, /8 (rigid, node-snapped: a different discretisation of the
 * contact, so its error contains a modelling difference that does not
 * vanish with dt). Errors: the support-load envelope's max norm over
 * [x_start, x_end] relative to its maximum, and the peak contact force's
 * relative error. IDA samples /pass every 2e-5 s (the reference too).
 *
 *   bench_workprecision [CSV] [--order5]  (default workprecision.csv;
 *                                          Markdown on stdout)
 *   /usr/bin/python3 postprocess/plot_workprecision.py CSV -o PNG */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"
#include "crossdyn/crossdyn.h"

#define OUT_INTERVAL "solver.output_interval=2e-5 s"

typedef struct {
  char method[16];
  double value; /* rtol or dt */
  long max_order;
  double atol_v_factor;
  double cpu, wall, peak, q_max, err_q, err_F;
  long steps;
  size_t n;
  double *q;
  double x0, x1, dx;
} wp_run;

/* One pass of the default case with the assignments (NULL-terminated). */
static int run(const char *const *sets, wp_run *r, xd_error *err) {
  xd_case *c = NULL;
  xd_params p;
  xd_beam *beam = NULL;
  xd_geometry *geom = NULL;
  xd_pass *ps = NULL;
  int rc = xd_case_load_file(XD_PAPER_CASE, &c, err);
  for (int i = 0; rc == XD_OK && sets[i]; ++i) rc = xd_case_set(c, sets[i], err);
  if (rc == XD_OK) rc = xd_case_resolve(c, &p, NULL, err);
  if (rc == XD_OK) rc = xd_beam_create_from_params(&p.track, &beam, err);
  if (rc == XD_OK) rc = xd_geometry_create(&p.geometry, "default", &geom, err);
  if (rc == XD_OK) rc = xd_pass_create(xd_beam_num_nodes(beam), &ps, err);
  double w0 = bench_clock(CLOCK_MONOTONIC), c0 = bench_clock(CLOCK_PROCESS_CPUTIME_ID);
  if (rc == XD_OK) rc = xd_pass_run(&p, beam, geom, ps, err);
  r->wall = bench_clock(CLOCK_MONOTONIC) - w0;
  r->cpu = bench_clock(CLOCK_PROCESS_CPUTIME_ID) - c0;
  if (rc == XD_OK) {
    r->n = ps->n_nodes, r->dx = p.track.dx;
    r->x0 = p.vehicle.x_start, r->x1 = p.vehicle.x_end;
    r->steps = ps->stats.steps ? ps->stats.steps : ps->n_steps;
    r->max_order = p.solver.max_order;
    r->q = malloc(r->n * sizeof *r->q);
    if (!r->q) rc = xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  }
  if (rc == XD_OK) {
    memcpy(r->q, ps->support_load_max, r->n * sizeof *r->q);
    r->peak = -INFINITY;
    for (size_t i = 0; i < ps->n_t; ++i)
      r->peak = fmax(r->peak, ps->contact_force[i]);
  }
  xd_pass_destroy(&ps);
  xd_geometry_destroy(&geom);
  xd_beam_destroy(&beam);
  xd_case_destroy(&c);
  return rc;
}

static void errors(wp_run *r, const wp_run *ref) {
  double dmax = 0.0, qref = 0.0;
  for (size_t k = 0; k < r->n && k < ref->n; ++k) {
    double x = (double)k * r->dx;
    if (x < r->x0 - 1e-9 || x > r->x1 + 1e-9) continue;
    dmax = fmax(dmax, fabs(r->q[k] - ref->q[k]));
    qref = fmax(qref, fabs(ref->q[k]));
  }
  r->q_max = qref;
  r->err_q = dmax / qref;
  r->err_F = fabs(r->peak - ref->peak) / ref->peak;
}

/* An adaptive solver (ida, cvode, arkode) at rtol, Hertz contact. */
static int adaptive_run(const char *method, double rtol, long order,
                        double fav, wp_run *r, xd_error *err) {
  char s_rtol[64], s_atol[64], s_atolv[64], s_ord[64];
  double scale = rtol / 1e-6;
  snprintf(s_rtol, sizeof s_rtol, "solver.rtol=%.17g", rtol);
  snprintf(s_atol, sizeof s_atol, "solver.atol=%.17g m", 1e-9 * scale);
  snprintf(s_atolv, sizeof s_atolv, "solver.atol_velocity=%.17g m/s",
           1e-4 * scale * fav);
  snprintf(s_ord, sizeof s_ord, "solver.max_order=%ld", order);
  char s_method[64];
  snprintf(s_method, sizeof s_method, "solver.method=%s", method);
  const char *sets[] = {s_method, "solver.contact=hertz",
                        OUT_INTERVAL, s_rtol, s_atol, s_atolv, s_ord, NULL};
  snprintf(r->method, sizeof r->method, "%s", method);
  r->value = rtol, r->atol_v_factor = fav;
  return run(sets, r, err);
}

static int newmark_run(double dt, wp_run *r, xd_error *err) {
  char s_dt[64];
  snprintf(s_dt, sizeof s_dt, "solver.dt=%.17g s", dt);
  const char *sets[] = {"solver.method=newmark-paper", s_dt, NULL};
  snprintf(r->method, sizeof r->method, "newmark");
  r->value = dt, r->atol_v_factor = NAN;
  int rc = run(sets, r, err);
  r->max_order = 0;
  return rc;
}

static void print_row(FILE *f, const wp_run *r, int csv) {
  if (csv)
    fprintf(f, "%s,%.6g,%ld,%.6g,%.6g,%.6g,%ld,%.10g,%.10g,%.6g,%.6g\n",
            r->method, r->value, r->max_order, r->atol_v_factor, r->cpu,
            r->wall, r->steps, r->peak, r->q_max, r->err_q, r->err_F);
  else
    fprintf(f, "| %s | %.3g | %ld | %.3g | %.3f | %.3f | %ld | %.3f | "
               "%.3e | %.3e |\n",
            r->method, r->value, r->max_order, r->atol_v_factor, r->cpu,
            r->wall, r->steps, 1e-3 * r->peak, r->err_q, r->err_F);
}

int main(int argc, char **argv) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  const char *csv_path = "workprecision.csv";
  int order5 = 0;
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--order5") == 0) order5 = 1;
    else csv_path = argv[i];
  }
  xd_error err;
  xd_error_clear(&err);
  enum { MAXR = 40 };
  wp_run ref, runs[MAXR];
  memset(&ref, 0, sizeof ref);
  memset(runs, 0, sizeof runs);
  size_t n = 0;
  int rc = adaptive_run("ida", 1e-9, 2, 1.0, &ref, &err);
  if (rc == XD_OK) errors(&ref, &ref);
  if (rc == XD_OK)
    printf("reference: ida hertz rtol 1e-9, dx = 10 mm: peak F_C %.4f kN, "
           "max support load %.4f kN/m, %ld steps, cpu %.2f s\n\n",
           1e-3 * ref.peak, 1e-3 * ref.q_max, ref.steps, ref.cpu);
  const double rtols[] = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
  /* max_order 5 only with --order5: BDF orders 3-5 are not stable on the
   * grid modes and IDA crawls (docs/convergence.md) */
  const long orders[] = {2, 5};
  const size_t n_orders = order5 ? 2 : 1;
  for (size_t o = 0; rc == XD_OK && o < n_orders; ++o)
    for (size_t i = 0; rc == XD_OK && i < 5; ++i)
      rc = adaptive_run("ida", rtols[i], orders[o], 1.0, &runs[n++], &err);
  const double favs[] = {0.1, 10.0};
  for (size_t j = 0; rc == XD_OK && j < 2; ++j)
    for (size_t i = 1; rc == XD_OK && i < 4; ++i)
      rc = adaptive_run("ida", rtols[i], 2, favs[j], &runs[n++], &err);
  /* the cross-checks: CVODE (BDF, max_order 2 as IDA: at 5 it crawled here)
   * and ARKODE (ESDIRK order 3; max_order does not apply) */
  const char *const others[] = {"cvode", "arkode"};
  for (size_t m = 0; rc == XD_OK && m < 2; ++m)
    for (size_t i = 0; rc == XD_OK && i < 5; ++i)
      rc = adaptive_run(others[m], rtols[i], 2, 1.0, &runs[n++],
                        &err);
  const double dt0 = 0.01 / (100.0 / 3.6);
  for (int k = 0; rc == XD_OK && k < 4; ++k)
    rc = newmark_run(dt0 / (double)(1 << k), &runs[n++], &err);
  if (rc != XD_OK) {
    fprintf(stderr, "bench_workprecision: %s\n", err.msg);
    return 1;
  }
  FILE *f = fopen(csv_path, "w");
  if (!f) {
    fprintf(stderr, "bench_workprecision: cannot write %s\n", csv_path);
    return 1;
  }
  fprintf(f, "method,value,max_order,atol_v_factor,cpu_time,wall_time,steps,"
             "peak_contact_force,q_ref,err_support_load,err_peak_force\n");
  printf("| method | rtol or dt (s) | max_order | atol_v x | cpu (s) | "
         "wall (s) | steps | peak F_C (kN) | err q_max-norm (rel) | "
         "err peak F_C (rel) |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < n; ++i) {
    errors(&runs[i], &ref);
    print_row(f, &runs[i], 1);
    print_row(stdout, &runs[i], 0);
    free(runs[i].q);
  }
  fclose(f);
  free(ref.q);
  printf("\nwrote %s\n", csv_path);
  return 0;
}
