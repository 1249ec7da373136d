/* crossdyn: the integration loop of the adaptive solvers, on their dense
 * output (dense_impl.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/finite_impl.h"
#include "solver/dense/dense_impl.h"

typedef struct {
  const xd_adaptive_ops *ops;
  void *ctx;
  xd_bsys *sys;
  xd_sink *sink;
  xd_solver_stats *st;
  N_Vector ya, yta, yb, ytb; /* the span's ends: values and derivatives */
  double *z, *u;             /* nodal state (N + 1) */
  double t_done, t_last;     /* folded up to; the last output time */
  double dt_out, dt_field;
  long k_out, n_out, k_field, n_field;
} dense_run;

static void nodal(dense_run *d, const double *y) {
  const xd_bsys *s = d->sys;
  for (size_t i = 0; i < s->n; ++i)
    d->z[i + 1] = y[i], d->u[i + 1] = y[s->n + i];
  d->z[0] = d->z[s->N] = d->u[0] = d->u[s->N] = 0.0;
}

/* One series sample (and its probes) at t from the state y, y'. */
static int sample(dense_run *d, double t, const double *y, const double *yp,
                  xd_error *err) {
  const xd_bsys *s = d->sys;
  nodal(d, y);
  xd_contact_state c;
  xd_bsys_contact(s, t, y, &c);
  double zU = 0.0, F = xd_bsys_contact_force(s, t, y, yp, &zU);
  XD_TRY(xd_sink_check_state(d->sink, d->z, d->u, s->N + 1, t, c.x_c,
                             s->name, err));
  const xd_sample smp = {t, c.x_c, F, zU, c.w,
                         s->veh.sprung ? y[XD_IZS(s)] : 0.0,
                         xd_bsys_wheel_accel(s, t, y, yp)};
  return d->sink->ops->sample(d->sink->ctx, &smp, d->z, d->u, err);
}

static int field(dense_run *d, double t, const double *y, xd_error *err) {
  nodal(d, y);
  return d->sink->ops->field(d->sink->ctx, t, d->z, d->u, err);
}

/* The end of a span: finite (else the message names the node), and the
 * stop flag. */
static int check_end(dense_run *d, const double *y, double t, xd_error *err) {
  if (xd_all_finite(y, (size_t)d->sys->nv) &&
      !(d->sink->stop && *d->sink->stop))
    return XD_OK;
  nodal(d, y);
  return xd_sink_check_state(d->sink, d->z, d->u, d->sys->N + 1, t,
                             d->sys->x0 + d->sys->v * t, d->sys->name, err);
}

/* Everything of (t_done, b] from the interpolant of the last step. */
static int advance(dense_run *d, double t_hi, xd_error *err) {
  const double a = d->t_done, b = fmin(t_hi, d->t_last);
  if (!(b > a)) return XD_OK;
  const xd_adaptive_ops *o = d->ops;
  /* the four interpolations made together (bsys_nvec.c) */
  if (o->dky_batch) xd_bsys_lc_batch_begin();
  int rc = o->dky(d->ctx, a, 0, d->ya, err);
  if (rc == XD_OK) rc = o->dky(d->ctx, a, 1, d->yta, err);
  if (rc == XD_OK) rc = o->dky(d->ctx, b, 0, d->yb, err);
  if (rc == XD_OK) rc = o->dky(d->ctx, b, 1, d->ytb, err);
  xd_bsys_lc_batch_end();
  XD_TRY(rc);
  const double *ya = N_VGetArrayPointer(d->ya), *yta = N_VGetArrayPointer(d->yta);
  const double *yb = N_VGetArrayPointer(d->yb), *ytb = N_VGetArrayPointer(d->ytb);
  const size_t n = d->sys->n;
  xd_pass_span sp = {1, n, b - a, {ya, yb}, {yta, ytb}, {ya + n, yb + n},
                     {yta + n, ytb + n}};
  XD_TRY(check_end(d, yb, b, err));
  d->sink->ops->fold_span(d->sink->ctx, &sp);
  /* the samples and snapshots inside the span: ya, yta serve as scratch */
  for (; d->k_out <= d->n_out; ++d->k_out) {
    double t = (double)d->k_out * d->dt_out;
    if (t > b) break;
    XD_TRY(o->dky(d->ctx, t, 0, d->ya, err));
    XD_TRY(o->dky(d->ctx, t, 1, d->yta, err));
    XD_TRY(sample(d, t, N_VGetArrayPointer(d->ya), N_VGetArrayPointer(d->yta),
                  err));
  }
  for (; d->k_field <= d->n_field; ++d->k_field) {
    double t = (double)d->k_field * d->dt_field;
    if (t > b) break;
    XD_TRY(o->dky(d->ctx, t, 0, d->ya, err));
    XD_TRY(field(d, t, N_VGetArrayPointer(d->ya), err));
  }
  d->t_done = b;
  return XD_OK;
}

/* At the nose kink (a stop time): the state at t from the left, then the
 * right-hand geometry, the solver's impulse and its restart. */
static int kink(dense_run *d, double t, double jump, xd_error *err) {
  const xd_adaptive_ops *o = d->ops;
  o->stats(d->ctx, d->st);
  d->sys->side = +1;
  double J = o->kink_impulse ? o->kink_impulse(d->ctx, t, jump) : 0.0;
  d->sink->ops->impulse(d->sink->ctx, J, d->sys->x0 + d->sys->v * t);
  d->st->restarts++;
  XD_TRY(o->restart(d->ctx, t, t + d->dt_out, err));
  return o->set_stop_time(d->ctx, d->t_last, err);
}

static int begin(dense_run *d, const double *yp0, xd_error *err) {
  const double *y0 = N_VGetArrayPointer(d->ops->state(d->ctx));
  nodal(d, y0);
  d->sink->ops->fold_state(d->sink->ctx, d->z, d->u);
  XD_TRY(sample(d, 0.0, y0, yp0, err));
  if (d->n_field >= 0) XD_TRY(field(d, 0.0, y0, err));
  d->k_out = d->k_field = 1;
  d->t_done = 0.0;
  return XD_OK;
}

static int loop(dense_run *d, double t_kink, double jump, xd_error *err) {
  const xd_adaptive_ops *o = d->ops;
  int kink_ahead = t_kink > 0.0 && t_kink < d->t_last;
  XD_TRY(o->set_stop_time(d->ctx, kink_ahead ? t_kink : d->t_last, err));
  while (d->t_done < d->t_last) {
    double t_ret = 0.0;
    xd_step_result what = XD_STEP_DONE;
    XD_TRY(o->step(d->ctx, d->t_last, &t_ret, &what, err));
    if (what == XD_STEP_ROOT)
      XD_TRY(d->sink->ops->event(d->sink->ctx, t_ret,
                                 d->sys->x0 + d->sys->v * t_ret,
                                 o->root_direction(d->ctx) > 0 ? 1 : -1, err));
    XD_TRY(advance(d, what == XD_STEP_STOP ? t_ret : o->current_time(d->ctx),
                   err));
    if (what != XD_STEP_STOP) continue;
    if (!kink_ahead) break;
    kink_ahead = 0;
    XD_TRY(kink(d, t_ret, jump, err));
  }
  return XD_OK;
}

int xd_dense_integrate(const xd_adaptive_ops *ops, void *ctx, xd_bsys *sys,
                       const xd_params *par, const xd_beam *beam,
                       const xd_geometry *geom, const double *yp0,
                       xd_sink *sink, xd_solver_stats *st, xd_error *err) {
  dense_run d = {.ops = ops, .ctx = ctx, .sys = sys, .sink = sink, .st = st};
  xd_bsys_schedule sch;
  xd_bsys_schedule_of(sys, par, beam, geom, &sch);
  d.dt_out = sch.dt_out;
  d.n_out = sch.n_out;
  d.t_last = (double)sch.n_out * sch.dt_out;
  d.dt_field = sink->field_interval;
  d.n_field = d.dt_field > 0.0 ? (long)floor(d.t_last / d.dt_field + 1e-9) : -1;
  N_Vector y = ops->state(ctx);
  d.ya = N_VClone(y);
  d.yta = N_VClone(y);
  d.yb = N_VClone(y);
  d.ytb = N_VClone(y);
  d.z = xd_calloc(2 * (sys->N + 1), sizeof(double), err);
  int rc = d.ya && d.yta && d.yb && d.ytb && d.z
               ? XD_OK
               : xd_error_set(err, XD_ERR_NOMEM, "%s: out of memory (dense "
                              "output)", sys->name);
  if (rc == XD_OK) {
    d.u = d.z + sys->N + 1;
    rc = begin(&d, yp0, err);
  }
  if (rc == XD_OK) rc = loop(&d, sch.t_kink, sch.jump, err);
  N_VDestroy(d.ya);
  N_VDestroy(d.yta);
  N_VDestroy(d.yb);
  N_VDestroy(d.ytb);
  free(d.z);
  return rc;
}

void xd_dense_keep_message(int code, const char *module, const char *function,
                           char *msg, void *buffer) {
  snprintf(buffer, XD_SOLVER_MSG_MAX, "%s %s (%d): %s", module, function,
           code, msg);
}
