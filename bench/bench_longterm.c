/* Benchmark: the full lifecycle (2e6 load cycles) of the default case
 * (paper-consistent) with adaptive cycle jumping: passes, rejected jumps,
 * wall and CPU time, the settlement at the nose at the end.
 * Prints figures; never fails on time.
 *
 * Usage: bench_longterm [--set KEY=VALUE ...]
 *   bench_longterm                                  newmark-paper, dx 10 mm
 *   bench_longterm --set solver.method=ida --set solver.contact=hertz
 * The goal (newmark-paper, dx 10 mm): at most 300 passes, under
 * 30 s wall on a 2-core machine. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"
#include "crossdyn/crossdyn.h"

typedef struct {
  double cycle;
  long passes, rejected;
  double s_nose, s_max;
  double x_nose, dx;
} last_state;

static int keep(void *ctx, const xd_longterm_snapshot *s, xd_error *err) {
  (void)err;
  last_state *L = ctx;
  size_t j = (size_t)lround(L->x_nose / L->dx);
  L->cycle = s->cycle, L->passes = s->passes, L->rejected = s->rejected;
  L->s_nose = j < s->n_nodes ? s->settlement[j] : NAN;
  L->s_max = 0.0;
  for (size_t i = 0; i < s->n_nodes; ++i)
    L->s_max = fmax(L->s_max, s->settlement[i]);
  return XD_OK;
}

int main(int argc, char **argv) {
  xd_error err;
  xd_error_clear(&err);
  xd_case *c = NULL;
  xd_params p;
  xd_beam *beam = NULL;
  xd_geometry *geom = NULL;
  xd_pass *pass = NULL;
  int rc = xd_case_load_file(XD_PAPER_CASE, &c, &err);
  if (rc == XD_OK) rc = xd_case_set(c, "longterm.cycles=2e6", &err);
  for (int i = 1; rc == XD_OK && i < argc; ++i) {
    if (strcmp(argv[i], "--set") == 0 && i + 1 < argc)
      rc = xd_case_set(c, argv[++i], &err);
    else {
      fprintf(stderr, "usage: bench_longterm [--set KEY=VALUE ...]\n");
      xd_case_destroy(&c);
      return 2;
    }
  }
  if (rc == XD_OK) rc = xd_case_resolve(c, &p, NULL, &err);
  if (rc == XD_OK) rc = xd_beam_create_from_params(&p.track, &beam, &err);
  if (rc == XD_OK) rc = xd_geometry_create(&p.geometry, "default", &geom, &err);
  if (rc == XD_OK) rc = xd_pass_create(xd_beam_num_nodes(beam), &pass, &err);
  last_state L = {0};
  if (rc == XD_OK) {
    L.x_nose = p.geometry.nose_position, L.dx = p.track.dx;
    xd_longterm_sink sink = {keep, NULL, &L, NULL, NULL, NULL};
    double t0 = bench_clock(CLOCK_MONOTONIC);
    double c0 = bench_clock(CLOCK_PROCESS_CPUTIME_ID);
    rc = xd_longterm_run(&p, beam, geom, pass, NULL, &sink, NULL, &err);
    double t = bench_clock(CLOCK_MONOTONIC) - t0, cpu = bench_clock(CLOCK_PROCESS_CPUTIME_ID) - c0;
    if (rc == XD_OK) {
      printf("lifecycle %.0f cycles (%.1f Mt), %s, dx %.0f mm, tolerance %g\n",
             L.cycle, xd_settlement_tonnage(&p.settlement, L.cycle),
             p.solver.method == XD_METHOD_IDA ? "ida" : "newmark-paper",
             1e3 * p.track.dx, p.longterm.tolerance);
      printf("passes %ld (rejected jumps %ld)  wall %.1f s  cpu %.1f s  "
             "%.3f s/pass\n",
             L.passes, L.rejected, t, cpu, t / (double)L.passes);
      printf("settlement at the nose %.3f mm, max %.3f mm\n", 1e3 * L.s_nose,
             1e3 * L.s_max);
    }
  }
  if (rc != XD_OK) fprintf(stderr, "bench_longterm: %s\n", err.msg);
  xd_pass_destroy(&pass);
  xd_geometry_destroy(&geom);
  xd_beam_destroy(&beam);
  xd_case_destroy(&c);
  return rc == XD_OK ? 0 : 1;
}
