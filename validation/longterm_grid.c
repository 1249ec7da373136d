/* Validation study: grid independence of the long-term loop (model-notes
 * K7) and why the curvature must be smoothed.
 *
 * 1. The paper-consistent case (cases/paper-consistent.ini: 30 m beam, nose
 *    at 10 m, wheel 5..25 m) in the long-term loop (cycle_jump adaptive) to
 *    CYCLES cycles at dx = 20, 10, 5 mm with the default curvature_length
 *    (4 m), with two pass solvers:
 *      "nms"  newmark-paper with geometry.nose_smoothing_length = 0.2 m:
 *             a pass that converges in dx (order ~2, measured with
 *             `crossdyn converge`, see the report); the checked configuration;
 *      "nm"   newmark-paper with the paper's sharp kink: its peak contact
 *             force diverges with dx and its support load converges at order
 *             ~0.5 (docs/convergence.md (a)); reported, not checked.
 *    On the common nodes (every 20 mm) inside the evaluated window: the
 *    largest differences of settlement, curvature and stiffness between
 *    successive grids, and the observed order, at each snapshot cycle.
 * 2. The raw curvature: the second difference of the settlement the sink
 *    receives, its grid-scale ripple against dx, and the stiffness eq. (49)
 *    (K4, K5; evaluated here, independently of the library) would give
 *    from it: the fraction of window nodes voided, against the smoothed
 *    curvature's.
 * 3. (coupled consequence) curvature_length = 2 dx, the smallest the
 *    library accepts, at dx = 20 and 10 mm with the "nms" pass, as the
 *    nearest stand-in for the raw curvature inside the coupled loop; each
 *    run is stopped after ELL2DX_BUDGET s of wall time (the loop's stop
 *    flag) and reported at its last snapshot.
 *
 * Usage: validate_longterm_grid [output-dir]   (exit 1 when a check fails) */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include "xdval.h"

#define CASE_FILE XD_SOURCE_DIR "/cases/paper-consistent.ini"
#define CYCLES "1e4"
#define SNAP_LIST "1,10,100,1000"
#define MAX_SNAPS 8
#define N_DX 3
#define ELL2DX_BUDGET 150.0 /* s of wall time per curvature_length = 2 dx run */

/* tolerances of the checks (stated in the report) */
#define TOL_S 1e-2     /* dx 10 vs 5 mm settlement diff / max settlement */
#define TOL_K 1e-2     /* dx 10 vs 5 mm stiffness diff / k_B0 */
#define TOL_KAPPA 2e-2 /* dx 10 vs 5 mm curvature diff / kappa_0 */
#define TOL_EQ49 1e-9  /* library k_T against eq. (49) here, / k_B0 */
#define MIN_RAW_VOID 1e-2 /* raw curvature voids at least 1 % of the window */

static const double DXS[N_DX] = {0.02, 0.01, 0.005};

typedef struct {
  double cycle;
  long passes, rejected;
  double F_max;
  double *s, *kappa, *k, *q;
} snap;

typedef struct {
  const char *cfg;
  double dx, ell;
  xd_params p;
  size_t n, i_a, i_b;
  snap snaps[MAX_SNAPS];
  size_t n_snaps;
  double wall;
  int rc;          /* XD_OK, or the loop's failure */
  int stopped;     /* stopped by the wall-time budget */
  double budget;   /* s, 0 = none */
  double t0;
  volatile sig_atomic_t stop;
  char msg[1024];
} lt_run;

typedef struct {
  const char *tag, *label;
  const char *sets[4];
  int checked;
  double floor; /* the pass solver's envelope error floor (relative) */
} cfg_t;

static const cfg_t CFGS[] = {
    {"nms",
     "newmark-paper, nose smoothed over 0.2 m",
     {"geometry.nose_smoothing_length=0.2 m", NULL},
     1, 0.0},
    {"idah",
     "ida, Hertz contact, paper's sharp kink, envelope sampled every 20 us",
     {"solver.method=ida", "solver.contact=hertz",
      "solver.output_interval=2e-5 s", NULL},
     1, 1e-3},
    {"nm", "newmark-paper, paper's sharp kink", {NULL}, 0, 0.0},
};
#define N_CFG (sizeof CFGS / sizeof CFGS[0])

static int keep_snap(void *ctx, const xd_longterm_snapshot *s, xd_error *err) {
  lt_run *r = ctx;
  if (r->n_snaps >= MAX_SNAPS)
    return xd_error_set(err, XD_ERR_INPUT, "longterm_grid: too many snapshots");
  snap *q = &r->snaps[r->n_snaps];
  const size_t n = s->n_nodes;
  q->s = malloc(4 * n * sizeof(double));
  if (!q->s) return xd_error_set(err, XD_ERR_NOMEM, "longterm_grid: no memory");
  q->kappa = q->s + n, q->k = q->kappa + n, q->q = q->k + n;
  memcpy(q->s, s->settlement, n * sizeof(double));
  memcpy(q->kappa, s->curvature, n * sizeof(double));
  memcpy(q->k, s->stiffness, n * sizeof(double));
  memcpy(q->q, s->support_load, n * sizeof(double));
  q->cycle = s->cycle, q->passes = s->passes, q->rejected = s->rejected;
  q->F_max = s->contact_force_max;
  r->n_snaps++;
  return XD_OK;
}

static int watch_jump(void *ctx, const xd_longterm_jump *j, xd_error *err) {
  (void)j, (void)err;
  lt_run *r = ctx;
  if (r->budget > 0.0 && xdv_now() - r->t0 > r->budget) r->stop = 1;
  return XD_OK;
}

static int resolve(const cfg_t *c, double dx, double ell, xd_params *p) {
  xd_case *cs = NULL;
  xd_error err;
  xd_error_clear(&err);
  char a_dx[64], a_ell[64];
  snprintf(a_dx, sizeof a_dx, "track.dx=%.9g m", dx);
  snprintf(a_ell, sizeof a_ell, "settlement.curvature_length=%.9g m", ell);
  const char *base[] = {a_dx, "longterm.cycles=" CYCLES,
                        "longterm.cycle_jump=adaptive", "longterm.snapshots=1",
                        "longterm.snapshot_cycles=" SNAP_LIST};
  int rc = xd_case_load_file(CASE_FILE, &cs, &err);
  for (size_t i = 0; rc == XD_OK && i < sizeof base / sizeof base[0]; ++i)
    rc = xd_case_set(cs, base[i], &err);
  if (rc == XD_OK && ell > 0.0) rc = xd_case_set(cs, a_ell, &err);
  for (int i = 0; rc == XD_OK && i < 4 && c->sets[i]; ++i)
    rc = xd_case_set(cs, c->sets[i], &err);
  if (rc == XD_OK) rc = xd_case_resolve(cs, p, stderr, &err);
  if (rc != XD_OK) fprintf(stderr, "longterm_grid: %s\n", err.msg);
  xd_case_destroy(&cs);
  return rc;
}

/* ell = 0: the case's (default) curvature_length. */
static int run_loop(const cfg_t *c, double dx, double ell, double budget,
                    lt_run *r) {
  memset(r, 0, sizeof *r);
  r->cfg = c->tag, r->dx = dx, r->budget = budget;
  if (resolve(c, dx, ell, &r->p) != XD_OK) return r->rc = XD_ERR_INPUT;
  r->ell = r->p.settlement.curvature_length;
  xd_error err;
  xd_error_clear(&err);
  double x_a, x_b;
  if (xd_settlement_window(&r->p, &x_a, &x_b, &err) != XD_OK) {
    fprintf(stderr, "longterm_grid: %s\n", err.msg);
    return r->rc = XD_ERR_INPUT;
  }
  /* snapped inward to nodes as src/settlement/settlement.c does */
  r->i_a = (size_t)ceil(x_a / dx - 1e-9);
  r->i_b = (size_t)floor(x_b / dx + 1e-9);
  xd_beam *b = NULL;
  xd_geometry *g = NULL;
  xd_pass *pass = NULL;
  r->t0 = xdv_now();
  int rc = xd_beam_create_from_params(&r->p.track, &b, &err);
  if (rc == XD_OK) rc = xd_geometry_create(&r->p.geometry, CASE_FILE, &g, &err);
  if (rc == XD_OK) {
    r->n = xd_beam_num_nodes(b);
    rc = xd_pass_create(r->n, &pass, &err);
  }
  if (rc == XD_OK) {
    xd_longterm_sink sink = {keep_snap, watch_jump, r, NULL, &r->stop, NULL};
    rc = xd_longterm_run(&r->p, b, g, pass, NULL, &sink, stderr, &err);
  }
  r->wall = xdv_now() - r->t0;
  if (rc != XD_OK && r->stop) {
    r->stopped = 1;
    rc = XD_OK;
  } else if (rc != XD_OK) {
    snprintf(r->msg, sizeof r->msg, "%s", err.msg);
    fprintf(stderr, "longterm_grid: %s dx %g: %s\n", c->tag, dx, err.msg);
  }
  xd_pass_destroy(&pass);
  xd_geometry_destroy(&g);
  xd_beam_destroy(&b);
  const snap *l = r->n_snaps ? &r->snaps[r->n_snaps - 1] : NULL;
  printf("  %-4s dx %4.1f mm ell %6.3f m: cycle %6.0f, %4ld passes, %3ld "
         "rejected, %.1f s%s%s\n",
         c->tag, 1e3 * dx, r->ell, l ? l->cycle : 0.0, l ? l->passes : 0L,
         l ? l->rejected : 0L, r->wall, r->stopped ? " (stopped: budget)" : "",
         rc != XD_OK ? " FAILED" : "");
  fflush(stdout);
  return r->rc = rc;
}

static void run_free(lt_run *r) {
  for (size_t i = 0; i < r->n_snaps; ++i) free(r->snaps[i].s);
  r->n_snaps = 0;
}

/* ---- eq. (49) with K4, K5, written out here (not the library's) -------- */
static double eq49(const xd_settlement_params *sp, double s, double kappa) {
  double a = 1.0 - s / sp->settlement_limit;
  a = a < 0.0 ? 0.0 : (a > 1.0 ? 1.0 : a);
  double b = 1.0 - kappa / sp->curvature_limit;
  if (b < 0.0) b = 0.0;
  double k = b * sp->ballast_stiffness / (2.0 + a);
  return fmin(k, 0.5 * sp->ballast_stiffness);
}

/* raw curvature -s'' by the second difference (window interior; 0 else) */
static void raw_curvature(const lt_run *r, const double *s, double *kr) {
  const double h2 = r->dx * r->dx;
  for (size_t i = 0; i < r->n; ++i) kr[i] = 0.0;
  for (size_t i = r->i_a + 1; i < r->i_b; ++i)
    kr[i] = -(s[i + 1] - 2.0 * s[i] + s[i - 1]) / h2;
}

typedef struct {
  double max_raw, rms_ripple, max_smooth, void_raw, void_smooth, cap_raw;
  double eq49_err; /* library k_T vs eq49(s, kappa smoothed), / k_B0 */
} raw_stats;

static raw_stats raw_analysis(const lt_run *r, const snap *q, double *kr,
                              double *kt_raw) {
  raw_stats o;
  memset(&o, 0, sizeof o);
  const xd_settlement_params *sp = &r->p.settlement;
  raw_curvature(r, q->s, kr);
  size_t cnt = 0, vr = 0, vs = 0, cr = 0;
  double ss = 0.0;
  for (size_t i = 0; i < r->n; ++i) kt_raw[i] = NAN;
  for (size_t i = r->i_a + 1; i < r->i_b; ++i) {
    kt_raw[i] = eq49(sp, q->s[i], kr[i]);
    double ks = eq49(sp, q->s[i], q->kappa[i]);
    o.eq49_err = fmax(o.eq49_err, fabs(ks - q->k[i]) / sp->ballast_stiffness);
    o.max_raw = fmax(o.max_raw, fabs(kr[i]));
    o.max_smooth = fmax(o.max_smooth, fabs(q->kappa[i]));
    double d = kr[i] - q->kappa[i];
    ss += d * d;
    ++cnt;
    vr += kt_raw[i] == 0.0;
    vs += q->k[i] == 0.0;
    cr += kt_raw[i] >= 0.5 * sp->ballast_stiffness;
  }
  o.rms_ripple = sqrt(ss / (double)cnt);
  o.void_raw = (double)vr / (double)cnt;
  o.void_smooth = (double)vs / (double)cnt;
  o.cap_raw = (double)cr / (double)cnt;
  return o;
}

/* largest |a_f - a_c| on the coarse grid's window nodes (every 20 mm),
 * the fine grid's largest |a_f| there, and where */
typedef struct {
  double d, scale, x;
} gdiff;

static gdiff grid_diff_in(const lt_run *c, const double *ac, const lt_run *f,
                          const double *af, const lt_run *coarsest,
                          double x_lo, double x_hi) {
  gdiff g = {0.0, 0.0, NAN};
  const size_t stride_c = (size_t)lround(coarsest->dx / c->dx);
  const size_t stride_f = (size_t)lround(coarsest->dx / f->dx);
  for (size_t j = coarsest->i_a; j <= coarsest->i_b; ++j) {
    double x = (double)j * coarsest->dx;
    if (x < x_lo || x > x_hi) continue;
    double a = ac[j * stride_c], b = af[j * stride_f];
    g.scale = fmax(g.scale, fabs(b));
    if (fabs(a - b) > g.d) g.d = fabs(a - b), g.x = x;
  }
  return g;
}

static gdiff grid_diff(const lt_run *c, const double *ac, const lt_run *f,
                       const double *af, const lt_run *coarsest) {
  return grid_diff_in(c, ac, f, af, coarsest, -INFINITY, INFINITY);
}

static const snap *find_snap(const lt_run *r, double cycle) {
  for (size_t i = 0; i < r->n_snaps; ++i)
    if (r->snaps[i].cycle == cycle) return &r->snaps[i];
  return NULL;
}

static void write_profiles(const char *dir, const lt_run *r) {
  char name[128];
  if (r->ell < 0.5)
    snprintf(name, sizeof name, "profiles_%s_ell2dx_dx%g.csv", r->cfg,
             1e3 * r->dx);
  else
    snprintf(name, sizeof name, "profiles_%s_dx%g.csv", r->cfg, 1e3 * r->dx);
  FILE *f = xdv_open(dir, name);
  if (!f) return;
  fprintf(f, "cycle,x,in_window,settlement,kappa_smoothed,kappa_raw,"
             "stiffness,stiffness_raw,support_load\n");
  double *kr = malloc(2 * r->n * sizeof *kr);
  if (!kr) {
    fclose(f);
    return;
  }
  double *kt = kr + r->n;
  for (size_t k = 0; k < r->n_snaps; ++k) {
    const snap *q = &r->snaps[k];
    raw_analysis(r, q, kr, kt);
    const double x0 = r->p.vehicle.x_start, x1 = r->p.vehicle.x_end;
    for (size_t i = 0; i < r->n; ++i) {
      double x = (double)i * r->dx;
      if (x < x0 - 1.0 || x > x1 + 1.0) continue;
      fprintf(f, "%.0f,%.4f,%d,%.9e,%.6e,%.6e,%.6e,%.6e,%.6e\n", q->cycle, x,
              i >= r->i_a && i <= r->i_b, q->s[i], q->kappa[i], kr[i], q->k[i],
              kt[i], q->q[i]);
    }
  }
  free(kr);
  fclose(f);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : XD_VALIDATION_DIR;
  if (xdv_mkdir_p(dir) != 0) return 2;
  const double t_start = xdv_now();
  int fail = 0;
  static lt_run runs[N_CFG][N_DX];
  static lt_run ell2[2];
  const double snaps[] = {1, 10, 100, 1000, 1e4};
  const size_t n_sn = sizeof snaps / sizeof snaps[0];

  printf("longterm_grid: %zu configurations x %d grids, %s cycles\n", N_CFG,
         N_DX, CYCLES);
  for (size_t c = 0; c < N_CFG; ++c)
    for (int d = 0; d < N_DX; ++d) {
      run_loop(&CFGS[c], DXS[d], 0.0, 0.0, &runs[c][d]);
      write_profiles(dir, &runs[c][d]);
    }
  for (int d = 0; d < 2; ++d) {
    run_loop(&CFGS[0], DXS[d], 2.0 * DXS[d], ELL2DX_BUDGET, &ell2[d]);
    write_profiles(dir, &ell2[d]);
  }

  FILE *rep = xdv_open(dir, "report.md");
  FILE *fr = xdv_open(dir, "runs.csv"), *fd = xdv_open(dir, "diffs.csv"),
       *fw = xdv_open(dir, "raw.csv");
  if (!rep || !fr || !fd || !fw) return 2;
  const xd_settlement_params *sp = &runs[0][0].p.settlement;
  const double kB0 = sp->ballast_stiffness, kap0 = sp->curvature_limit;

  fprintf(rep,
          "# Validation: grid independence of the long-term loop (K7)\n\n"
          "The paper-consistent case (`cases/paper-consistent.ini`: %.3g m "
          "beam, nose at %.3g m, wheel %.3g..%.3g m at 100 km/h, k_B0 = %.3g N/m^2) "
          "in the long-term loop to %s cycles (`cycle_jump = adaptive`, "
          "default tolerance %.0e and max_change %.0e; snapshots at %s, %s "
          "cycles) at dx = 20, 10, 5 mm, with the default "
          "`settlement.curvature_length` ell = %.3g m (the triweight "
          "parabola fit of src/settlement/curvature.c). The evaluated window "
          "(K8) is [%.3f m, %.3f m] (dx = 20 mm).\n\n"
          "Produced by `build/validation/validate_longterm_grid` "
          "(`cd build && ctest -R validation_longterm_grid`, label slow).\n\n",
          runs[0][0].p.track.length, runs[0][0].p.geometry.nose_position,
          runs[0][0].p.vehicle.x_start, runs[0][0].p.vehicle.x_end,
          kB0, CYCLES, runs[0][0].p.longterm.tolerance,
          runs[0][0].p.longterm.max_change, SNAP_LIST, CYCLES,
          runs[0][0].ell, (double)runs[0][0].i_a * 0.02, (double)runs[0][0].i_b * 0.02);

  fprintf(rep,
          "## The pass solvers, and why\n\n"
          "- **nm**, newmark-paper with the paper's sharp kink (the paper's "
          "own scheme): its peak contact force does not converge with dx "
          "(203/251/321/422 kN at dx = 40/20/10/5 mm) and its support load, "
          "which the settlement takes, converges at order ~0.5 "
          "(docs/convergence.md (a)). Reported, not checked: the loop cannot "
          "converge faster than its pass.\n"
          "- **nms**, newmark-paper with `geometry.nose_smoothing_length = "
          "0.2 m`: the checked configuration. Not in docs/convergence.md; "
          "measured for this study with `crossdyn converge --dx "
          "0.04,0.02,0.01,0.005 --set \"geometry.nose_smoothing_length=0.2 "
          "m\"` (30 m case): peak F_C 174.66, 177.83, 178.73, 178.91 kN, max "
          "support load 61.135, 62.118, 62.393, 62.461 kN/m, observed orders "
          "1.8-2.3 (scalars) and 1.5-2.3 (envelope norms). Same cost as "
          "the paper's scheme (0.8 s per pass at 5 mm). It changes the "
          "physics (the smoothing length is a geometry parameter: the load "
          "is 27 %% lower than with the kink), not the question asked here.\n"
          "- **idah**, ida with `solver.contact = hertz` and the sharp kink: "
          "the paper geometry with a pass that converges at order 2 "
          "(docs/convergence.md (b); default tolerances, rtol 1e-6, whose "
          "envelope floor is ~4e-4 relative), with the envelope sampled "
          "every 20 us (`solver.output_interval = 2e-5 s`): with the default "
          "sampling at node crossings (dx/v), the support-load envelope just "
          "behind the nose differs by 1.65 %% between dx = 10 and 5 mm after "
          "one pass, against 3.6e-4 with 20 us sampling (a first run of this "
          "study with the default sampling failed its 1 %% settlement check "
          "for idah with 1.63 %% at x = 17.32 m for this reason). About 10x "
          "the cost per pass of newmark. Checked too, with the same "
          "tolerances.\n\n");
  /* ---- runs table ---- */
  fprintf(fr, "cfg,dx,ell,cycle,passes,rejected,F_max_last,wall,stopped,rc,"
              "nose\n");
  fprintf(rep, "## Runs\n\n| configuration | dx (mm) | ell (m) | cycles "
               "reached | passes | rejected jumps | peak F_C, last pass (kN) | "
               "wall (s) |\n|---|---|---|---|---|---|---|---|\n");
  for (size_t c = 0; c < N_CFG + 1; ++c)
    for (int d = 0; d < (c < N_CFG ? N_DX : 2); ++d) {
      lt_run *r = c < N_CFG ? &runs[c][d] : &ell2[d];
      const snap *l = r->n_snaps ? &r->snaps[r->n_snaps - 1] : NULL;
      const char *lab = c < N_CFG ? CFGS[c].label
                                  : "newmark-paper, nose smoothed, ell = 2 dx";
      fprintf(rep, "| %s | %g | %.3g | %.0f%s | %ld | %ld | %.1f | %.1f |\n",
              lab, 1e3 * r->dx, r->ell, l ? l->cycle : 0.0,
              r->stopped ? " (stopped, budget)"
                         : (r->rc != XD_OK ? " (**failed**)" : ""),
              l ? l->passes : 0L, l ? l->rejected : 0L,
              l ? 1e-3 * l->F_max : NAN, r->wall);
      fprintf(fr, "%s,%g,%g,%.0f,%ld,%ld,%.6e,%.3f,%d,%d,%g\n",
              c < N_CFG ? r->cfg : "nms_ell2dx", r->dx, r->ell,
              l ? l->cycle : 0.0, l ? l->passes : 0L, l ? l->rejected : 0L,
              l ? l->F_max : NAN, r->wall, r->stopped, r->rc,
              r->p.geometry.nose_position);
      if (c < N_CFG) {
        int ok = r->rc == XD_OK && l && l->cycle == 1e4;
        if (!ok) {
          fail = 1;
          fprintf(rep, "\n**FAIL**: %s at dx = %g mm did not reach %s "
                       "cycles: %s\n\n",
                  lab, 1e3 * r->dx, CYCLES, r->msg);
        }
      }
    }
  fclose(fr);

  /* ---- grid differences ---- */
  fprintf(fd, "cfg,cycle,pair,ds,s_scale,x_ds,dkappa,kappa_scale,x_dkappa,"
              "dk,x_dk,dkappa_interior,dk_interior\n");
  int conv_ok = 1;
  char checks[8192] = "";
  size_t cl = 0;
  for (size_t c = 0; c < N_CFG; ++c) {
    fprintf(rep,
            "## Grid differences: %s\n\n"
            "On the common nodes (every 20 mm) inside the evaluated window: "
            "ds = max |s_h - s_h/2| / max s_h/2, dkappa = max |kappa_h - "
            "kappa_h/2| (1/m; also per kappa_0 = %.0e 1/m and per max "
            "|kappa_h/2|), dk = max |k_h - k_h/2| / k_B0; p = log2 of the "
            "ratio of successive differences; x = where the largest "
            "difference is; interior: the same orders over [x_a + ell + "
            "40 mm, x_b - ell - 40 mm], where every fit is centred on its own "
            "node (within ell of the window edges the fit is the one shifted "
            "window, centred at x_a + ell resp. x_b - ell, and x_a, x_b snap "
            "to the grid: an O(dx) shift).\n\n"
            "| cycle | max s (mm) | ds 20-10 | ds 10-5 | p(s) | x (m) | dkappa "
            "20-10 (/kappa_0) | dkappa 10-5 (/kappa_0) | dkappa 10-5 / max "
            "kappa | p(kappa) | x (m) | dk 20-10 | dk 10-5 | p(k) | x (m) | "
            "interior: p(kappa) | interior: p(k) |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
            "---|\n",
            CFGS[c].label, kap0);
    for (size_t k = 0; k < n_sn; ++k) {
      const snap *q[N_DX];
      int have = 1;
      for (int d = 0; d < N_DX; ++d) {
        q[d] = find_snap(&runs[c][d], snaps[k]);
        have &= q[d] != NULL;
      }
      if (!have) {
        fprintf(rep, "| %.0f | (missing) |\n", snaps[k]);
        if (CFGS[c].checked) conv_ok = 0;
        continue;
      }
      gdiff ds[2], dkap[2], dk[2], dkapi[2], dki[2];
      /* interior: where every fit is centred on its own node, at least
       * ell + 2 dx_coarse from the window edges of every grid */
      const double xi_lo = (double)runs[c][0].i_a * runs[c][0].dx +
                           runs[c][0].ell + 0.04,
                   xi_hi = (double)runs[c][0].i_b * runs[c][0].dx -
                           runs[c][0].ell - 0.04;
      for (int pr = 0; pr < 2; ++pr) {
        const lt_run *a = &runs[c][pr], *b = &runs[c][pr + 1];
        ds[pr] = grid_diff(a, q[pr]->s, b, q[pr + 1]->s, &runs[c][0]);
        dkap[pr] = grid_diff(a, q[pr]->kappa, b, q[pr + 1]->kappa, &runs[c][0]);
        dk[pr] = grid_diff(a, q[pr]->k, b, q[pr + 1]->k, &runs[c][0]);
        dkapi[pr] = grid_diff_in(a, q[pr]->kappa, b, q[pr + 1]->kappa,
                                 &runs[c][0], xi_lo, xi_hi);
        dki[pr] = grid_diff_in(a, q[pr]->k, b, q[pr + 1]->k, &runs[c][0],
                               xi_lo, xi_hi);
        fprintf(fd, "%s,%.0f,%s,%.6e,%.6e,%.3f,%.6e,%.6e,%.3f,%.6e,%.3f,%.6e,"
                    "%.6e\n",
                CFGS[c].tag, snaps[k], pr ? "10-5" : "20-10", ds[pr].d,
                ds[pr].scale, ds[pr].x, dkap[pr].d, dkap[pr].scale, dkap[pr].x,
                dk[pr].d, dk[pr].x, dkapi[pr].d, dki[pr].d);
      }
      double rs0 = ds[0].d / ds[0].scale, rs1 = ds[1].d / ds[1].scale;
      double rk0 = dk[0].d / kB0, rk1 = dk[1].d / kB0;
      fprintf(rep,
              "| %.0f | %.4f | %.2e | %.2e | %.2f | %.2f | %.2e | %.2e | "
              "%.2e | %.2f | %.2f | %.2e | %.2e | %.2f | %.2f | %.2f | %.2f "
              "|\n",
              snaps[k], 1e3 * ds[1].scale, rs0, rs1, log2(rs0 / rs1),
              ds[1].x, dkap[0].d / kap0, dkap[1].d / kap0,
              dkap[1].d / dkap[1].scale, log2(dkap[0].d / dkap[1].d),
              dkap[1].x, rk0, rk1, log2(rk0 / rk1), dk[1].x,
              log2(dkapi[0].d / dkapi[1].d), log2(dki[0].d / dki[1].d));
      if (CFGS[c].checked) {
        /* below the pass solver's own envelope floor a difference cannot
         * be asked to shrink: IDA at rtol 1e-6 leaves ~4e-4 relative
         * (docs/convergence.md); newmark-paper's fixed-step solve has none */
        const double fl = CFGS[c].floor;
        int ok_s = (rs1 < rs0 || rs1 <= fl) && rs1 <= TOL_S;
        int ok_k = (rk1 < rk0 || rk1 <= fl) && rk1 <= TOL_K;
        int ok_kap = dkap[1].d / kap0 <= TOL_KAPPA;
        conv_ok &= ok_s && ok_k && ok_kap;
        cl += (size_t)snprintf(
            checks + cl, sizeof checks - cl,
            "| %s | %.0f | ds 10-5 = %.2e < ds 20-10 = %.2e (or <= floor "
            "%.0e) and <= %.0e | %s | dk 10-5 = %.2e < dk 20-10 = %.2e (or <= "
            "floor) and <= %.0e | %s | dkappa 10-5 = %.2e kappa_0 <= %.0e "
            "kappa_0 | %s |\n",
            CFGS[c].tag, snaps[k], rs1, rs0, fl, TOL_S,
            ok_s ? "pass" : "**FAIL**", rk1, rk0, TOL_K,
            ok_k ? "pass" : "**FAIL**", dkap[1].d / kap0, TOL_KAPPA,
            ok_kap ? "pass" : "**FAIL**");
        if (cl >= sizeof checks) cl = sizeof checks - 1;
      }
    }
    fprintf(rep, "\n![settlement %s](settlement_%s.png)\n\n"
                 "![stiffness %s](stiffness_%s.png)\n\n",
            CFGS[c].tag, CFGS[c].tag, CFGS[c].tag, CFGS[c].tag);
  }
  fprintf(rep, "![differences](grid_differences.png)\n\n");
  fclose(fd);

  /* ---- raw curvature ---- */
  fprintf(fw, "cfg,dx,ell,cycle,max_raw,rms_ripple,max_smooth,void_raw,"
              "void_smooth,cap_raw,eq49_err\n");
  fprintf(rep,
          "## The raw curvature\n\n"
          "kappa_raw = -(s[i+1] - 2 s[i] + s[i-1])/dx^2 of the settlement "
          "the sink received, on the window's interior nodes; ripple = rms "
          "of kappa_raw - kappa_smoothed over them; k_T from eq. (49), K4, "
          "K5 (evaluated in the study: k_T = min(max(0, 1 - kappa/kappa_0) "
          "k_B0/(2 + clamp(1 - s/s_T0, 0, 1)), k_B0/2), kappa_0 = %.0e 1/m, "
          "s_T0 = %.3g mm); void = fraction of window nodes with k_T = 0, "
          "cap = fraction at k_B0/2. These are what the *next* pass would "
          "see from the raw curvature, on the state the smoothed loop "
          "produced (the library has no raw-curvature switch; section "
          "'coupled' below has the loop's own response).\n\n"
          "| configuration | dx (mm) | cycle | max \\|kappa_raw\\| (1/m) | "
          "ripple rms (1/m) | max \\|kappa_smoothed\\| (1/m) | void, raw | "
          "void, smoothed | cap, raw |\n|---|---|---|---|---|---|---|---|---|\n",
          kap0, 1e3 * sp->settlement_limit);
  int raw_ok = 1, eq_ok = 1;
  double eq_worst = 0.0;
  char rawchk[4096] = "";
  size_t rl = 0;
  for (size_t c = 0; c < N_CFG + 1; ++c) {
    raw_stats last[N_DX];
    int nd = c < N_CFG ? N_DX : 2;
    for (int d = 0; d < nd; ++d) {
      lt_run *r = c < N_CFG ? &runs[c][d] : &ell2[d];
      double *kr = malloc(2 * (r->n ? r->n : 1) * sizeof *kr);
      if (!kr) return 2;
      memset(&last[d], 0, sizeof last[d]);
      for (size_t k = 0; k < r->n_snaps; ++k) {
        const snap *q = &r->snaps[k];
        raw_stats o = raw_analysis(r, q, kr, kr + r->n);
        fprintf(fw, "%s,%g,%g,%.0f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.3e\n",
                c < N_CFG ? r->cfg : "nms_ell2dx", r->dx, r->ell, q->cycle,
                o.max_raw, o.rms_ripple, o.max_smooth, o.void_raw,
                o.void_smooth, o.cap_raw, o.eq49_err);
        eq_worst = fmax(eq_worst, o.eq49_err);
        if (q->cycle == 1 || k + 1 == r->n_snaps)
          fprintf(rep, "| %s | %g | %.0f | %.3g | %.3g | %.3g | %.1f %% | "
                       "%.1f %% | %.1f %% |\n",
                  c < N_CFG ? CFGS[c].label : "nms, ell = 2 dx (coupled)",
                  1e3 * r->dx, q->cycle, o.max_raw, o.rms_ripple,
                  o.max_smooth, 100 * o.void_raw, 100 * o.void_smooth,
                  100 * o.cap_raw);
        if (k + 1 == r->n_snaps) last[d] = o;
      }
      free(kr);
    }
    if (c < N_CFG) {
      int grow_max = last[1].max_raw > last[0].max_raw &&
                     last[2].max_raw > last[1].max_raw;
      int grow_rms = last[1].rms_ripple > last[0].rms_ripple &&
                     last[2].rms_ripple > last[1].rms_ripple;
      int voids = 1;
      for (int d = 0; d < N_DX; ++d)
        voids &= last[d].void_raw >= MIN_RAW_VOID && last[d].void_smooth == 0.0;
      raw_ok &= grow_max && grow_rms && voids;
      rl += (size_t)snprintf(
          rawchk + rl, sizeof rawchk - rl,
          "| %s | max \\|kappa_raw\\| %.3g, %.3g, %.3g 1/m grows as dx "
          "shrinks | %s | ripple rms %.3g, %.3g, %.3g 1/m grows | %s | raw "
          "voids %.1f, %.1f, %.1f %% >= %.0f %%, smoothed voids %.1f, %.1f, "
          "%.1f %% = 0 | %s |\n",
          CFGS[c].label, last[0].max_raw, last[1].max_raw, last[2].max_raw,
          grow_max ? "pass" : "**FAIL**", last[0].rms_ripple,
          last[1].rms_ripple, last[2].rms_ripple, grow_rms ? "pass" : "**FAIL**",
          100 * last[0].void_raw, 100 * last[1].void_raw,
          100 * last[2].void_raw, 100 * MIN_RAW_VOID, 100 * last[0].void_smooth,
          100 * last[1].void_smooth, 100 * last[2].void_smooth,
          voids ? "pass" : "**FAIL**");
      if (rl >= sizeof rawchk) rl = sizeof rawchk - 1;
    }
  }
  eq_ok = eq_worst <= TOL_EQ49;
  fclose(fw);
  fputc('\n', rep);
  for (size_t c = 0; c < N_CFG; ++c)
    fprintf(rep, "![raw vs smoothed curvature %s](curvature_%s.png)\n\n",
            CFGS[c].tag, CFGS[c].tag);
  fprintf(rep, "![raw ripple](raw_ripple.png)\n\n");

  /* ---- coupled, ell = 2 dx ---- */
  fprintf(rep, "## Coupled: curvature_length = 2 dx\n\n");
  for (int d = 0; d < 2; ++d) {
    const lt_run *r = &ell2[d];
    const snap *l = r->n_snaps ? &r->snaps[r->n_snaps - 1] : NULL;
    fprintf(rep, "- dx = %g mm, ell = %g mm: %s at cycle %.0f after %ld "
                 "passes (%ld rejected jumps), %.0f s.\n",
            1e3 * r->dx, 1e3 * r->ell,
            r->stopped ? "stopped by the wall-time budget"
                       : (r->rc == XD_OK ? "finished" : "failed"),
            l ? l->cycle : 0.0, l ? l->passes : 0L, l ? l->rejected : 0L,
            r->wall);
  }
  fprintf(rep, "\n![coupled ell = 2 dx](ell2dx.png)\n\n");

  /* ---- checks ---- */
  fprintf(rep,
          "## Checks\n\n"
          "Grid convergence of the checked configurations (nms = newmark-paper "
          "with the nose smoothed over 0.2 m, idah = ida with Hertz contact "
          "and the sharp kink; nm is not checked: its pass does not converge), "
          "at every "
          "snapshot cycle: the dx = 10 vs 5 mm difference smaller than the "
          "20 vs 10 mm one and within %.0f %% of the largest settlement, "
          "%.0f %% of k_B0 for the stiffness and %.0f %% of kappa_0 for the "
          "smoothed curvature:\n\n"
          "| configuration | cycle | settlement | | stiffness | | curvature | |\n"
          "|---|---|---|---|---|---|---|---|\n%s\n",
          100 * TOL_S, 100 * TOL_K, 100 * TOL_KAPPA, checks);
  fprintf(rep,
          "Raw curvature, final snapshot, both configurations: its largest "
          "value and its ripple grow as dx shrinks (20 -> 10 -> 5 mm), its "
          "eq. (49) voids at least %.0f %% of the window at every dx while "
          "the smoothed curvature voids none:\n\n"
          "| configuration | max | | ripple | | voids | |\n"
          "|---|---|---|---|---|---|---|\n%s\n",
          100 * MIN_RAW_VOID, rawchk);
  fprintf(rep,
          "Eq. (49) evaluated here from the snapshot's s and smoothed kappa "
          "against the library's k_T, all runs, window nodes: largest "
          "difference %.1e k_B0 (tolerance %.0e): %s\n\n",
          eq_worst, TOL_EQ49, eq_ok ? "pass" : "**FAIL**");
  fail |= !conv_ok || !raw_ok || !eq_ok;
  double wall = xdv_now() - t_start;
  fprintf(rep, "Total wall time %.0f s. Result: %s\n", wall,
          fail ? "**FAIL**" : "**all checks pass**");
  fclose(rep);
  xdv_plot(XD_SOURCE_DIR, "longterm_grid", dir);
  printf("longterm_grid: %s (%.0f s), report %s/report.md\n",
         fail ? "FAIL" : "pass", wall, dir);
  for (size_t c = 0; c < N_CFG; ++c)
    for (int d = 0; d < N_DX; ++d) run_free(&runs[c][d]);
  for (int d = 0; d < 2; ++d) run_free(&ell2[d]);
  return fail ? 1 : 0;
}
