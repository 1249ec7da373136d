/* crossdyn: compiled kernels for the serial N_Vector of IDA and CVODE
 * (issue #10 item 4).
 *
 * Debian 12's SUNDIALS 6.4.1 libraries are built without optimisation
 * (disassembly of N_VWSqrSumLocal_Serial: the accumulator goes through the
 * stack on every element); on the 2n + 4 unknowns of the beam a weighted
 * RMS norm took 41 us at n = 3000, and the vector operations were over half
 * of an IDA step. xd_bsys_nvector_fast() points the operations of one
 * serial vector at the same loops compiled with the project's flags;
 * N_VClone copies the table, so every work vector of the integrator cloned
 * from it inherits them.
 *
 * Each kernel does the arithmetic of its SUNDIALS counterpart in the same
 * order, the special cases of N_VLinearSum included (a (x + y) and
 * a (x - y) round differently from a x + b y), so results are bitwise those
 * of the library (C11 mode: no contraction to FMA). The fused operations
 * compute what the library's fallbacks compute when they are disabled (the
 * default): N_VScale, then N_VLinearSum term by term, per element here. */
#include <math.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_sparse.h>

/* The element-wise loops vectorised (the same operations per element, so
 * the same results; reductions stay sequential without -ffast-math). */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("tree-vectorize")
#endif

#include "core/simd_impl.h"
#include "solver/bsys/bsys_impl.h"

static sunindextype len(N_Vector v) { return NV_LENGTH_S(v); }
static double *dat(N_Vector v) { return NV_DATA_S(v); }

/* y += a x (SUNDIALS' axpy, with its a = +-1 cases). */
XD_VECTOR_CLONES
static void axpy(double a, N_Vector x, N_Vector y) {
  const double *xd = dat(x);
  double *yd = dat(y);
  const sunindextype n = len(x);
  if (a == 1.0)
    for (sunindextype i = 0; i < n; ++i) yd[i] += xd[i];
  else if (a == -1.0)
    for (sunindextype i = 0; i < n; ++i) yd[i] -= xd[i];
  else
    for (sunindextype i = 0; i < n; ++i) yd[i] += a * xd[i];
}

/* The forms of N_VLinearSum's special cases: z = c v1 + v2, c v1 - v2,
 * c (v1 + v2), c (v1 - v2), and its general case c v1 + d v2. */
enum { XD_LIN_PLUS, XD_LIN_MINUS, XD_LIN_SUM, XD_LIN_DIFF, XD_LIN_AB };
XD_VECTOR_CLONES
static void lin2(int form, double c, double d, N_Vector v1, N_Vector v2,
                 N_Vector z) {
  const double *a = dat(v1), *b = dat(v2);
  double *zd = dat(z);
  const sunindextype n = len(z);
  switch (form) {
  case XD_LIN_PLUS:
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * a[i] + b[i];
    break;
  case XD_LIN_MINUS:
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * a[i] - b[i];
    break;
  case XD_LIN_SUM:
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * (a[i] + b[i]);
    break;
  case XD_LIN_DIFF:
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * (a[i] - b[i]);
    break;
  default:
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * a[i] + d * b[i];
  }
}

static void lin(int form, double c, N_Vector v1, N_Vector v2, N_Vector z) {
  lin2(form, c, 0.0, v1, v2, z);
}

/* N_VLinearSum's cases, in its order. */
static void linear_sum(double a, N_Vector x, double b, N_Vector y,
                       N_Vector z) {
  if (b == 1.0 && z == y) axpy(a, x, y);
  else if (a == 1.0 && z == x) axpy(b, y, x);
  else if (a == 1.0 && b == 1.0) lin(XD_LIN_PLUS, 1.0, x, y, z);
  else if (a == 1.0 && b == -1.0) lin(XD_LIN_MINUS, 1.0, x, y, z);
  else if (a == -1.0 && b == 1.0) lin(XD_LIN_MINUS, 1.0, y, x, z);
  else if (a == 1.0) lin(XD_LIN_PLUS, b, y, x, z);
  else if (b == 1.0) lin(XD_LIN_PLUS, a, x, y, z);
  else if (a == -1.0) lin(XD_LIN_MINUS, b, y, x, z);
  else if (b == -1.0) lin(XD_LIN_MINUS, a, x, y, z);
  else if (a == b) lin(XD_LIN_SUM, a, x, y, z);
  else if (a == -b) lin(XD_LIN_DIFF, a, x, y, z);
  else lin2(XD_LIN_AB, a, b, x, y, z);
}

XD_VECTOR_CLONES
static void vconst(double c, N_Vector z) {
  double *zd = dat(z);
  for (sunindextype i = 0; i < len(z); ++i) zd[i] = c;
}

XD_VECTOR_CLONES
static void prod(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = dat(x), *yd = dat(y);
  double *zd = dat(z);
  for (sunindextype i = 0; i < len(z); ++i) zd[i] = xd[i] * yd[i];
}

XD_VECTOR_CLONES
static void vdiv(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = dat(x), *yd = dat(y);
  double *zd = dat(z);
  for (sunindextype i = 0; i < len(z); ++i) zd[i] = xd[i] / yd[i];
}

XD_VECTOR_CLONES
static void scale(double c, N_Vector x, N_Vector z) {
  const double *xd = dat(x);
  double *zd = dat(z);
  const sunindextype n = len(z);
  if (c == 1.0 && z != x)
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i];
  else if (c == -1.0 && z != x)
    for (sunindextype i = 0; i < n; ++i) zd[i] = -xd[i];
  else
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}

XD_VECTOR_CLONES
static void vabs(N_Vector x, N_Vector z) {
  const double *xd = dat(x);
  double *zd = dat(z);
  for (sunindextype i = 0; i < len(z); ++i) zd[i] = fabs(xd[i]);
}

XD_VECTOR_CLONES
static void inv(N_Vector x, N_Vector z) {
  const double *xd = dat(x);
  double *zd = dat(z);
  for (sunindextype i = 0; i < len(z); ++i) zd[i] = 1.0 / xd[i];
}

XD_VECTOR_CLONES
static void add_const(N_Vector x, double b, N_Vector z) {
  const double *xd = dat(x);
  double *zd = dat(z);
  for (sunindextype i = 0; i < len(z); ++i) zd[i] = xd[i] + b;
}

static double dot(N_Vector x, N_Vector y) {
  const double *xd = dat(x), *yd = dat(y);
  double s = 0.0;
  for (sunindextype i = 0; i < len(x); ++i) s += xd[i] * yd[i];
  return s;
}

static double max_norm(N_Vector x) {
  const double *xd = dat(x);
  double m = 0.0;
  for (sunindextype i = 0; i < len(x); ++i)
    if (fabs(xd[i]) > m) m = fabs(xd[i]);
  return m;
}

static double wsqr_sum(N_Vector x, N_Vector w) {
  const double *xd = dat(x), *wd = dat(w);
  double s = 0.0;
  for (sunindextype i = 0; i < len(x); ++i) {
    double p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

static double wsqr_sum_mask(N_Vector x, N_Vector w, N_Vector id) {
  const double *xd = dat(x), *wd = dat(w), *m = dat(id);
  double s = 0.0;
  for (sunindextype i = 0; i < len(x); ++i)
    if (m[i] > 0.0) {
      double p = xd[i] * wd[i];
      s += p * p;
    }
  return s;
}

static double wrms_norm(N_Vector x, N_Vector w) {
  return sqrt(wsqr_sum(x, w) / (double)len(x));
}

static double wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id) {
  return sqrt(wsqr_sum_mask(x, w, id) / (double)len(x));
}

static double wl2_norm(N_Vector x, N_Vector w) { return sqrt(wsqr_sum(x, w)); }

static double vmin(N_Vector x) {
  const double *xd = dat(x);
  double m = xd[0];
  for (sunindextype i = 1; i < len(x); ++i)
    if (xd[i] < m) m = xd[i];
  return m;
}

static double l1_norm(N_Vector x) {
  const double *xd = dat(x);
  double s = 0.0;
  for (sunindextype i = 0; i < len(x); ++i) s += fabs(xd[i]);
  return s;
}

XD_VECTOR_CLONES
static void compare(double c, N_Vector x, N_Vector z) {
  const double *xd = dat(x);
  double *zd = dat(z);
  for (sunindextype i = 0; i < len(z); ++i)
    zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

static booleantype inv_test(N_Vector x, N_Vector z) {
  const double *xd = dat(x);
  double *zd = dat(z);
  booleantype ok = SUNTRUE;
  for (sunindextype i = 0; i < len(x); ++i) {
    if (xd[i] == 0.0) ok = SUNFALSE;
    else zd[i] = 1.0 / xd[i];
  }
  return ok;
}

/* Fused: z = c_0 X_0, then z += c_k X_k (the fallback's order), in one
 * sweep; sequentially as the fallback if z is one of X_1.. (its result
 * then depends on the order). */
/* z[i0, i1) = c_0 x_0 + c_1 x_1 (+ c_2 x_2 (+ c_3 x_3)), 2 <= nvec <= 4:
 * the fused form, left to right (the fallback's order: N_VScale, then
 * N_VLinearSum term by term, per element). */
XD_VECTOR_CLONES
static void lc_range(int nvec, const double *c, const double *const *x,
                     double *z, sunindextype i0, sunindextype i1) {
  const double *x0 = x[0], *x1 = x[1], *x2 = x[2], *x3 = x[3];
  if (nvec == 2)
    for (sunindextype i = i0; i < i1; ++i) z[i] = c[0] * x0[i] + c[1] * x1[i];
  else if (nvec == 3)
    for (sunindextype i = i0; i < i1; ++i)
      z[i] = c[0] * x0[i] + c[1] * x1[i] + c[2] * x2[i];
  else
    for (sunindextype i = i0; i < i1; ++i)
      z[i] = c[0] * x0[i] + c[1] * x1[i] + c[2] * x2[i] + c[3] * x3[i];
}

/* Linear combinations deferred between xd_bsys_lc_batch_begin and _end
 * (the four interpolations of a span: IDAGetDky reads the same history
 * vectors four times), then made block by block, each block of the inputs
 * read from memory once and from the cache by the others. Each z is
 * computed by lc_range as it would be at once: the same bits. */
enum { XD_LC_BATCH = 4, XD_LC_BLOCK = 512 };
typedef struct {
  int nvec;
  double c[4];
  const double *x[4];
  double *z;
} lc_job;
static _Thread_local struct {
  int on, n;
  sunindextype len;
  lc_job job[XD_LC_BATCH];
} lc_batch;

static void lc_flush(void) {
  const sunindextype n = lc_batch.len;
  for (sunindextype i0 = 0; i0 < n; i0 += XD_LC_BLOCK) {
    const sunindextype i1 = n - i0 < XD_LC_BLOCK ? n : i0 + XD_LC_BLOCK;
    for (int j = 0; j < lc_batch.n; ++j) {
      const lc_job *b = &lc_batch.job[j];
      lc_range(b->nvec, b->c, b->x, b->z, i0, i1);
    }
  }
  lc_batch.n = 0;
}

/* Whether the combination may wait: the batch has room, the length
 * matches, and the order of the deferred ones cannot matter (no output is
 * an input or an output of another). */
static int lc_may_defer(int nvec, const double *const *x, const double *z,
                        sunindextype n) {
  if (!lc_batch.on || nvec < 2 || nvec > 4) return 0;
  if (lc_batch.n == XD_LC_BATCH || (lc_batch.n && lc_batch.len != n))
    lc_flush();
  for (int j = 0; j < lc_batch.n; ++j) {
    const lc_job *b = &lc_batch.job[j];
    int clash = b->z == z;
    for (int k = 0; k < nvec; ++k) clash |= x[k] == b->z;
    for (int k = 0; k < b->nvec; ++k) clash |= b->x[k] == z;
    if (clash) {
      lc_flush();
      break;
    }
  }
  return 1;
}

void xd_bsys_lc_batch_begin(void) {
  lc_batch.on = 1;
  lc_batch.n = 0;
}

void xd_bsys_lc_batch_end(void) {
  if (lc_batch.n) lc_flush();
  lc_batch.on = 0;
}

static int linear_combination(int nvec, double *c, N_Vector *X, N_Vector z) {
  int alias = 0;
  for (int k = 1; k < nvec; ++k) alias |= X[k] == z;
  if (alias || nvec > 4) {
    scale(c[0], X[0], z);
    for (int k = 1; k < nvec; ++k) axpy(c[k], X[k], z);
    return 0;
  }
  if (nvec == 1) {
    scale(c[0], X[0], z);
    return 0;
  }
  const double *x[4] = {NULL, NULL, NULL, NULL};
  for (int k = 0; k < nvec; ++k) x[k] = dat(X[k]);
  double *zd = dat(z);
  const sunindextype n = len(z);
  if (lc_may_defer(nvec, x, zd, n)) {
    lc_job *b = &lc_batch.job[lc_batch.n++];
    b->nvec = nvec;
    b->z = zd;
    for (int k = 0; k < 4; ++k) b->c[k] = k < nvec ? c[k] : 0.0, b->x[k] = x[k];
    lc_batch.len = n;
    return 0;
  }
  lc_range(nvec, c, x, zd, 0, n);
  return 0;
}

static int scale_add_multi(int nvec, double *a, N_Vector x, N_Vector *Y,
                           N_Vector *Z) {
  for (int k = 0; k < nvec; ++k) linear_sum(a[k], x, 1.0, Y[k], Z[k]);
  return 0;
}

static int dot_multi(int nvec, N_Vector x, N_Vector *Y, double *d) {
  for (int k = 0; k < nvec; ++k) d[k] = dot(x, Y[k]);
  return 0;
}

static int linear_sum_array(int nvec, double a, N_Vector *X, double b,
                            N_Vector *Y, N_Vector *Z) {
  for (int k = 0; k < nvec; ++k) linear_sum(a, X[k], b, Y[k], Z[k]);
  return 0;
}

static int scale_array(int nvec, double *c, N_Vector *X, N_Vector *Z) {
  for (int k = 0; k < nvec; ++k) scale(c[k], X[k], Z[k]);
  return 0;
}

static int const_array(int nvec, double c, N_Vector *Z) {
  for (int k = 0; k < nvec; ++k) vconst(c, Z[k]);
  return 0;
}

static int wrms_array(int nvec, N_Vector *X, N_Vector *W, double *nrm) {
  for (int k = 0; k < nvec; ++k) nrm[k] = wrms_norm(X[k], W[k]);
  return 0;
}

static int wrms_mask_array(int nvec, N_Vector *X, N_Vector *W, N_Vector id,
                           double *nrm) {
  for (int k = 0; k < nvec; ++k) nrm[k] = wrms_norm_mask(X[k], W[k], id);
  return 0;
}

int xd_bsys_nvector_fast(N_Vector v) {
  if (!v || !v->ops || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) return -1;
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linear_sum;
  o->nvconst = vconst;
  o->nvprod = prod;
  o->nvdiv = vdiv;
  o->nvscale = scale;
  o->nvabs = vabs;
  o->nvinv = inv;
  o->nvaddconst = add_const;
  o->nvdotprod = o->nvdotprodlocal = dot;
  o->nvmaxnorm = o->nvmaxnormlocal = max_norm;
  o->nvwrmsnorm = wrms_norm;
  o->nvwrmsnormmask = wrms_norm_mask;
  o->nvmin = o->nvminlocal = vmin;
  o->nvwl2norm = wl2_norm;
  o->nvl1norm = o->nvl1normlocal = l1_norm;
  o->nvcompare = compare;
  o->nvinvtest = o->nvinvtestlocal = inv_test;
  o->nvwsqrsumlocal = wsqr_sum;
  o->nvwsqrsummasklocal = wsqr_sum_mask;
  o->nvlinearcombination = linear_combination;
  o->nvscaleaddmulti = scale_add_multi;
  o->nvdotprodmulti = dot_multi;
  o->nvlinearsumvectorarray = linear_sum_array;
  o->nvscalevectorarray = scale_array;
  o->nvconstvectorarray = const_array;
  o->nvwrmsnormvectorarray = wrms_array;
  o->nvwrmsnormmaskvectorarray = wrms_mask_array;
  return 0;
}

/* SUNMatZero_Sparse, which IDA and CVODE call before every Jacobian: the
 * values, the row indices and the column pointers zeroed (the library's
 * loop is the -O0 one, element by element) */
static int sparse_zero(SUNMatrix A) {
  memset(SM_DATA_S(A), 0, (size_t)SM_NNZ_S(A) * sizeof(sunrealtype));
  memset(SM_INDEXVALS_S(A), 0, (size_t)SM_NNZ_S(A) * sizeof(sunindextype));
  memset(SM_INDEXPTRS_S(A), 0, (size_t)(SM_NP_S(A) + 1) * sizeof(sunindextype));
  return SUNMAT_SUCCESS;
}

int xd_bsys_matrix_fast(SUNMatrix A) {
  if (!A || !A->ops || SUNMatGetID(A) != SUNMATRIX_SPARSE) return -1;
  A->ops->zero = sparse_zero;
  return 0;
}
