/* Benchmark (issue #25): one IDA Hertz pass of the default case
 * (cases/reference.ini) on the tensionless bed over a settled crossing
 * against the same pass on the bilateral bed, measured in the same run,
 * alternated repeat by repeat: best CPU and wall time of each and their
 * ratio. The settled crossing is a cosine void 6 m long and 3 mm deep
 * centred on the nose (the order of a lifecycle's gap at the nose,
 * docs/longterm.md); the tensionless pass's rail hangs over it and the
 * wheel closes it. Prints figures; never fails on time.
 *
 *   bench_tensionless [repeats] [--set section.key=value]...
 *
 * Goal: the ratio of CPU times at most 2 (docs/performance.md,
 * "Tensionless bed"). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_clock.h"
#include "crossdyn/crossdyn.h"

enum { XD_BENCH_MAX_SETS = 32 };

typedef struct {
  const char *label;
  xd_case *c;
  xd_params p;
  xd_beam *beam;
  xd_geometry *geom;
  xd_pass *pass;
  double wall, cpu;
} side_t;

static int open_side(side_t *s, const char *const *common, int n_common,
                     const char *const *own, xd_error *err) {
  s->wall = s->cpu = 1e300;
  int rc = xd_case_load_default(&s->c, err);
  for (int i = 0; rc == XD_OK && i < n_common; ++i)
    rc = xd_case_set(s->c, common[i], err);
  for (int i = 0; rc == XD_OK && own[i]; ++i) rc = xd_case_set(s->c, own[i], err);
  if (rc == XD_OK) rc = xd_case_resolve(s->c, &s->p, NULL, err);
  if (rc == XD_OK) rc = xd_beam_create_from_params(&s->p.track, &s->beam, err);
  if (rc == XD_OK)
    rc = xd_geometry_create(&s->p.geometry, "default", &s->geom, err);
  if (rc == XD_OK)
    rc = xd_pass_create(xd_beam_num_nodes(s->beam), &s->pass, err);
  return rc;
}

static int time_side(side_t *s, xd_error *err) {
  double w0 = bench_clock(CLOCK_MONOTONIC);
  double c0 = bench_clock(CLOCK_PROCESS_CPUTIME_ID);
  int rc = xd_pass_run(&s->p, s->beam, s->geom, s->pass, err);
  double w = bench_clock(CLOCK_MONOTONIC) - w0;
  double c = bench_clock(CLOCK_PROCESS_CPUTIME_ID) - c0;
  if (w < s->wall) s->wall = w;
  if (c < s->cpu) s->cpu = c;
  return rc;
}

static double peak(const xd_pass *p) {
  double F = 0.0;
  for (size_t i = 0; i < p->n_t; ++i)
    if (p->contact_force[i] > F) F = p->contact_force[i];
  return F;
}

static void close_side(side_t *s) {
  xd_pass_destroy(&s->pass);
  xd_geometry_destroy(&s->geom);
  xd_beam_destroy(&s->beam);
  xd_case_destroy(&s->c);
}

int main(int argc, char **argv) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  int repeats = 5, n_common = 0;
  const char *common[XD_BENCH_MAX_SETS];
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--set") == 0 && i + 1 < argc &&
        n_common < XD_BENCH_MAX_SETS)
      common[n_common++] = argv[++i];
    else
      repeats = atoi(argv[i]);
  }
  if (repeats < 1) repeats = 1;
  static const char *const bil[] = {"track.bed=bilateral", NULL};
  static const char *const ten[] = {"track.bed=tensionless",
                                    "track.void_start=117m",
                                    "track.void_end=123m",
                                    "track.void_depth=3mm", NULL};
  side_t side[2] = {{.label = "bilateral"}, {.label = "tensionless"}};
  xd_error err;
  xd_error_clear(&err);
  int rc = open_side(&side[0], common, n_common, bil, &err);
  if (rc == XD_OK) rc = open_side(&side[1], common, n_common, ten, &err);
  for (int r = 0; rc == XD_OK && r < repeats; ++r)
    for (int k = 0; rc == XD_OK && k < 2; ++k) rc = time_side(&side[k], &err);
  if (rc == XD_OK) {
    printf("default case (IDA, Hertz)%s, %zu nodes; best of %d (CPU and "
           "wall s)\n",
           n_common ? " with overrides" : "",
           xd_beam_num_nodes(side[0].beam), repeats);
    for (int k = 0; k < 2; ++k)
      printf("%-12s cpu %8.4f  wall %8.4f  steps %7ld  peak F_C %8.2f kN\n",
             side[k].label, side[k].cpu, side[k].wall, side[k].pass->n_steps,
             1e-3 * peak(side[k].pass));
    printf("ratio tensionless / bilateral: cpu %.3f  wall %.3f\n",
           side[1].cpu / side[0].cpu, side[1].wall / side[0].wall);
  } else {
    fprintf(stderr, "bench_tensionless: %s\n", err.msg);
  }
  close_side(&side[0]);
  close_side(&side[1]);
  return rc == XD_OK ? 0 : 1;
}
