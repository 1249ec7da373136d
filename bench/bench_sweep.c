/* bench_sweep: the sweep on 1 and on 2 MPI ranks (docs/sweeps.md, "Bench").
 *
 *   build/bench/bench_sweep [CASES [CYCLES [DX]]]     (16, 2e5, "20 mm")
 *
 * CASES long-term cases of the paper-consistent crossing (newmark-paper,
 * speeds 80 to 155 km/h), run by `crossdyn sweep` under `mpirun -n 1` and
 * `mpirun -n 2` into two fresh directories; the cases' own wall times come
 * from each index. Prints, per rank count: the command's wall time T, the
 * sum of the case times C, the sweep's own overhead (P T - C) / C (process
 * start, MPI, checking the directory, status files, the index, and idle
 * ranks at the end), and the parallel efficiency T_1 / (2 T_2). Never fails
 * on time. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench_clock.h"

static int sh(const char *cmd) {
  int rc = system(cmd);
  if (rc != 0) fprintf(stderr, "bench_sweep: '%s' returned %d\n", cmd, rc);
  return rc;
}

/* Sum and count of the index's wall_time column, done cases only. */
static double case_seconds(const char *dir, int *n_done) {
  char path[4400];
  snprintf(path, sizeof path, "%s/index.csv", dir);
  FILE *f = fopen(path, "r");
  *n_done = 0;
  if (!f) return 0.0;
  static char line[1 << 16];
  int col = -1;
  double sum = 0.0;
  if (fgets(line, sizeof line, f)) { /* the header: find "wall_time [s]" */
    int c = 0;
    for (char *t = strtok(line, ","); t; t = strtok(NULL, ","), ++c)
      if (strncmp(t, "wall_time", 9) == 0) col = c;
  }
  while (col >= 0 && fgets(line, sizeof line, f)) {
    int c = 0, done = 0;
    for (char *t = strtok(line, ","); t; t = strtok(NULL, ","), ++c) {
      if (c == 1) done = strcmp(t, "done") == 0;
      if (c == col && done) sum += strtod(t, NULL), ++*n_done;
    }
  }
  fclose(f);
  return sum;
}

int main(int argc, char **argv) {
  int n = argc > 1 ? atoi(argv[1]) : 16;
  const char *cycles = argc > 2 ? argv[2] : "2e5";
  const char *dx = argc > 3 ? argv[3] : "20 mm";
  if (n < 2) n = 2;
  char tmp[] = "/tmp/xd-bench-sweep-XXXXXX";
  if (!mkdtemp(tmp)) return 1;
  char sweep[4200], cmd[16384];
  snprintf(sweep, sizeof sweep, "%s/bench.ini", tmp);
  FILE *f = fopen(sweep, "w");
  if (!f) return 1;
  fprintf(f,
          "[sweep]\nbase = %s/cases/paper-consistent.ini\n[set]\n"
          "track.dx = %s\nlongterm.cycles = %s\n[axes]\n"
          "vehicle.speed = linear(80 km/h, %g km/h, %d)\n",
          XD_SOURCE_DIR, dx, cycles, 80.0 + 5.0 * (n - 1), n);
  fclose(f);
  printf("bench_sweep: %d long-term cases (paper-consistent, newmark-paper, "
         "dx %s, %s cycles), %s\n",
         n, dx, cycles, XD_MPIEXEC[0] ? XD_MPIEXEC : "no MPI: serial only");
  double T[3] = {0, 0, 0}, C[3] = {0, 0, 0};
  int ranks_max = XD_MPIEXEC[0] ? 2 : 1;
  for (int P = 1; P <= ranks_max; ++P) {
    if (XD_MPIEXEC[0])
      snprintf(cmd, sizeof cmd,
               "%s -n %d --allow-run-as-root --oversubscribe --bind-to none "
               "%s sweep %s -o %s/ranks%d --quiet 2>/dev/null",
               XD_MPIEXEC, P, XD_CLI_PATH, sweep, tmp, P);
    else
      snprintf(cmd, sizeof cmd, "%s sweep %s -o %s/ranks%d --quiet 2>/dev/null",
               XD_CLI_PATH, sweep, tmp, P);
    double t0 = bench_clock(CLOCK_MONOTONIC);
    int rc = sh(cmd);
    T[P] = bench_clock(CLOCK_MONOTONIC) - t0;
    char dir[4300];
    snprintf(dir, sizeof dir, "%s/ranks%d", tmp, P);
    int done = 0;
    C[P] = case_seconds(dir, &done);
    printf("  %d rank%s: wall %.2f s, cases %d done, case time %.2f s "
           "(%.3f s per case), overhead (P T - C)/C = %.2f %%%s\n",
           P, P == 1 ? " " : "s", T[P], done, C[P], done ? C[P] / done : 0.0,
           C[P] > 0 ? 100.0 * ((double)P * T[P] - C[P]) / C[P] : 0.0,
           rc ? " (the sweep failed)" : "");
  }
  if (ranks_max == 2 && T[2] > 0)
    printf("  parallel efficiency T_1 / (2 T_2) = %.3f (goal >= 0.9); the "
           "case time itself grew %.1f %% on 2 ranks (the cores' share)\n",
           T[1] / (2.0 * T[2]), C[1] > 0 ? 100.0 * (C[2] - C[1]) / C[1] : 0.0);
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
  sh(cmd);
  return 0;
}
