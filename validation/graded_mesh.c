/* Validation study: the graded mesh (issue #22; model-notes M1-M6) against
 * independent truths.
 *
 * A. Static, Hetenyi (anchor 1): a point load between nodes of a graded
 *    150 m track (dx 10 mm, dx_max 100 mm, fine zone 60-90 m, grading 1.05)
 *    through the B-spline contact weights; the nodal deflection in the fine
 *    zone within 1e-3 of w0 of the closed form, everywhere in it.
 * B. Order: the same load in the grading ramp (58.5 m) on three meshes of
 *    the mapped refinement x = X(xi) (dx, dx_max and grading - 1 halved
 *    together); the largest nodal error against Hetenyi, observed order
 *    >= 1.9 between the finer pairs.
 * C. A slow moving force (alpha = 0.01, IDA) across the graded track from
 *    the coarse zone through the fine one: deflection_max in the fine zone
 *    within 1e-3 of w0.
 * D. The damped moving force (anchor 2, alpha 0.5, b 0.1; IDA rtol 1e-8)
 *    on graded meshes: the DAF over a window of the fine zone against the
 *    same run on a uniform 150 m grid within 5e-5, against the closed form
 *    within 5e-3 (the anchor's tolerance, validation/moving_force.c), and
 *    observed order >= 1.9 of the DAF in the finest spacing (mapped
 *    refinement, Richardson differences of three meshes).
 * E. Reflection: a bending wave packet (wavelength 2 m, Gaussian envelope)
 *    runs from the fine zone into the grading; the same on a uniform grid.
 *    Their difference in the fine zone once the packet has left it is what
 *    the grading sent back; its energy (kinetic + bed + bending, with the
 *    rows' weights, M3) against the packet's, at most 1 %. Integrated by
 *    the average-acceleration Newmark rule (energy-conserving) with
 *    LAPACK's banded Cholesky, here in the study, not in the library.
 *
 * F. The crossing pass (IDA, Hertz): the graded 150 m track against the
 *    uniform 40 m one, peak contact force within 0.2 %, support-load
 *    envelope near the nose within 1e-3 of its maximum.
 * G. (--lifecycle, label slow) the same two tracks to 2e6 cycles: nose
 *    settlement within 1 %.
 *
 * Usage: validate_graded_mesh [output-dir [--lifecycle]]   (exit 1 when a
 * tolerance is missed) */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xdval.h"

#define TOL_STATIC 1e-3 /* of w0 */
#define MIN_ORDER 1.9
#define TOL_DAF_UNIFORM 5e-5
#define TOL_DAF_CF 5e-3
#define TOL_REFLECT 1e-2 /* of the packet's energy */

void dpbsv_(const char *uplo, const int *n, const int *kd, const int *nrhs,
            double *ab, const int *ldab, double *b, const int *ldb, int *info);
void dpbtrf_(const char *uplo, const int *n, const int *kd, double *ab,
             const int *ldab, int *info);
void dpbtrs_(const char *uplo, const int *n, const int *kd, const int *nrhs,
             const double *ab, const int *ldab, double *b, const int *ldb,
             int *info);

static xd_track_params graded_track(double L, double dx, double dx_max,
                                    double f0, double f1, double grading) {
  xd_track_params t = {.length = L, .dx = dx, .bending_stiffness = XDV_EI,
                       .mass_per_length = XDV_M, .bed_stiffness = XDV_K,
                       .bed_viscosity = XDV_ETA,
                       .boundary = XD_BOUNDARY_SIMPLY_SUPPORTED,
                       .dx_max = dx_max, .fine_start = f0, .fine_end = f1,
                       .grading = grading};
  return t;
}

/* Static load P at x_c through the contact weights; the largest nodal
 * |z - w| / w0 over [a, b]. Returns -1 on failure. */
static double static_error(const xd_track_params *t, double x_c, double a,
                           double b, size_t *cells) {
  xd_beam *beam = NULL;
  xd_error err;
  xd_error_clear(&err);
  if (xd_beam_create_from_params(t, &beam, &err) != XD_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return -1.0;
  }
  const size_t nn = xd_beam_num_nodes(beam);
  const double P = XDV_F0, w0 = P * xdv_beta(XDV_K, XDV_EI) / (2.0 * XDV_K);
  double *z = malloc(nn * sizeof *z), e = -1.0;
  size_t nodes[4];
  double w[4];
  size_t nl = xd_contact_load_nodes(beam, x_c, nodes, w);
  if (z && xd_beam_static(beam, nl, nodes, w, P, z, &err) == XD_OK) {
    e = 0.0;
    for (size_t p = 0; p < nn; ++p) {
      double x = xd_beam_x(beam, p);
      if (x < a || x > b) continue;
      e = fmax(e, fabs(z[p] - xdv_hetenyi_w(P, XDV_K, XDV_EI, x - x_c)) / w0);
    }
  }
  *cells = nn - 1;
  free(z);
  xd_beam_destroy(&beam);
  return e;
}

/* The moving force of D on a mesh: DAF = mean of deflection_max / w0 over
 * the window [x0, x1]. */
static int daf_run(double dx, double dx_max, double grading, double *daf,
                   size_t *cells, double *wall) {
  const double b = 0.1, alpha = 0.5;
  const double c = b * 2.0 * sqrt(XDV_K * XDV_M);
  const double v = alpha * xdv_vcr(XDV_K, XDV_EI, XDV_M);
  xd_params p = xdv_moving_force_params(150.0, dx, XDV_EI, XDV_M, XDV_K, c,
                                        XDV_F0, v, 50.0, 100.0);
  p.track.dx_max = dx_max;
  p.track.fine_start = 60.0, p.track.fine_end = 90.0;
  p.track.grading = grading;
  p.geometry.nose_position = 75.0;
  xdv_use_ida(&p, 1e-8, 1e-12, 1e-7);
  xdv_run r;
  if (xdv_run_pass(&p, &r) != XD_OK) return -1;
  const double w0 = XDV_F0 * xdv_beta(XDV_K, XDV_EI) / (2.0 * XDV_K);
  double s = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < r.pass->n_nodes; ++i) {
    double x = xd_beam_x(r.beam, i);
    if (x < 72.0 || x > 78.0) continue;
    s += r.pass->deflection_max[i] / w0;
    ++n;
  }
  *daf = n ? s / (double)n : NAN;
  *cells = r.pass->n_nodes - 1;
  *wall = r.wall;
  xdv_run_free(&r);
  return n ? 0 : -1;
}

/* ---- E: a wave packet through the grading -------------------------------- */

typedef struct {
  size_t n;          /* unknowns (interior nodes) */
  double *ab;        /* band of M + dt^2/4 K, factorised (ldab 3) */
  double *K0, *K1, *K2, *M; /* K's diagonals, the rows' masses r m */
  const double *x;
} wave_sys;

static void kmul(const wave_sys *s, const double *z, double *out) {
  for (size_t i = 0; i < s->n; ++i) {
    double v = s->K0[i] * z[i];
    if (i >= 1) v += s->K1[i - 1] * z[i - 1];
    if (i >= 2) v += s->K2[i - 2] * z[i - 2];
    if (i + 1 < s->n) v += s->K1[i] * z[i + 1];
    if (i + 2 < s->n) v += s->K2[i] * z[i + 2];
    out[i] = v;
  }
}

/* The packet moving right, A exp(-(x-xc)^2/(2 s^2)) cos(k x), on a beam
 * without damping; z and u at time T (interior nodes). */
static int wave_run(const xd_beam *beam, double T, double **zo, double **uo,
                    wave_sys *s) {
  xd_error err;
  xd_error_clear(&err);
  const size_t n = xd_beam_num_nodes(beam) - 2;
  s->n = n;
  s->x = xd_beam_nodes(beam) + 1;
  double *buf = calloc(12 * n, sizeof *buf);
  if (!buf) return -1;
  s->K0 = buf, s->K1 = buf + n, s->K2 = buf + 2 * n, s->M = buf + 3 * n;
  s->ab = buf + 4 * n;
  double *z = buf + 7 * n, *u = buf + 8 * n, *a = buf + 9 * n,
         *rhs = buf + 10 * n, *tmp = buf + 11 * n;
  if (xd_beam_stiffness_diagonals(beam, s->K0, s->K1, s->K2, &err) != XD_OK)
    return -1;
  const double *r = xd_beam_row_weights(beam);
  const double k = 2.0 * M_PI / 2.0, sig = 2.0, xc = 15.0;
  const double om = sqrt((XDV_EI * pow(k, 4) + XDV_K) / XDV_M);
  const double dt = 0.02 / om;
  for (size_t i = 0; i < n; ++i) {
    s->M[i] = r[i + 1] * XDV_M;
    double xi = s->x[i], env = exp(-0.5 * pow((xi - xc) / sig, 2));
    z[i] = 1e-3 * env * cos(k * xi);
    u[i] = 1e-3 * om * env * sin(k * xi);
  }
  /* a0 = -M^-1 K z0 */
  kmul(s, z, a);
  for (size_t i = 0; i < n; ++i) a[i] = -a[i] / s->M[i];
  const double c = 0.25 * dt * dt;
  for (size_t i = 0; i < n; ++i) { /* upper band, LAPACK layout ldab = 3 */
    s->ab[3 * i + 2] = s->M[i] + c * s->K0[i];
    if (i >= 1) s->ab[3 * i + 1] = c * s->K1[i - 1];
    if (i >= 2) s->ab[3 * i + 0] = c * s->K2[i - 2];
  }
  int N = (int)n, kd = 2, ldab = 3, one = 1, info = 0;
  dpbtrf_("U", &N, &kd, s->ab, &ldab, &info);
  if (info != 0) return -1;
  const long steps = (long)ceil(T / dt);
  const double h = T / (double)steps;
  if (fabs(h - dt) > 1e-12) { /* refactorise at the exact step */
    const double c2 = 0.25 * h * h;
    memset(s->ab, 0, 3 * n * sizeof *s->ab);
    for (size_t i = 0; i < n; ++i) {
      s->ab[3 * i + 2] = s->M[i] + c2 * s->K0[i];
      if (i >= 1) s->ab[3 * i + 1] = c2 * s->K1[i - 1];
      if (i >= 2) s->ab[3 * i + 0] = c2 * s->K2[i - 2];
    }
    dpbtrf_("U", &N, &kd, s->ab, &ldab, &info);
    if (info != 0) return -1;
  }
  for (long st = 0; st < steps; ++st) {
    for (size_t i = 0; i < n; ++i)
      tmp[i] = z[i] + h * u[i] + 0.25 * h * h * a[i];
    kmul(s, tmp, rhs);
    for (size_t i = 0; i < n; ++i) rhs[i] = -rhs[i];
    dpbtrs_("U", &N, &kd, &one, s->ab, &ldab, rhs, &N, &info);
    if (info != 0) return -1;
    for (size_t i = 0; i < n; ++i) {
      u[i] += 0.5 * h * (a[i] + rhs[i]);
      z[i] = tmp[i] + 0.25 * h * h * rhs[i];
      a[i] = rhs[i];
    }
  }
  *zo = z, *uo = u;
  return 0;
}

/* Energy of (z, u) at the nodes with x <= x_hi: sum of the nodal shares
 * M u^2 / 2 + z (K z) / 2 of the whole field (in the rows' scaling, energy
 * per dx); over all nodes it is the field's energy. */
static double wave_energy(const wave_sys *s, const double *z, const double *u,
                          double x_hi) {
  double *Kz = calloc(s->n, sizeof *Kz), E = 0.0;
  if (!Kz) return NAN;
  kmul(s, z, Kz);
  for (size_t i = 0; i < s->n; ++i)
    if (s->x[i] <= x_hi) E += 0.5 * s->M[i] * u[i] * u[i] + 0.5 * z[i] * Kz[i];
  free(Kz);
  return E;
}

/* ---- F, G: the crossing, graded 150 m against uniform 40 m ------------- */

typedef struct {
  size_t n;
  double *x, *q, *s; /* nodes relative to the nose, support-load envelope,
                        settlement of the last snapshot */
  double peak, wall;
  long passes;
} cross_run;

static int on_snap(void *ctx, const xd_longterm_snapshot *sn, xd_error *err) {
  (void)err;
  cross_run *r = ctx;
  memcpy(r->s, sn->settlement, r->n * sizeof *r->s);
  r->passes = sn->passes;
  return XD_OK;
}

/* The default case with IDA and Hertz contact and the given overrides; a
 * pass, or the lifecycle to 2e6 cycles. */
static int cross_case(const char *const *sets, size_t n_sets, double nose,
                      int lifecycle, cross_run *r) {
  xd_error err;
  xd_error_clear(&err);
  xd_case *c = NULL;
  xd_params p;
  xd_beam *b = NULL;
  xd_geometry *g = NULL;
  xd_pass *ps = NULL;
  const double t0 = xdv_now();
  int rc = xd_case_load_file(XD_SOURCE_DIR "/cases/paper-consistent.ini", &c,
                              &err);
  const char *ida[] = {"solver.method=ida", "solver.contact=hertz",
                       lifecycle ? "longterm.cycles=2e6" : "longterm.cycles=0"};
  for (size_t i = 0; rc == XD_OK && i < 3; ++i) rc = xd_case_set(c, ida[i], &err);
  for (size_t i = 0; rc == XD_OK && i < n_sets; ++i)
    rc = xd_case_set(c, sets[i], &err);
  if (rc == XD_OK) rc = xd_case_resolve(c, &p, NULL, &err);
  if (rc == XD_OK) rc = xd_beam_create_from_params(&p.track, &b, &err);
  if (rc == XD_OK) rc = xd_geometry_create(&p.geometry, "validation", &g, &err);
  if (rc == XD_OK) rc = xd_pass_create(xd_beam_num_nodes(b), &ps, &err);
  if (rc == XD_OK) {
    r->n = xd_beam_num_nodes(b);
    r->x = calloc(3 * r->n, sizeof *r->x);
    if (!r->x) rc = XD_ERR_NOMEM;
  }
  if (rc == XD_OK) {
    r->q = r->x + r->n, r->s = r->q + r->n;
    for (size_t i = 0; i < r->n; ++i) r->x[i] = xd_beam_x(b, i) - nose;
    xd_geometry_set_cycles(g, p.geometry.wear_cycles);
    xd_longterm_sink sink = {on_snap, NULL, r, NULL, NULL, NULL};
    rc = lifecycle ? xd_longterm_run(&p, b, g, ps, NULL, &sink, NULL, &err)
                   : xd_pass_run(&p, b, g, ps, &err);
  }
  if (rc == XD_OK && !lifecycle) {
    memcpy(r->q, ps->support_load_max, r->n * sizeof *r->q);
    r->peak = 0.0;
    for (size_t k = 0; k < ps->n_t; ++k) r->peak = fmax(r->peak, ps->contact_force[k]);
  }
  if (rc != XD_OK) fprintf(stderr, "crossing run: %s\n", err.msg);
  r->wall = xdv_now() - t0;
  xd_pass_destroy(&ps);
  xd_geometry_destroy(&g);
  xd_beam_destroy(&b);
  xd_case_destroy(&c);
  return rc;
}

/* max over a's nodes in [lo, hi] of |a - b(x)| (b linearly interpolated),
 * and max |a| there. */
static double window_diff(const cross_run *a, const double *va,
                          const cross_run *b, const double *vb, double lo,
                          double hi, double *amax) {
  double d = 0.0;
  size_t j = 0;
  *amax = 0.0;
  for (size_t i = 0; i < a->n; ++i) {
    double x = a->x[i];
    if (x < lo || x > hi) continue;
    while (j + 2 < b->n && b->x[j + 1] < x) ++j;
    double w = (x - b->x[j]) / (b->x[j + 1] - b->x[j]);
    d = fmax(d, fabs(va[i] - ((1.0 - w) * vb[j] + w * vb[j + 1])));
    *amax = fmax(*amax, fabs(va[i]));
  }
  return d;
}

static const char *const graded150[] = {
    "track.length=150 m", "geometry.nose_position=75 m",
    "vehicle.x_start=10 m", "vehicle.x_end=140 m", "track.dx_max=100 mm",
    "track.fine_zone=60 m, 90 m"};

/* F (a pass) or G (a lifecycle): returns 0 when it meets its tolerance. */
static int crossing_part(FILE *rep, int lifecycle) {
  cross_run u = {0}, g = {0};
  if (cross_case(NULL, 0, 17.0, lifecycle, &u) != XD_OK ||
      cross_case(graded150, 6, 75.0, lifecycle, &g) != XD_OK)
    return -1;
  int ok;
  if (!lifecycle) {
    double qmax, dq = window_diff(&u, u.q, &g, g.q, -11.0, 17.0, &qmax);
    double dF = fabs(g.peak - u.peak) / u.peak;
    ok = dF <= 2e-3 && dq <= 1e-3 * qmax;
    fprintf(rep,
            "## F. The crossing pass: graded 150 m against uniform 40 m\n\n"
            "The default case with IDA and Hertz contact: the 40 m track at dx "
            "10 mm (nose 17 m, wheel 5-35 m, %zu cells) and the 150 m track "
            "graded to 100 mm outside a fine zone 15 m either side of the "
            "nose (nose 75 m, wheel 10-140 m, %zu cells). Peak contact force "
            "%.3f kN against %.3f kN: %.2e (tolerance 2e-3). Support-load "
            "envelope from 11 m before to 17 m after the nose: largest "
            "difference %.2e of its maximum (tolerance 1e-3). %.1f s and "
            "%.1f s: %s\n\n",
            u.n - 1, g.n - 1, 1e-3 * g.peak, 1e-3 * u.peak, dF, dq / qmax,
            u.wall, g.wall, ok ? "**pass**" : "**FAIL**");
    printf("F: crossing pass, peak force %.2e, envelope %.2e %s\n", dF,
           dq / qmax, ok ? "ok" : "FAIL");
  } else {
    size_t iu = 0, ig = 0;
    for (size_t i = 0; i < u.n; ++i) if (fabs(u.x[i]) < fabs(u.x[iu])) iu = i;
    for (size_t i = 0; i < g.n; ++i) if (fabs(g.x[i]) < fabs(g.x[ig])) ig = i;
    double ds = fabs(g.s[ig] - u.s[iu]) / u.s[iu];
    ok = ds <= 1e-2;
    fprintf(rep,
            "## G. The lifecycle to 2e6 cycles: graded 150 m against uniform "
            "40 m\n\nThe two tracks of F, `longterm.cycles = 2e6`. Nose "
            "settlement %.4f mm (graded, %ld passes) against %.4f mm "
            "(uniform, %ld passes): %.2e (tolerance 1e-2). %.0f s and %.0f s: "
            "%s\n\n",
            1e3 * g.s[ig], g.passes, 1e3 * u.s[iu], u.passes, ds, u.wall,
            g.wall, ok ? "**pass**" : "**FAIL**");
    printf("G: lifecycle, nose settlement %.2e %s\n", ds, ok ? "ok" : "FAIL");
  }
  free(u.x);
  free(g.x);
  return ok ? 0 : 1;
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : XD_VALIDATION_DIR;
  const int lifecycle = argc > 2 && strcmp(argv[2], "--lifecycle") == 0;
  if (xdv_mkdir_p(dir) != 0) return 2;
  if (lifecycle) { /* G alone (label slow): its own report */
    FILE *rep = xdv_open(dir, "report_lifecycle.md");
    if (!rep) return 2;
    fprintf(rep, "# Validation: the graded mesh over a lifecycle\n\n"
                 "Produced by `build/validation/validate_graded_mesh DIR "
                 "--lifecycle` (ctest -R validation_graded_lifecycle).\n\n");
    int r = crossing_part(rep, 1);
    fclose(rep);
    return r < 0 ? 2 : r;
  }
  FILE *rep = xdv_open(dir, "report.md");
  if (!rep) return 2;
  int fail = 0;
  const double t0 = xdv_now();
  fprintf(rep,
          "# Validation: the graded mesh\n\nIssue #22, model-notes M1-M6. "
          "Table 1's track (EI = 2.44e7 N m^2, k = 1.6e7 N/m^2, m = 480 "
          "kg/m), P = 100 kN, a simply supported 150 m track, fine zone "
          "60-90 m. Produced by `build/validation/validate_graded_mesh` "
          "(ctest -R validation_graded_mesh).\n\n");
  /* A */
  xd_track_params t = graded_track(150.0, 0.01, 0.1, 60.0, 90.0, 1.05);
  size_t cells = 0;
  double eA = static_error(&t, 75.0037, 60.0, 90.0, &cells);
  double eA_all = static_error(&t, 75.0037, 0.0, 150.0, &cells);
  int okA = eA >= 0.0 && eA <= TOL_STATIC;
  fail |= !okA;
  fprintf(rep,
          "## A. Static point load in the fine zone (Hetenyi)\n\n"
          "dx 10 mm, dx_max 100 mm, grading 1.05: %zu cells (a uniform grid "
          "would have 15000). Load at 75.0037 m between nodes. Largest "
          "|z - w| / w0: %.3e in the fine zone (tolerance %.0e), %.3e over "
          "the whole track: %s\n\n",
          cells, eA, TOL_STATIC, eA_all, okA ? "**pass**" : "**FAIL**");
  printf("A: static error in the fine zone %.3e (all %.3e) %s\n", eA, eA_all,
         okA ? "ok" : "FAIL");
  /* B */
  fprintf(rep,
          "## B. Order of the static solution with the load in the ramp\n\n"
          "Load at 58.5 m, 1.5 m outside the fine zone where the spacing "
          "grows; mapped refinement (dx, dx_max, grading - 1 scaled "
          "together). Error: largest nodal |z - w| / w0 over the track.\n\n"
          "| dx (mm) | dx_max (mm) | grading | cells | error | order |\n"
          "|---|---|---|---|---|---|\n");
  const double sB[3] = {4.0, 2.0, 1.0};
  double eB[3], pB = 0.0;
  for (int g = 0; g < 3; ++g) {
    xd_track_params tg = graded_track(150.0, 0.01 * sB[g], 0.1 * sB[g], 60.0,
                                      90.0, 1.0 + 0.05 * sB[g]);
    eB[g] = static_error(&tg, 58.5, 0.0, 150.0, &cells);
    if (eB[g] < 0.0) return 2;
    char o[32] = "-";
    if (g > 0) {
      double p = log(eB[g - 1] / eB[g]) / log(2.0);
      snprintf(o, sizeof o, "%.3f", p);
      pB = g == 1 ? p : fmin(pB, p);
    }
    fprintf(rep, "| %g | %g | %g | %zu | %.3e | %s |\n", 10 * sB[g],
            100 * sB[g], 1.0 + 0.05 * sB[g], cells, eB[g], o);
  }
  int okB = pB >= MIN_ORDER;
  fail |= !okB;
  fprintf(rep, "\nSmallest observed order %.3f (at least %.1f): %s\n\n", pB,
          MIN_ORDER, okB ? "**pass**" : "**FAIL**");
  printf("B: static order %.3f %s\n", pB, okB ? "ok" : "FAIL");
  /* C */
  {
    const double alpha = 0.01, v = alpha * xdv_vcr(XDV_K, XDV_EI, XDV_M);
    xd_params p = xdv_moving_force_params(150.0, 0.01, XDV_EI, XDV_M, XDV_K,
                                          XDV_ETA, XDV_F0, v, 56.0, 94.0);
    p.track.dx_max = 0.1, p.track.grading = 1.05;
    p.track.fine_start = 60.0, p.track.fine_end = 90.0;
    p.geometry.nose_position = 75.0;
    xdv_use_ida(&p, 1e-6, 1e-9, 1e-4);
    xdv_run r;
    if (xdv_run_pass(&p, &r) != XD_OK) return 2;
    const double w0 = XDV_F0 * xdv_beta(XDV_K, XDV_EI) / (2.0 * XDV_K);
    double e = 0.0;
    for (size_t i = 0; i < r.pass->n_nodes; ++i) {
      double x = xd_beam_x(r.beam, i);
      if (x >= 60.0 && x <= 90.0)
        e = fmax(e, fabs(r.pass->deflection_max[i] / w0 - 1.0));
    }
    int okC = e <= TOL_STATIC &&
              xdv_nonfinite(r.pass->deflection_max, r.pass->n_nodes) == 0;
    fail |= !okC;
    fprintf(rep,
            "## C. A slow moving force across the graded track (IDA)\n\n"
            "alpha = %.2f (v = %.3f m/s), Table 1's damping, m_U = 0, "
            "constant load from 56 m (in the coarse zone's ramp) to 94 m; "
            "rtol 1e-6. Largest |deflection_max / w0 - 1| in the fine zone: "
            "%.3e (tolerance %.0e), %ld steps, %.1f s: %s\n\n",
            alpha, v, e, TOL_STATIC, r.pass->n_steps, r.wall,
            okC ? "**pass**" : "**FAIL**");
    printf("C: slow force, fine zone error %.3e %s\n", e, okC ? "ok" : "FAIL");
    xdv_run_free(&r);
  }
  /* D */
  {
    xdv_moving mv;
    if (xdv_moving_init(0.5, 0.1, &mv) != 0) return 2;
    double du, dg[3], wall;
    size_t cu, cg[3];
    if (daf_run(0.02, 0.02, 1.05, &du, &cu, &wall) != 0) return 2;
    const double sD[3] = {4.0, 2.0, 1.0};
    fprintf(rep,
            "## D. The damped moving force (anchor 2) on graded meshes\n\n"
            "alpha = 0.5, b = 0.1, the force from 50 m to 100 m, IDA rtol "
            "1e-8; DAF = mean deflection_max / w0 over 72-78 m. Closed form "
            "%.6f. Uniform 150 m grid at dx 20 mm (%zu cells): %.8f.\n\n"
            "| dx (mm) | dx_max (mm) | grading | cells | DAF | DAF - uniform "
            "(rel) | DAF - closed form (rel) |\n|---|---|---|---|---|---|---|\n",
            mv.w_max, cu, du);
    for (int g = 0; g < 3; ++g) {
      if (daf_run(0.02 * sD[g], 0.2 * sD[g], 1.0 + 0.05 * sD[g], &dg[g],
                  &cg[g], &wall) != 0)
        return 2;
      char ru[32] = "-";
      if (g == 2) snprintf(ru, sizeof ru, "%+.2e", (dg[g] - du) / du);
      fprintf(rep, "| %g | %g | %g | %zu | %.8f | %s | %+.2e |\n", 20 * sD[g],
              200 * sD[g], 1.0 + 0.05 * sD[g], cg[g], dg[g], ru,
              (dg[g] - mv.w_max) / mv.w_max);
    }
    double rel_u = fabs(dg[2] - du) / du, rel_cf = fabs(dg[2] - mv.w_max) / mv.w_max;
    double d01 = dg[0] - dg[1], d12 = dg[1] - dg[2];
    /* an order means something only where the differences shrink with one
     * sign (the asymptotic range) */
    double pD = d01 * d12 > 0.0 ? log(d01 / d12) / log(2.0) : NAN;
    int okD = rel_u <= TOL_DAF_UNIFORM && rel_cf <= TOL_DAF_CF && pD >= MIN_ORDER;
    fail |= !okD;
    fprintf(rep,
            "\nAt dx 20 mm the graded DAF differs from the uniform grid's by "
            "%.2e (tolerance %.0e) and from the closed form by %.2e "
            "(tolerance %.0e); observed order of the DAF in the finest "
            "spacing (Richardson, three meshes) %.3f (at least %.1f): %s\n\n",
            rel_u, TOL_DAF_UNIFORM, rel_cf, TOL_DAF_CF, pD, MIN_ORDER,
            okD ? "**pass**" : "**FAIL**");
    printf("D: DAF vs uniform %.2e, vs closed form %.2e, order %.3f %s\n",
           rel_u, rel_cf, pD, okD ? "ok" : "FAIL");
  }
  /* E */
  {
    xd_track_params tg = graded_track(120.0, 0.01, 0.1, 0.0, 30.0, 1.05);
    xd_track_params tu = graded_track(120.0, 0.01, 0.01, 0.0, 120.0, 1.05);
    tg.bed_viscosity = tu.bed_viscosity = 0.0;
    xd_beam *bg = NULL, *bu = NULL;
    xd_error err;
    xd_error_clear(&err);
    if (xd_beam_create_from_params(&tg, &bg, &err) != XD_OK ||
        xd_beam_create_from_params(&tu, &bu, &err) != XD_OK) {
      fprintf(stderr, "%s\n", err.msg);
      return 2;
    }
    const double k = M_PI, om = sqrt((XDV_EI * pow(k, 4) + XDV_K) / XDV_M);
    const double cg_speed = 2.0 * XDV_EI * pow(k, 3) / (XDV_M * om);
    const double T = 35.0 / cg_speed; /* the packet's centre 35 m on */
    wave_sys sg, su;
    double *zg, *ug, *zu, *uu;
    if (wave_run(bg, T, &zg, &ug, &sg) != 0 || wave_run(bu, T, &zu, &uu, &su) != 0)
      return 2;
    /* the fine zone's nodes are the uniform grid's: the same indices */
    size_t nf = 0;
    while (nf < sg.n && sg.x[nf] < 30.0 - 1e-9) ++nf;
    double *dz = calloc(2 * su.n, sizeof *dz);
    if (!dz) return 2;
    double *du = dz + su.n;
    for (size_t i = 0; i < nf; ++i) {
      dz[i] = zg[i] - zu[i];
      du[i] = ug[i] - uu[i];
    }
    /* the packet's energy (conserved, no damping): the uniform run's */
    double E_pack = wave_energy(&su, zu, uu, 1e9);
    double E_ref = wave_energy(&su, dz, du, 28.0);
    double E_left = wave_energy(&su, zu, uu, 28.0);
    double ratio = E_ref / E_pack;
    int okE = ratio <= TOL_REFLECT && isfinite(ratio);
    fail |= !okE;
    fprintf(rep,
            "## E. Reflection where the mesh grades\n\n"
            "A packet of wavelength 2 m (omega = %.1f rad/s, group speed "
            "%.0f m/s), Gaussian envelope of 2 m at 15 m, moving right on a "
            "120 m track graded from 30 m on (dx 10 mm to 100 mm, grading "
            "1.05; %zu cells) and on a uniform 10 mm grid; no damping, "
            "average-acceleration Newmark at omega dt = 0.02, to t = %.4f s "
            "(its centre at about 50 m). Energy in the fine zone (x <= 28 m) "
            "at t: of the graded run's difference from the uniform run "
            "%.3e of the packet's energy (tolerance %.0e), of the uniform "
            "run itself (the packet's slow tail) %.3e: %s\n\n",
            om, cg_speed, xd_beam_num_nodes(bg) - 1, T, ratio, TOL_REFLECT,
            E_left / E_pack, okE ? "**pass**" : "**FAIL**");
    printf("E: reflected energy %.3e of the packet (tail %.3e) %s\n", ratio,
           E_left / E_pack, okE ? "ok" : "FAIL");
    free(dz);
    free(sg.K0);
    free(su.K0);
    xd_beam_destroy(&bg);
    xd_beam_destroy(&bu);
  }
  {
    int r = crossing_part(rep, 0);
    if (r < 0) return 2;
    fail |= r;
  }
  fprintf(rep, "Total wall time %.0f s. Result: %s\n", xdv_now() - t0,
          fail ? "**FAIL**" : "**pass**");
  fclose(rep);
  return fail ? 1 : 0;
}
