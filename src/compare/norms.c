/* crossdyn compare: the norm arithmetic (docs/compare.md): linear
 * interpolation, L2 and max norms, peaks, and the lag by cross-correlation
 * (liquid-dsp's FFT of the zero-padded series). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <liquid/liquid.h>

#include "crossdyn/compare.h"

void xd_compare_interp(const double *xs, const double *ys, size_t ns,
                       const double *xq, size_t nq, double *out) {
  size_t j = 0;
  for (size_t i = 0; i < nq; ++i) {
    double x = xq[i];
    if (j > 0 && x < xs[j]) j = 0; /* xq not increasing: search again */
    while (j + 2 < ns && xs[j + 1] <= x) ++j;
    double w = (x - xs[j]) / (xs[j + 1] - xs[j]);
    w = fmin(1.0, fmax(0.0, w));
    out[i] = w == 0.0   ? ys[j]
             : w == 1.0 ? ys[j + 1]
                        : (1.0 - w) * ys[j] + w * ys[j + 1];
  }
}

/* ---- the cross-correlation ------------------------------------------------ */

/* c[m] = sum_i r[i] o[i + k], k = m for m < n, k = m - len otherwise
 * (len >= 2 n, a power of 2; c has len entries), by liquid-dsp's FFT of the
 * zero-padded series (single precision: it locates the peak; peak_of
 * refines it from direct sums in double). */
static int xcorr(const double *r, const double *o, size_t n, size_t len,
                 double *c, xd_error *err) {
  float complex *w = xd_calloc(3 * len, sizeof *w, err);
  if (!w) return XD_ERR_NOMEM;
  float complex *x = w, *y = w + len, *R = w + 2 * len;
  const unsigned ln = (unsigned)len;
  fftplan fwd = fft_create_plan(ln, x, y, LIQUID_FFT_FORWARD, 0);
  fftplan bwd = fft_create_plan(ln, x, y, LIQUID_FFT_BACKWARD, 0);
  int rc = XD_OK;
  if (!fwd || !bwd) {
    rc = xd_error_set(err, XD_ERR_LIB,
                      "compare: liquid-dsp refused an FFT plan of %zu points",
                      len);
  } else {
    for (size_t m = 0; m < n; ++m) x[m] = (float)r[m];
    fft_execute(fwd);
    memcpy(R, y, len * sizeof *R);
    for (size_t m = 0; m < n; ++m) x[m] = (float)o[m];
    fft_execute(fwd);
    for (size_t m = 0; m < len; ++m) x[m] = conjf(R[m]) * y[m];
    fft_execute(bwd);
    for (size_t m = 0; m < len; ++m) c[m] = (double)crealf(y[m]) / (double)len;
  }
  if (fwd) fft_destroy_plan(fwd);
  if (bwd) fft_destroy_plan(bwd);
  free(w);
  return rc;
}

/* sum_i r[i] o[i + k] directly, in double. */
static double xcorr_at(const double *r, const double *o, size_t n, long k) {
  double s = 0.0;
  const size_t i0 = k < 0 ? (size_t)(-k) : 0, i1 = k > 0 ? n - (size_t)k : n;
  for (size_t i = i0; i < i1; ++i) s += r[i] * o[(size_t)((long)i + k)];
  return s;
}

/* ---- the lag -------------------------------------------------------------- */

static int is_uniform(const double *a, size_t n) {
  double h = (a[n - 1] - a[0]) / (double)(n - 1);
  for (size_t i = 1; i < n; ++i)
    if (fabs(a[i] - a[i - 1] - h) > 1e-6 * h) return 0;
  return 1;
}

/* v minus the chord between its end values, on a uniform grid: copied
 * when a is uniform, else resampled at n equidistant points. */
static void detrend(const double *a, const double *v, size_t n, int uniform,
                    const double *grid, double *out) {
  if (uniform)
    memcpy(out, v, n * sizeof *out);
  else
    xd_compare_interp(a, v, n, grid, n, out);
  double v0 = out[0], v1 = out[n - 1];
  for (size_t i = 0; i < n; ++i)
    out[i] -= v0 + (v1 - v0) * (double)i / (double)(n - 1);
}

/* The peak of c (the FFT's) over |k| <= kmax, climbed to the local
 * maximum of the direct sums in double and refined by the parabola through
 * them (in samples). */
static double peak_of(const double *c, size_t len, size_t kmax,
                      const double *r, const double *o, size_t n) {
  long best = 0;
  double cb = c[0];
  for (long k = -(long)kmax; k <= (long)kmax; ++k) {
    double v = c[k >= 0 ? (size_t)k : len - (size_t)(-k)];
    if (v > cb) cb = v, best = k;
  }
  const long lim = (long)kmax;
  cb = xcorr_at(r, o, n, best);
  double cm = best > -lim ? xcorr_at(r, o, n, best - 1) : -INFINITY;
  double cp = best < lim ? xcorr_at(r, o, n, best + 1) : -INFINITY;
  while (cm > cb || cp > cb) { /* the float search was off by rounding */
    if (cp > cb) {
      cm = cb, cb = cp, ++best;
      cp = best < lim ? xcorr_at(r, o, n, best + 1) : -INFINITY;
    } else {
      cp = cb, cb = cm, --best;
      cm = best > -lim ? xcorr_at(r, o, n, best - 1) : -INFINITY;
    }
  }
  if (best == -lim || best == lim) return (double)best;
  double den = cm - 2.0 * cb + cp;
  return (double)best + (den < 0.0 ? 0.5 * (cm - cp) / den : 0.0);
}

int xd_compare_lag(const double *a, const double *ref, const double *other,
                   size_t n, double *lag, int *resampled, xd_error *err) {
  *lag = NAN, *resampled = 0;
  if (n < 3) return XD_OK;
  size_t len = 1;
  while (len < 2 * n) len <<= 1;
  double *w = xd_calloc(3 * n + len, sizeof *w, err);
  if (!w) return XD_ERR_NOMEM;
  double *grid = w, *r = w + n, *o = w + 2 * n, *c = w + 3 * n;
  double h = (a[n - 1] - a[0]) / (double)(n - 1);
  for (size_t i = 0; i < n; ++i) grid[i] = a[0] + h * (double)i;
  grid[n - 1] = a[n - 1];
  int uniform = is_uniform(a, n);
  detrend(a, ref, n, uniform, grid, r);
  detrend(a, other, n, uniform, grid, o);
  double er = 0.0, eo = 0.0;
  for (size_t i = 0; i < n; ++i) er += r[i] * r[i], eo += o[i] * o[i];
  int rc = XD_OK;
  if (er > 0.0 && eo > 0.0 && (rc = xcorr(r, o, n, len, c, err)) == XD_OK) {
    *lag = h * peak_of(c, len, n / 2, r, o, n);
    *resampled = !uniform;
  }
  free(w);
  return rc;
}

/* ---- the norms ------------------------------------------------------------ */

/* The sample of largest |v| with a within [lo, hi]: its value and position. */
static void peak(const double *a, const double *v, size_t n, double lo,
                 double hi, double *val, double *pos) {
  *val = NAN, *pos = NAN;
  for (size_t i = 0; i < n; ++i) {
    if (!(a[i] >= lo && a[i] <= hi) || !isfinite(v[i])) continue;
    if (isnan(*val) || fabs(v[i]) > fabs(*val)) *val = v[i], *pos = a[i];
  }
}

int xd_compare_norms_compute(const double *a, const double *ref,
                             const double *other, size_t n,
                             const double *a_ref, const double *v_ref,
                             size_t n_ref, const double *a_oth,
                             const double *v_oth, size_t n_oth,
                             xd_compare_norms *out, xd_error *err) {
  memset(out, 0, sizeof *out);
  if (n < 2)
    return xd_error_set(err, XD_ERR_INPUT,
                        "compare: %zu common samples; expected at least 2", n);
  out->n = n, out->lo = a[0], out->hi = a[n - 1];
  double s2 = 0.0, dmax = 0.0, rmax = 0.0;
  for (size_t i = 0; i < n; ++i) {
    double d = other[i] - ref[i];
    s2 += d * d;
    dmax = fmax(dmax, fabs(d));
    rmax = fmax(rmax, fabs(ref[i]));
  }
  out->ref_max = rmax;
  out->l2 = sqrt(s2 / (double)n), out->max = dmax;
  out->l2_rel = rmax > 0.0 ? out->l2 / rmax : NAN;
  out->max_rel = rmax > 0.0 ? dmax / rmax : NAN;
  peak(a_ref, v_ref, n_ref, out->lo, out->hi, &out->peak_ref,
       &out->peak_pos_ref);
  peak(a_oth, v_oth, n_oth, out->lo, out->hi, &out->peak_other,
       &out->peak_pos_other);
  out->peak_rel = fabs(out->peak_other - out->peak_ref) / fabs(out->peak_ref);
  out->peak_pos = out->peak_pos_other - out->peak_pos_ref;
  return xd_compare_lag(a, ref, other, n, &out->lag, &out->resampled, err);
}
