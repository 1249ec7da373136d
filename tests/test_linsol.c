/* Tests of the band solver (solver/linsol) against a different solver, KLU,
 * on Newton matrices of the beam system (bsys): IDA's dF/dy + c_j dF/dy'
 * and CVODE's I - gamma df/dy at several contact positions (at a node,
 * between nodes, next to both beam ends), rigid and Hertz contact (in and
 * out of contact), with and without suspension, massless wheel; the two
 * solutions agree to 1e-12 (relative, per block) and the band solution's
 * residual is at rounding. Bad input: a band too narrow for the matrix, a
 * singular rail block, a matrix of another size. Whole passes with band and
 * KLU agree (IDA rigid and Hertz, CVODE Hertz). */
#include <math.h>
#include <stdlib.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "solver/bsys/bsys_impl.h"
#include "solver/linsol/linsol_impl.h"
#include "xd_test_util.h"

typedef struct {
  xd_params p;
  xd_beam *beam;
  xd_geometry *geom;
  xd_bsys s;
  SUNContext ctx;
  N_Vector y, yp, x1, x2, b;
  SUNMatrix J;
  SUNLinearSolver band, klu, pband; /* pband: always partial pivoting */
} fixture;

/* Deterministic uniform numbers in [-1, 1] (LCG). */
static double rnd(unsigned long *st) {
  *st = *st * 6364136223846793005UL + 1442695040888963407UL;
  return (double)(*st >> 11) / 4503599627370496.0 - 1.0;
}

/* The paper's track over 6 m at dx = 20 mm (n = 299), dip at 3 m, a
 * non-uniform bed. */
static void fx_init(fixture *f, xd_contact contact, int sprung, double m_U) {
  memset(f, 0, sizeof *f);
  f->p = xd_paper_params(6.0, 0.02, 30.0);
  f->p.vehicle.x_start = 0.0, f->p.vehicle.x_end = 6.0;
  f->p.geometry.nose_position = 3.0;
  f->p.geometry.dip_depth = 3e-3;
  f->p.solver.contact = contact;
  f->p.vehicle.suspension_frequency = sprung ? 1.5 : 0.0;
  f->p.vehicle.unsprung_mass = m_U;
  assert_int_equal(xd_beam_create_from_params(&f->p.track, &f->beam, NULL),
                   XD_OK);
  for (size_t i = 0; i < xd_beam_num_nodes(f->beam); ++i)
    xd_beam_stiffness(f->beam)[i] *= 1.0 + 0.3 * sin((double)i);
  assert_int_equal(xd_geometry_create(&f->p.geometry, "t", &f->geom, NULL),
                   XD_OK);
  assert_int_equal(xd_bsys_init(&f->s, &f->p, f->beam, f->geom, NULL), XD_OK);
  assert_int_equal(SUNContext_Create(NULL, &f->ctx), 0);
  const sunindextype nv = f->s.nv;
  N_Vector *v[] = {&f->y, &f->yp, &f->x1, &f->x2, &f->b};
  for (int i = 0; i < 5; ++i) {
    *v[i] = N_VNew_Serial(nv, f->ctx);
    assert_non_null(*v[i]);
  }
  f->J = SUNSparseMatrix(nv, nv, xd_bsys_nnz(&f->s), CSC_MAT, f->ctx);
  assert_non_null(f->J);
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_linsol_create(XD_LINEAR_SOLVER_BAND, &f->s, f->y, f->J,
                                    f->ctx, &f->band, &err),
                   XD_OK);
  assert_int_equal(xd_linsol_create(XD_LINEAR_SOLVER_KLU, &f->s, f->y, f->J,
                                    f->ctx, &f->klu, &err),
                   XD_OK);
  assert_int_equal(xd_linsol_create(XD_LINEAR_SOLVER_BAND, &f->s, f->y, f->J,
                                    f->ctx, &f->pband, &err),
                   XD_OK);
  xd_linsol_band_set_pivoting(f->pband, 1);
}

static void fx_free(fixture *f) {
  SUNLinSolFree(f->band);
  SUNLinSolFree(f->klu);
  SUNLinSolFree(f->pband);
  SUNMatDestroy(f->J);
  N_Vector v[] = {f->y, f->yp, f->x1, f->x2, f->b};
  for (int i = 0; i < 5; ++i) N_VDestroy(v[i]);
  SUNContext_Free(&f->ctx);
  xd_bsys_free(&f->s);
  xd_geometry_destroy(&f->geom);
  xd_beam_destroy(&f->beam);
}

/* A realistic state at t: the static deflection at x_0 = x_c(t), perturbed
 * by 10 %, velocities ~0.05 m/s; Hertz: penetration pen (m, < 0: none). */
static void fx_state(fixture *f, double t, double pen, unsigned long *st) {
  xd_bsys *s = &f->s;
  double *y = N_VGetArrayPointer(f->y), *yp = N_VGetArrayPointer(f->yp);
  double *zbuf = calloc(s->N + 1, sizeof *zbuf);
  assert_non_null(zbuf);
  double x0 = s->x0;
  s->x0 = fmin(fmax(x0 + s->v * t, 0.05), 5.95);
  assert_int_equal(xd_bsys_initial_state(s, &f->p, f->beam, y, zbuf, NULL),
                   XD_OK);
  s->x0 = x0;
  free(zbuf);
  for (size_t i = 0; i < s->n; ++i) {
    y[i] *= 1.0 + 0.1 * rnd(st);
    y[s->n + i] = 0.05 * rnd(st);
  }
  for (sunindextype i = 0; i < s->nv; ++i) yp[i] = rnd(st);
  if (s->hertz) {
    xd_contact_state c;
    xd_bsys_contact(s, t, y, &c);
    y[XD_IZU(s)] = c.w + c.zE + pen;
  }
}

/* IDA's matrix at (t, cj); CVODE's I - gamma df/dy with cj < 0 and
 * gamma = -cj (df/dy = -(dF/dy) / M, the rows of cvode.c). */
static void fx_matrix(fixture *f, double t, double cj) {
  sunindextype *cp = SUNSparseMatrix_IndexPointers(f->J);
  sunindextype *ri = SUNSparseMatrix_IndexValues(f->J);
  double *val = SUNSparseMatrix_Data(f->J);
  xd_bsys_pattern(&f->s, cp, ri);
  xd_bsys_jacobian(&f->s, t, fmax(cj, 0.0), N_VGetArrayPointer(f->y),
                   N_VGetArrayPointer(f->yp), cp, ri, val);
  if (cj >= 0.0) return;
  for (sunindextype c = 0; c < f->s.nv; ++c)
    for (sunindextype q = cp[c]; q < cp[c + 1]; ++q) {
      val[q] *= -cj / xd_bsys_mass(&f->s, ri[q]); /* -gamma (-dF/dy / M) */
      if (ri[q] == c) val[q] += 1.0;
    }
}

/* max |a - b| / max |b| over entries lo..hi-1 */
static double rel_diff(const double *a, const double *b, sunindextype lo,
                       sunindextype hi) {
  double d = 0.0, m = 0.0;
  for (sunindextype i = lo; i < hi; ++i) {
    d = fmax(d, fabs(a[i] - b[i]));
    m = fmax(m, fabs(b[i]));
  }
  return m > 0.0 ? d / m : d;
}

/* The worst of rel_diff over the blocks z, u and the border. */
static double block_diff(const fixture *f, const double *a, const double *b) {
  const sunindextype n = (sunindextype)f->s.n, nv = f->s.nv;
  double d = fmax(rel_diff(a, b, 0, n), rel_diff(a, b, n, 2 * n));
  return fmax(d, rel_diff(a, b, 2 * n, nv));
}

/* r = b - J x, accumulated in long double; ||J x - b||_inf relative to
 * ||J||_inf ||x||_inf + ||b||_inf returned. */
static double residual(const fixture *f, const double *x, const double *b,
                       double *r) {
  const sunindextype nv = f->s.nv;
  const sunindextype *cp = SUNSparseMatrix_IndexPointers(f->J);
  const sunindextype *ri = SUNSparseMatrix_IndexValues(f->J);
  const double *val = SUNSparseMatrix_Data(f->J);
  long double *acc = calloc(2 * (size_t)nv, sizeof *acc), *rs = acc + nv;
  assert_non_null(acc);
  for (sunindextype i = 0; i < nv; ++i) acc[i] = b[i];
  for (sunindextype c = 0; c < nv; ++c)
    for (sunindextype q = cp[c]; q < cp[c + 1]; ++q) {
      acc[ri[q]] -= (long double)val[q] * x[c];
      rs[ri[q]] += fabs(val[q]);
    }
  double rm = 0.0, xm = 0.0, bm = 0.0, jm = 0.0;
  for (sunindextype i = 0; i < nv; ++i) {
    r[i] = (double)acc[i];
    rm = fmax(rm, fabs(r[i])), xm = fmax(xm, fabs(x[i]));
    bm = fmax(bm, fabs(b[i])), jm = fmax(jm, (double)rs[i]);
  }
  free(acc);
  return rm / (jm * xm + bm);
}

typedef struct {
  double klu_band; /* |band - KLU| (relative, per block) */
  double e_klu, e_band, e_piv; /* each against the refined reference */
  double res;      /* the band solution's normwise residual */
  double growth;   /* of the unpivoted LU */
  long pivoted;    /* setups that fell back to partial pivoting */
} solve_figures;

/* Solve J x = b (b at the scales of Newton residuals) with KLU, the band
 * solver and the band solver with partial pivoting; the reference is the
 * band solution after one step of refinement with a long double
 * residual. */
static void compare_solvers(fixture *f, unsigned long *st, solve_figures *sf) {
  assert_int_equal(SUNLinSolSetup(f->band, f->J), SUNLS_SUCCESS);
  assert_int_equal(SUNLinSolSetup(f->klu, f->J), SUNLS_SUCCESS);
  assert_int_equal(SUNLinSolSetup(f->pband, f->J), SUNLS_SUCCESS);
  const sunindextype n = (sunindextype)f->s.n, nv = f->s.nv;
  double *b = N_VGetArrayPointer(f->b);
  for (sunindextype i = 0; i < nv; ++i)
    b[i] = (i < n ? 1e-6 : i < 2 * n ? 1e3 : 1.0) * rnd(st);
  N_Vector x3v = N_VClone(f->b), rv = N_VClone(f->b), xrv = N_VClone(f->b);
  assert_non_null(x3v), assert_non_null(rv), assert_non_null(xrv);
  assert_int_equal(SUNLinSolSolve(f->klu, f->J, f->x1, f->b, 0.0), 0);
  assert_int_equal(SUNLinSolSolve(f->band, f->J, f->x2, f->b, 0.0), 0);
  assert_int_equal(SUNLinSolSolve(f->pband, f->J, x3v, f->b, 0.0), 0);
  const double *x1 = N_VGetArrayPointer(f->x1), *x2 = N_VGetArrayPointer(f->x2);
  const double *x3 = N_VGetArrayPointer(x3v);
  double *xr = N_VGetArrayPointer(xrv);
  sf->res = residual(f, x2, b, N_VGetArrayPointer(rv));
  assert_int_equal(SUNLinSolSolve(f->band, f->J, xrv, rv, 0.0), 0);
  for (sunindextype i = 0; i < nv; ++i) xr[i] += x2[i];
  sf->klu_band = block_diff(f, x2, x1);
  sf->e_klu = block_diff(f, x1, xr);
  sf->e_band = block_diff(f, x2, xr);
  sf->e_piv = block_diff(f, x3, xr);
  xd_linsol_band_info bi;
  xd_linsol_band_stats(f->band, &bi);
  sf->growth = bi.growth, sf->pivoted = bi.pivoted_setups;
  /* in place (x aliasing b): the same numbers */
  N_VScale(1.0, f->b, x3v);
  assert_int_equal(SUNLinSolSolve(f->band, f->J, x3v, x3v, 0.0), 0);
  assert_true(rel_diff(x3, x2, 0, nv) == 0.0);
  N_VDestroy(x3v), N_VDestroy(rv), N_VDestroy(xrv);
}

/* IDA's c_j and CVODE's gamma (as -gamma) of the matrices: c_j >= 3e4 and
 * gamma <= 3e-5 are well conditioned on this grid; c_j = 2e3 and
 * gamma = 1e-3 (steps of 1 ms) are not: there the 1e-12 agreement is out
 * of reach of any double precision solver, and both are held to their
 * distance from the refined reference. */
static const double cjs[] = {3e4, 2e5, -3e-5, -3e-6, 2e3, -1e-3};
enum { XD_WELL_CONDITIONED = 4 };

static void check_case(xd_contact contact, int sprung, double m_U) {
  fixture f;
  fx_init(&f, contact, sprung, m_U);
  unsigned long st = 12345;
  const double dx = 0.02, v = 30.0;
  /* x_c: at a node, between nodes, next to both ends, at the nose */
  const double xs[] = {1.0, 1.0 + 0.37 * dx, 0.5 * dx, 0.021, 6.0 - 0.013,
                       3.0};
  const double pens[] = {1e-4, -1e-5}; /* Hertz: in contact, and not */
  double agree = 0.0, e_klu = 0.0, e_band = 0.0, e_piv = 0.0, res = 0.0,
         growth = 0.0;
  long pivoted = 0;
  int cases = 0;
  for (size_t a = 0; a < sizeof xs / sizeof *xs; ++a)
    for (size_t b = 0; b < sizeof cjs / sizeof *cjs; ++b)
      for (size_t c = 0; c < (contact == XD_CONTACT_HERTZ ? 2u : 1u); ++c) {
        if (cjs[b] < 0.0 && contact != XD_CONTACT_HERTZ) continue; /* CVODE */
        double t = xs[a] / v; /* x_0 = 0 */
        solve_figures sf;
        fx_state(&f, t, pens[c], &st);
        fx_matrix(&f, t, cjs[b]);
        compare_solvers(&f, &st, &sf);
        if (b < XD_WELL_CONDITIONED && sf.klu_band > 1e-12)
          fail_msg("x_c = %g m, c_j %g: band vs KLU %.3e", xs[a], cjs[b],
                   sf.klu_band);
        if (sf.e_band > 1e-10 || sf.e_klu > 1e-10 || sf.res > 1e-18)
          fail_msg("x_c = %g m, c_j %g: against the reference band %.3e, KLU "
                   "%.3e; residual %.3e", xs[a], cjs[b], sf.e_band, sf.e_klu,
                   sf.res);
        if (b < XD_WELL_CONDITIONED) agree = fmax(agree, sf.klu_band);
        else e_klu = fmax(e_klu, sf.e_klu), e_band = fmax(e_band, sf.e_band);
        if (b >= XD_WELL_CONDITIONED) e_piv = fmax(e_piv, sf.e_piv);
        res = fmax(res, sf.res), growth = fmax(growth, sf.growth);
        pivoted = sf.pivoted;
        ++cases;
      }
  print_message("contact %d sprung %d m_U %g: %d matrices; well conditioned: "
                "band vs KLU %.2e; ill conditioned, against the reference: "
                "KLU %.2e, band %.2e (pivoting %.2e); residual %.2e; growth "
                "%.2f, %ld pivoted setups\n",
                (int)contact, sprung, m_U, cases, agree, e_klu, e_band, e_piv,
                res, growth, pivoted);
  assert_int_equal(pivoted, 0); /* the unpivoted LU was always safe */
  fx_free(&f);
}

static void test_rigid_sprung(void **state) {
  (void)state;
  check_case(XD_CONTACT_RIGID, 1, XD_T1_MU);
}
static void test_rigid_unsprung(void **state) {
  (void)state;
  check_case(XD_CONTACT_RIGID, 0, XD_T1_MU);
}
static void test_rigid_massless(void **state) {
  (void)state;
  check_case(XD_CONTACT_RIGID, 0, 0.0);
}
static void test_hertz_sprung(void **state) {
  (void)state;
  check_case(XD_CONTACT_HERTZ, 1, XD_T1_MU);
}
static void test_hertz_unsprung(void **state) {
  (void)state;
  check_case(XD_CONTACT_HERTZ, 0, XD_T1_MU);
}

/* A matrix outside the solver's structure or singular: setup says so. */
static void test_bad_matrices(void **state) {
  (void)state;
  fixture f;
  fx_init(&f, XD_CONTACT_RIGID, 1, XD_T1_MU);
  unsigned long st = 7;
  const double t = (1.0 + 0.37 * 0.02) / 30.0;
  fx_state(&f, t, 0.0, &st);
  fx_matrix(&f, t, 3e4);
  SUNLinearSolver narrow = NULL;
  xd_error err;
  xd_error_clear(&err);
  /* the rigid contact couples four nodes: half-bandwidth 3, not 2 */
  assert_int_equal(xd_linsol_band_create(f.y, f.J, (sunindextype)f.s.n, 2, 2,
                                         f.ctx, &narrow, &err),
                   XD_OK);
  assert_int_equal(SUNLinSolSetup(narrow, f.J), SUNLS_PACKAGE_FAIL_UNREC);
  assert_non_null(strstr(xd_linsol_band_message(narrow), "outside the band"));
  assert_int_equal(SUNLinSolLastFlag(narrow), SUNLS_PACKAGE_FAIL_UNREC);
  SUNLinSolFree(narrow);
  sunindextype *cp = SUNSparseMatrix_IndexPointers(f.J);
  sunindextype *ri = SUNSparseMatrix_IndexValues(f.J);
  double *val = SUNSparseMatrix_Data(f.J);
  const sunindextype n = (sunindextype)f.s.n, row = n + 100;
  /* a zero velocity row: the rail block is singular (recoverable) */
  for (sunindextype q = 0; q < cp[f.s.nv]; ++q)
    if (ri[q] == row) val[q] = 0.0;
  assert_int_equal(SUNLinSolSetup(f.band, f.J), SUNLS_LUFACT_FAIL);
  assert_non_null(strstr(xd_linsol_band_message(f.band), "singular"));
  /* a z row without its velocity term */
  fx_matrix(&f, t, 3e4);
  for (sunindextype q = cp[n + 7]; q < cp[n + 8]; ++q)
    if (ri[q] == 7) val[q] = 0.0;
  assert_int_equal(SUNLinSolSetup(f.band, f.J), SUNLS_PACKAGE_FAIL_UNREC);
  assert_non_null(strstr(xd_linsol_band_message(f.band), "z row 7"));
  /* and back: a good matrix clears the message */
  fx_matrix(&f, t, 3e4);
  assert_int_equal(SUNLinSolSetup(f.band, f.J), SUNLS_SUCCESS);
  assert_string_equal(xd_linsol_band_message(f.band), "");
  /* a zero first pivot (J_uz(0, 0) = -c_j J_uu(0, 0)) but a regular
   * matrix: the unpivoted LU is refused, partial pivoting solves it */
  sunindextype q00 = cp[0] + 1, quu = cp[n]; /* rows n in columns 0, n */
  while (ri[quu] != n) ++quu;
  assert_int_equal(ri[q00], n);
  val[q00] = -3e4 * val[quu];
  xd_linsol_band_info bi0, bi1;
  xd_linsol_band_stats(f.band, &bi0);
  assert_int_equal(SUNLinSolSetup(f.band, f.J), SUNLS_SUCCESS);
  assert_int_equal(SUNLinSolSetup(f.klu, f.J), SUNLS_SUCCESS);
  xd_linsol_band_stats(f.band, &bi1);
  assert_int_equal(bi1.pivoted_setups, bi0.pivoted_setups + 1);
  N_VConst(1.0, f.b);
  assert_int_equal(SUNLinSolSolve(f.band, f.J, f.x1, f.b, 0.0), 0);
  assert_int_equal(SUNLinSolSolve(f.klu, f.J, f.x2, f.b, 0.0), 0);
  double dfb = block_diff(&f, N_VGetArrayPointer(f.x1), N_VGetArrayPointer(f.x2));
  print_message("zero first pivot: partial pivoting, band vs KLU %.2e\n", dfb);
  assert_true(dfb < 1e-12);
  /* sizes: no border left, a band wider than the matrix */
  assert_int_equal(xd_linsol_band_create(f.y, f.J, (sunindextype)f.s.nv / 2,
                                         3, 3, f.ctx, &narrow, &err),
                   XD_ERR_INPUT);
  assert_null(narrow);
  assert_non_null(strstr(err.msg, "border of 0 unknowns"));
  assert_int_equal(xd_linsol_band_create(f.y, f.J, n, (int)n, 3, f.ctx,
                                         &narrow, &err),
                   XD_ERR_INPUT);
  fx_free(&f);
}

/* Whole passes with band and KLU at tight tolerances (where the step
 * sequences of the two stay together): peak contact force and envelopes
 * agree within 1e-8 (relative to their maxima). At the default rtol 1e-6
 * they need not: the step sequence is sensitive to rounding (KLU with two
 * orderings differs as much; docs/model.md, "Linear solver"). */
static double env_diff(const double *a, const double *b, size_t n) {
  double d = 0.0, m = 0.0;
  for (size_t i = 0; i < n; ++i)
    d = fmax(d, fabs(a[i] - b[i])), m = fmax(m, fabs(a[i]));
  return d / m;
}

static double peak(const xd_pass *p) {
  double F = 0.0;
  for (size_t k = 0; k < p->n_t; ++k) F = fmax(F, p->contact_force[k]);
  return F;
}

/* The worst of the peak force and envelope differences of b against a. */
static double pass_diff(const xd_pass *a, const xd_pass *b) {
  const size_t nn = a->n_nodes;
  double d = fabs(peak(b) - peak(a)) / peak(a);
  d = fmax(d, env_diff(a->support_load_max, b->support_load_max, nn));
  d = fmax(d, env_diff(a->deflection_max, b->deflection_max, nn));
  return fmax(d, env_diff(a->deflection_min, b->deflection_min, nn));
}

/* KLU, band, and KLU at rtol (1 + 1e-9): the spread that rounding-level
 * changes alone give the step sequence. band against KLU within 1e-8, or
 * within 10 x that spread where it is larger (rigid contact: the grid
 * modes the wheel reads, docs/model.md). */
static void check_pass(xd_method method, xd_contact contact) {
  xd_params p = xd_paper_params(12.0, 0.04, 100.0 / 3.6);
  p.vehicle.x_start = 5.5, p.vehicle.x_end = 6.5;
  p.geometry.dip_depth = 3e-3;
  p.geometry.nose_position = 6.0;
  if (contact == XD_CONTACT_RIGID) p.geometry.nose_smoothing_length = 0.05;
  p.solver.method = method;
  p.solver.contact = contact;
  p.solver.rtol = 1e-9;
  p.solver.atol = 1e-13;
  p.solver.atol_velocity = 1e-9;
  xd_run_t a, b, c;
  p.solver.linear_solver = XD_LINEAR_SOLVER_KLU;
  xd_run_pass(&p, &a);
  p.solver.linear_solver = XD_LINEAR_SOLVER_BAND;
  xd_run_pass(&p, &b);
  p.solver.linear_solver = XD_LINEAR_SOLVER_KLU;
  p.solver.rtol *= 1.0 + 1e-9;
  xd_run_pass(&p, &c);
  double d = pass_diff(a.pass, b.pass), spread = pass_diff(a.pass, c.pass);
  print_message("method %d contact %d: steps klu %ld band %ld; band vs klu "
                "%.2e (peak force, envelopes); klu vs klu at rtol (1 + "
                "1e-9) %.2e\n",
                (int)method, (int)contact, a.pass->stats.steps,
                b.pass->stats.steps, d, spread);
  assert_true(d < fmax(1e-8, 10.0 * spread));
  assert_true(peak(a.pass) > 1.2 * XD_T1_F0); /* the nose is hit */
  xd_free_run(&a);
  xd_free_run(&b);
  xd_free_run(&c);
}

static void test_passes(void **state) {
  (void)state;
  check_pass(XD_METHOD_IDA, XD_CONTACT_HERTZ);
  check_pass(XD_METHOD_IDA, XD_CONTACT_RIGID);
  check_pass(XD_METHOD_CVODE, XD_CONTACT_HERTZ);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rigid_sprung),
      cmocka_unit_test(test_rigid_unsprung),
      cmocka_unit_test(test_rigid_massless),
      cmocka_unit_test(test_hertz_sprung),
      cmocka_unit_test(test_hertz_unsprung),
      cmocka_unit_test(test_bad_matrices),
      cmocka_unit_test(test_passes),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
