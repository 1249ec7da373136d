/* Validation study 1 (issue #3): a constant force P moving at speed v on a
 * long damped Winkler beam, against the steady-state closed form of
 * validation-anchors.md section 2 (characteristic quartic
 * g^4 + 4 a^2 g^2 - 8 a b g + 4 = 0, implemented in xdval.c).
 *
 * Table 1's EI, m, k; c = b 2 sqrt(k m); alpha = v/v_cr in {0.3, 0.5, 0.8},
 * b in {0.1, 0.3}; both solvers (IDA the reference, newmark-paper).
 *
 * What the public API gives, and what is compared (w normalised by w0):
 *  - DAF: the per-node deflection_max over a window that the steady wave
 *    has reached (start transient decayed to < 1e-3, ends far), tolerance
 *    0.5 %; the window must be flat (spread < 0.1 %) for the check to mean
 *    anything.
 *  - uplift: the per-node deflection_min over the same window against the
 *    closed form's min_s w(s), tolerance 1 % of w0.
 *  - w(0): rail_displacement at the contact over the steady part of the
 *    run, tolerance 1 % of w0.
 *  - the profile ahead of the load: at the end of the pass (load at x_end)
 *    a node at s = beta (x - x_end) > 0 has seen only the part s' >= s of
 *    the wave, so its deflection_max / deflection_min are the running
 *    envelopes max/min_{s' >= s} w(s'), which the closed form gives too;
 *    tolerance 1 % of w0. The profile behind the load is not observable
 *    through xd_pass (see the report).
 * A dx refinement (newmark-paper, every case; IDA, one case) shows the FD
 * dispersion error against (beta dx)^2/4.
 *
 * Usage: validate_moving_force [output-dir [--no-ida]]
 *   (exit 1 when a tolerance is missed; --no-ida: newmark-paper only) */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xdval.h"

#define TOL_DAF 5e-3     /* relative */
#define TOL_FLAT 1e-3    /* spread of deflection_max / w0 in the window */
#define TOL_W 1e-2       /* of w0: uplift, w(0), frontal profile */
#define DX_MAIN 0.02     /* m */
#define WINDOW 4.0       /* m */
#define QUANTUM 0.16     /* positions are multiples of this (all dx divide) */

typedef struct {
  double alpha, b;
  const char *solver;
  double dx;
  /* geometry of the run */
  double L, x_start, x_w0, x_w1, x_end;
  /* results, normalised by w0 */
  double daf_cf, daf, daf_err, flat;
  double wmin_cf, wmin, wmin_err;
  double w0_cf, w0_h_err; /* w(0): closed form; max |z_R/w0 - w(0)| */
  double front_err;       /* max over the frontal nodes */
  double fd_w0_err;       /* (beta dx)^2/4 */
  long steps;
  double wall;
  int ok;
} mf_result;

static double quantise(double x) { return QUANTUM * ceil(x / QUANTUM - 1e-9); }

static void layout(const xdv_moving *mv, double beta, double v, double sigma,
                   mf_result *r) {
  double la = xdv_moving_decay_length(mv, +1, 1e-5) / beta; /* m */
  double lb = xdv_moving_decay_length(mv, -1, 1e-5) / beta;
  double t_tr = log(1e3) / sigma; /* start transient decays by 1e3 */
  r->x_start = quantise(8.0 / beta);
  r->x_w0 = quantise(r->x_start + v * t_tr);
  r->x_w1 = r->x_w0 + WINDOW;
  r->x_end = quantise(r->x_w1 + lb);
  r->L = quantise(r->x_end + la + 8.0 / beta);
}

/* Closed-form running envelopes ahead of the load: M[j], m[j] at
 * s = beta dx j (j = 0..n-1) = max/min over s' >= s of w(s'). */
static void front_envelopes(const xdv_moving *mv, double beta, double dx,
                            size_t n, double *M, double *m) {
  const int sub = 20;
  double run_max = 0.0, run_min = 0.0; /* the node's initial state, ~0 */
  long jfar = (long)(n + 200) * sub;
  for (long j = jfar; j >= 0; --j) {
    double w = xdv_moving_w(mv, beta * dx * (double)j / sub);
    run_max = fmax(run_max, w), run_min = fmin(run_min, w);
    if (j % sub == 0 && (size_t)(j / sub) < n)
      M[j / sub] = run_max, m[j / sub] = run_min;
  }
}

static int run_case(const char *dir, double alpha, double b, int ida,
                    double dx, int write_csv, mf_result *r) {
  memset(r, 0, sizeof *r);
  r->alpha = alpha, r->b = b, r->dx = dx;
  r->solver = ida ? "ida" : "newmark-paper";
  const double EI = XDV_EI, m = XDV_M, k = XDV_K, P = XDV_F0;
  const double beta = xdv_beta(k, EI), vcr = xdv_vcr(k, EI, m);
  const double c = b * 2.0 * sqrt(k * m), v = alpha * vcr;
  const double w0 = P * beta / (2.0 * k), sigma = c / (2.0 * m);
  xdv_moving mv;
  if (xdv_moving_init(alpha, b, &mv) != 0) {
    fprintf(stderr, "closed form failed for alpha %g b %g\n", alpha, b);
    return -1;
  }
  layout(&mv, beta, v, sigma, r);
  xd_params p = xdv_moving_force_params(r->L, dx, EI, m, k, c, P, v,
                                        r->x_start, r->x_end);
  if (ida) xdv_use_ida(&p, 1e-6, 1e-10, 1e-5);
  xdv_run run;
  if (xdv_run_pass(&p, &run) != XD_OK) return -1;
  const xd_pass *ps = run.pass;
  r->steps = ps->n_steps;
  r->wall = run.wall;
  r->fd_w0_err = 0.25 * (beta * dx) * (beta * dx);
  r->daf_cf = mv.w_max, r->wmin_cf = mv.w_min;
  r->w0_cf = xdv_moving_w(&mv, 0.0);
  /* window: DAF, flatness, uplift */
  size_t i0 = xdv_node(r->x_w0, dx), i1 = xdv_node(r->x_w1, dx);
  double sum = 0.0, lo = INFINITY, hi = -INFINITY, smin = 0.0;
  for (size_t i = i0; i <= i1; ++i) {
    double d = ps->deflection_max[i] / w0;
    sum += d, lo = fmin(lo, d), hi = fmax(hi, d);
    smin += ps->deflection_min[i] / w0;
  }
  double nw = (double)(i1 - i0 + 1);
  r->daf = sum / nw;
  r->daf_err = fabs(r->daf - r->daf_cf) / r->daf_cf;
  r->flat = hi - lo;
  r->wmin = smin / nw;
  r->wmin_err = fabs(r->wmin - r->wmin_cf);
  /* w(0) at the contact over the steady part */
  double werr = 0.0;
  for (size_t q = 0; q < ps->n_t; ++q) {
    if (ps->x_contact[q] < r->x_w0) continue;
    werr = fmax(werr, fabs(ps->rail_displacement[q] / w0 - r->w0_cf));
  }
  r->w0_h_err = werr;
  /* frontal profile at the end of the pass */
  size_t ie = xdv_node(r->x_end, dx), N = ps->n_nodes - 1;
  size_t nf = (size_t)floor((r->L - r->x_end - 8.0 / beta) / dx);
  if (ie + nf > N) nf = N - ie;
  double *M = malloc(2 * nf * sizeof *M), *mm = M + nf;
  if (!M) return -1;
  front_envelopes(&mv, beta, dx, nf, M, mm);
  double ferr = 0.0;
  for (size_t j = 0; j < nf; ++j) {
    ferr = fmax(ferr, fabs(ps->deflection_max[ie + j] / w0 - M[j]));
    ferr = fmax(ferr, fabs(ps->deflection_min[ie + j] / w0 - mm[j]));
  }
  r->front_err = ferr;
  size_t bad = xdv_nonfinite(ps->deflection_max, ps->n_nodes) +
               xdv_nonfinite(ps->rail_displacement, ps->n_t);
  r->ok = bad == 0 && r->daf_err <= TOL_DAF && r->flat <= TOL_FLAT &&
          r->wmin_err <= TOL_W && r->w0_h_err <= TOL_W && r->front_err <= TOL_W;
  if (write_csv) {
    char name[128];
    snprintf(name, sizeof name, "nodes_%s_a%.1f_b%.1f.csv", ida ? "ida" : "newmark",
             alpha, b);
    FILE *f = xdv_open(dir, name);
    if (f) {
      fprintf(f, "x,s_end,dmax,dmin,front_max_cf,front_min_cf\n");
      for (size_t i = 0; i <= N; ++i) {
        double s = beta * ((double)i * dx - r->x_end);
        size_t j = i >= ie ? i - ie : 0;
        int fr = i >= ie && j < nf;
        fprintf(f, "%.6f,%.6f,%.8e,%.8e,%s%.8e,%.8e\n", (double)i * dx, s,
                ps->deflection_max[i] / w0, ps->deflection_min[i] / w0, "",
                fr ? M[j] : NAN, fr ? mm[j] : NAN);
      }
      fclose(f);
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    f = fopen(path, "a");
    if (f) {
      fprintf(f, "%s,%.1f,%.1f,%g,%.4f,%.4f,%.4f,%.4f,%.8f,%.8f\n",
              ida ? "ida" : "newmark", alpha, b, dx, r->x_start, r->x_w0,
              r->x_w1, r->x_end, r->daf_cf, r->wmin_cf);
      fclose(f);
    }
  }
  free(M);
  xdv_run_free(&run);
  printf("  %-13s alpha %.1f b %.1f dx %5.3f: L %6.1f m, DAF %.5f (cf %.5f, "
         "err %.2e, flat %.1e), min %.4f (cf %.4f), w(0) err %.1e, front err "
         "%.1e, %ld steps, %.1f s %s\n",
         r->solver, alpha, b, dx, r->L, r->daf, r->daf_cf, r->daf_err, r->flat,
         r->wmin, r->wmin_cf, r->w0_h_err, r->front_err, r->steps, r->wall,
         dx != DX_MAIN ? "(refinement, no tolerance)" : r->ok ? "ok" : "FAIL");
  fflush(stdout);
  return 0;
}

/* Self-checks of the closed form: Hetenyi at alpha = b = 0, the undamped
 * DAF 1/sqrt(1 - alpha^2), real w. */
static int closed_form_checks(FILE *rep) {
  xdv_moving mv;
  double e_het = 0.0, e_daf = 0.0, e_im = 0.0;
  if (xdv_moving_init(0.0, 0.0, &mv) != 0) return 1;
  for (double s = -6.0; s <= 6.0; s += 0.01)
    e_het = fmax(e_het, fabs(xdv_moving_w(&mv, s) -
                             exp(-fabs(s)) * (cos(fabs(s)) + sin(fabs(s)))));
  const double as[3] = {0.3, 0.5, 0.8};
  for (int i = 0; i < 3; ++i) {
    if (xdv_moving_init(as[i], 0.0, &mv) != 0) return 1;
    e_daf = fmax(e_daf, fabs(mv.w_max - 1.0 / sqrt(1.0 - as[i] * as[i])));
    if (xdv_moving_init(as[i], 0.3, &mv) != 0) return 1;
    for (double s = -8.0; s <= 8.0; s += 0.01)
      e_im = fmax(e_im, fabs(xdv_moving_w_imag(&mv, s)));
  }
  int ok = e_het < 1e-12 && e_daf < 1e-10 && e_im < 1e-12;
  fprintf(rep,
          "Closed-form self-checks (xdval.c): alpha = b = 0 against Hetenyi "
          "max error %.1e (tol 1e-12); undamped DAF against 1/sqrt(1 - "
          "alpha^2) at alpha 0.3, 0.5, 0.8: max error %.1e (tol 1e-10); "
          "imaginary part of w at b = 0.3: %.1e (tol 1e-12). %s\n\n",
          e_het, e_daf, e_im, ok ? "**pass**" : "**FAIL**");
  printf("closed-form self-checks: Hetenyi %.1e, undamped DAF %.1e, imag %.1e "
         "%s\n", e_het, e_daf, e_im, ok ? "ok" : "FAIL");
  return !ok;
}

static void write_closed_forms(const char *dir, const double *as,
                               const double *bs) {
  FILE *f = xdv_open(dir, "closed_form.csv");
  if (!f) return;
  fprintf(f, "alpha,b,s,w\n");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) {
      xdv_moving mv;
      if (xdv_moving_init(as[i], bs[j], &mv) != 0) continue;
      for (double s = -10.0; s <= 10.0 + 1e-9; s += 0.02)
        fprintf(f, "%.1f,%.1f,%.4f,%.8e\n", as[i], bs[j], s, xdv_moving_w(&mv, s));
    }
  fclose(f);
}

static void table_header(FILE *rep) {
  fprintf(rep, "| alpha | b | solver | dx (mm) | beam (m) | window (m) | DAF "
               "closed form | DAF solver | rel. err | window spread | min w "
               "closed form | min w solver | err/w0 | w(0) err/w0 | front "
               "err/w0 | steps | wall (s) | |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
               "---|---|---|\n");
}

static void table_row(FILE *rep, const mf_result *r) {
  fprintf(rep, "| %.1f | %.1f | %s | %g | %.1f | %.1f-%.1f | %.5f | %.5f | "
               "%.1e | %.1e | %.5f | %.5f | %.1e | %.1e | %.1e | %ld | %.1f | %s |\n",
          r->alpha, r->b, r->solver, 1e3 * r->dx, r->L, r->x_w0, r->x_w1,
          r->daf_cf, r->daf, r->daf_err, r->flat, r->wmin_cf, r->wmin,
          r->wmin_err, r->w0_h_err, r->front_err, r->steps, r->wall,
          r->ok ? "pass" : "**FAIL**");
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : XD_VALIDATION_DIR;
  const int quick = argc > 2 && strcmp(argv[2], "--no-ida") == 0;
  if (xdv_mkdir_p(dir) != 0) {
    fprintf(stderr, "cannot create %s\n", dir);
    return 2;
  }
  double t0 = xdv_now();
  FILE *rep = xdv_open(dir, "report.md");
  if (!rep) return 2;
  const double as[3] = {0.3, 0.5, 0.8}, bs[2] = {0.1, 0.3};
  const double beta = xdv_beta(XDV_K, XDV_EI);
  fprintf(rep,
          "# Validation: constant force moving on a damped Winkler beam\n\n"
          "Anchor 2 of validation-anchors.md (steady state in s = beta (x - v t), "
          "characteristic quartic g^4 + 4 alpha^2 g^2 - 8 alpha b g + 4 = 0, "
          "roots by Aberth iteration, constants by a 4x4 complex solve; "
          "validation/xdval.c). Table 1's EI = 2.44e7 N m^2, m = 480 kg/m, "
          "k = 1.6e7 N/m^2; c = b 2 sqrt(k m); P = 100 kN, no wheel mass, "
          "no suspension, no geometry error; simply supported ends, static "
          "initial state. beta = %.4f 1/m, v_cr = %.2f m/s, w0 = P beta/(2k) "
          "= %.4f mm.\n\nProduced by `build/validation/validate_moving_force` (ctest -R "
          "validation_moving_force).\n\n",
          beta, xdv_vcr(XDV_K, XDV_EI, XDV_M), 1e3 * XDV_F0 * beta / (2.0 * XDV_K));
  int fail = closed_form_checks(rep);
  FILE *runs = xdv_open(dir, "runs.csv");
  if (runs) {
    fprintf(runs, "solver,alpha,b,dx,x_start,x_w0,x_w1,x_end,daf_cf,wmin_cf\n");
    fclose(runs);
  }
  write_closed_forms(dir, as, bs);
  fprintf(rep,
          "## What is compared and the tolerances\n\n"
          "Lengths from the closed form: the load starts at 8/beta from the "
          "beam start (static state), the window of %.0f m begins after the "
          "start transient has decayed by 1e3 (every mode decays at c/(2m), "
          "the damping being mass-proportional: t = ln(1e3) 2m/c), the load "
          "stops where the wave behind the window has decayed to 1e-5 w0, "
          "and the beam ends where the wave ahead has (plus 8/beta).\n\n"
          "- DAF = mean over the window of deflection_max / w0, against "
          "max_s w(s): tolerance %.1f %%; the spread (max - min) of "
          "deflection_max / w0 over the window must be below %.1e (flat: "
          "steady wave reached).\n"
          "- uplift = mean over the window of deflection_min / w0 against "
          "min_s w(s): tolerance %.0f %% of w0.\n"
          "- w(0): rail_displacement at the contact (x_c in the window and "
          "after) against w(0): tolerance %.0f %% of w0.\n"
          "- profile ahead of the load: at the end of the pass a node at "
          "s = beta (x - x_end) > 0 has seen only s' >= s, so deflection_max "
          "and deflection_min there are the running envelopes max/min over "
          "s' >= s of w(s'), evaluated from the closed form: tolerance %.0f "
          "%% of w0 at every node ahead (plot profile.png). With b = 0.1 this "
          "error, about 1e-3 and the same on every grid, sits far ahead "
          "(s = 7-9): the start transient's dispersive waves, faster than "
          "the load, reached those nodes before they decayed (a precursor "
          "of +/- 1e-3 w0 in their envelopes).\n\n",
          WINDOW, 100 * TOL_DAF, TOL_FLAT, 100 * TOL_W, 100 * TOL_W, 100 * TOL_W);
  /* main grid, both solvers */
  mf_result res[2][6];
  for (int s = quick ? 1 : 0; s < 2; ++s)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 2; ++j) {
        mf_result *r = &res[s][i * 2 + j];
        if (run_case(dir, as[i], bs[j], s == 0, DX_MAIN, 1, r) != 0) {
          r->ok = 0, r->solver = s == 0 ? "ida" : "newmark-paper";
          r->alpha = as[i], r->b = bs[j];
        }
        fail |= !r->ok;
      }
  fprintf(rep, "## Results at dx = %g mm ((beta dx)^2/4 = %.1e)\n\n",
          1e3 * DX_MAIN, 0.25 * pow(beta * DX_MAIN, 2));
  table_header(rep);
  for (int s = quick ? 1 : 0; s < 2; ++s)
    for (int c = 0; c < 6; ++c) table_row(rep, &res[s][c]);
  fprintf(rep,
          "\nIDA: rtol 1e-6, atol 1e-10 m and 1e-5 m/s, BDF order <= 2, "
          "envelopes sampled at every node crossing (dx/v). newmark-paper: "
          "dt = dx/v, load on the nearest node.\n\n"
          "![deflection envelopes](envelopes.png)\n\n"
          "![profile ahead of the load](profile.png)\n\n");
  /* dx refinement */
  const double dxs[4] = {0.16, 0.08, 0.04, 0.02};
  FILE *rc = xdv_open(dir, "refinement.csv");
  if (rc) fprintf(rc, "solver,alpha,b,dx,daf_err_signed,wmin_err,fd_w0\n");
  fprintf(rep, "## dx refinement\n\nSigned DAF error (solver - closed form)"
               "/closed form; the FD dispersion estimate (beta dx)^2/4 of the "
               "static w0 for scale. The 0.5 %% tolerance applies at dx = %g "
               "mm only.\n\n| solver | alpha | b | dx (mm) | (beta dx)^2/4 | "
               "DAF err | min w err/w0 | wall (s) |\n|---|---|---|---|---|---|"
               "---|---|\n", 1e3 * DX_MAIN);
  for (int s = quick ? 1 : 0; s < 2; ++s)
    for (int c = 0; c < 6; ++c) {
      if (s == 0 && c != 5) continue; /* IDA: alpha 0.8, b 0.3 only */
      for (int d = 0; d < 4; ++d) {
        mf_result r;
        if (dxs[d] == DX_MAIN) r = res[s][c];
        else if (run_case(dir, as[c / 2], bs[c % 2], s == 0, dxs[d], 0, &r) != 0)
          continue;
        double sgn = (r.daf - r.daf_cf) / r.daf_cf;
        fprintf(rep, "| %s | %.1f | %.1f | %g | %.1e | %+.2e | %.1e | %.1f |\n",
                r.solver, r.alpha, r.b, 1e3 * dxs[d], 0.25 * pow(beta * dxs[d], 2),
                sgn, r.wmin_err, r.wall);
        if (rc) fprintf(rc, "%s,%.1f,%.1f,%g,%.6e,%.6e,%.6e\n", r.solver, r.alpha,
                        r.b, dxs[d], sgn, r.wmin_err, 0.25 * pow(beta * dxs[d], 2));
      }
    }
  if (rc) fclose(rc);
  fprintf(rep,
          "\n![refinement](refinement.png)\n\n"
          "## What the public API does not expose\n\n"
          "xd_pass records the contact time series and per-node envelopes, "
          "not the nodal field at an instant nor a fixed node's history. The "
          "steady profile behind the load (s < 0: the peak, which lags the "
          "load when b > 0, and the uplift behind) is therefore seen only "
          "through its extrema (DAF and uplift above); ahead of the load the "
          "running envelopes at the end of the pass recover w(s) from s = 0 "
          "to its first zero and from the first trough on. Proposed API: "
          "`xd_params.output.probe_x` (a list of positions; xd_pass gains "
          "`probe_displacement[n_t][n_probe]` sampled with the time series) "
          "and/or `xd_pass_set_observer(xd_pass *, void (*fn)(void *ctx, "
          "double t, const double *z, const double *zd, size_t n_nodes), "
          "void *ctx)` called at every output time, so that a study can take "
          "snapshots of the field without touching the solvers.\n\n");
  double wall = xdv_now() - t0;
  fprintf(rep, "Total wall time %.0f s. Result: %s\n", wall,
          fail ? "**FAIL**" : "**all checks pass**");
  fclose(rep);
  xdv_plot(XD_SOURCE_DIR, "moving_force", dir);
  printf("moving_force: %s (%.0f s), report %s/report.md\n",
         fail ? "FAIL" : "pass", wall, dir);
  return fail ? 1 : 0;
}
