/* crossdyn benches: one pass of the paper-consistent case with overrides,
 * set up once and timed over repeats (the set-up the pass benches share). */
#ifndef CROSSDYN_BENCH_CASE_H
#define CROSSDYN_BENCH_CASE_H

#include <stddef.h>

#include "bench_clock.h"
#include "crossdyn/crossdyn.h"

typedef struct {
  xd_case *c;
  xd_params p;
  xd_beam *beam;
  xd_geometry *geom;
  xd_pass *pass;
} bench_case;

/* The paper-consistent case (cases/paper-consistent.ini, the default before
 * cases/reference.ini) with the NULL-terminated overrides sets (or NULL),
 * resolved, with its beam, geometry and a pass. */
static inline int bench_case_open(bench_case *b, const char *const *sets,
                                  xd_error *err) {
  b->c = NULL, b->beam = NULL, b->geom = NULL, b->pass = NULL;
  int rc = xd_case_load_file(XD_PAPER_CASE, &b->c, err);
  for (int i = 0; rc == XD_OK && sets && sets[i]; ++i)
    rc = xd_case_set(b->c, sets[i], err);
  if (rc == XD_OK) rc = xd_case_resolve(b->c, &b->p, NULL, err);
  if (rc == XD_OK) rc = xd_beam_create_from_params(&b->p.track, &b->beam, err);
  if (rc == XD_OK)
    rc = xd_geometry_create(&b->p.geometry, "default", &b->geom, err);
  if (rc == XD_OK)
    rc = xd_pass_create(xd_beam_num_nodes(b->beam), &b->pass, err);
  return rc;
}

/* The best wall and CPU time (s; cpu may be NULL) of repeats passes. */
static inline int bench_case_time(bench_case *b, int repeats, double *wall,
                                  double *cpu, xd_error *err) {
  int rc = XD_OK;
  *wall = 1e300;
  if (cpu) *cpu = 1e300;
  for (int r = 0; rc == XD_OK && r < repeats; ++r) {
    double w0 = bench_clock(CLOCK_MONOTONIC);
    double c0 = bench_clock(CLOCK_PROCESS_CPUTIME_ID);
    rc = xd_pass_run(&b->p, b->beam, b->geom, b->pass, err);
    double w = bench_clock(CLOCK_MONOTONIC) - w0;
    double cp = bench_clock(CLOCK_PROCESS_CPUTIME_ID) - c0;
    if (w < *wall) *wall = w;
    if (cpu && cp < *cpu) *cpu = cp;
  }
  return rc;
}

/* The peak contact force of the last pass (N). */
static inline double bench_case_peak(const bench_case *b) {
  double peak = 0.0;
  for (size_t i = 0; i < b->pass->n_t; ++i)
    if (b->pass->contact_force[i] > peak) peak = b->pass->contact_force[i];
  return peak;
}

static inline void bench_case_close(bench_case *b) {
  xd_pass_destroy(&b->pass);
  xd_geometry_destroy(&b->geom);
  xd_beam_destroy(&b->beam);
  xd_case_destroy(&b->c);
}

#endif
