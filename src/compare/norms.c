/* crossdyn compare: the norm arithmetic (docs/compare.md): linear
 * interpolation, L2 and max norms, peaks, and the lag by cross-correlation
 * (a radix-2 FFT of the zero-padded series). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/math_impl.h"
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

/* ---- the FFT -------------------------------------------------------------- */

/* In-place radix-2 transform of (re, im), n a power of 2; sign -1 forward,
 * +1 inverse (unscaled). */
static void fft(double *re, double *im, size_t n, int sign) {
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j |= bit;
    if (i < j) {
      double t = re[i]; re[i] = re[j]; re[j] = t;
      t = im[i]; im[i] = im[j]; im[j] = t;
    }
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    double ang = sign * 2.0 * XD_PI / (double)len;
    for (size_t i = 0; i < n; i += len)
      for (size_t k = 0; k < len / 2; ++k) {
        double c = cos(ang * (double)k), s = sin(ang * (double)k);
        size_t p = i + k, q = p + len / 2;
        double xr = re[q] * c - im[q] * s, xi = re[q] * s + im[q] * c;
        re[q] = re[p] - xr, im[q] = im[p] - xi;
        re[p] += xr, im[p] += xi;
      }
  }
}

/* c[m] = sum_i r[i] o[i + k], k = m for m < n, k = m - len otherwise
 * (len >= 2 n, a power of 2; c has len entries). */
static int xcorr(const double *r, const double *o, size_t n, size_t len,
                 double *c, xd_error *err) {
  double *w = xd_calloc(3 * len, sizeof *w, err);
  if (!w) return XD_ERR_NOMEM;
  double *ri = w, *or_ = w + len, *oi = w + 2 * len;
  memcpy(c, r, n * sizeof *c);
  memset(c + n, 0, (len - n) * sizeof *c);
  memcpy(or_, o, n * sizeof *or_);
  fft(c, ri, len, -1);
  fft(or_, oi, len, -1);
  for (size_t m = 0; m < len; ++m) { /* conj(R) O */
    double a = c[m] * or_[m] + ri[m] * oi[m];
    double b = c[m] * oi[m] - ri[m] * or_[m];
    c[m] = a, ri[m] = b;
  }
  fft(c, ri, len, +1);
  for (size_t m = 0; m < len; ++m) c[m] /= (double)len;
  free(w);
  return XD_OK;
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

/* The peak of c over |k| <= kmax, refined by a parabola (in samples). */
static double peak_of(const double *c, size_t len, size_t kmax) {
  long best = 0;
  double cb = c[0];
  for (long k = -(long)kmax; k <= (long)kmax; ++k) {
    double v = c[k >= 0 ? (size_t)k : len - (size_t)(-k)];
    if (v > cb) cb = v, best = k;
  }
  if (best == -(long)kmax || best == (long)kmax) return (double)best;
  size_t im = best - 1 >= 0 ? (size_t)(best - 1) : len - (size_t)(1 - best);
  size_t ip = best + 1 >= 0 ? (size_t)(best + 1) : len - (size_t)(-1 - best);
  double cm = c[im], cp = c[ip], den = cm - 2.0 * cb + cp;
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
    *lag = h * peak_of(c, len, n / 2);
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
