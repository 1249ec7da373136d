/* Benchmark (issue #26 goal 3): one IDA Hertz pass against one
 * newmark-paper pass of the default case on the same mesh (dx = 10 mm,
 * the 40 m track), measured in the same run: each a pass reused between
 * repeats (as a lifecycle reuses it), the two alternated repeat by repeat
 * so that a drift of the machine's speed hits both; best CPU time (and
 * wall time) of each, and their ratio. Prints figures; never fails on time.
 *
 *   bench_one_pass [repeats] [--set section.key=value]...
 *
 * (default 5 repeats; the overrides apply to both passes, before the
 * solver's own: e.g. --set track.dx=20mm.)
 *
 * Goal: the ratio of CPU times at most 2 (docs/performance.md,
 * "One pass"). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_case.h"

enum { XD_BENCH_MAX_SETS = 32 };

typedef struct {
  const char *label;
  bench_case bc;
  double wall, cpu;
} bench_side;

static int open_side(bench_side *s, const char *const *common, int n_common,
                     const char *const *own, xd_error *err) {
  const char *sets[XD_BENCH_MAX_SETS + 4];
  int n = 0;
  for (int i = 0; i < n_common; ++i) sets[n++] = common[i];
  for (int i = 0; own[i]; ++i) sets[n++] = own[i];
  sets[n] = NULL;
  s->wall = s->cpu = 1e300;
  return bench_case_open(&s->bc, sets, err);
}

static int time_side(bench_side *s, xd_error *err) {
  double w, c;
  int rc = bench_case_time(&s->bc, 1, &w, &c, err);
  if (w < s->wall) s->wall = w;
  if (c < s->cpu) s->cpu = c;
  return rc;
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
  static const char *const nm[] = {"solver.method=newmark-paper", NULL};
  static const char *const ida[] = {"solver.method=ida",
                                    "solver.contact=hertz", NULL};
  bench_side side[2] = {{.label = "newmark-paper"}, {.label = "ida hertz"}};
  xd_error err;
  xd_error_clear(&err);
  int rc = open_side(&side[0], common, n_common, nm, &err);
  if (rc == XD_OK) rc = open_side(&side[1], common, n_common, ida, &err);
  for (int r = 0; rc == XD_OK && r < repeats; ++r)
    for (int k = 0; rc == XD_OK && k < 2; ++k) rc = time_side(&side[k], &err);
  if (rc == XD_OK) {
    printf("default case%s, %zu nodes; best of %d (CPU and wall s)\n",
           n_common ? " with overrides" : "",
           xd_beam_num_nodes(side[0].bc.beam), repeats);
    for (int k = 0; k < 2; ++k)
      printf("%-14s cpu %8.4f  wall %8.4f  steps %7ld  peak F_C %8.2f kN\n",
             side[k].label, side[k].cpu, side[k].wall,
             side[k].bc.pass->n_steps, 1e-3 * bench_case_peak(&side[k].bc));
    printf("ratio ida hertz / newmark-paper: cpu %.3f  wall %.3f\n",
           side[1].cpu / side[0].cpu, side[1].wall / side[0].wall);
  } else {
    fprintf(stderr, "bench_one_pass: %s\n", err.msg);
  }
  bench_case_close(&side[0].bc);
  bench_case_close(&side[1].bc);
  return rc == XD_OK ? 0 : 1;
}
