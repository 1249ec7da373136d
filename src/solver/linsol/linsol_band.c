/* crossdyn: the structured direct solver of the beam system's Newton matrix
 * (issue #10 item 4), a SUNLinearSolver of type DIRECT on the CSC matrix
 * that IDA and CVODE fill (linsol_impl.h, docs/model.md "Linear solver").
 *
 * Setup reads the matrix into
 *   a_j, b_j     the z rows, a_j dz_j + b_j du_j = r_z,j,
 *   A            J_uz - J_uu diag(a/b) in LAPACK band storage, factorised
 *                without interchanges when its growth shows that to be safe
 *                (A is positive definite for Hertz contact), else by dgbtrf
 *                (partial pivoting),
 *   G            A^{-1} C, one band solve per nonzero border column,
 *   S            D - R G, the nb x nb Schur complement (dgetrf),
 * and solve runs, for r = (r_z, r_u, r_v):
 *   q = r_z / b,  w = A^{-1} (r_u - J_uu q),
 *   dv = S^{-1} (r_v - J_vu q - R w),  dz = w - G dv,  du = q - (a/b) dz.
 * The triangular sweeps of A are written here (reference BLAS goes through
 * one call per column in dgbtrs); tests/test_linsol.c checks the whole
 * solve against KLU. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sunmatrix/sunmatrix_sparse.h>

#include "core/simd_impl.h"
#include "solver/linsol/linsol_impl.h"

/* the element-wise loops of the solve vectorised (reduce_rhs,
 * back_substitute: the same operations per element, the same results) */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("tree-vectorize")
#endif

/* One stored nonzero (i, j, v) of a coupling block. */
typedef struct {
  sunindextype i, j;
  double v;
} xd_band_entry;

typedef struct {
  xd_band_entry *e;
  size_t len, cap;
} xd_band_entries;

typedef struct {
  sunindextype n, nb; /* rail nodes, border unknowns: size 2 n + nb */
  int kl, ku, ldab;   /* band of A; LAPACK storage rows 2 kl + ku + 1 */
  double *ab;         /* A, then its LU (n columns of ldab) */
  int *ipiv;          /* dgbtrf's interchanges */
  double *inv_u;      /* 1 / U(j, j) */
  double *rows;       /* unpivoted, kl, ku <= 3: row j of the factors,
                         L(j, j-1..3), 1/U(j, j), U(j, j+1..3)/U(j, j), 0 */
  int fast;           /* the factors are in rows (sweep3) */
  double *za, *zb;    /* z row j: za_j dz_j + zb_j du_j */
  double *zb_inv, *ratio; /* 1 / zb, za / zb */
  double *uu_d;       /* diagonal of J_uu */
  xd_band_entries uu, vz, vu; /* J_uu off its diagonal, J_vz, J_vu */
  double *G;          /* A^{-1} C: n x nb, column-major */
  unsigned char *gcol; /* border column k has entries in the u rows */
  double *S;          /* D - R G (nb x nb, column-major), then its LU */
  int *spiv;
  double *q, *rv;     /* scratch: n, nb */
  int uw;             /* bandwidth of U: ku, or kl + ku after pivoting */
  int force_pivoting; /* always dgbtrf (xd_linsol_band_set_pivoting) */
  double growth;      /* max |U| / max |A| of the last unpivoted LU */
  long setups, pivoted_setups; /* all, and those that pivoted */
  sunindextype last_flag;
  char msg[256];
} xd_band_ls;

extern void dgbtrf_(const int *m, const int *n, const int *kl, const int *ku,
                    double *ab, const int *ldab, int *ipiv, int *info);
extern void dgetrf_(const int *m, const int *n, double *a, const int *lda,
                    int *ipiv, int *info);
extern void dgetrs_(const char *trans, const int *n, const int *nrhs,
                    const double *a, const int *lda, const int *ipiv,
                    double *b, const int *ldb, int *info);

static xd_band_ls *content(SUNLinearSolver LS) { return LS->content; }

/* Record a failure of setup: flag, and the sentence for the message. */
static int fail(xd_band_ls *B, int flag, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int fail(xd_band_ls *B, int flag, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(B->msg, sizeof B->msg, fmt, ap);
  va_end(ap);
  B->last_flag = flag;
  return flag;
}

static int in_band(const xd_band_ls *B, sunindextype i, sunindextype j) {
  return i - j <= B->kl && j - i <= B->ku;
}

/* A(i, j) += v in LAPACK's band storage; 0, or -1 outside the band. */
static int band_add(xd_band_ls *B, sunindextype i, sunindextype j, double v) {
  if (!in_band(B, i, j)) return v == 0.0 ? 0 : -1;
  B->ab[(size_t)(B->kl + B->ku + i - j) + (size_t)j * (size_t)B->ldab] += v;
  return 0;
}

static int push(xd_band_entries *e, sunindextype i, sunindextype j,
                double v) {
  if (v == 0.0) return 0;
  if (e->len == e->cap) return -1;
  e->e[e->len++] = (xd_band_entry){i, j, v};
  return 0;
}

/* Column j of a z or u block (u = 1): the z row, the rail rows of the u
 * rows, the border rows. */
static int read_rail_column(xd_band_ls *B, int u, sunindextype j,
                            const sunindextype *ri, const double *val,
                            sunindextype q0, sunindextype q1) {
  const sunindextype n = B->n;
  for (sunindextype q = q0; q < q1; ++q) {
    sunindextype r = ri[q];
    double v = val[q];
    if (r < n) {
      if (r != j && v != 0.0)
        return fail(B, SUNLS_PACKAGE_FAIL_UNREC,
                    "z row %ld couples to rail column %ld: not of the form "
                    "a dz + b du", (long)r, (long)(j + (u ? n : 0)));
      if (r == j) (u ? B->zb : B->za)[j] = v;
    } else if (r < 2 * n && !u) {
      if (band_add(B, r - n, j, v))
        return fail(B, SUNLS_PACKAGE_FAIL_UNREC,
                    "entry (%ld, %ld) of J_uz lies outside the band",
                    (long)r, (long)j);
    } else if (r < 2 * n) {
      if (r - n == j) B->uu_d[j] = v;
      else if ((v != 0.0 && !in_band(B, r - n, j)) || push(&B->uu, r - n, j, v))
        return fail(B, SUNLS_PACKAGE_FAIL_UNREC,
                    "entry (%ld, %ld) of J_uu lies outside the band",
                    (long)r, (long)(j + n));
    } else if (push(u ? &B->vu : &B->vz, r - 2 * n, j, v)) {
      return fail(B, SUNLS_PACKAGE_FAIL_UNREC,
                  "border row %ld: more entries than %ld", (long)r,
                  (long)B->vz.cap);
    }
  }
  return 0;
}

/* Border column k: C into G's column k, D into S's column k. */
static int read_border_column(xd_band_ls *B, sunindextype k,
                              const sunindextype *ri, const double *val,
                              sunindextype q0, sunindextype q1) {
  const sunindextype n = B->n;
  for (sunindextype q = q0; q < q1; ++q) {
    sunindextype r = ri[q];
    if (r < n && val[q] != 0.0)
      return fail(B, SUNLS_PACKAGE_FAIL_UNREC,
                  "z row %ld couples to border column %ld", (long)r,
                  (long)(2 * n + k));
    if (r >= n && r < 2 * n) {
      B->G[(size_t)k * (size_t)n + (size_t)(r - n)] = val[q];
      if (val[q] != 0.0) B->gcol[k] = 1;
    } else if (r >= 2 * n) {
      B->S[(size_t)k * (size_t)B->nb + (size_t)(r - 2 * n)] = val[q];
    }
  }
  return 0;
}

static void clear(xd_band_ls *B) {
  const size_t n = (size_t)B->n, nb = (size_t)B->nb;
  memset(B->ab, 0, n * (size_t)B->ldab * sizeof *B->ab);
  memset(B->G, 0, n * nb * sizeof *B->G);
  memset(B->S, 0, nb * nb * sizeof *B->S);
  memset(B->gcol, 0, nb);
  memset(B->za, 0, n * sizeof *B->za);
  memset(B->zb, 0, n * sizeof *B->zb);
  memset(B->uu_d, 0, n * sizeof *B->uu_d);
  B->uu.len = B->vz.len = B->vu.len = 0;
}

static int read_matrix(xd_band_ls *B, SUNMatrix A) {
  const sunindextype n = B->n, nv = 2 * n + B->nb;
  if (SUNMatGetID(A) != SUNMATRIX_SPARSE || SM_SPARSETYPE_S(A) != CSC_MAT ||
      SM_ROWS_S(A) != nv || SM_COLUMNS_S(A) != nv)
    return fail(B, SUNLS_ILL_INPUT,
                "band solver: needs a CSC sparse matrix of size %ld",
                (long)nv);
  const sunindextype *cp = SM_INDEXPTRS_S(A), *ri = SM_INDEXVALS_S(A);
  const double *val = SM_DATA_S(A);
  clear(B);
  for (sunindextype c = 0; c < nv; ++c) {
    int rc = c < 2 * n ? read_rail_column(B, c >= n, c % n, ri, val, cp[c],
                                          cp[c + 1])
                       : read_border_column(B, c - 2 * n, ri, val, cp[c],
                                            cp[c + 1]);
    if (rc) return rc;
  }
  return 0;
}

/* A = J_uz - J_uu diag(a/b): the velocities eliminated (du = q - (a/b) dz). */
static int eliminate_velocities(xd_band_ls *B) {
  for (sunindextype j = 0; j < B->n; ++j) {
    if (B->zb[j] == 0.0)
      return fail(B, SUNLS_PACKAGE_FAIL_UNREC,
                  "z row %ld has no velocity term", (long)j);
    B->ratio[j] = B->za[j] / B->zb[j];
    B->zb_inv[j] = 1.0 / B->zb[j];
    band_add(B, j, j, -B->uu_d[j] * B->ratio[j]);
  }
  for (size_t e = 0; e < B->uu.len; ++e) {
    const xd_band_entry *x = &B->uu.e[e];
    band_add(B, x->i, x->j, -x->v * B->ratio[x->j]);
  }
  return 0;
}

/* The unpivoted factors row by row for sweep3 (zero outside A). */
static void fill_rows(xd_band_ls *B) {
  const sunindextype n = B->n;
  const int kd = B->kl + B->ku;
  const size_t ld = (size_t)B->ldab;
  for (sunindextype j = 0; j < n; ++j) {
    double *r = B->rows + 8 * (size_t)j;
    for (int i = 1; i <= 3; ++i) {
      r[i - 1] = i <= B->kl && j >= i
                     ? B->ab[(size_t)(kd + i) + (size_t)(j - i) * ld] : 0.0;
      r[3 + i] = i <= B->ku && j + i < n
                     ? B->ab[(size_t)(kd - i) + (size_t)(j + i) * ld] *
                           B->inv_u[j]
                     : 0.0;
    }
    r[3] = B->inv_u[j], r[7] = 0.0;
  }
}

/* x = A^{-1} x, unpivoted LU of half-bandwidths <= 3: the two sweeps with
 * the last three values in registers; U's rows are scaled by 1/U(j, j), so
 * that the longest chain per row is one multiply and one subtraction. */
static void sweep3(const double *rows, sunindextype n, double *x) {
  double y1 = 0.0, y2 = 0.0, y3 = 0.0;
  for (sunindextype j = 0; j < n; ++j) {
    const double *r = rows + 8 * (size_t)j;
    double y = (x[j] - r[2] * y3 - r[1] * y2) - r[0] * y1;
    x[j] = y, y3 = y2, y2 = y1, y1 = y;
  }
  y1 = y2 = y3 = 0.0;
  for (sunindextype j = n - 1; j >= 0; --j) {
    const double *r = rows + 8 * (size_t)j;
    double y = (x[j] * r[3] - r[6] * y3 - r[5] * y2) - r[4] * y1;
    x[j] = y, y3 = y2, y2 = y1, y1 = y;
  }
}

/* max |A(i, j)| over the stored band (rows kd - uw .. kd + kl) */
static double band_max(const xd_band_ls *B, int uw) {
  const int kd = B->kl + B->ku;
  double m = 0.0;
  for (sunindextype j = 0; j < B->n; ++j) {
    const double *col = B->ab + (size_t)j * (size_t)B->ldab;
    for (int r = kd - uw; r <= kd + B->kl; ++r) m = fmax(m, fabs(col[r]));
  }
  return m;
}

/* LU of A without interchanges (in place, the same storage). A is
 * symmetric positive definite for Hertz contact (K + dF/dx B B^T +
 * c_j diag(eta + c_j m); CVODE: that times a positive diagonal), where
 * elimination needs no pivoting and its growth is at most 1; for rigid
 * contact the moving wheel adds a small non-symmetric rank-two part. The
 * growth max |U| / max |A| is checked: 0, or -1 (zero or non-finite pivot,
 * or growth above XD_BAND_GROWTH) for partial pivoting instead. */
#define XD_BAND_GROWTH 16.0
static int factor_unpivoted(xd_band_ls *B) {
  const sunindextype n = B->n;
  const int kl = B->kl, ku = B->ku, kd = kl + ku;
  const size_t ld = (size_t)B->ldab;
  double amax = band_max(B, ku), umax = 0.0;
  for (sunindextype j = 0; j < n; ++j) {
    double *col = B->ab + (size_t)j * ld + (size_t)kd; /* col[i] = A(j+i, j) */
    if (!isfinite(col[0]) || col[0] == 0.0) return -1;
    const double inv = 1.0 / col[0];
    const sunindextype lm = n - 1 - j < kl ? n - 1 - j : kl;
    const sunindextype um = n - 1 - j < ku ? n - 1 - j : ku;
    for (sunindextype i = 1; i <= lm; ++i) col[i] *= inv;
    for (sunindextype c = 1; c <= um; ++c) {
      double *cc = B->ab + (size_t)(j + c) * ld + (size_t)(kd - c); /* A(j+i, j+c) */
      const double a = cc[0];
      umax = fmax(umax, fabs(a));
      for (sunindextype i = 1; i <= lm; ++i) cc[i] -= col[i] * a;
    }
    umax = fmax(umax, fabs(col[0]));
    B->inv_u[j] = inv;
    B->ipiv[j] = (int)j + 1;
  }
  B->growth = amax > 0.0 ? umax / amax : 0.0;
  return isfinite(B->growth) && B->growth <= XD_BAND_GROWTH ? 0 : -1;
}

/* LU of A with partial pivoting (LAPACK dgbtrf); the reciprocal pivots. */
static int factor_pivoted(xd_band_ls *B) {
  const int n = (int)B->n;
  int info = 0;
  dgbtrf_(&n, &n, &B->kl, &B->ku, B->ab, &B->ldab, B->ipiv, &info);
  if (info < 0)
    return fail(B, SUNLS_PACKAGE_FAIL_UNREC, "dgbtrf: argument %d", -info);
  if (info > 0)
    return fail(B, SUNLS_LUFACT_FAIL,
                "the rail block is singular: zero pivot at node %d", info);
  const int kd = B->kl + B->ku;
  for (int j = 0; j < n; ++j)
    B->inv_u[j] = 1.0 / B->ab[(size_t)kd + (size_t)j * (size_t)B->ldab];
  return 0;
}

/* The matrix read into A and the lists (above); its LU: unpivoted when
 * that is safe (B->uw = ku), else with partial pivoting (uw = kl + ku). */
static int assemble_and_factor(xd_band_ls *B, SUNMatrix A) {
  int rc = read_matrix(B, A);
  if (!rc) rc = eliminate_velocities(B);
  if (rc) return rc;
  B->uw = B->ku;
  B->fast = 0;
  if (!B->force_pivoting && factor_unpivoted(B) == 0) {
    B->fast = B->kl <= 3 && B->ku <= 3;
    if (B->fast) fill_rows(B);
    return 0;
  }
  B->pivoted_setups++;
  B->uw = B->kl + B->ku;
  rc = read_matrix(B, A);
  if (!rc) rc = eliminate_velocities(B);
  return rc ? rc : factor_pivoted(B);
}

/* x = A^{-1} x with the factors of dgbtrf (the sweeps of dgbtrs). */
static void band_solve(const xd_band_ls *B, double *x) {
  const sunindextype n = B->n;
  if (B->fast) {
    sweep3(B->rows, n, x);
    return;
  }
  const int kl = B->kl, kd = B->kl + B->ku, ld = B->ldab, uw = B->uw;
  for (sunindextype j = 0; j < n; ++j) { /* L, with the interchanges */
    sunindextype l = B->ipiv[j] - 1;
    double t = x[l];
    x[l] = x[j], x[j] = t;
    const double *col = B->ab + (size_t)j * (size_t)ld + (size_t)kd + 1;
    sunindextype lm = n - 1 - j < kl ? n - 1 - j : kl;
    for (sunindextype i = 0; i < lm; ++i) x[j + 1 + i] -= col[i] * t;
  }
  for (sunindextype j = n - 1; j >= 0; --j) { /* U: bandwidth uw */
    double t = x[j] * B->inv_u[j];
    x[j] = t;
    const double *col = B->ab + (size_t)j * (size_t)ld + (size_t)kd - (size_t)j;
    sunindextype i0 = j > uw ? j - uw : 0;
    for (sunindextype i = i0; i < j; ++i) x[i] -= col[i] * t;
  }
}

/* R x (R = J_vz - J_vu diag(a/b)) subtracted from the border vector r. */
static void sub_border_rows(const xd_band_ls *B, const double *x, double *r) {
  for (size_t e = 0; e < B->vz.len; ++e)
    r[B->vz.e[e].i] -= B->vz.e[e].v * x[B->vz.e[e].j];
  for (size_t e = 0; e < B->vu.len; ++e) {
    const xd_band_entry *v = &B->vu.e[e];
    r[v->i] += v->v * B->ratio[v->j] * x[v->j];
  }
}

/* G = A^{-1} C and S = D - R G, factorised. */
static int schur(xd_band_ls *B) {
  const size_t n = (size_t)B->n, nb = (size_t)B->nb;
  for (size_t k = 0; k < nb; ++k)
    if (B->gcol[k]) {
      band_solve(B, B->G + k * n);
      sub_border_rows(B, B->G + k * n, B->S + k * nb);
    }
  const int m = (int)nb;
  int info = 0;
  dgetrf_(&m, &m, B->S, &m, B->spiv, &info);
  if (info > 0)
    return fail(B, SUNLS_LUFACT_FAIL,
                "the vehicle's Schur complement is singular (pivot %d)",
                info);
  return info < 0 ? fail(B, SUNLS_PACKAGE_FAIL_UNREC,
                         "dgetrf: argument %d", -info)
                  : 0;
}

static int ls_setup(SUNLinearSolver LS, SUNMatrix A) {
  xd_band_ls *B = content(LS);
  B->msg[0] = '\0';
  B->last_flag = SUNLS_SUCCESS;
  B->setups++;
  int rc = assemble_and_factor(B, A);
  return rc ? rc : schur(B);
}

/* The right-hand sides of the reduced system: q = r_z / b into B->q,
 * r_u - J_uu q into x_z, r_v - J_vu q into B->rv. x may alias b. */
/* q = r_z / b (zb_inv = 1 / b) and x = r_u - diag(J_uu) q: x may alias
 * rz, never ru or q. */
XD_VECTOR_CLONES
static void reduce_diag(sunindextype n, const double *rz,
                        const double *restrict ru,
                        const double *restrict zb_inv,
                        const double *restrict uu_d, double *restrict q,
                        double *x) {
  for (sunindextype j = 0; j < n; ++j) q[j] = rz[j] * zb_inv[j];
  for (sunindextype j = 0; j < n; ++j) x[j] = ru[j] - uu_d[j] * q[j];
}

static void reduce_rhs(xd_band_ls *B, const double *b, double *x) {
  const sunindextype n = B->n;
  double *q = B->q;
  reduce_diag(n, b, b + n, B->zb_inv, B->uu_d, q, x);
  for (size_t e = 0; e < B->uu.len; ++e)
    x[B->uu.e[e].i] -= B->uu.e[e].v * q[B->uu.e[e].j];
  for (sunindextype k = 0; k < B->nb; ++k) B->rv[k] = b[2 * n + k];
  for (size_t e = 0; e < B->vu.len; ++e)
    B->rv[B->vu.e[e].i] -= B->vu.e[e].v * q[B->vu.e[e].j];
}

/* x -= d g */
XD_VECTOR_CLONES
static void sub_scaled(sunindextype n, const double *restrict g, double d,
                       double *restrict x) {
  for (sunindextype j = 0; j < n; ++j) x[j] -= g[j] * d;
}

/* du = q - (a/b) dz */
XD_VECTOR_CLONES
static void velocities(sunindextype n, const double *restrict q,
                       const double *restrict ratio,
                       const double *restrict dz, double *restrict du) {
  for (sunindextype j = 0; j < n; ++j) du[j] = q[j] - ratio[j] * dz[j];
}

static int ls_solve(SUNLinearSolver LS, SUNMatrix A, N_Vector xv, N_Vector bv,
                    sunrealtype tol) {
  (void)A, (void)tol;
  xd_band_ls *B = content(LS);
  const sunindextype n = B->n, nb = B->nb;
  const double *b = N_VGetArrayPointer(bv);
  double *x = N_VGetArrayPointer(xv), *dv = x + 2 * n;
  reduce_rhs(B, b, x);
  band_solve(B, x);
  sub_border_rows(B, x, B->rv);
  const int m = (int)nb, one = 1;
  int info = 0;
  dgetrs_("N", &m, &one, B->S, &m, B->spiv, B->rv, &m, &info);
  for (sunindextype k = 0; k < nb; ++k) {
    dv[k] = B->rv[k];
    if (!B->gcol[k] || dv[k] == 0.0) continue;
    sub_scaled(n, B->G + (size_t)k * (size_t)n, dv[k], x);
  }
  velocities(n, B->q, B->ratio, x, x + n);
  B->last_flag = info == 0 ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_UNREC;
  return (int)B->last_flag;
}

static SUNLinearSolver_Type ls_type(SUNLinearSolver LS) {
  (void)LS;
  return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID ls_id(SUNLinearSolver LS) {
  (void)LS;
  return SUNLINEARSOLVER_CUSTOM;
}

static int ls_initialize(SUNLinearSolver LS) {
  content(LS)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

static sunindextype ls_last_flag(SUNLinearSolver LS) {
  return content(LS)->last_flag;
}

/* The storage of the content (reals, integers), as SUNDIALS counts it. */
static void sizes(const xd_band_ls *B, long *lrw, long *liw) {
  const long n = (long)B->n, nb = (long)B->nb, ne = (long)B->uu.cap +
                                                   2 * (long)B->vz.cap;
  *lrw = n * (B->ldab + 6) + n * nb + nb * nb + nb + ne;
  *liw = n + nb + 2 * ne;
}

static int ls_space(SUNLinearSolver LS, long *lrw, long *liw) {
  sizes(content(LS), lrw, liw);
  return SUNLS_SUCCESS;
}

static void free_content(xd_band_ls *B) {
  if (!B) return;
  free(B->ab), free(B->ipiv), free(B->inv_u), free(B->rows), free(B->za);
  free(B->uu.e), free(B->vz.e), free(B->vu.e);
  free(B->G), free(B->gcol), free(B->S), free(B->spiv), free(B->rv);
  free(B);
}

static int ls_free(SUNLinearSolver LS) {
  if (!LS) return SUNLS_SUCCESS;
  free_content(LS->content);
  LS->content = NULL;
  SUNLinSolFreeEmpty(LS);
  return SUNLS_SUCCESS;
}

static int alloc_entries(xd_band_entries *e, size_t cap, xd_error *err) {
  e->cap = cap;
  e->e = xd_calloc(cap, sizeof *e->e, err);
  return e->e ? XD_OK : XD_ERR_NOMEM;
}

/* The content's arrays: za, zb, zb_inv, ratio, uu_d, q share one block. */
static int alloc_content(xd_band_ls *B, xd_error *err) {
  const size_t n = (size_t)B->n, nb = (size_t)B->nb;
  B->ab = xd_calloc(n * (size_t)B->ldab, sizeof *B->ab, err);
  B->ipiv = B->ab ? xd_calloc(n, sizeof *B->ipiv, err) : NULL;
  B->inv_u = B->ipiv ? xd_calloc(n, sizeof *B->inv_u, err) : NULL;
  B->rows = B->inv_u ? xd_calloc(8 * n, sizeof *B->rows, err) : NULL;
  B->za = B->rows ? xd_calloc(6 * n, sizeof *B->za, err) : NULL;
  B->G = B->za ? xd_calloc(n * nb, sizeof *B->G, err) : NULL;
  B->gcol = B->G ? xd_calloc(nb, 1, err) : NULL;
  B->S = B->gcol ? xd_calloc(nb * nb, sizeof *B->S, err) : NULL;
  B->spiv = B->S ? xd_calloc(nb, sizeof *B->spiv, err) : NULL;
  B->rv = B->spiv ? xd_calloc(nb, sizeof *B->rv, err) : NULL;
  if (!B->rv) return XD_ERR_NOMEM;
  B->zb = B->za + n, B->zb_inv = B->zb + n, B->ratio = B->zb_inv + n;
  B->uu_d = B->ratio + n, B->q = B->uu_d + n;
  XD_TRY(alloc_entries(&B->uu, n * (size_t)(B->kl + B->ku), err));
  XD_TRY(alloc_entries(&B->vz, n * nb, err));
  return alloc_entries(&B->vu, n * nb, err);
}

static int new_solver(xd_band_ls *B, SUNContext ctx, SUNLinearSolver *out,
                      xd_error *err) {
  SUNLinearSolver LS = SUNLinSolNewEmpty(ctx);
  if (!LS) return xd_error_set(err, XD_ERR_NOMEM, "SUNLinSolNewEmpty failed");
  LS->ops->gettype = ls_type;
  LS->ops->getid = ls_id;
  LS->ops->initialize = ls_initialize;
  LS->ops->setup = ls_setup;
  LS->ops->solve = ls_solve;
  LS->ops->lastflag = ls_last_flag;
  LS->ops->space = ls_space;
  LS->ops->free = ls_free;
  LS->content = B;
  *out = LS;
  return XD_OK;
}

int xd_linsol_band_create(N_Vector y, SUNMatrix A, sunindextype n, int kl,
                          int ku, SUNContext ctx, SUNLinearSolver *out,
                          xd_error *err) {
  *out = NULL;
  const sunindextype nv = y ? N_VGetLength(y) : 0;
  if (!A || SUNMatGetID(A) != SUNMATRIX_SPARSE ||
      SM_SPARSETYPE_S(A) != CSC_MAT || SM_ROWS_S(A) != nv)
    return xd_error_set(err, XD_ERR_INPUT,
                        "band solver: needs a CSC matrix of the vector's "
                        "size %ld", (long)nv);
  if (n < 1 || n > 100000000 || nv - 2 * n < 1 || nv - 2 * n > 64 ||
      kl < 0 || ku < 0 || kl >= n || ku >= n)
    return xd_error_set(err, XD_ERR_INPUT,
                        "band solver: %ld rail nodes, band %d, %d and a "
                        "border of %ld unknowns",
                        (long)n, kl, ku, (long)(nv - 2 * n));
  xd_band_ls *B = xd_calloc(1, sizeof *B, err);
  if (!B) return XD_ERR_NOMEM;
  B->n = n, B->nb = nv - 2 * n, B->kl = kl, B->ku = ku;
  B->ldab = 2 * kl + ku + 1;
  int rc = alloc_content(B, err);
  if (rc == XD_OK) rc = new_solver(B, ctx, out, err);
  if (rc != XD_OK) free_content(B);
  return rc;
}

const char *xd_linsol_band_message(SUNLinearSolver LS) {
  return LS && LS->content ? content(LS)->msg : "";
}

void xd_linsol_band_stats(SUNLinearSolver LS, xd_linsol_band_info *info) {
  const xd_band_ls *B = content(LS);
  info->setups = B->setups;
  info->pivoted_setups = B->pivoted_setups;
  info->growth = B->growth;
}

void xd_linsol_band_set_pivoting(SUNLinearSolver LS, int always) {
  content(LS)->force_pivoting = always != 0;
}
