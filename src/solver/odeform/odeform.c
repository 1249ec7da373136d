/* crossdyn: the ODE form of the residual system (odeform_impl.h). */
#include <math.h>

#include "core/finite_impl.h"
#include "solver/odeform/odeform_impl.h"

int xd_odeform_init(xd_odeform *o, const xd_bsys *s, const xd_params *par,
                    SUNContext ctx, xd_error *err) {
  const sunindextype nv = s->nv;
  o->sys = s;
  o->zero = N_VNew_Serial(nv, ctx);
  o->minv = N_VNew_Serial(nv, ctx);
  o->atol = N_VNew_Serial(nv, ctx);
  if (!o->zero || !o->minv || !o->atol)
    return xd_error_set(err, XD_ERR_NOMEM, "%s: out of memory", s->name);
  /* the library's vector loops are built at -O0 on Debian 12 (bsys_nvec.c) */
  xd_bsys_nvector_fast(o->zero);
  xd_bsys_nvector_fast(o->minv);
  xd_bsys_nvector_fast(o->atol);
  N_VConst(0.0, o->zero);
  double *a = N_VGetArrayPointer(o->atol), *mi = N_VGetArrayPointer(o->minv);
  for (sunindextype i = 0; i < nv; ++i) {
    int vel = (i >= (sunindextype)s->n && i < 2 * (sunindextype)s->n) ||
              i == XD_IUS(s) || i == XD_IUU(s);
    a[i] = vel ? par->solver.atol_velocity : par->solver.atol;
    mi[i] = 1.0 / xd_bsys_mass(s, i);
  }
  return XD_OK;
}

void xd_odeform_free(xd_odeform *o) {
  N_Vector *v[] = {&o->zero, &o->minv, &o->atol};
  for (size_t i = 0; i < 3; ++i)
    if (*v[i]) N_VDestroy(*v[i]), *v[i] = NULL;
}

int xd_odeform_rhs(const xd_odeform *o, double t, N_Vector y, N_Vector ydot) {
  xd_bsys_residual(o->sys, t, N_VGetArrayPointer(y),
                   N_VGetArrayPointer(o->zero), N_VGetArrayPointer(ydot));
  N_VProd(ydot, o->minv, ydot);
  N_VScale(-1.0, ydot, ydot);
  /* a non-finite right-hand side is not recoverable: stop at once
   * (element-wise, as the integrator's norms would square it) */
  return xd_all_squarable(N_VGetArrayPointer(ydot),
                          (size_t)N_VGetLength(ydot))
             ? 0
             : -1;
}

void xd_odeform_jac(const xd_odeform *o, double t, N_Vector y, SUNMatrix J) {
  sunindextype *cp = SUNSparseMatrix_IndexPointers(J);
  sunindextype *ri = SUNSparseMatrix_IndexValues(J);
  double *val = SUNSparseMatrix_Data(J);
  const double *mi = N_VGetArrayPointer(o->minv);
  xd_bsys_pattern(o->sys, cp, ri);
  xd_bsys_jacobian(o->sys, t, 0.0, N_VGetArrayPointer(y),
                   N_VGetArrayPointer(o->zero), cp, ri, val);
  for (sunindextype q = 0; q < cp[o->sys->nv]; ++q) val[q] *= -mi[ri[q]];
}

double xd_odeform_root(const xd_odeform *o, double t, N_Vector y) {
  const double *yy = N_VGetArrayPointer(y);
  xd_contact_state c;
  xd_bsys_contact(o->sys, t, yy, &c);
  return xd_bsys_penetration(o->sys, &c, yy);
}
