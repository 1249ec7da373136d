/* crossdyn: the long-term coupling loop with adaptive cycle jumping
 * (eq. (44)-(50), model-notes L5; docs/longterm.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock_impl.h"
#include "crossdyn/longterm.h"
#include "crossdyn/settlement.h"

typedef struct {
  const xd_params *par;
  xd_beam *beam;
  xd_geometry *geom;
  xd_pass *pass;
  xd_params *rec_par;     /* the measuring run's case, or NULL (the vehicle's) */
  xd_pass *rec;           /* its pass */
  const xd_longterm_sink *sink;
  size_t n;               /* nodes */
  size_t i_a, i_b;        /* evaluated window (nodes) */
  xd_settlement *st;      /* accepted state */
  xd_settlement *trial;   /* state at the end of a jump */
  double N, N_prev, dN;   /* accepted cycle, the one before, next jump */
  long plain, backoff;    /* plain passes still to do; their next count */
  long passes, rejected, jumps;
  double *q_last, *q_prev, *q_pred, *zE, *traj, *path;
  double F_max;           /* peak contact force of the last accepted pass */
  double *snaps;
  size_t n_snaps, next_snap;
  double *rec_cycles;     /* the measuring run's cycles: snapshot_cycles, C */
  size_t n_rec;
  double t_start;
  xd_validity validity;   /* the range of validity over the accepted passes */
} lt_loop;

void xd_longterm_restart_free(xd_longterm_restart *r) {
  if (!r) return;
  free(r->history);
  free(r->q_last);
  free(r->q_prev);
  free(r->settlement);
  r->history = r->q_last = r->q_prev = r->settlement = NULL;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int xd_longterm_snapshot_cycles(const xd_longterm_params *lt, double **out,
                                size_t *n, xd_error *err) {
  const double C = floor(lt->cycles);
  size_t cap = (size_t)lt->snapshots + 2 + strlen(lt->snapshot_cycles) / 2 + 1;
  double *c = xd_calloc(cap, sizeof *c, err);
  if (!c) return XD_ERR_NOMEM;
  size_t k = 0;
  for (long i = 0; i < lt->snapshots; ++i) { /* log-spaced, 1 .. C */
    double e = lt->snapshots > 1 ? (double)i / (double)(lt->snapshots - 1) : 1.0;
    c[k++] = floor(pow(C, e) + 0.5);
  }
  const char *s = lt->snapshot_cycles;
  while (*s) {
    char *end = NULL;
    double v = strtod(s, &end);
    if (end == s || !(v >= 1.0) || v != floor(v)) {
      free(c);
      return xd_error_set(err, XD_ERR_INPUT,
                          "[longterm] snapshot_cycles = '%s': expected whole "
                          "cycle counts >= 1 separated by commas",
                          lt->snapshot_cycles);
    }
    if (v <= C && k < cap) c[k++] = v;
    s = end + strspn(end, " ,");
  }
  c[k++] = C;
  qsort(c, k, sizeof *c, cmp_double);
  size_t u = 0;
  for (size_t i = 0; i < k; ++i)
    if (c[i] >= 1.0 && (u == 0 || c[i] > c[u - 1])) c[u++] = c[i];
  *out = c;
  *n = u;
  return XD_OK;
}

/* L7: the wheel's path from the settlement s (the beam holds the pass's
 * bed): the settlement line, or the rail's line over it. */
static int set_path(lt_loop *L, const double *s, xd_error *err) {
  XD_TRY(xd_settlement_path(&L->par->settlement, L->beam, L->i_a, L->i_b, s,
                            L->path, err));
  return xd_geometry_set_settlement(L->geom, L->n, xd_beam_nodes(L->beam),
                                    L->path, err);
}

/* The state st at cycle number c on the beam and geometry: the bed, the
 * wear (G3) and the settlement in the path (L7); what names the pass for
 * the messages. */
static int set_state(lt_loop *L, const xd_settlement *st, double c,
                     const char *what, xd_error *err) {
  XD_TRY_CTX(err, xd_settlement_apply(st, L->beam, err),
             "lifecycle: the bed of %s at cycle %.0f", what, c);
  xd_geometry_set_cycles(L->geom, c);
  if (xd_beam_is_tensionless(L->beam)) /* B5: the void and the gap */
    XD_TRY_CTX(err,
               xd_settlement_gap(&L->par->settlement, &L->par->track, L->beam,
                                 L->i_a, L->i_b, xd_settlement_total(st), err),
               "lifecycle: the gap of %s at cycle %.0f", what, c);
  if (L->par->settlement.settlement_in_geometry != XD_SETTLEMENT_GEOMETRY_OFF)
    XD_TRY_CTX(err, set_path(L, xd_settlement_total(st), err),
               "lifecycle: the geometry of %s at cycle %.0f", what, c);
  return XD_OK;
}

/* One dynamic pass at cycle number c with the stiffness of state st:
 * wear (G3), settlement in the path (L7) and the bed, then the pass. */
static int run_pass(lt_loop *L, const xd_settlement *st, double c,
                    xd_error *err) {
  XD_TRY(set_state(L, st, c, "the pass", err));
  XD_TRY_CTX(err, xd_pass_run(L->par, L->beam, L->geom, L->pass, err),
             "lifecycle: the pass at cycle %.0f (pass %ld)", c,
             L->passes + 1);
  L->passes++;
  return XD_OK;
}

static double pass_peak_force(const xd_pass *p) {
  double F = 0.0;
  for (size_t k = 0; k < p->n_t; ++k) F = fmax(F, p->contact_force[k]);
  return F;
}

/* The wheel trajectory z_U(x_c) of pass p on the mesh nodes (NaN outside
 * the run). */
static void trajectory(lt_loop *L, const xd_pass *p) {
  size_t k = 0;
  for (size_t i = 0; i < L->n; ++i) {
    double x = xd_beam_x(L->beam, i);
    L->traj[i] = NAN;
    if (p->n_t < 2 || x < p->x_contact[0] || x > p->x_contact[p->n_t - 1])
      continue;
    while (k + 2 < p->n_t && p->x_contact[k + 1] < x) ++k;
    double x0 = p->x_contact[k], x1 = p->x_contact[k + 1];
    double w = x1 > x0 ? (x - x0) / (x1 - x0) : 0.0;
    L->traj[i] = (1.0 - w) * p->wheel_displacement[k] +
                 w * p->wheel_displacement[k + 1];
  }
}

/* Accept the pass just run at cycle c on state st (st <- st + pass). */
static int accept(lt_loop *L, xd_settlement *st, double c, xd_error *err) {
  XD_TRY(xd_settlement_update(st, L->pass->support_load_max, L->n, c, err));
  memcpy(L->q_prev, L->q_last, L->n * sizeof(double));
  memcpy(L->q_last, L->pass->support_load_max, L->n * sizeof(double));
  L->N_prev = L->N;
  L->N = c;
  L->F_max = pass_peak_force(L->pass);
  trajectory(L, L->pass);
  if (st != L->st) XD_TRY(xd_settlement_copy(L->st, st, err));
  /* the range of validity (docs/cases.md): a warning for the pass's
   * criteria, a hard stop for a settlement deeper than the ballast layer */
  xd_validity_check_pass(&L->validity, L->par, L->beam, L->pass, c);
  return xd_validity_check_settlement(&L->validity, xd_settlement_total(L->st),
                                      xd_beam_nodes(L->beam), L->n, c, err);
}

/* The wheel's path over the sensor's measuring run ([sensor] x_start,
 * x_end, when it is not the vehicle's) on the snapshot's state: the bed,
 * the wear and the path (L7) of cycle N's accepted state, the state the
 * sensor command reruns (docs/measurements.md). Not a pass of the loop:
 * its envelope is not folded in, and the next pass sets its own bed. */
static int record_pass(lt_loop *L, xd_error *err) {
  const double c = L->N;
  XD_TRY(set_state(L, L->st, c, "the measuring run", err));
  XD_TRY_CTX(err, xd_pass_run(L->rec_par, L->beam, L->geom, L->rec, err),
             "lifecycle: the measuring run ([sensor] x_start..x_end) at "
             "cycle %.0f", c);
  trajectory(L, L->rec);
  return XD_OK;
}

static int recorded_at(const lt_loop *L, double c) {
  for (size_t i = 0; i < L->n_rec; ++i)
    if (L->rec_cycles[i] == c) return 1;
  return 0;
}

static int snapshot(lt_loop *L, xd_error *err) {
  const xd_settlement *st = L->st;
  if (L->rec && recorded_at(L, L->N)) XD_TRY(record_pass(L, err));
  for (size_t i = 0; i < L->n; ++i)
    L->zE[i] = xd_geometry_eval(L->geom, xd_beam_x(L->beam, i));
  xd_longterm_snapshot s = {
      .n_nodes = L->n, .cycle = L->N,
      .tonnage = L->N * L->par->settlement.axle_load, /* kg (SI) */
      .passes = L->passes, .rejected = L->rejected, .jumps = L->jumps,
      .contact_force_max = L->F_max, .N_prev = L->N_prev, .dN = L->dN,
      .settlement = xd_settlement_total(st),
      .plastic = xd_settlement_plastic(st),
      .viscoplastic = xd_settlement_viscoplastic(st),
      .curvature = xd_settlement_curvature(st),
      .stiffness = xd_settlement_stiffness(st),
      .history = xd_settlement_history(st), .support_load = L->q_last,
      .geometry_error = L->zE, .wheel_trajectory = L->traj,
      .q_prev = L->q_prev, .law = xd_settlement_law_of_state(st)};
  for (size_t k = 0; k < s.law->n_fields && k < XD_LAW_FIELDS_MAX; ++k)
    s.law_values[k] = xd_settlement_law_field(st, k);
  if (L->sink && L->sink->snapshot)
    XD_TRY(L->sink->snapshot(L->sink->ctx, &s, err));
  return XD_OK;
}

static void progress(lt_loop *L, int final) {
  FILE *f = L->sink ? L->sink->progress : NULL;
  if (!f) return;
  const double C = L->par->longterm.cycles, el = xd_wall_seconds() - L->t_start;
  /* the cost per pass is what is left to spend; passes grow ~log(N) */
  double frac = log1p(L->N) / log1p(C);
  double eta = frac > 0.0 ? el * (1.0 - frac) / frac : 0.0;
  fprintf(f,
          "\r  cycle %10.0f / %.0f  %7.3f Mt  passes %4ld  rejected %3ld  "
          "ETA %5.0f s ",
          L->N, C, xd_settlement_tonnage(&L->par->settlement, L->N), L->passes,
          L->rejected, final ? 0.0 : eta);
  if (final) fputc('\n', f);
  fflush(f);
}

/* Largest |a - b| over the window, and max |b| there. */
static double window_diff(const lt_loop *L, const double *a, const double *b,
                          double *scale) {
  double d = 0.0, s = 0.0;
  for (size_t i = L->i_a; i <= L->i_b; ++i) {
    d = fmax(d, fabs(a[i] - b[i]));
    s = fmax(s, fabs(b[i]));
  }
  if (scale) *scale = s;
  return d;
}

/* The state after dN more cycles: envelope extrapolated linearly from the
 * last two accepted passes, ratchet, (46) at N + dN exactly. Returns the
 * predicted changes of s (per s_T0) and k_T (per k_B0). */
static int predict(lt_loop *L, double dN, double *ds, double *dk,
                   xd_error *err) {
  double rate_den = L->N - L->N_prev;
  for (size_t i = 0; i < L->n; ++i) {
    double rate = rate_den > 0.0 ? (L->q_last[i] - L->q_prev[i]) / rate_den
                                 : 0.0;
    L->q_pred[i] = L->q_last[i] + rate * dN;
  }
  XD_TRY(xd_settlement_copy(L->trial, L->st, err));
  XD_TRY(xd_settlement_update(L->trial, L->q_pred, L->n, L->N + dN, err));
  const xd_settlement_params *sp = &L->par->settlement;
  *ds = window_diff(L, xd_settlement_total(L->trial),
                    xd_settlement_total(L->st), NULL) / sp->settlement_limit;
  *dk = window_diff(L, xd_settlement_stiffness(L->trial),
                    xd_settlement_stiffness(L->st), NULL) /
        sp->ballast_stiffness;
  return XD_OK;
}

/* One step of the loop: a plain pass, or a jump of dN cycles and its check
 * pass. */
static int step(lt_loop *L, double limit, xd_error *err) {
  const xd_longterm_params *lt = &L->par->longterm;
  const int geometric = lt->cycle_jump == XD_CYCLE_JUMP_GEOMETRIC;
  const int settled = lt->cycle_jump == XD_CYCLE_JUMP_SETTLED || geometric;
  double dN = fmin(floor(geometric ? lt->jump_ratio * L->N : L->dN),
                   limit - L->N - (settled ? 2.0 : 1.0));
  if (lt->cycle_jump == XD_CYCLE_JUMP_OFF || dN < 1.0 || L->N_prev <= 0.0 ||
      L->plain > 0) {
    if (L->plain > 0) L->plain--;
    XD_TRY(run_pass(L, L->st, L->N + 1.0, err));
    return accept(L, L->st, L->N + 1.0, err);
  }
  double ds = 0.0, dk = 0.0;
  for (;;) { /* limit the predicted change of the state (not on a fixed
               * schedule: the halving would be a decision that moves with
               * the parameters) */
    XD_TRY(predict(L, dN, &ds, &dk, err));
    if (geometric || fmax(ds, dk) <= lt->max_change || dN < 2.0) break;
    dN = floor(0.5 * dN);
  }
  XD_TRY(run_pass(L, L->trial, L->N + dN + 1.0, err));
  /* the check: the envelope the extrapolation predicts for this pass,
   * against the one computed. What matters is the settlement the miss
   * would cause, by the law's closed form from the state BEFORE the jump
   * (xd_settlement_jump_miss; the trial's state already holds q_pred and
   * would hide an overshoot), relative to s_T0. The paper's law: c_P1
   * (4/3) |max(H, q_pred) - max(H, q)| (eq. 41-47). */
  const xd_settlement_params *sp = &L->par->settlement;
  double rate_den = L->N - L->N_prev, qs = 0.0, miss = 0.0, dq_pred = 0.0,
         dq_act = 0.0;
  for (size_t i = L->i_a; i <= L->i_b; ++i) {
    double rate = (L->q_last[i] - L->q_prev[i]) / rate_den;
    double pred = L->q_last[i] + rate * (dN + 1.0);
    double act = L->pass->support_load_max[i];
    qs = fmax(qs, fabs(L->q_last[i]));
    miss = fmax(miss, xd_settlement_jump_miss(L->st, i, dN + 1.0, pred, act));
    dq_pred = fmax(dq_pred, fabs(pred - L->q_last[i]));
    dq_act = fmax(dq_act, fabs(act - L->q_last[i]));
  }
  double e = miss / sp->settlement_limit;
  xd_longterm_jump j = {L->N, dN, geometric || e <= lt->tolerance,
                        dq_pred / qs, dq_act / qs, e};
  L->jumps++;
  if (L->sink && L->sink->jump) XD_TRY(L->sink->jump(L->sink->ctx, &j, err));
  /* step-size control: the miss grows about like dN^2 */
  double f = e > 0.0 ? 0.9 * sqrt(lt->tolerance / e) : 2.0;
  if (!j.accepted) {
    L->rejected++;
    if (dN < 2.0) { /* even one cycle misses: plain passes for a while */
      L->plain = L->backoff;
      L->backoff = L->backoff ? (L->backoff < 8 ? 2 * L->backoff : 8) : 1;
    }
    L->dN = fmax(1.0, dN * fmin(0.5, fmax(0.1, f)));
    return XD_OK;
  }
  if (settled) {
    /* one plain pass lets the loop's response to the jump's own error decay
     * (by |1 - G|/2, docs/longterm.md) before the envelope is used for the
     * next rate, which then spans the two settled passes around the jump */
    const double N_before = L->N;
    /* q_pred is free once the check is done: it keeps the settled envelope
     * of cycle N_before while accept() shifts the check pass in */
    memcpy(L->q_pred, L->q_last, L->n * sizeof(double));
    XD_TRY(accept(L, L->trial, L->N + dN + 1.0, err));
    XD_TRY(run_pass(L, L->st, L->N + 1.0, err));
    XD_TRY(accept(L, L->st, L->N + 1.0, err));
    memcpy(L->q_prev, L->q_pred, L->n * sizeof(double));
    L->N_prev = N_before;
  } else {
    XD_TRY(accept(L, L->trial, L->N + dN + 1.0, err));
  }
  L->backoff = 0;
  L->dN = fmax(1.0, dN * fmin(2.0, fmax(1.0, f)));
  return XD_OK;
}

/* The short-wave gain of the settlement in the wheel's path (L7; eq. (41),
 * (44), (45); docs/longterm.md, "Settlement in the wheel's path"): bumps of
 * one node and depth b, 2 m apart over the evaluated window, are added to
 * the path of a pass on the current state (the bed unchanged); G is the
 * largest rise of the support load q_0 near and after a bump per b, times
 * the settlement one pass puts in per unit of load (the law's one_pass,
 * c_P1 for the paper's law). G > 1: a ratcheted settlement bump comes back
 * larger at the next pass. Two extra passes, not counted and not kept:
 * the state and the loop's pass sequence are unchanged. Warns only. */
static int path_gain(lt_loop *L, FILE *warn, xd_error *err) {
  const xd_params *p = L->par;
  /* `gap`: the settlement opens a gap instead of moving the path (not
   * measured here: the bumps would have to open the gap) */
  if (!warn ||
      p->settlement.settlement_in_geometry == XD_SETTLEMENT_GEOMETRY_OFF ||
      p->settlement.settlement_in_geometry == XD_SETTLEMENT_GEOMETRY_GAP)
    return XD_OK;
  const size_t n = L->n;
  const double dx = xd_beam_dx(L->beam), c = L->N + 1.0;
  const double b = 1e-4 * p->settlement.settlement_limit;
  const size_t step = (size_t)fmax(8.0, round(2.0 / dx));
  double *q0 = xd_calloc(2 * n, sizeof *q0, err);
  if (!q0) return XD_ERR_NOMEM;
  double *line = q0 + n;
  const double *s = xd_settlement_line(L->st);
  int rc = XD_OK;
  for (int k = 0; k < 2 && rc == XD_OK; ++k) {
    memcpy(line, s, n * sizeof *line);
    for (size_t i = L->i_a + step / 2; k && i + step / 2 <= L->i_b; i += step)
      line[i] += b;
    rc = xd_settlement_apply(L->st, L->beam, err);
    if (rc == XD_OK) {
      xd_geometry_set_cycles(L->geom, c);
      rc = set_path(L, line, err);
    }
    if (rc == XD_OK) rc = xd_pass_run(p, L->beam, L->geom, L->pass, err);
    if (rc != XD_OK)
      xd_error_context(err, "lifecycle: the path-gain pass at cycle %.0f", c);
    else if (k == 0)
      memcpy(q0, L->pass->support_load_max, n * sizeof *q0);
  }
  double G = 0.0, x_G = 0.0;
  const xd_settlement_law *law = xd_settlement_law_of(&p->settlement);
  for (size_t i = L->i_a + step / 2; rc == XD_OK && i + step / 2 <= L->i_b;
       i += step) {
    double rise = 0.0, q = fmax(q0[i], 1.0);
    for (size_t j = i - step / 4; j < i + step / 2; ++j)
      rise = fmax(rise, L->pass->support_load_max[j] - q0[j]);
    double ds_dq = (law->one_pass(&p->settlement, 1.01 * q) -
                    law->one_pass(&p->settlement, q)) / (0.01 * q);
    if (ds_dq * rise / b > G) G = ds_dq * rise / b, x_G = xd_beam_x(L->beam, i);
  }
  free(q0);
  if (rc == XD_OK && G > 1.0)
    fprintf(warn,
            "crossdyn: warning: [settlement] settlement_in_geometry = %s: a "
            "settlement bump of one node (dx = %.3g m) in the wheel's path "
            "comes back %.2f times larger at the next pass (at x = %.3g m, "
            "cycle %.0f): the loop amplifies short-wave settlement, and "
            "perturbations as small as a cycle jump's error set off "
            "settlement events, so the results depend on the jump sequence "
            "(snapshot cycles, tolerance) once one occurs; `rail` lets the "
            "rail bridge short-wave settlement (docs/longterm.md, "
            "settlement in the wheel's path)\n",
            p->settlement.settlement_in_geometry ==
                    XD_SETTLEMENT_GEOMETRY_RAIL
                ? "rail"
                : "on",
            dx, G, x_G, c);
  return rc;
}

static int loop_init(lt_loop *L, const xd_longterm_restart *r, FILE *warn,
                     xd_error *err) {
  const xd_params *p = L->par;
  L->n = xd_beam_num_nodes(L->beam);
  XD_TRY(xd_settlement_create_from_params(p, &L->st, err));
  XD_TRY(xd_settlement_create_from_params(p, &L->trial, err));
  xd_settlement_window_nodes(L->st, &L->i_a, &L->i_b);
  L->q_last = xd_calloc(6 * L->n, sizeof(double), err);
  if (!L->q_last) return XD_ERR_NOMEM;
  L->q_prev = L->q_last + L->n, L->q_pred = L->q_prev + L->n;
  L->zE = L->q_pred + L->n, L->traj = L->zE + L->n;
  L->path = L->traj + L->n;
  XD_TRY(xd_longterm_snapshot_cycles(&p->longterm, &L->snaps, &L->n_snaps,
                                     err));
  double k0 = p->settlement.ballast_stiffness / 3.0;
  if (warn && fabs(p->track.bed_stiffness - k0) > 1e-9 * k0)
    fprintf(warn,
            "crossdyn: warning: the long-term loop starts from eq. (50), "
            "k_T = k_B0/3 = %.6g N/m^2 ([settlement] ballast_stiffness = "
            "%.6g N/m^2), not from [track] bed_stiffness = %.6g N/m^2\n",
            k0, p->settlement.ballast_stiffness, p->track.bed_stiffness);
  xd_settlement_stability stab;
  XD_TRY(xd_settlement_loop_stability(&p->settlement,
                                      p->track.bending_stiffness,
                                      p->vehicle.wheel_load, &stab, err));
  if (warn && stab.gain > XD_LOOP_GAIN_LIMIT)
    fprintf(warn,
            "crossdyn: warning: [settlement] curvature_length = %.6g m: the "
            "coupling loop is unstable (a settlement ripple of wavelength "
            "%.3g m grows: gain %.3g > %.0f on the straight track, s0 = %.3g "
            "mm); expected curvature_length >= %.3g m (docs/longterm.md, loop "
            "stability)\n",
            p->settlement.curvature_length, stab.wavelength, stab.gain,
            XD_LOOP_GAIN_LIMIT, 1e3 * stab.settlement,
            stab.curvature_length_min);
  const xd_sensor_params *sr = &p->sensor;
  if ((sr->x_start != p->vehicle.x_start || sr->x_end != p->vehicle.x_end) &&
      sr->x_end > sr->x_start) {
    L->rec_par = xd_calloc(1, sizeof *L->rec_par, err);
    if (!L->rec_par) return XD_ERR_NOMEM;
    *L->rec_par = *p;
    L->rec_par->vehicle.x_start = sr->x_start;
    L->rec_par->vehicle.x_end = sr->x_end;
    XD_TRY(xd_pass_create(L->n, &L->rec, err));
    L->rec->stop = L->pass->stop;
    /* measured at the listed snapshot cycles and at the end only: the
     * log-spaced snapshots keep the loop's pass (docs/measurements.md) */
    xd_longterm_params only = p->longterm;
    only.snapshots = 1;
    XD_TRY(xd_longterm_snapshot_cycles(&only, &L->rec_cycles, &L->n_rec, err));
  }
  L->dN = 1.0;
  if (!r) return XD_OK;
  if (r->n_nodes != L->n)
    return xd_error_set(err, XD_ERR_INPUT,
                        "restart: the file has %zu nodes, the case %zu",
                        r->n_nodes, L->n);
  XD_TRY(xd_settlement_restore(L->st, r->history, r->settlement, L->n,
                               r->cycle, err));
  memcpy(L->q_last, r->q_last, L->n * sizeof(double));
  memcpy(L->q_prev, r->q_prev, L->n * sizeof(double));
  L->N = r->cycle, L->N_prev = r->N_prev, L->dN = r->dN;
  L->passes = r->passes, L->rejected = r->rejected, L->jumps = r->jumps;
  while (L->next_snap < L->n_snaps && L->snaps[L->next_snap] <= L->N)
    L->next_snap++;
  return XD_OK;
}

int xd_longterm_run(const xd_params *params, xd_beam *beam, xd_geometry *geom,
                    xd_pass *pass, const xd_longterm_restart *restart,
                    const xd_longterm_sink *sink, FILE *warn, xd_error *err) {
  lt_loop L;
  memset(&L, 0, sizeof L);
  L.par = params, L.beam = beam, L.geom = geom, L.pass = pass, L.sink = sink;
  L.t_start = xd_wall_seconds();
  xd_validity_init(&L.validity);
  int rc = loop_init(&L, restart, warn, err);
  if (rc == XD_OK) rc = path_gain(&L, warn, err);
  const double C = floor(params->longterm.cycles);
  while (rc == XD_OK && L.N < C) {
    if (sink && sink->stop && *sink->stop) {
      rc = xd_error_set(err, XD_ERR_INTERRUPTED,
                        "interrupted at cycle %.0f", L.N);
      break;
    }
    double limit = L.next_snap < L.n_snaps ? L.snaps[L.next_snap] : C;
    rc = step(&L, limit, err);
    if (rc == XD_OK && L.next_snap < L.n_snaps && L.N >= L.snaps[L.next_snap]) {
      while (L.next_snap < L.n_snaps && L.snaps[L.next_snap] <= L.N)
        L.next_snap++;
      rc = snapshot(&L, err);
    }
    progress(&L, 0);
  }
  progress(&L, 1);
  if (sink && sink->validity) *sink->validity = L.validity;
  xd_settlement_destroy(&L.st);
  xd_settlement_destroy(&L.trial);
  free(L.q_last);
  free(L.snaps);
  free(L.rec_par);
  free(L.rec_cycles);
  xd_pass_destroy(&L.rec);
  return rc;
}
