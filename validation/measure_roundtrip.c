/* Validation study: the measurement chain on the model (issue #9, "round
 * trip"; docs/measurements.md).
 *
 * An IDA Hertz pass of the paper-consistent case (dx 10 mm, output every
 * 50 us = the sensor's 20 kHz, so the sensor takes the integrator's dense
 * output), the virtual sensor with noise 0.5 m/s^2 rms, bias 0.2 m/s^2 and
 * speed_error 0.5 %, then the trajectory; against the pass's own
 * wheel_displacement z_U(x) put through the same band
 * (xd_trajectory_bandpass_x). The measured trajectory is in the odometer's
 * x; it is aligned by the record's nose_position (a shift), as a user with
 * a nose marker would. Checked over 5 seeds: in-band RMS error <= 2 % of
 * the reference's peak-to-peak over the trajectory's valid part, trough
 * (the maximum of z within 1.5 m of the nose) within 20 mm. Reported: how
 * the error grows with the noise and with the speed error.
 *
 * Usage: validate_measure_roundtrip [output-dir]   (exit 1 on a failed check) */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/trajectory.h"
#include "xdval.h"

#define CASE XD_SOURCE_DIR "/cases/paper-consistent.ini"
#define TOL_RMS 0.02 /* of the reference's peak-to-peak */
#define TOL_TROUGH 0.02 /* m */

typedef struct {
  xd_params p;
  xdv_run run;
  double *xr, *zr; /* the reference on a uniform grid */
  size_t nr;
  double dx;
} study;

/* z_U over x on a grid of spacing dx (linear between the 50 us samples,
 * 1.4 mm apart at 100 km/h), through the band. */
static int reference(study *S, xd_error *err) {
  const xd_pass *ps = S->run.pass;
  const double x0 = ps->x_contact[0], x1 = ps->x_contact[ps->n_t - 1];
  S->dx = S->p.trajectory.dx;
  S->nr = (size_t)floor((x1 - x0) / S->dx) + 1;
  S->xr = calloc(2 * S->nr, sizeof(double));
  if (!S->xr) return XD_ERR_NOMEM;
  S->zr = S->xr + S->nr;
  size_t k = 0;
  for (size_t i = 0; i < S->nr; ++i) {
    double x = x0 + (double)i * S->dx;
    while (k + 2 < ps->n_t && ps->x_contact[k + 1] < x) ++k;
    double w = (x - ps->x_contact[k]) / (ps->x_contact[k + 1] - ps->x_contact[k]);
    S->xr[i] = x;
    S->zr[i] = (1.0 - w) * ps->wheel_displacement[k] + w * ps->wheel_displacement[k + 1];
  }
  return xd_trajectory_bandpass_x(S->zr, S->nr, S->dx, &S->p.trajectory,
                                  S->p.vehicle.speed, S->zr, err);
}

static double ref_at(const study *S, double x) {
  double q = (x - S->xr[0]) / S->dx;
  size_t i = (size_t)floor(q);
  if (q < 0.0 || i + 1 >= S->nr) return NAN;
  double w = q - (double)i;
  return (1.0 - w) * S->zr[i] + w * S->zr[i + 1];
}

typedef struct {
  double rms, ptp, trough_err, shift;
  int ok;
} result;

/* One sensor + trajectory with the given errors, compared. */
static int one(const study *S, double noise, double bias, double speed_err,
               long seed, result *res, xd_error *err) {
  xd_sensor_params sp = S->p.sensor;
  sp.noise = noise, sp.bias = bias, sp.speed_error = speed_err, sp.seed = seed;
  xd_sensor_frame fr = {S->p.solver.output_interval, S->p.vehicle.x_start,
                        S->p.vehicle.speed, S->p.geometry.nose_position, 0.0,
                        "roundtrip"};
  xd_record *r = NULL;
  xd_trajectory *t = NULL;
  int rc = xd_sensor_record(S->run.pass, &sp, &fr, &r, err);
  if (rc == XD_OK) rc = xd_trajectory_compute(r, &S->p.trajectory, &t, err);
  if (rc != XD_OK) {
    xd_record_destroy(&r);
    return rc;
  }
  const double nose = S->p.geometry.nose_position;
  res->shift = nose - r->nose_position; /* the nose marker's alignment */
  double s2 = 0.0, lo = INFINITY, hi = -INFINITY, zmax = -INFINITY,
         rmax = -INFINITY, xt = 0.0, xrf = 0.0;
  size_t n = 0;
  for (size_t k = 0; k < t->n; ++k) {
    double x = t->x[k] + res->shift, zr = ref_at(S, x);
    if (isnan(zr)) continue;
    s2 += (t->z[k] - zr) * (t->z[k] - zr), ++n;
    lo = fmin(lo, zr), hi = fmax(hi, zr);
    if (fabs(x - nose) <= 1.5) {
      if (t->z[k] > zmax) zmax = t->z[k], xt = x;
      if (zr > rmax) rmax = zr, xrf = x;
    }
  }
  res->rms = n ? sqrt(s2 / (double)n) : INFINITY;
  res->ptp = hi - lo;
  res->trough_err = xt - xrf;
  res->ok = n > 0 && res->rms <= TOL_RMS * res->ptp &&
            fabs(res->trough_err) <= TOL_TROUGH;
  xd_trajectory_destroy(&t);
  xd_record_destroy(&r);
  return XD_OK;
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : XD_VALIDATION_DIR;
  if (xdv_mkdir_p(dir) != 0) return 2;
  double t0 = xdv_now();
  study S;
  memset(&S, 0, sizeof S);
  const char *sets[] = {"solver.method=ida", "solver.contact=hertz",
                        "solver.output_interval=50 us"};
  if (xdv_case_params(CASE, sets, 3, &S.p) != 0) return 2;
  if (xdv_run_pass(&S.p, &S.run) != 0) return 2;
  xd_error err;
  xd_error_clear(&err);
  if (reference(&S, &err) != XD_OK) {
    fprintf(stderr, "reference: %s\n", err.msg);
    return 2;
  }
  FILE *rep = xdv_open(dir, "report.md");
  if (!rep) return 2;
  fprintf(rep,
          "# Validation: the measurement chain on the model\n\n"
          "An IDA Hertz pass of `cases/paper-consistent.ini` (dx 10 mm, 100 "
          "km/h, output every 50 us), the virtual sensor at 20 kHz, the "
          "trajectory with the default band (%.3g .. %.3g m); against the "
          "pass's wheel_displacement through the same band "
          "(`xd_trajectory_bandpass_x`), aligned by the record's "
          "nose_position. Produced by `build/validation/"
          "validate_measure_roundtrip` (ctest -R validation_measure_roundtrip)."
          "\n\n## Issue settings: noise 0.5 m/s^2, bias 0.2 m/s^2, speed "
          "error 0.5 %%\n\n| seed | RMS error (mm) | of peak-to-peak | trough "
          "error (mm) | alignment shift (mm) | ok |\n|---|---|---|---|---|---|\n",
          S.p.trajectory.lambda_min, S.p.trajectory.lambda_max);
  int fail = 0;
  for (long seed = 1; seed <= 5; ++seed) {
    result res;
    if (one(&S, 0.5, 0.2, 0.005, seed, &res, &err) != XD_OK) {
      fprintf(stderr, "seed %ld: %s\n", seed, err.msg);
      return 2;
    }
    fail |= !res.ok;
    fprintf(rep, "| %ld | %.4f | %.4f | %+.1f | %+.1f | %s |\n", seed,
            1e3 * res.rms, res.rms / res.ptp, 1e3 * res.trough_err,
            1e3 * res.shift, res.ok ? "yes" : "**no**");
    printf("seed %ld: rms %.3g of ptp, trough %+.1f mm\n", seed,
           res.rms / res.ptp, 1e3 * res.trough_err);
  }
  fprintf(rep, "\nTolerances: RMS <= %.0f %% of the peak-to-peak, trough "
               "within %.0f mm.\n\n## Error against the noise (bias 0, speed "
               "error 0, seed 1)\n\n| noise (m/s^2 rms) | RMS of peak-to-peak "
               "|\n|---|---|\n",
          100 * TOL_RMS, 1e3 * TOL_TROUGH);
  const double noises[] = {0.0, 0.5, 1.0, 2.0, 5.0, 10.0};
  for (size_t i = 0; i < sizeof noises / sizeof noises[0]; ++i) {
    result res;
    if (one(&S, noises[i], 0.0, 0.0, 1, &res, &err) != XD_OK) return 2;
    fprintf(rep, "| %.1f | %.2e |\n", noises[i], res.rms / res.ptp);
  }
  fprintf(rep, "\n## Error against the speed error (noise 0, bias 0)\n\n"
               "| speed error | RMS of peak-to-peak | trough error (mm) |\n"
               "|---|---|---|\n");
  const double serr[] = {0.0, 0.005, 0.01, 0.02, 0.05};
  for (size_t i = 0; i < sizeof serr / sizeof serr[0]; ++i) {
    result res;
    if (one(&S, 0.0, 0.0, serr[i], 1, &res, &err) != XD_OK) return 2;
    fprintf(rep, "| %.1f %% | %.2e | %+.1f |\n", 100 * serr[i],
            res.rms / res.ptp, 1e3 * res.trough_err);
  }
  fprintf(rep, "\nWall time %.1f s (a noisy shared machine).\n\n%s\n",
          xdv_now() - t0, fail ? "**FAILED**" : "All checks passed.");
  fclose(rep);
  free(S.xr);
  xdv_run_free(&S.run);
  printf("measure_roundtrip: %s (report %s/report.md)\n",
         fail ? "FAILED" : "passed", dir);
  return fail;
}
