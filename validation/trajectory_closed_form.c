/* Validation study: the wheel trajectory from an axle-box record
 * (xd_trajectory_compute, docs/trajectory.md) on records whose trajectory is
 * known in closed form, z(x) = sum A_i sin(2 pi x / lambda_i + phi_i), with
 * the exact acceleration a = d2z/dt2 at constant speed, sampled at 20 kHz.
 *
 * Part A: three speeds (50, 100, 160 km/h) x (speed channel, position
 * channel): in-band waves against the truth, edge waves against the truth
 * scaled by xd_trajectory_response. Part B: white noise of rms sigma added
 * to a: the error's rms against the prediction
 *   var = int_0^{fs/2} (2 sigma^2 / fs) |H(f)|^2 / (2 pi f)^4 df
 * (H = xd_trajectory_response), three seeds. Part C: the single-precision
 * design's deviation from the ideal Butterworth at the record rate and at
 * working rates (why the chain decimates). Part D: the error at the kept
 * part's ends against the record length (the taper's leakage).
 *
 * Usage: validate_trajectory_closed_form [output-dir] (exit 1 on a failed
 * check) */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/trajectory.h"
#include "measure/filter_impl.h"
#include "xdval.h"

#define FS 20000.0
#define TOL_IN 1e-3   /* in-band error / amplitude */
#define TOL_EDGE 3e-3 /* error / amplitude of scaled edge waves */

typedef struct {
  double A, lambda, phi;
} wave;

static const xd_trajectory_params P = {0.2, 10.0, 4, 0.05, 0.01, ""};

static unsigned long long rng_state;
static double gauss(void) { /* Box-Muller on a 64-bit LCG */
  rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
  double u1 = ((double)(rng_state >> 11) + 0.5) / 9007199254740992.0;
  rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
  double u2 = (double)(rng_state >> 11) / 9007199254740992.0;
  return sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
}

static xd_record *make(const wave *w, size_t nw, double v, double length,
                       int with_x, double sigma) {
  const size_t n = (size_t)(length / v * FS) + 1;
  xd_record *r = NULL;
  xd_error err;
  if (xd_record_create(n, with_x, with_x ? 0 : 1, &r, &err) != XD_OK)
    return NULL;
  snprintf(r->source, sizeof r->source, "closed-form");
  r->fs = FS;
  if (!with_x) r->v[0] = v;
  for (size_t k = 0; k < n; ++k) {
    const double t = (double)k / FS;
    r->t[k] = t;
    if (with_x) r->x[k] = v * t;
    double a = sigma > 0.0 ? sigma * gauss() : 0.0;
    for (size_t i = 0; i < nw; ++i) {
      const double om = 2.0 * M_PI * v / w[i].lambda;
      a -= w[i].A * om * om * sin(om * t + w[i].phi);
    }
    r->a[k] = a;
  }
  return r;
}

/* max and rms of z - sum g_i w_i over the kept part (g = response or 1) */
static void errors(const xd_trajectory *t, const wave *w, size_t nw,
                   double v, int scaled, double *emax, double *erms) {
  double m = 0.0, s = 0.0;
  for (size_t j = 0; j < t->n; ++j) {
    double z = 0.0;
    for (size_t i = 0; i < nw; ++i)
      z += (scaled ? xd_trajectory_response(t, v / w[i].lambda) : 1.0) *
           w[i].A * sin(2.0 * M_PI * t->x[j] / w[i].lambda + w[i].phi);
    const double e = t->z[j] - z;
    m = fmax(m, fabs(e)), s += e * e;
  }
  *emax = m, *erms = sqrt(s / (double)t->n);
}

static xd_trajectory *run(const xd_record *r) {
  xd_trajectory *t = NULL;
  xd_error err;
  xd_error_clear(&err);
  if (xd_trajectory_compute(r, &P, &t, &err) != XD_OK)
    fprintf(stderr, "trajectory: %s\n", err.msg);
  return t;
}

static int part_a(FILE *rep, FILE *csv) {
  const double kmh[] = {50.0, 100.0, 160.0};
  const wave in[] = {{1e-3, 1.0, 0.3}, {5e-4, 2.0, 1.1}, {3e-4, 0.8, 2.0},
                     {2e-4, 1.5, -0.4}};
  const wave edge[] = {{1e-3, 11.5, 0.5}, {1e-3, 0.25, 0.2}, {1e-3, 0.17, 1.0}};
  int fail = 0;
  fprintf(rep, "## A. Speeds and channels (record 150 m, 20 kHz)\n\n"
               "| speed (km/h) | channel | M | fs_work (Hz) | design "
               "deviation | in-band max error / A | edge waves: 11.5 m, "
               "0.25 m, 0.17 m: response; max error / A |\n"
               "|---|---|---|---|---|---|---|\n");
  fprintf(csv, "speed_kmh,channel,M,fs_work,deviation,inband_max,e115,e025,e017\n");
  for (size_t s = 0; s < 3; ++s)
    for (int with_x = 0; with_x <= 1; ++with_x) {
      const double v = kmh[s] / 3.6;
      xd_record *r = make(in, 4, v, 150.0, with_x, 0.0);
      xd_trajectory *t = r ? run(r) : NULL;
      if (!t) return 1;
      double em, er, ee[3], H[3];
      errors(t, in, 4, v, 0, &em, &er);
      fail |= !(em <= TOL_IN * 1e-3);
      for (size_t i = 0; i < 3; ++i) {
        xd_record *re = make(&edge[i], 1, v, 150.0, with_x, 0.0);
        xd_trajectory *te = re ? run(re) : NULL;
        if (!te) return 1;
        errors(te, &edge[i], 1, v, 1, &ee[i], &er);
        H[i] = xd_trajectory_response(te, v / edge[i].lambda);
        fail |= !(ee[i] <= TOL_EDGE * 1e-3);
        xd_trajectory_destroy(&te);
        xd_record_destroy(&re);
      }
      fprintf(rep, "| %.0f | %s | %zu | %.1f | %.2e | %.2e | %.3g; %.2e, "
                   "%.3g; %.2e, %.3g; %.2e |\n",
              kmh[s], with_x ? "position" : "speed", t->decimation,
              t->fs_work, t->deviation, em / 1e-3, H[0], ee[0] / 1e-3, H[1],
              ee[1] / 1e-3, H[2], ee[2] / 1e-3);
      fprintf(csv, "%.0f,%s,%zu,%.3f,%.3e,%.3e,%.3e,%.3e,%.3e\n", kmh[s],
              with_x ? "position" : "speed", t->decimation, t->fs_work,
              t->deviation, em / 1e-3, ee[0] / 1e-3, ee[1] / 1e-3,
              ee[2] / 1e-3);
      xd_trajectory_destroy(&t);
      xd_record_destroy(&r);
    }
  fprintf(rep, "\nIn-band waves: 1 mm at 1 m, 0.5 mm at 2 m, 0.3 mm at "
               "0.8 m, 0.2 mm at 1.5 m; tolerance %.0e of 1 mm. Edge waves: "
               "1 mm each, one record each, tolerance %.0e of 1 mm against "
               "the truth times the designed response. Check: **%s**\n\n",
          TOL_IN, TOL_EDGE, fail ? "fail" : "pass");
  return fail;
}

/* Predicted rms of the noise in the trajectory (see the header). */
static double noise_prediction(const xd_trajectory *t, double sigma) {
  const double f0 = 0.05 * t->f_lo, f1 = 0.5 * t->fs_work;
  const size_t m = 20000;
  const double dl = log(f1 / f0) / (double)m;
  double s = 0.0;
  for (size_t i = 0; i < m; ++i) {
    const double f = f0 * exp(dl * ((double)i + 0.5));
    const double h = xd_trajectory_response(t, f) / pow(2.0 * M_PI * f, 2.0);
    s += h * h * f * dl;
  }
  return sqrt(2.0 * sigma * sigma / FS * s);
}

static int part_b(FILE *rep, FILE *csv) {
  const double sig[] = {0.1, 1.0, 10.0};
  const wave w = {1e-3, 1.0, 0.3};
  const double v = 100.0 / 3.6;
  int fail = 0;
  fprintf(rep, "## B. White noise on the acceleration (100 km/h, record "
               "600 m, 1 mm at 1 m)\n\n"
               "| noise rms (m/s^2) | seed | error rms (mm) | predicted "
               "(mm) | ratio | error max (mm) |\n|---|---|---|---|---|---|\n");
  fprintf(csv, "sigma,seed,rms_mm,pred_mm,max_mm\n");
  for (size_t i = 0; i < 3; ++i)
    for (unsigned seed = 1; seed <= 3; ++seed) {
      rng_state = 0x9E3779B97F4A7C15ULL * seed;
      xd_record *r = make(&w, 1, v, 600.0, 0, sig[i]);
      xd_trajectory *t = r ? run(r) : NULL;
      if (!t) return 1;
      double em, er;
      errors(t, &w, 1, v, 1, &em, &er);
      const double pr = noise_prediction(t, sig[i]), q = er / pr;
      fail |= !(q > 0.5 && q < 2.0);
      fprintf(rep, "| %.1f | %u | %.4f | %.4f | %.2f | %.4f |\n", sig[i], seed,
              1e3 * er, 1e3 * pr, q, 1e3 * em);
      fprintf(csv, "%.2f,%u,%.6e,%.6e,%.6e\n", sig[i], seed, 1e3 * er,
              1e3 * pr, 1e3 * em);
      xd_trajectory_destroy(&t);
      xd_record_destroy(&r);
    }
  fprintf(rep, "\nThe error grows linearly with the noise rms and matches "
               "the prediction from the designed response within the "
               "scatter of a narrow-band process (its power sits near f_lo, "
               "a few periods over the kept part); check ratio in 0.5..2: "
               "**%s**\n\n",
          fail ? "fail" : "pass");
  return fail;
}

static void part_c(FILE *rep) {
  const double v = 100.0 / 3.6, fsr[] = {20000.0, 10000.0, 5000.0, 2222.2,
                                         1428.6};
  fprintf(rep, "## C. The single-precision design (liquid_iirdes) against "
               "the ideal Butterworth\n\nmax | |H| - |H_ideal| | of one "
               "band-pass (high-pass at f_lo = %.3f Hz times low-pass at "
               "f_hi = %.2f Hz), 100 km/h, by the rate it is designed "
               "at:\n\n| rate (Hz) | f_lo / rate | order 2 | order 4 | order "
               "6 | order 8 |\n|---|---|---|---|---|---|\n",
          v / 10.0, v / 0.2);
  for (size_t i = 0; i < 5; ++i) {
    fprintf(rep, "| %.1f | %.2e |", fsr[i], v / 10.0 / fsr[i]);
    for (long o = 2; o <= 8; o += 2) {
      xd_bandpass bp;
      xd_error err;
      if (xd_bandpass_design(o, v / 10.0 / fsr[i], v / 0.2 / fsr[i], &bp,
                             &err) == XD_OK)
        fprintf(rep, " %.2e |", xd_bandpass_deviation(&bp));
      else
        fprintf(rep, " refused |");
    }
    fprintf(rep, "\n");
  }
  fprintf(rep, "\nThe chain designs at fs_work = fs / M in 16..32 f_hi "
               "(2222.2 Hz here); three stages forward and backward raise "
               "a deviation d to about 6 d in the chain's response.\n\n");
}

static void part_d(FILE *rep) {
  const double L[] = {60.0, 100.0, 150.0, 300.0, 600.0};
  const wave w = {1e-3, 1.0, 0.3};
  const double v = 100.0 / 3.6;
  fprintf(rep, "## D. The kept part's ends against the record length "
               "(100 km/h, 1 mm at 1 m)\n\n| record (m) | taper (m) | kept "
               "(m) | max error / A | rms error / A |\n|---|---|---|---|---|\n");
  for (size_t i = 0; i < 5; ++i) {
    xd_record *r = make(&w, 1, v, L[i], 0, 0.0);
    xd_trajectory *t = r ? run(r) : NULL;
    if (t) {
      double em, er;
      errors(t, &w, 1, v, 0, &em, &er);
      fprintf(rep, "| %.0f | %.1f | %.2f | %.2e | %.2e |\n", L[i],
              0.05 * L[i], t->x_last_valid - t->x_first_valid, em / 1e-3,
              er / 1e-3);
    } else {
      fprintf(rep, "| %.0f | %.1f | refused | | |\n", L[i], 0.05 * L[i]);
    }
    xd_trajectory_destroy(&t);
    xd_record_destroy(&r);
  }
  fprintf(rep, "\nThe largest error sits at the kept part's ends (the "
               "Tukey taper's leakage through the high-pass); it falls as "
               "the taper grows longer than lambda_max.\n\n");
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : XD_VALIDATION_DIR;
  if (xdv_mkdir_p(dir) != 0) return 1;
  FILE *rep = xdv_open(dir, "report.md");
  FILE *ca = xdv_open(dir, "speeds.csv"), *cb = xdv_open(dir, "noise.csv");
  if (!rep || !ca || !cb) return 1;
  const double t0 = xdv_now();
  fprintf(rep, "# Validation: the trajectory chain on closed-form records\n\n"
               "Records made here: z(x) a sum of sines, a = d2z/dt2 exact at "
               "constant speed, 20 kHz; band 0.2 m .. 10 m, order 4, taper "
               "0.05, dx 10 mm (docs/trajectory.md). Errors over the kept "
               "part (beyond the tapers and 2 lambda_max).\n\n");
  int fail = part_a(rep, ca);
  fail |= part_b(rep, cb);
  part_c(rep);
  part_d(rep);
  fprintf(rep, "Total wall time %.0f s. Result: **%s**\n", xdv_now() - t0,
          fail ? "a check failed" : "all checks pass");
  fclose(rep), fclose(ca), fclose(cb);
  printf("trajectory_closed_form: %s (report in %s)\n",
         fail ? "FAILED" : "pass", dir);
  return fail ? 1 : 0;
}
