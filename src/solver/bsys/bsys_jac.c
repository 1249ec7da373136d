/* crossdyn: the analytic Jacobian dF/dy + c_j dF/dy' of the residual system
 * (bsys.c) in one fixed CSC pattern. IDA zeroes the matrix, index arrays
 * included, before every call: the whole pattern is written every time. */
#include <math.h>

#include "beam/bed_impl.h"
#include "solver/bsys/bsys_impl.h"

enum { XD_BAND = 3 };

static size_t band_lo(size_t j) { return j >= XD_BAND ? j - XD_BAND : 0; }
static size_t band_hi(const xd_bsys *s, size_t j) {
  return j + XD_BAND < s->n ? j + XD_BAND : s->n - 1;
}

sunindextype xd_bsys_nnz(const xd_bsys *s) {
  sunindextype nnz = 0;
  for (size_t j = 0; j < s->n; ++j)
    nnz += 2 * (sunindextype)(band_hi(s, j) - band_lo(j) + 1 + 3);
  return nnz + 4 * (sunindextype)(s->n + 3);
}

void xd_bsys_pattern(const xd_bsys *s, sunindextype *colptr,
                     sunindextype *rowind) {
  const sunindextype n = (sunindextype)s->n;
  sunindextype nz = 0, col = 0;
  for (int block = 0; block < 2; ++block) /* z_j, then u_j columns */
    for (size_t j = 0; j < s->n; ++j, ++col) {
      colptr[col] = nz;
      rowind[nz++] = (sunindextype)j;
      for (size_t i = band_lo(j); i <= band_hi(s, j); ++i)
        rowind[nz++] = n + (sunindextype)i;
      rowind[nz++] = XD_IUS(s);
      rowind[nz++] = XD_IUU(s);
    }
  for (int v = 0; v < 4; ++v, ++col) { /* z_S, u_S, z_U, u_U */
    colptr[col] = nz;
    for (sunindextype i = 0; i < n; ++i) rowind[nz++] = n + i;
    if (v < 2) {
      rowind[nz++] = XD_IZS(s);
      rowind[nz++] = XD_IUS(s);
    } else {
      rowind[nz++] = XD_IUS(s);
      rowind[nz++] = XD_IZU(s);
    }
    rowind[nz++] = XD_IUU(s);
  }
  colptr[col] = nz;
}

/* values[(row, col)] += v, found by bisection in the sorted column. */
static void add(const sunindextype *colptr, const sunindextype *rowind,
                double *values, sunindextype row, sunindextype col, double v) {
  sunindextype lo = colptr[col], hi = colptr[col + 1] - 1;
  while (lo < hi) {
    sunindextype mid = (lo + hi) / 2;
    if (rowind[mid] < row) lo = mid + 1;
    else hi = mid;
  }
  values[lo] += v; /* the pattern holds every entry written here */
}

void xd_bsys_jacobian(const xd_bsys *s, double t, double cj, const double *y,
                      const double *yp, const sunindextype *colptr,
                      const sunindextype *rowind, double *values) {
  (void)yp;
  const sunindextype n = (sunindextype)s->n, nnz = colptr[s->nv];
  const sunindextype IZS = XD_IZS(s), IUS = XD_IUS(s), IZU = XD_IZU(s),
                     IUU = XD_IUU(s);
  const xd_vehicle *veh = &s->veh;
  const double v = s->v, kS = veh->k_S, cS = veh->c_S, mU = veh->m_U;
#define ADD(r, c, val) add(colptr, rowind, values, (r), (c), (val))
  for (sunindextype q = 0; q < nnz; ++q) values[q] = 0.0;
  /* rail: z' - u and m u' + eta u + K z */
  for (sunindextype i = 0; i < n; ++i) {
    size_t p = (size_t)i + 1, ii = (size_t)i;
    ADD(i, i, cj);
    ADD(i, n + i, -1.0);
    double bz = 0.0, bu = 0.0; /* the tensionless bed's rows (B4) */
    if (s->tensionless)
      (void)xd_bed_correction(s->rk[p], s->eta[p], s->ws[p], s->gap[p],
                              s->eps, y[ii], y[n + i], &bz, &bu);
    ADD(n + i, n + i, s->eta[p] + cj * s->m[p] + bu);
    ADD(n + i, i, s->K0[ii] + bz);
    if (i + 1 < n) {
      ADD(n + i, i + 1, s->K1[ii]);
      ADD(n + i + 1, i, s->K1[ii]);
    }
    if (i + 2 < n) {
      ADD(n + i, i + 2, s->K2[ii]);
      ADD(n + i + 2, i, s->K2[ii]);
    }
  }
  ADD(IZS, IZS, cj);
  ADD(IZS, IUS, -1.0);
  if (veh->sprung) {
    ADD(IUS, IZS, kS);
    ADD(IUS, IUS, cS + cj * veh->m_S);
  } else {
    ADD(IUS, IUS, cj);
  }
  xd_contact_state c;
  xd_bsys_contact(s, t, y, &c);
  if (!s->hertz) {
    /* rigid: ru_i -= (B_i/dx) F_C(z, u, u', z_S, u_S) */
    ADD(IZU, IZU, cj);
    ADD(IUU, IUU, cj);
    for (int a = 0; a < 4; ++a) {
      if (c.idx[a] < 0) continue;
      sunindextype ia = n + c.idx[a];
      double wa = c.B[a] / s->dx;
      ADD(ia, IZS, -wa * kS);
      ADD(ia, IUS, -wa * cS);
      for (int b = 0; b < 4; ++b) {
        if (c.idx[b] < 0) continue;
        sunindextype jb = c.idx[b];
        double dFz = -kS * c.B[b] - cS * v * c.dB[b] - mU * v * v * c.d2B[b];
        double dFu = -cS * c.B[b] - 2.0 * mU * v * c.dB[b] - cj * mU * c.B[b];
        ADD(ia, jb, -wa * dFz);
        ADD(ia, n + jb, -wa * dFu);
      }
    }
    if (veh->sprung)
      for (int b = 0; b < 4; ++b) {
        if (c.idx[b] < 0) continue;
        ADD(IUS, c.idx[b], -kS * c.B[b] - cS * v * c.dB[b]);
        ADD(IUS, n + c.idx[b], -cS * c.B[b]);
      }
  } else {
    double dF, delta = xd_bsys_penetration(s, &c, y);
    dF = delta > 0.0 ? 1.5 * s->C_H * sqrt(delta) : 0.0;
    ADD(IZU, IZU, cj);
    ADD(IZU, IUU, -1.0);
    ADD(IUU, IUU, cj * mU + cS);
    ADD(IUU, IZU, kS + dF);
    ADD(IUU, IZS, -kS);
    ADD(IUU, IUS, -cS);
    if (veh->sprung) {
      ADD(IUS, IZU, -kS);
      ADD(IUS, IUU, -cS);
    }
    for (int a = 0; a < 4; ++a) {
      if (c.idx[a] < 0) continue;
      sunindextype ia = n + c.idx[a];
      double wa = c.B[a] / s->dx;
      ADD(ia, IZU, -wa * dF);
      ADD(IUU, c.idx[a], -dF * c.B[a]);
      for (int b = 0; b < 4; ++b)
        if (c.idx[b] >= 0) ADD(ia, c.idx[b], wa * dF * c.B[b]);
    }
  }
#undef ADD
}
