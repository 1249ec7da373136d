/* crossdyn: filters of the trajectory chain: liquid-dsp designs (float),
 * double-precision zero-phase application (filter_impl.h,
 * docs/trajectory.md). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <liquid/liquid.h>

#include "measure/filter_impl.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---------------------------------------------------------------- design */

/* One Butterworth half (low- or high-pass) of order n at fc, appended to s. */
static int butter_half(int highpass, long order, double fc, xd_sos *s,
                       xd_error *err) {
  const unsigned n = (unsigned)order;
  const size_t sections = (n + 1) / 2;
  float B[3 * XD_SOS_MAX], A[3 * XD_SOS_MAX];
  if (s->n + sections > XD_SOS_MAX)
    return xd_error_set(err, XD_ERR_INPUT,
                        "band-pass: %zu second-order sections exceed %d",
                        s->n + sections, XD_SOS_MAX);
  if (liquid_iirdes(LIQUID_IIRDES_BUTTER,
                    highpass ? LIQUID_IIRDES_HIGHPASS : LIQUID_IIRDES_LOWPASS,
                    LIQUID_IIRDES_SOS, n, (float)fc, 0.0f, 1.0f, 60.0f, B,
                    A) != LIQUID_OK)
    return xd_error_set(err, XD_ERR_LIB,
                        "band-pass: liquid_iirdes refused a Butterworth "
                        "%s of order %u at %.6g of the sample rate",
                        highpass ? "high-pass" : "low-pass", n, fc);
  for (size_t k = 0; k < sections; ++k, ++s->n)
    for (size_t j = 0; j < 3; ++j) {
      s->b[s->n][j] = (double)B[3 * k + j] / (double)A[3 * k];
      s->a[s->n][j] = (double)A[3 * k + j] / (double)A[3 * k];
    }
  return XD_OK;
}

int xd_bandpass_design(long order, double f_lo, double f_hi, xd_bandpass *bp,
                       xd_error *err) {
  memset(bp, 0, sizeof *bp);
  if (order < 1 || order > 8)
    return xd_error_set(err, XD_ERR_INPUT,
                        "band-pass: order %ld outside 1..8", order);
  if (!(f_lo > 0.0 && f_lo < f_hi && f_hi < 0.5))
    return xd_error_set(err, XD_ERR_INPUT,
                        "band-pass: edges %.6g and %.6g of the sample rate "
                        "do not satisfy 0 < f_lo < f_hi < 0.5",
                        f_lo, f_hi);
  bp->order = order, bp->f_lo = f_lo, bp->f_hi = f_hi;
  XD_TRY(butter_half(1, order, f_lo, &bp->sos, err));
  return butter_half(0, order, f_hi, &bp->sos, err);
}

/* ------------------------------------------------------------ magnitudes */

double xd_sos_mag(const xd_sos *s, double f) {
  const double complex z1 = cexp(-2.0 * M_PI * f * I), z2 = z1 * z1;
  double complex h = 1.0;
  for (size_t k = 0; k < s->n; ++k)
    h *= (s->b[k][0] + s->b[k][1] * z1 + s->b[k][2] * z2) /
         (1.0 + s->a[k][1] * z1 + s->a[k][2] * z2);
  return cabs(h);
}

double xd_bandpass_ideal(const xd_bandpass *bp, double f) {
  if (!(f > 0.0)) return 0.0;
  if (f >= 0.5) return 0.0;
  const double t = tan(M_PI * f), n2 = 2.0 * (double)bp->order;
  const double hp = pow(tan(M_PI * bp->f_lo) / t, n2);
  const double lp = pow(t / tan(M_PI * bp->f_hi), n2);
  return 1.0 / sqrt((1.0 + hp) * (1.0 + lp));
}

double xd_bandpass_deviation(const xd_bandpass *bp) {
  /* log grid from f_lo/100 to 0.5, 400 points per decade */
  const double f0 = 0.01 * bp->f_lo, decades = log10(0.5 / f0);
  const size_t m = (size_t)(400.0 * decades) + 1;
  double dev = 0.0;
  for (size_t i = 0; i <= m; ++i) {
    double f = f0 * pow(10.0, decades * (double)i / (double)m);
    if (f >= 0.5) f = 0.4999999;
    dev = fmax(dev, fabs(xd_sos_mag(&bp->sos, f) - xd_bandpass_ideal(bp, f)));
  }
  return dev;
}

/* ------------------------------------------------- zero-phase application */

/* Steady-state states of every section for a constant input u. */
static void steady_state(const xd_sos *s, double u, double z[][2]) {
  for (size_t k = 0; k < s->n; ++k) {
    const double *b = s->b[k], *a = s->a[k];
    const double den = 1.0 + a[1] + a[2];
    const double y = fabs(den) > 1e-300 ? u * (b[0] + b[1] + b[2]) / den : 0.0;
    z[k][1] = b[2] * u - a[2] * y;
    z[k][0] = b[1] * u - a[1] * y + z[k][1];
    u = y;
  }
}

/* Transposed direct form II over x[0..n-1] in the direction step (+1 or
 * -1, starting at x[0] or x[n-1]), sections inside the sample loop so that
 * they pipeline. */
static void sos_pass(const xd_sos *s, double *x, size_t n, int backward) {
  double z[XD_SOS_MAX][2];
  steady_state(s, backward ? x[n - 1] : x[0], z);
  const size_t ns = s->n;
  for (size_t i = 0; i < n; ++i) {
    double *p = backward ? &x[n - 1 - i] : &x[i];
    double u = *p;
    for (size_t k = 0; k < ns; ++k) {
      const double *b = s->b[k], *a = s->a[k];
      const double y = b[0] * u + z[k][0];
      z[k][0] = b[1] * u - a[1] * y + z[k][1];
      z[k][1] = b[2] * u - a[2] * y;
      u = y;
    }
    *p = u;
  }
}

void xd_sos_filtfilt(const xd_sos *s, double *x, size_t n, size_t npad,
                     double *work) {
  if (npad > n - 1) npad = n - 1;
  double *w = work + npad;
  memcpy(w, x, n * sizeof *x);
  for (size_t j = 1; j <= npad; ++j) {
    w[-(ptrdiff_t)j] = 2.0 * x[0] - x[j];
    w[n - 1 + j] = 2.0 * x[n - 1] - x[n - 1 - j];
  }
  sos_pass(s, work, n + 2 * npad, 0);
  sos_pass(s, work, n + 2 * npad, 1);
  memcpy(x, w, n * sizeof *x);
}

size_t xd_bandpass_padding(const xd_bandpass *bp, size_t n) {
  double pad = ceil(3.0 / bp->f_lo);
  if (pad > (double)(n - 1)) return n - 1;
  return (size_t)pad;
}

/* ------------------------------------------------------ decimating FIR */

int xd_fir_decim_design(size_t M, double f_pass, double f_stop, double As,
                        xd_fir_decim *d, xd_error *err) {
  memset(d, 0, sizeof *d);
  d->M = M;
  if (!(f_pass > 0.0 && f_pass < f_stop && f_stop < 0.5))
    return xd_error_set(err, XD_ERR_INPUT,
                        "anti-alias filter: pass band to %.6g and stop band "
                        "from %.6g of the rate do not satisfy 0 < f_pass < "
                        "f_stop < 0.5",
                        f_pass, f_stop);
  unsigned len = estimate_req_filter_len((float)(f_stop - f_pass), (float)As);
  len |= 1u; /* odd: an integer delay, so the zero-phase shift is exact */
  float *hf = xd_calloc(len, sizeof *hf, err);
  d->h = xd_calloc(len, sizeof *d->h, err);
  if (!hf || !d->h) {
    free(hf);
    xd_fir_decim_free(d);
    return XD_ERR_NOMEM;
  }
  int rc = liquid_firdes_kaiser(len, (float)(0.5 * (f_pass + f_stop)),
                                (float)As, 0.0f, hf);
  double sum = 0.0;
  for (unsigned k = 0; k < len; ++k) sum += (double)hf[k];
  for (unsigned k = 0; k < len; ++k) d->h[k] = (double)hf[k] / sum;
  free(hf);
  if (rc != LIQUID_OK || !(sum > 0.0)) {
    xd_fir_decim_free(d);
    return xd_error_set(err, XD_ERR_LIB,
                        "anti-alias filter: liquid_firdes_kaiser refused "
                        "%u taps",
                        len);
  }
  d->len = len;
  return XD_OK;
}

void xd_fir_decim_free(xd_fir_decim *d) {
  free(d->h);
  d->h = NULL;
  d->len = 0;
}

double xd_fir_mag(const xd_fir_decim *d, double f) {
  const size_t c = (d->len - 1) / 2;
  double h = d->h[c];
  for (size_t k = 1; k <= c; ++k)
    h += 2.0 * d->h[c + k] * cos(2.0 * M_PI * f * (double)k);
  return fabs(h);
}

/* The symmetric taps folded: out = h_c x_c + sum_k h_{c+k} (x_{c-k} +
 * x_{c+k}), four partial sums to hide the add latency. */
void xd_fir_decim_apply(const xd_fir_decim *d, const double *xp,
                        size_t n_out, double *out) {
  const size_t c = (d->len - 1) / 2, M = d->M;
  const double *h = d->h + c;
  for (size_t j = 0; j < n_out; ++j) {
    const double *x = xp + j * M + c;
    double s0 = h[0] * x[0], s1 = 0.0, s2 = 0.0, s3 = 0.0;
    size_t k = 1;
    for (; k + 3 <= c; k += 4) {
      s0 += h[k] * (x[-(ptrdiff_t)k] + x[k]);
      s1 += h[k + 1] * (x[-(ptrdiff_t)k - 1] + x[k + 1]);
      s2 += h[k + 2] * (x[-(ptrdiff_t)k - 2] + x[k + 2]);
      s3 += h[k + 3] * (x[-(ptrdiff_t)k - 3] + x[k + 3]);
    }
    for (; k <= c; ++k) s0 += h[k] * (x[-(ptrdiff_t)k] + x[k]);
    out[j] = (s0 + s1) + (s2 + s3);
  }
}
