/* crossdyn tests: shared helpers and closed forms (validation-anchors). */
#ifndef XD_TEST_UTIL_H
#define XD_TEST_UTIL_H

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>

#include "crossdyn/crossdyn.h"

/* The paper's scheme on its 40 m track (cases/paper-consistent.ini: the
 * default case before the reference case, which most unit tests are
 * written against). */
#define XD_PAPER_CASE XD_SOURCE_DIR "/cases/paper-consistent.ini"

/* Table 1 of the paper in SI, written out by hand (not read from a case). */
#define XD_T1_F0 1.0e5     /* N */
#define XD_T1_MU 2000.0    /* kg */
#define XD_T1_M 480.0      /* kg/m */
#define XD_T1_EI 2.44e7    /* N m^2 */
#define XD_T1_K 1.6e7      /* N/m^2 */
#define XD_T1_ETA 1.67e5   /* N s/m^2 */

/* Anchor 1: Hetenyi, point load on an infinite Winkler beam. */
static inline double xd_hetenyi_beta(double k, double EI) {
  return pow(k / (4.0 * EI), 0.25);
}
static inline double xd_hetenyi_w(double P, double k, double EI, double x) {
  double b = xd_hetenyi_beta(k, EI), s = b * fabs(x);
  return P * b / (2.0 * k) * exp(-s) * (cos(s) + sin(s));
}
static inline double xd_critical_speed_cf(double k, double EI, double m) {
  return pow(4.0 * k * EI / (m * m), 0.25);
}

/* Check that |a - b| <= tol * |ref|, with a message. */
#define XD_ASSERT_REL(a, b, tol)                                               \
  do {                                                                         \
    double xa_ = (a), xb_ = (b);                                               \
    double xr_ = fabs(xa_ - xb_) / fmax(fabs(xb_), 1e-300);                    \
    if (!(xr_ <= (tol)))                                                       \
      fail_msg("%s = %.12g vs %s = %.12g: relative error %.3e > %.3e", #a,     \
               xa_, #b, xb_, xr_, (double)(tol));                              \
  } while (0)

#define XD_ASSERT_CLOSE(a, b, tol)                                             \
  do {                                                                         \
    double xa_ = (a), xb_ = (b);                                               \
    if (!(fabs(xa_ - xb_) <= (tol)))                                           \
      fail_msg("%s = %.12g vs %s = %.12g: |diff| %.3e > %.3e", #a, xa_, #b,    \
               xb_, fabs(xa_ - xb_), (double)(tol));                           \
  } while (0)

#include <stdio.h>
#include <string.h>

/* The paper's Table 1 track and wheel, set by hand (not from a case file). */
static inline xd_params xd_paper_params(double length, double dx, double speed) {
  xd_params p;
  memset(&p, 0, sizeof p);
  snprintf(p.name, sizeof p.name, "test");
  p.track = (xd_track_params){.length = length, .dx = dx,
                              .bending_stiffness = XD_T1_EI,
                              .mass_per_length = XD_T1_M,
                              .bed_stiffness = XD_T1_K,
                              .bed_viscosity = XD_T1_ETA,
                              .boundary = XD_BOUNDARY_SIMPLY_SUPPORTED};
  p.vehicle = (xd_vehicle_params){.wheel_load = XD_T1_F0,
                                  .unsprung_mass = XD_T1_MU, .speed = speed,
                                  .x_start = 5.0, .x_end = length - 5.0,
                                  .suspension_frequency = 1.5,
                                  .suspension_damping_ratio = 0.1,
                                  .gravity = 9.81};
  p.geometry.nose_position = 0.5 * length;
  p.geometry.dip_length = 2.0;
  p.geometry.wear_length = 0.5;
  p.geometry.wear_offset = 0.1;
  p.solver.method = XD_METHOD_NEWMARK_PAPER;
  p.solver.dt = dx / speed;
  p.solver.initial_state = XD_INIT_STATIC;
  p.solver.rtol = 1e-6;
  p.solver.atol = 1e-9;
  p.solver.atol_velocity = 1e-4;
  p.solver.max_order = 2;
  p.vehicle.wheel_radius = 0.46;
  p.output.every = 1;
  return p;
}

typedef struct {
  xd_beam *beam;
  xd_geometry *geom;
  xd_pass *pass;
} xd_run_t;

static inline void xd_run_pass(const xd_params *p, xd_run_t *r) {
  xd_error err;
  xd_error_clear(&err);
  memset(r, 0, sizeof *r);
  assert_int_equal(xd_beam_create_from_params(&p->track, &r->beam, &err), XD_OK);
  assert_int_equal(xd_geometry_create(&p->geometry, "test", &r->geom, &err),
                   XD_OK);
  assert_int_equal(xd_pass_create(xd_beam_num_nodes(r->beam), &r->pass, &err),
                   XD_OK);
  int rc = xd_pass_run(p, r->beam, r->geom, r->pass, &err);
  if (rc != XD_OK) fail_msg("pass failed: %s", err.msg);
}

static inline void xd_free_run(xd_run_t *r) {
  xd_pass_destroy(&r->pass);
  xd_geometry_destroy(&r->geom);
  xd_beam_destroy(&r->beam);
}

#endif
