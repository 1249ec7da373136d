/* crossdyn: the wheel trajectory from an axle-box acceleration record by
 * band-limited double integration (crossdyn/trajectory.h,
 * docs/trajectory.md). Filters: measure/filter.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/sysmem_impl.h"
#include "crossdyn/trajectory.h"
#include "measure/filter_impl.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define XD_TRAJ_WORK_RATIO 16.0 /* fs_work >= 16 f_hi (and < 32 f_hi) */
#define XD_TRAJ_AA_STOP 2.0     /* anti-alias stop band from fs_work - 2 f_hi */
#define XD_TRAJ_AA_AS 120.0     /* anti-alias attenuation (dB) */
#define XD_TRAJ_SETTLE 2.0 /* settling length dropped: lambda_max times this */
#define XD_TRAJ_MAX_DEV 1e-3    /* largest accepted design deviation */
#define XD_TRAJ_SPLINE_MARGIN 50 /* knots beyond the kept part */

struct xd_trajectory_filters {
  xd_bandpass bp; /* at fs_work */
  xd_fir_decim aa; /* at fs; len = 0 when M = 1 */
  double fs, fs_work;
};

static const char *src(const xd_record *r) {
  return r->source[0] ? r->source : "record";
}

/* ------------------------------------------------------- positions */

/* Positions at the few samples the chain needs, in one pass and without a
 * full-rate array: every M-th sample into xd, and samples 0, m, n-1-m,
 * n-1 into ends[0..3]. The same numbers as xd_record_positions: the
 * position channel, else the trapezoid of the speed from x = 0. */
static double speed_at(const xd_record *r, size_t k) {
  return r->n_v == 1 ? r->v[0] : r->v[k];
}

static void positions(const xd_record *r, size_t M, size_t m, double *xd,
                      double ends[4]) {
  const size_t n = r->n, idx[4] = {0, m, n - 1 - m, n - 1};
  for (size_t i = 0; i < 4; ++i) ends[i] = 0.0; /* n = 0: nothing to read */
  if (r->x) {
    for (size_t j = 0; j * M < n; ++j) xd[j] = r->x[j * M];
    for (size_t i = 0; i < 4; ++i) ends[i] = r->x[idx[i]];
    return;
  }
  double x = 0.0;
  size_t next = 0, j = 0;
  for (size_t k = 0; k < n; ++k) {
    if (k > 0)
      x += 0.5 * (speed_at(r, k) + speed_at(r, k - 1)) * (r->t[k] - r->t[k - 1]);
    if (k == next) xd[j++] = x, next += M;
    for (size_t i = 0; i < 4; ++i)
      if (k == idx[i]) ends[i] = x;
  }
}

/* The distance covered (x at the last sample minus the first). */
static double distance(const xd_record *r) {
  if (r->x) return r->x[r->n - 1] - r->x[0];
  if (r->n_v == 1) {
    double x = 0.0;
    for (size_t k = 1; k < r->n; ++k) x += r->v[0] * (r->t[k] - r->t[k - 1]);
    return x;
  }
  double x = 0.0;
  for (size_t k = 1; k < r->n; ++k)
    x += 0.5 * (r->v[k] + r->v[k - 1]) * (r->t[k] - r->t[k - 1]);
  return x;
}

/* ------------------------------------------------------------ the plan */

static int check_params(const xd_record *r, const xd_trajectory_params *p,
                        xd_error *err) {
  if (!(p->lambda_min > 0.0 && p->lambda_min < p->lambda_max))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [trajectory] lambda_min = %g m must be positive "
                        "and below [trajectory] lambda_max = %g m",
                        src(r), p->lambda_min, p->lambda_max);
  if (p->order < 1 || p->order > 8)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [trajectory] order = %ld outside 1..8", src(r),
                        p->order);
  if (!(p->taper >= 0.0 && p->taper <= 0.5))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [trajectory] taper = %g outside 0..0.5", src(r),
                        p->taper);
  if (!(p->dx > 0.0 && isfinite(p->dx)))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [trajectory] dx = %g m must be positive", src(r),
                        p->dx);
  return XD_OK;
}

/* The output grid against the band and the memory, before anything is
 * allocated: dx resolves lambda_min (the band-pass in x needs dx <=
 * lambda_min / 2.5), and the grid over the record's distance, with the
 * record's own series and the filters' work (about 8 doubles a sample),
 * fits in 3/4 of the machine's memory. */
static int check_grid(const xd_record *r, const xd_trajectory_params *p,
                      xd_error *err) {
  if (!(p->dx <= p->lambda_min / 2.5))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [trajectory] dx = %g m: the band-pass in x "
                        "needs dx <= lambda_min / 2.5 = %g m ([trajectory] "
                        "lambda_min = %g m); expected a finer dx",
                        src(r), p->dx, p->lambda_min / 2.5, p->lambda_min);
  const double L = distance(r);
  const double need = (L / p->dx + 1.0 + (double)r->n) * 8.0 * sizeof(double);
  const double avail = xd_memory_budget();
  if (!(need <= avail))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [trajectory] dx = %g m over the record's %g m "
                        "needs about %.3g GiB, more than 3/4 of this "
                        "machine's %.3g GiB; expected a coarser dx",
                        src(r), p->dx, L, need / 1073741824.0,
                        avail / 0.75 / 1073741824.0);
  return XD_OK;
}

/* Band, working rate and decimation from the mean speed. */
static int plan(const xd_record *r, const xd_trajectory_params *p,
                xd_trajectory *t, xd_error *err) {
  const double T = r->t[r->n - 1] - r->t[0], L = distance(r);
  t->fs = 1.0 / (r->t[1] - r->t[0]);
  t->v_mean = L / T;
  t->f_lo = t->v_mean / p->lambda_max;
  t->f_hi = t->v_mean / p->lambda_min;
  double M = floor(t->fs / (XD_TRAJ_WORK_RATIO * t->f_hi));
  t->decimation = M >= 1.0 ? (size_t)M : 1;
  t->fs_work = t->fs / (double)t->decimation;
  if (!(t->f_hi < 0.5 * t->fs_work))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: f_hi = v_mean / lambda_min = %.6g m/s / %g m = "
                        "%.6g Hz is not below the Nyquist frequency %.6g Hz "
                        "of the record; raise [trajectory] lambda_min above "
                        "%.6g m",
                        src(r), t->v_mean, p->lambda_min, t->f_hi,
                        0.5 * t->fs_work, 2.0 * t->v_mean / t->fs_work);
  if (!(L >= 2.0 * p->lambda_max))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: the record covers %.6g m (%.6g s at %.6g m/s), "
                        "fewer than 2 periods of f_lo = v_mean / lambda_max "
                        "= %.6g Hz; [trajectory] lambda_max = %g m needs at "
                        "least %g m",
                        src(r), L, T, t->v_mean, t->f_lo, p->lambda_max,
                        2.0 * p->lambda_max);
  return XD_OK;
}

static int design(xd_trajectory *t, xd_error *err) {
  struct xd_trajectory_filters *f = t->filters;
  f->fs = t->fs, f->fs_work = t->fs_work;
  XD_TRY(xd_bandpass_design(t->order, t->f_lo / t->fs_work,
                            t->f_hi / t->fs_work, &f->bp, err));
  t->deviation = xd_bandpass_deviation(&f->bp);
  t->antialias_ripple = 0.0;
  if (t->decimation == 1) return XD_OK;
  XD_TRY(xd_fir_decim_design(
      t->decimation, t->f_hi / t->fs,
      (t->fs_work - XD_TRAJ_AA_STOP * t->f_hi) / t->fs, XD_TRAJ_AA_AS, &f->aa,
      err));
  for (size_t i = 0; i <= 200; ++i) {
    double fr = t->f_hi / t->fs * (double)i / 200.0;
    t->antialias_ripple =
        fmax(t->antialias_ripple, fabs(xd_fir_mag(&f->aa, fr) - 1.0));
  }
  return XD_OK;
}

/* ------------------------------------------------------ the full rate */

/* Odd reflection of w[0..n-1] into w[-pad..-1] and w[n..n-1+pad]. */
static void pad_odd(double *w, size_t n, size_t pad) {
  for (size_t j = 1; j <= pad; ++j) {
    w[-(ptrdiff_t)j] = 2.0 * w[0] - w[j];
    w[n - 1 + j] = 2.0 * w[n - 1] - w[n - 1 - j];
  }
}

/* Tukey window at sample k of n, tapering m samples at each end. */
static double tukey(size_t k, size_t n, double m) {
  double d = (double)(k < n - 1 - k ? k : n - 1 - k);
  return d >= m ? 1.0 : 0.5 * (1.0 - cos(M_PI * d / m));
}

/* The record detrended and tapered, sample by sample: a_k minus its least
 * squares line, times the Tukey window; odd reflection beyond both ends. */
typedef struct {
  const double *a;
  size_t n;
  double mean, slope, c, m; /* line a = mean + slope (k - c); taper m */
} prepared;

static prepared prepare(const xd_record *r, double taper) {
  const size_t n = r->n;
  const double c = 0.5 * (double)(n - 1), nn = (double)n;
  double sa = 0.0, sua = 0.0;
  for (size_t k = 0; k < n; ++k)
    sa += r->a[k], sua += ((double)k - c) * r->a[k];
  prepared q = {r->a, n, sa / nn, sua / (nn * (nn * nn - 1.0) / 12.0), c,
                taper * (double)(n - 1)};
  return q;
}

static double prepared_in(const prepared *q, size_t k) {
  double v = q->a[k] - q->mean - q->slope * ((double)k - q->c);
  if ((double)k < q->m || (double)(q->n - 1 - k) < q->m)
    v *= tukey(k, q->n, q->m);
  return v;
}

static double prepared_at(const prepared *q, ptrdiff_t k) {
  const ptrdiff_t last = (ptrdiff_t)q->n - 1;
  if (k < 0) return 2.0 * prepared_in(q, 0) - prepared_in(q, (size_t)-k);
  if (k > last)
    return 2.0 * prepared_in(q, (size_t)last) -
           prepared_in(q, (size_t)(2 * last - k));
  return prepared_in(q, (size_t)k);
}

#define XD_TRAJ_BLOCK 4096 /* outputs per block of the decimation */

/* The prepared record decimated to fs_work: y[0..n_dec-1] at samples j M,
 * block by block (no full-rate copy). */
static int decimate(const xd_record *r, const xd_trajectory *t, double *y,
                    size_t n_dec, xd_error *err) {
  const xd_fir_decim *aa = &t->filters->aa;
  const prepared q = prepare(r, t->taper);
  if (!aa->len) {
    for (size_t k = 0; k < r->n; ++k) y[k] = prepared_in(&q, k);
    return XD_OK;
  }
  const size_t half = (aa->len - 1) / 2, M = aa->M;
  if (half + 1 > r->n)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: %zu samples are fewer than the anti-alias "
                        "filter's %zu taps",
                        src(r), r->n, aa->len);
  double *buf = xd_calloc((XD_TRAJ_BLOCK - 1) * M + 2 * half + 1,
                          sizeof *buf, err);
  if (!buf) return XD_ERR_NOMEM;
  for (size_t j0 = 0; j0 < n_dec; j0 += XD_TRAJ_BLOCK) {
    const size_t nb = n_dec - j0 < XD_TRAJ_BLOCK ? n_dec - j0 : XD_TRAJ_BLOCK;
    const ptrdiff_t k0 = (ptrdiff_t)(j0 * M) - (ptrdiff_t)half;
    const size_t len = (nb - 1) * M + 2 * half + 1;
    for (size_t i = 0; i < len; ++i)
      buf[i] = prepared_at(&q, k0 + (ptrdiff_t)i);
    xd_fir_decim_apply(aa, buf, nb, y + j0);
  }
  free(buf);
  return XD_OK;
}

/* ------------------------------------------------------ the work rate */

/* Cumulative trapezoid with its fourth-order correction (the cubic
 * through the four neighbours of each interval), in place, from 0:
 *   int_{k-1}^{k} = h/2 (y_{k-1} + y_k) - h/24 (y_{k+1} - y_k - y_{k-1} + y_{k-2}).
 * The plain trapezoid loses (w h)^2/12 of the amplitude (docs/trajectory.md). */
static void integrate(double *y, size_t n, double h) {
  double ym2 = 0.0, ym1 = y[0], y0 = n > 1 ? y[1] : 0.0, acc = 0.0;
  y[0] = 0.0;
  for (size_t k = 1; k < n; ++k) {
    const double yp1 = k + 1 < n ? y[k + 1] : 0.0;
    double inc = 0.5 * (ym1 + y0);
    if (k >= 2 && k + 1 < n) inc -= (yp1 - y0 - ym1 + ym2) / 24.0;
    acc += h * inc;
    y[k] = acc;
    ym2 = ym1, ym1 = y0, y0 = yp1;
  }
}

/* Band-pass, integrate, band-pass, integrate, band-pass. */
static int chain(const xd_trajectory *t, double *y, size_t n, xd_error *err) {
  const xd_bandpass *bp = &t->filters->bp;
  const size_t pad = xd_bandpass_padding(bp, n);
  double *work = xd_calloc(n + 2 * pad, sizeof *work, err);
  if (!work) return XD_ERR_NOMEM;
  const double h = 1.0 / t->fs_work;
  xd_sos_filtfilt(&bp->sos, y, n, pad, work);
  integrate(y, n, h);
  xd_sos_filtfilt(&bp->sos, y, n, pad, work);
  integrate(y, n, h);
  xd_sos_filtfilt(&bp->sos, y, n, pad, work);
  free(work);
  return XD_OK;
}

/* ------------------------------------------------- onto the x grid */

/* The kept part on the grid k dx: beyond the tapers and one settling
 * length at each end. */
static int kept_part(const xd_record *r, const double x[4], xd_trajectory *t,
                     long *k0, size_t *count, xd_error *err) {
  t->settle_length = XD_TRAJ_SETTLE * t->lambda_max;
  const double xa = x[1] + t->settle_length;
  const double xb = x[2] - t->settle_length;
  const double ka = ceil(xa / t->dx), kb = floor(xb / t->dx);
  if (!(kb >= ka))
    return xd_error_set(
        err, XD_ERR_INPUT,
        "%s: nothing is kept: the record covers %.6g m, its tapers ([trajectory] "
        "taper = %g) take %.6g m and %.6g m, and one settling length "
        "[trajectory] lambda_max = %g m is dropped beyond each",
        src(r), x[3] - x[0], t->taper, x[1] - x[0], x[3] - x[2],
        t->lambda_max);
  *k0 = (long)ka;
  *count = (size_t)(kb - ka) + 1;
  snprintf(t->kept, sizeof t->kept,
           "x from %.6g m to %.6g m: the record beyond its Tukey tapers (%g of "
           "the samples at each end) and one settling length 2 lambda_max = "
           "%g m beyond each taper",
           ka * t->dx, kb * t->dx, t->taper, t->settle_length);
  return XD_OK;
}

/* Second derivatives of the natural cubic spline through (x, y)[0..n-1]. */
static void spline_init(const double *x, const double *y, size_t n,
                        double *M, double *c) {
  M[0] = M[n - 1] = 0.0;
  c[0] = 0.0;
  for (size_t i = 1; i + 1 < n; ++i) { /* Thomas, forward sweep */
    const double hl = x[i] - x[i - 1], hr = x[i + 1] - x[i];
    const double rhs =
        6.0 * ((y[i + 1] - y[i]) / hr - (y[i] - y[i - 1]) / hl);
    const double den = 2.0 * (hl + hr) - hl * c[i - 1];
    c[i] = hr / den;
    M[i] = (rhs - hl * M[i - 1]) / den;
  }
  for (size_t i = n - 2; i >= 1; --i) M[i] -= c[i] * M[i + 1];
}

static double spline_at(const double *x, const double *y, const double *M,
                        size_t i, double xe) {
  const double h = x[i + 1] - x[i];
  const double A = (x[i + 1] - xe) / h, B = 1.0 - A;
  return A * y[i] + B * y[i + 1] +
         ((A * A * A - A) * M[i] + (B * B * B - B) * M[i + 1]) * h * h / 6.0;
}

/* out[j] at xe[j] (increasing) from the natural cubic spline through
 * (xk, yk)[0..m-1] (m >= 2; beyond the knots: the end intervals' cubics). */
static int spline_onto(const double *xk, const double *yk, size_t m,
                       const double *xe, size_t ne, double *out,
                       xd_error *err) {
  double *M = xd_calloc(2 * m, sizeof *M, err);
  if (!M) return XD_ERR_NOMEM;
  spline_init(xk, yk, m, M, M + m);
  size_t i = 0;
  for (size_t j = 0; j < ne; ++j) {
    while (i + 2 < m && xk[i + 1] < xe[j]) ++i;
    out[j] = spline_at(xk, yk, M, i, xe[j]);
  }
  free(M);
  return XD_OK;
}

/* z on the grid from the decimated (xd, y), over knots near the kept part. */
static int resample(xd_trajectory *t, const double *xd, const double *y,
                    size_t n_dec, xd_error *err) {
  size_t ia = 0, ib = n_dec - 1;
  while (ia + 1 < n_dec && xd[ia + 1] <= t->x[0]) ++ia;
  while (ib > 0 && xd[ib - 1] >= t->x[t->n - 1]) --ib;
  ia = ia > XD_TRAJ_SPLINE_MARGIN ? ia - XD_TRAJ_SPLINE_MARGIN : 0;
  ib = ib + XD_TRAJ_SPLINE_MARGIN < n_dec ? ib + XD_TRAJ_SPLINE_MARGIN
                                          : n_dec - 1;
  return spline_onto(xd + ia, y + ia, ib - ia + 1, t->x, t->n, t->z, err);
}

/* ------------------------------------------------------------ the API */

static int alloc_traj(const xd_trajectory_params *p, xd_trajectory **out,
                      xd_error *err) {
  xd_trajectory *t = xd_calloc(1, sizeof *t, err);
  if (!t) return XD_ERR_NOMEM;
  t->filters = xd_calloc(1, sizeof *t->filters, err);
  if (!t->filters) {
    free(t);
    return XD_ERR_NOMEM;
  }
  t->lambda_min = p->lambda_min, t->lambda_max = p->lambda_max;
  t->order = p->order, t->taper = p->taper, t->dx = p->dx;
  *out = t;
  return XD_OK;
}

static int finish(const xd_record *r, xd_trajectory *t, xd_error *err) {
  for (size_t j = 0; j < t->n; ++j)
    if (!isfinite(t->z[j]))
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: the trajectory is not finite at x = %.6g m",
                          src(r), t->x[j]);
  t->x_first_valid = t->x[0];
  t->x_last_valid = t->x[t->n - 1];
  return XD_OK;
}

/* The steps after the plan: filters, positions, decimation, chain, grid. */
static int compute(const xd_record *r, xd_trajectory *t, xd_error *err) {
  XD_TRY(design(t, err));
  const size_t n_dec = (r->n - 1) / t->decimation + 1;
  const size_t m = (size_t)ceil(t->taper * (double)(r->n - 1));
  double *y = xd_calloc(2 * n_dec, sizeof *y, err), *xd = y + n_dec;
  double ends[4];
  if (!y) return XD_ERR_NOMEM;
  positions(r, t->decimation, m, xd, ends);
  long k0 = 0;
  int rc = kept_part(r, ends, t, &k0, &t->n, err);
  if (rc == XD_OK) {
    t->x = xd_calloc(2 * t->n, sizeof *t->x, err);
    rc = t->x ? XD_OK : XD_ERR_NOMEM;
  }
  if (rc == XD_OK) {
    t->z = t->x + t->n;
    for (size_t j = 0; j < t->n; ++j) t->x[j] = (double)(k0 + (long)j) * t->dx;
    rc = decimate(r, t, y, n_dec, err);
    if (rc == XD_OK) rc = chain(t, y, n_dec, err);
    if (rc == XD_OK) rc = resample(t, xd, y, n_dec, err);
    if (rc == XD_OK) rc = finish(r, t, err);
  }
  free(y);
  return rc;
}

/* The result passes the finiteness check of a pass and the trajectory's
 * limit (a record within its own limits at a crawl integrates to metres). */
static int check_result(const xd_record *r, const xd_trajectory *t,
                        xd_error *err) {
  for (size_t k = 0; k < t->n; ++k)
    if (!(fabs(t->z[k]) <= XD_TRAJECTORY_MAX_Z))
      return xd_error_set(err, XD_ERR_SOLVER,
                          "%s: the trajectory's z at x = %.6g m is %g m, "
                          "beyond the limit of %g m of a wheel's path "
                          "(docs/campaign.md): not written",
                          r->source[0] ? r->source : "record", t->x[k],
                          t->z[k], XD_TRAJECTORY_MAX_Z);
  return XD_OK;
}

int xd_trajectory_compute(const xd_record *r, const xd_trajectory_params *p,
                          xd_trajectory **out, xd_error *err) {
  *out = NULL;
  XD_TRY(check_params(r, p, err));
  XD_TRY(xd_record_check(r, err));
  XD_TRY(check_grid(r, p, err));
  xd_trajectory *t = NULL;
  XD_TRY(alloc_traj(p, &t, err));
  int rc = plan(r, p, t, err);
  if (rc == XD_OK) rc = compute(r, t, err);
  if (rc == XD_OK) rc = check_result(r, t, err);
  if (rc != XD_OK) xd_trajectory_destroy(&t);
  *out = t;
  return rc;
}

void xd_trajectory_destroy(xd_trajectory **t) {
  if (!t || !*t) return;
  if ((*t)->filters) xd_fir_decim_free(&(*t)->filters->aa);
  free((*t)->filters);
  free((*t)->x);
  free(*t);
  *t = NULL;
}

double xd_trajectory_response(const xd_trajectory *t, double f) {
  const struct xd_trajectory_filters *fl = t->filters;
  const double aa = fl->aa.len ? xd_fir_mag(&fl->aa, f / fl->fs) : 1.0;
  const double fw = f / fl->fs_work;
  if (!(fw >= 0.0 && fw < 0.5)) return 0.0;
  const double h = xd_sos_mag(&fl->bp.sos, fw);
  return aa * pow(h, 6.0);
}

/* Check the grid against the band (xd_trajectory_bandpass_x). */
static int check_x(size_t n, double dx, const xd_trajectory_params *p,
                   double v, xd_error *err) {
  if (!(p->lambda_min > 0.0 && p->lambda_min < p->lambda_max))
    return xd_error_set(err, XD_ERR_INPUT,
                        "band-pass in x: [trajectory] lambda_min = %g m must "
                        "be positive and below [trajectory] lambda_max = %g m",
                        p->lambda_min, p->lambda_max);
  if (!(dx > 0.0 && v > 0.0 && p->lambda_min >= 2.5 * dx &&
        (double)n * dx >= 2.0 * p->lambda_max && p->order >= 1 &&
        p->order <= 8))
    return xd_error_set(err, XD_ERR_INPUT,
                        "band-pass in x: %zu samples at dx = %g m (v = %g "
                        "m/s, order %ld) do not hold the band: [trajectory] "
                        "lambda_min = %g m needs dx <= lambda_min / 2.5, "
                        "[trajectory] lambda_max = %g m needs n dx >= 2 "
                        "lambda_max",
                        n, dx, v, p->order, p->lambda_min, p->lambda_max);
  return XD_OK;
}

/* The band-pass three times at the decimated rate, z already decimated
 * into y[0..m-1]; then the spline back onto the n samples. */
static int band_x_work(double *y, size_t m, size_t D, size_t n, double dx,
                       const xd_trajectory_params *p, double *out,
                       xd_error *err) {
  xd_bandpass bp;
  const double dw = dx * (double)D;
  XD_TRY(xd_bandpass_design(p->order, dw / p->lambda_max, dw / p->lambda_min,
                            &bp, err));
  const double dev = xd_bandpass_deviation(&bp);
  if (!(dev <= XD_TRAJ_MAX_DEV))
    return xd_error_set(err, XD_ERR_INPUT,
                        "band-pass in x: the single-precision design "
                        "deviates by %.3g from the ideal Butterworth at a "
                        "working spacing of %g m ([trajectory] lambda_max = "
                        "%g m, order %ld)",
                        dev, dw, p->lambda_max, p->order);
  const size_t pad = xd_bandpass_padding(&bp, m);
  double *work = xd_calloc(n + m + 2 * pad, sizeof *work, err);
  if (!work) return XD_ERR_NOMEM;
  for (int s = 0; s < 3; ++s) xd_sos_filtfilt(&bp.sos, y, m, pad, work);
  double *xk = work, *xe = work + m; /* sample indices as the abscissa */
  for (size_t j = 0; j < m; ++j) xk[j] = (double)(j * D);
  for (size_t i = 0; i < n; ++i) xe[i] = (double)i;
  int rc = m >= 2 ? spline_onto(xk, y, m, xe, n, out, err)
                  : xd_error_set(err, XD_ERR_INPUT, "band-pass in x: %zu "
                                 "samples are too few", n);
  free(work);
  return rc;
}

int xd_trajectory_bandpass_x(const double *z, size_t n, double dx,
                             const xd_trajectory_params *p, double v,
                             double *out, xd_error *err) {
  XD_TRY(check_x(n, dx, p, v, err));
  /* as in the chain: decimate to 16..32 samples per lambda_min */
  double Dr = floor(p->lambda_min / (XD_TRAJ_WORK_RATIO * dx));
  const size_t D = Dr >= 1.0 ? (size_t)Dr : 1;
  const size_t m = (n - 1) / D + 1;
  xd_fir_decim aa = {0, 1, NULL};
  if (D > 1)
    XD_TRY(xd_fir_decim_design(
        D, dx / p->lambda_min,
        1.0 / (double)D - XD_TRAJ_AA_STOP * dx / p->lambda_min,
        XD_TRAJ_AA_AS, &aa, err));
  const size_t pad = aa.len ? (aa.len - 1) / 2 : 0;
  double *buf = xd_calloc(n + 2 * pad + m, sizeof *buf, err);
  int rc = buf ? XD_OK : XD_ERR_NOMEM;
  if (rc == XD_OK && pad + 1 > n)
    rc = xd_error_set(err, XD_ERR_INPUT, "band-pass in x: %zu samples are "
                      "fewer than the anti-alias filter's %zu taps", n, aa.len);
  if (rc == XD_OK) {
    double *xp = buf + m;
    memcpy(xp + pad, z, n * sizeof *z);
    pad_odd(xp + pad, n, pad);
    if (D > 1) xd_fir_decim_apply(&aa, xp, m, buf);
    else memcpy(buf, z, n * sizeof *z);
    rc = band_x_work(buf, m, D, n, dx, p, out, err);
  }
  xd_fir_decim_free(&aa);
  free(buf);
  return rc;
}
