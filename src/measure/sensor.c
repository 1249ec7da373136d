/* crossdyn: the virtual axle-box sensor (ESAH-F-like, docs/measurements.md):
 * a pass's wheel acceleration as a measured record, with the sensor's
 * sample rate, anti-alias low-pass, gain and offset errors, white noise and
 * an odometer speed error. */
#include <liquid/liquid.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/math_impl.h"
#include "crossdyn/measure.h"

/* ---- a seeded Gaussian source (xorshift64*, Box-Muller): the same seed
 * gives the same noise on every machine ---- */

typedef struct {
  uint64_t s;
  int have;
  double spare;
} xd_rng;

static void rng_seed(xd_rng *g, long seed) {
  g->s = 0x9E3779B97F4A7C15ULL ^ (uint64_t)seed;
  if (!g->s) g->s = 1;
  g->have = 0;
}

static double rng_uniform(xd_rng *g) { /* (0, 1) */
  g->s ^= g->s >> 12, g->s ^= g->s << 25, g->s ^= g->s >> 27;
  uint64_t r = g->s * 2685821657736338717ULL;
  return ((double)(r >> 11) + 0.5) / 9007199254740992.0;
}

static double rng_normal(xd_rng *g) {
  if (g->have) {
    g->have = 0;
    return g->spare;
  }
  double u = rng_uniform(g), v = rng_uniform(g), r = sqrt(-2.0 * log(u));
  g->spare = r * sin(2.0 * XD_PI * v), g->have = 1;
  return r * cos(2.0 * XD_PI * v);
}

/* ---- resampling ---- */

/* The pass's samples on its regular output grid (events put extra samples
 * between grid points: they are left out). */
static size_t regular_samples(const xd_pass *p, double h, size_t *keep) {
  size_t n = 0;
  for (size_t k = 0; k < p->n_t; ++k) {
    double q = (p->t[k] - p->t[0]) / h;
    if (fabs(q - round(q)) < 1e-6 && (n == 0 || round(q) > round((p->t[keep[n - 1]] - p->t[0]) / h)))
      keep[n++] = k;
  }
  return n;
}

/* One stage of band-limited resampling of a[0..n) at rate fin by the ratio
 * r = fout/fin with liquid-dsp's polyphase arbitrary resampler (Kaiser
 * prototype, 80 dB stop band, 256 phases; semi-length 16 input samples, and
 * 16/r when decimating, so that the transition band keeps its width at the
 * output rate). The input is extended by its first and last samples so that
 * the filter sees no step at either end. Output j lies at j/fout - (m + P)/fin
 * (P = m priming samples, m the resampler's delay); those before the first
 * input or after t_end are dropped. *t_first: the time of the first kept
 * output after the first input. liquid-dsp writes at most ceil(r) + 1 samples
 * per input, the size of buf. */
static int resample_stage(const double *a, size_t n, double fin, double r,
                          double t_end, double **out, size_t *n_out,
                          double *t_first, xd_error *err) {
  const unsigned m = r < 1.0 ? (unsigned)ceil(16.0 / r) : 16u;
  const double fout = r * fin;
  resamp_rrrf q = resamp_rrrf_create((float)r, m, r < 1.0 ? 0.45f * (float)r : 0.45f,
                                     80.0f, 256);
  if (!q) return xd_error_set(err, XD_ERR_LIB, "liquid-dsp: resamp_rrrf_create failed");
  const size_t n_fed = (size_t)m + n + 2u * m, n_buf = (size_t)ceil(r) + 2u;
  size_t cap = (size_t)ceil(t_end * fout) + 2u;
  double *y = xd_calloc(cap, sizeof *y, err);
  float *buf = y ? xd_calloc(n_buf, sizeof *buf, err) : NULL;
  if (!buf) {
    free(y);
    resamp_rrrf_destroy(q);
    return XD_ERR_NOMEM;
  }
  size_t j = 0, kept = 0;
  const double eps = 1e-9 / fout;
  for (size_t k = 0; k < n_fed; ++k) {
    double x = a[k < m ? 0 : k - m < n ? k - m : n - 1];
    unsigned nw = 0;
    resamp_rrrf_execute(q, (float)x, buf, &nw);
    for (unsigned i = 0; i < nw && i < n_buf; ++i, ++j) {
      double t = (double)j / fout - (double)(2u * m) / fin;
      if (t < -eps || t > t_end + eps || kept == cap) continue;
      if (kept == 0) *t_first = fmax(t, 0.0);
      y[kept++] = buf[i];
    }
  }
  free(buf);
  resamp_rrrf_destroy(q);
  *out = y, *n_out = kept;
  return XD_OK;
}

/* The ratios one stage takes: liquid-dsp 1.5 refuses rates outside
 * [0.004, 250], and a decimation by more than 4 in one stage would need a
 * long filter of many phases; beyond them the stages are cascaded. */
#define XD_RESAMP_STAGE_MIN 0.25
#define XD_RESAMP_STAGE_MAX 200.0

/* The next stage's ratio on the way to the remaining ratio r. */
static double stage_ratio(double r) {
  if (r < XD_RESAMP_STAGE_MIN) return 0.5;
  if (r > XD_RESAMP_STAGE_MAX) return 10.0;
  return r;
}

/* Band-limited resampling of a[0..n) at rate fin to rate fout, in as many
 * stages as the ratio needs (decimation by halves, interpolation by tens,
 * then the rest). *out at fout, its first sample *t_first after a[0]. */
static int resample(const double *a, size_t n, double fin, double fout,
                    double **out, size_t *n_out, double *t_first,
                    xd_error *err) {
  double *x = NULL, t0 = 0.0, f = fin, r = fout / fin;
  const double t_last = (double)(n - 1) / fin;
  const double *in = a;
  size_t nx = n;
  int rc = XD_OK;
  for (;;) {
    const double rs = stage_ratio(r);
    const int last = rs == r;
    double *y = NULL, ts = 0.0;
    size_t ny = 0;
    /* a stage before the last keeps two of its samples past the end, so
     * that the last one still has the input's last instant to sample */
    const double t_end = t_last - t0 + (last ? 0.0 : 2.0 / (f * rs));
    rc = resample_stage(in, nx, f, rs, t_end, &y, &ny, &ts, err);
    free(x);
    if (rc != XD_OK) return rc;
    x = y, in = y, nx = ny, t0 += ts, f *= rs, r /= rs;
    if (last || nx < 2) break;
  }
  *out = x, *n_out = nx, *t_first = t0;
  return XD_OK;
}

/* ---- the sensor ---- */

/* A causal Butterworth low-pass of the sensor's order 4, designed by
 * liquid-dsp in second-order sections and run in double precision. */
static int anti_alias(double *a, size_t n, double fc, double fs,
                      xd_error *err) {
  enum { ORDER = 4, NSOS = ORDER / 2 };
  float B[3 * NSOS], A[3 * NSOS];
  if (liquid_iirdes(LIQUID_IIRDES_BUTTER, LIQUID_IIRDES_LOWPASS,
                    LIQUID_IIRDES_SOS, ORDER, (float)(fc / fs), 0.0f, 1.0f,
                    60.0f, B, A) != 0)
    return xd_error_set(err, XD_ERR_LIB, "liquid-dsp: liquid_iirdes failed");
  for (int s = 0; s < NSOS; ++s) {
    const double a0 = A[3 * s];
    const double b0 = B[3 * s] / a0, b1 = B[3 * s + 1] / a0,
                 b2 = B[3 * s + 2] / a0, a1 = A[3 * s + 1] / a0,
                 a2 = A[3 * s + 2] / a0;
    /* start in the steady state of a constant input a[0] */
    const double y0 = (b0 + b1 + b2) / (1.0 + a1 + a2) * a[0];
    double w2 = b2 * a[0] - a2 * y0, w1 = y0 - b0 * a[0];
    for (size_t k = 0; k < n; ++k) { /* transposed direct form II */
      double x = a[k], y = b0 * x + w1;
      w1 = b1 * x - a1 * y + w2;
      w2 = b2 * x - a2 * y;
      a[k] = y;
    }
  }
  return XD_OK;
}

int xd_sensor_record(const xd_pass *p, const xd_sensor_params *sp,
                     const xd_sensor_frame *fr, xd_record **out,
                     xd_error *err) {
  *out = NULL;
  if (p->n_t < 4)
    return xd_error_set(err, XD_ERR_INPUT, "sensor: the pass has %zu samples",
                        p->n_t);
  const double fs = sp->sample_rate;
  if (sp->anti_alias > 0.0 && !(sp->anti_alias < 0.5 * fs))
    return xd_error_set(err, XD_ERR_INPUT,
                        "[sensor] anti_alias = %g Hz: expected below half the "
                        "sample rate (%g Hz)",
                        sp->anti_alias, 0.5 * fs);
  size_t *keep = xd_calloc(p->n_t, sizeof *keep, err);
  if (!keep) return XD_ERR_NOMEM;
  const double h = fr->dt;
  size_t n = regular_samples(p, h, keep);
  double *a = xd_calloc(n, sizeof *a, err);
  int rc = a ? XD_OK : XD_ERR_NOMEM;
  for (size_t k = 0; rc == XD_OK && k < n; ++k) a[k] = p->wheel_acceleration[keep[k]];
  const double t0 = p->t[keep[0]];
  free(keep);
  double *y = NULL, t_first = 0.0;
  size_t ny = 0;
  if (rc == XD_OK && fabs(h * fs - 1.0) < 1e-9) { /* already at the rate */
    y = a, ny = n, a = NULL;
  } else if (rc == XD_OK) {
    rc = resample(a, n, 1.0 / h, fs, &y, &ny, &t_first, err);
  }
  free(a);
  if (rc == XD_OK && ny < 4)
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "[sensor] sample_rate = %g Hz: the pass lasts %g s, "
                      "which gives %zu samples at this rate (at least 4 "
                      "needed)", fs, (double)(n - 1) * h, ny);
  if (rc == XD_OK && sp->anti_alias > 0.0)
    rc = anti_alias(y, ny, sp->anti_alias, fs, err);
  if (rc == XD_OK) rc = xd_record_create(ny, 1, 0, out, err);
  if (rc == XD_OK) {
    xd_record *r = *out;
    xd_rng g;
    rng_seed(&g, sp->seed);
    const double x0 = fr->x_start, v = fr->speed, e = sp->speed_error;
    for (size_t k = 0; k < ny; ++k) {
      double t = t_first + (double)k / fs; /* relative to the pass start */
      r->t[k] = t0 + t;
      r->a[k] = (1.0 + sp->scale_error) * y[k] + sp->bias +
                (sp->noise > 0.0 ? sp->noise * rng_normal(&g) : 0.0);
      r->x[k] = x0 + (1.0 + e) * v * (t0 + t); /* the odometer */
    }
    r->fs = fs;
    r->tonnage = fr->tonnage;
    r->nose_position = x0 + (1.0 + e) * (fr->nose_position - x0);
    snprintf(r->crossing, sizeof r->crossing, "%s", fr->crossing);
    snprintf(r->source, sizeof r->source, "%s", "sensor");
  }
  free(y);
  if (rc != XD_OK) xd_record_destroy(out);
  return rc;
}
