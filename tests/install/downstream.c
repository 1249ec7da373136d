/* A downstream program of an installed libcrossdyn (tests/test_install.sh):
 * the public API only. Loads the embedded default case, resolves it, builds
 * its beam and prints the version, the node count and the critical speed;
 * exits 0 when the mesh is consistent with the case (it spans the track,
 * increasing, with at most length/dx + 1 nodes). */
#include <math.h>
#include <stdio.h>

#include <crossdyn/crossdyn.h>

int main(void) {
  xd_error err;
  xd_error_clear(&err);
  xd_case *c = NULL;
  xd_beam *beam = NULL;
  xd_params p;
  int rc = xd_case_load_default(&c, &err);
  if (rc == XD_OK) rc = xd_case_resolve(c, &p, stderr, &err);
  if (rc == XD_OK) rc = xd_beam_create_from_params(&p.track, &beam, &err);
  if (rc != XD_OK) {
    fprintf(stderr, "downstream: %s\n", err.msg);
    xd_case_destroy(&c);
    return 1;
  }
  /* the mesh spans the track, increasing, with at most the uniform grid's
   * nodes (the default case is graded: docs/model.md, "Graded mesh") */
  size_t n = xd_beam_num_nodes(beam);
  const double *x = xd_beam_nodes(beam);
  int ok = n >= 2 && x[0] == 0.0 &&
           fabs(x[n - 1] - p.track.length) <= 1e-9 * p.track.length &&
           (double)n <= p.track.length / p.track.dx + 1.5;
  for (size_t i = 1; ok && i < n; ++i) ok = x[i] > x[i - 1];
  printf("crossdyn %s: %zu nodes, critical speed %.2f m/s\n", xd_version(), n,
         xd_critical_speed(&p.track));
  xd_beam_destroy(&beam);
  xd_case_destroy(&c);
  return ok ? 0 : 1;
}
