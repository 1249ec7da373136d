/* crossdyn: one wheel passage: results container and solver dispatch. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/pass.h"
#include "core/clock_impl.h"
#include "pass/pass_bed_impl.h"

int xd_pass_create(size_t n_nodes, xd_pass **out, xd_error *err) {
  *out = NULL;
  xd_pass *p = xd_calloc(1, sizeof *p, err);
  if (!p) return XD_ERR_NOMEM;
  p->n_nodes = n_nodes;
  p->support_load_max = xd_calloc(3 * n_nodes, sizeof(double), err);
  if (!p->support_load_max) {
    free(p);
    return XD_ERR_NOMEM;
  }
  p->deflection_max = p->support_load_max + n_nodes;
  p->deflection_min = p->deflection_max + n_nodes;
  xd_pass_reset(p);
  *out = p;
  return XD_OK;
}

void xd_pass_destroy(xd_pass **p) {
  if (!p || !*p) return;
  free((*p)->t);
  free((*p)->support_load_max);
  free((*p)->event_t);
  free((*p)->event_kind);
  free((*p)->probe_x);
  free((*p)->probe_node);
  free((*p)->probe_z);
  free((*p)->field_t);
  free((*p)->bed_buf);
  free(*p);
  *p = NULL;
}

void xd_pass_reset(xd_pass *p) {
  p->n_t = 0;
  p->n_steps = 0;
  p->wall_time = 0.0;
  memset(&p->stats, 0, sizeof p->stats);
  p->nose_impulse = p->nose_x = 0.0;
  p->n_events = 0;
  p->n_fields = 0;
  for (size_t i = 0; i < p->n_nodes; ++i) {
    p->support_load_max[i] = -INFINITY;
    p->deflection_max[i] = -INFINITY;
    p->deflection_min[i] = INFINITY;
  }
}

enum { XD_PASS_SERIES = 7 };

static int grow(xd_pass *p, xd_error *err) {
  size_t cap = p->cap_t ? 2 * p->cap_t : 1024;
  double *buf = realloc(p->t, XD_PASS_SERIES * cap * sizeof *buf);
  if (!buf)
    return xd_error_set(err, XD_ERR_NOMEM,
                        "out of memory for %zu time samples", cap);
  /* move the series apart to their new stride, last first */
  for (size_t s = XD_PASS_SERIES; s-- > 1;)
    for (size_t i = p->n_t; i-- > 0;) buf[s * cap + i] = buf[s * p->cap_t + i];
  p->t = buf;
  p->x_contact = buf + cap;
  p->contact_force = buf + 2 * cap;
  p->wheel_displacement = buf + 3 * cap;
  p->rail_displacement = buf + 4 * cap;
  p->sprung_displacement = buf + 5 * cap;
  p->wheel_acceleration = buf + 6 * cap;
  if (p->n_probes) {
    double *pb = realloc(p->probe_z, 3 * p->n_probes * cap * sizeof *pb);
    if (!pb)
      return xd_error_set(err, XD_ERR_NOMEM,
                          "out of memory for %zu probe samples", cap);
    const size_t old = p->n_probes * p->cap_t, now = p->n_probes * cap;
    for (size_t s = 3; s-- > 1;)
      for (size_t i = p->n_probes * p->n_t; i-- > 0;)
        pb[s * now + i] = pb[s * old + i];
    p->probe_z = pb;
    p->probe_zt = pb + now;
    p->probe_q = pb + 2 * now;
  }
  p->cap_t = cap;
  return XD_OK;
}

int xd_pass_append(xd_pass *p, double t, double x_c, double F_C, double z_U,
                   double z_R, double z_S, double a_U, xd_error *err) {
  if (!isfinite(t + x_c + F_C + z_U + z_R + z_S + a_U))
    return xd_error_set(err, XD_ERR_SOLVER,
                        "the pass turned non-finite at t = %.9g s, contact "
                        "at x = %.6g m (F_C = %g N, z_U = %g m, z_T = %g m, "
                        "z_S = %g m, a_U = %g m/s^2)",
                        t, x_c, F_C, z_U, z_R, z_S, a_U);
  if (p->n_t == p->cap_t) XD_TRY(grow(p, err));
  size_t i = p->n_t++;
  p->t[i] = t;
  p->x_contact[i] = x_c;
  p->contact_force[i] = F_C;
  p->wheel_displacement[i] = z_U;
  p->rail_displacement[i] = z_R;
  p->sprung_displacement[i] = z_S;
  p->wheel_acceleration[i] = a_U;
  for (size_t j = 0; j < p->n_probes; ++j) /* until sampled */
    p->probe_z[i * p->n_probes + j] = p->probe_zt[i * p->n_probes + j] =
        p->probe_q[i * p->n_probes + j] = NAN;
  return XD_OK;
}

int xd_pass_add_event(xd_pass *p, double t, double x, int kind,
                      xd_error *err) {
  if (p->n_events == p->cap_events) {
    size_t cap = p->cap_events ? 2 * p->cap_events : 16;
    double *tx = realloc(p->event_t, 2 * cap * sizeof *tx);
    if (!tx) return xd_error_set(err, XD_ERR_NOMEM, "out of memory (events)");
    for (size_t i = p->n_events; i-- > 0;) tx[cap + i] = tx[p->cap_events + i];
    int *k = realloc(p->event_kind, cap * sizeof *k);
    p->event_t = tx;
    p->event_x = tx + cap;
    if (!k) return xd_error_set(err, XD_ERR_NOMEM, "out of memory (events)");
    p->event_kind = k;
    p->cap_events = cap;
  }
  p->event_t[p->n_events] = t;
  p->event_x[p->n_events] = x;
  p->event_kind[p->n_events] = kind;
  p->n_events++;
  return XD_OK;
}

/* eq. (44): the support load k z + eta z_t, maximised over the pass. */
void xd_pass_update_envelopes(xd_pass *p, const double *k, const double *eta,
                              const double *z, const double *zd) {
  for (size_t i = 0; i < p->n_nodes; ++i) {
    double q = k[i] * z[i] + eta[i] * zd[i] + xd_pass_bed(p, k, eta, i, z, zd);
    if (q > p->support_load_max[i]) p->support_load_max[i] = q;
    if (z[i] > p->deflection_max[i]) p->deflection_max[i] = z[i];
    if (z[i] < p->deflection_min[i]) p->deflection_min[i] = z[i];
  }
}

/* ---- the pass as a solver's sink ---------------------------------------- */

/* The caller's progress callback, a few times a second at most. */
static void report_progress(xd_pass *p, double x_c) {
  double now = xd_wall_seconds();
  if (now - p->progress_last < XD_PASS_PROGRESS_INTERVAL) return;
  p->progress_last = now;
  double way = p->progress_x1 - p->progress_x0;
  double f = way != 0.0 ? (x_c - p->progress_x0) / way : 0.0;
  p->progress(p->progress_ctx, f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f));
}

static int sink_sample(void *ctx, const xd_sample *s, const double *z,
                       const double *zd, xd_error *err) {
  xd_pass *p = ctx;
  XD_TRY(xd_pass_append(p, s->t, s->x_contact, s->contact_force,
                        s->wheel_displacement, s->rail_displacement,
                        s->sprung_displacement, s->wheel_acceleration, err));
  xd_pass_sample_probes(p, p->bed_k, p->bed_eta, z, zd);
  if (p->progress) report_progress(p, s->x_contact);
  return XD_OK;
}

static void sink_fold_state(void *ctx, const double *z, const double *zd) {
  xd_pass *p = ctx;
  xd_pass_update_envelopes(p, p->bed_k, p->bed_eta, z, zd);
}

static void sink_fold_span(void *ctx, const xd_pass_span *sp) {
  xd_pass *p = ctx;
  xd_pass_fold_span(p, p->bed_k, p->bed_eta, sp);
}

static int sink_field(void *ctx, double t, const double *z, const double *zd,
                      xd_error *err) {
  xd_pass *p = ctx;
  return xd_pass_add_field(p, t, p->bed_k, p->bed_eta, z, zd, err);
}

static int sink_event(void *ctx, double t, double x, int kind,
                      xd_error *err) {
  return xd_pass_add_event(ctx, t, x, kind, err);
}

static void sink_impulse(void *ctx, double J, double x) {
  xd_pass *p = ctx;
  p->nose_impulse = J;
  p->nose_x = x;
}

static void sink_finish(void *ctx, const xd_solver_stats *st, double wall) {
  xd_pass *p = ctx;
  p->stats = *st;
  p->n_steps = st->steps;
  p->wall_time = wall;
}

static const xd_sink_ops pass_sink_ops = {
    sink_sample, sink_fold_state, sink_fold_span, sink_field,
    sink_event,  sink_impulse,    sink_finish};

void xd_pass_sink(xd_pass *p, const double *k, const double *eta,
                  xd_sink *sink) {
  p->bed_k = k;
  p->bed_eta = eta;
  sink->ops = &pass_sink_ops;
  sink->ctx = p;
  sink->field_interval = p->field_interval;
  sink->stop = p->stop;
}

int xd_pass_run(const xd_params *params, const xd_beam *beam,
                const xd_geometry *geom, xd_pass *out, xd_error *err) {
  if (out->n_nodes != xd_beam_num_nodes(beam))
    return xd_error_set(err, XD_ERR_INPUT,
                        "pass result has %zu nodes, the beam %zu",
                        out->n_nodes, xd_beam_num_nodes(beam));
  const xd_solver_type *type = xd_solver_of(params);
  XD_TRY(xd_solver_check(type, params, err));
  xd_pass_reset(out);
  out->bed_ws = out->bed_gap = NULL;
  if (xd_beam_is_tensionless(beam)) { /* B1-B4: the support load's law */
    if (!out->bed_buf) {
      out->bed_buf = xd_calloc(out->n_nodes, sizeof(double), err);
      if (!out->bed_buf) return XD_ERR_NOMEM;
    }
    XD_TRY(xd_beam_self_weight_line(beam, out->bed_buf, err));
    out->bed_ws = out->bed_buf;
    out->bed_gap = xd_beam_gap_c(beam);
    /* the law the solver integrates (B3): the exact one (e = 0) for a
     * solver with XD_SOLVER_EXACT_BED, else the case's bed_smoothing */
    out->bed_eps = (type->caps & XD_SOLVER_EXACT_BED)
                       ? 0.0
                       : xd_beam_bed_smoothing(beam);
  }
  out->progress_x0 = params->vehicle.x_start;
  out->progress_x1 = params->vehicle.x_end;
  out->progress_last = xd_wall_seconds();
  xd_sink sink;
  xd_pass_sink(out, xd_beam_stiffness_c(beam), xd_beam_viscosity_c(beam),
               &sink);
  return type->run(params, beam, geom, &sink, err);
}
