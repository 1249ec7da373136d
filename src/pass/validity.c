/* crossdyn: the model's range of validity (issue #24 item 5; docs/cases.md,
 * "Range of validity"): one pass or a lifecycle's passes and settlement
 * against the thresholds of crossdyn/validity.h. */
#include <math.h>
#include <string.h>

#include "crossdyn/validity.h"

static const char *const names[XD_VALIDITY_N] = {
    "mesh", "deflection", "contact_force", "tensile_contact", "settlement"};

const char *xd_validity_name(xd_validity_criterion c) {
  return (unsigned)c < XD_VALIDITY_N ? names[c] : "?";
}

void xd_validity_init(xd_validity *v) {
  memset(v, 0, sizeof *v);
  for (int c = 0; c < XD_VALIDITY_N; ++c)
    v->item[c].t = NAN;
}

/* Keep the worse of the recorded value and this one (larger is worse). */
static void note(xd_validity *v, xd_validity_criterion c, double value,
                 double limit, double x, double t, double cycle) {
  xd_validity_item *it = &v->item[c];
  if (it->exceeded && !(value > it->value)) return;
  *it = (xd_validity_item){1, value, limit, x, t, cycle};
}

/* The largest spacing that resolves the pass: a quarter of the bed's
 * influence length 1/beta, beta = (k/(4 EI))^(1/4) of eq. (1) (the stiffest
 * node gives the shortest length), and a tenth of the dip length lambda_ED
 * when there is a dip (G1). */
/* The bed's influence length 1/beta at its stiffest node. */
static double dx_allowed_bed(const xd_params *p, const xd_pass *pass) {
  double k = p->track.bed_stiffness;
  if (pass->bed_k)
    for (size_t i = 0; i < pass->n_nodes; ++i)
      k = fmax(k, pass->bed_k[i]);
  return 1.0 / pow(k / (4.0 * p->track.bending_stiffness), 0.25);
}

static double dx_allowed(const xd_params *p, const xd_pass *pass) {
  double dx = 0.25 * dx_allowed_bed(p, pass);
  if (p->geometry.dip_depth != 0.0)
    dx = fmin(dx, p->geometry.dip_length / XD_VALIDITY_DIP_CELLS);
  return dx;
}

static void check_deflection(xd_validity *v, const xd_beam *beam,
                             const xd_pass *pass, double cycle) {
  double z = 0.0;
  size_t i_z = 0;
  for (size_t i = 0; i < pass->n_nodes; ++i) {
    double a =
        fmax(fabs(pass->deflection_max[i]), fabs(pass->deflection_min[i]));
    if (isfinite(a) && a > z) z = a, i_z = i;
  }
  if (z > XD_VALIDITY_DEFLECTION_MAX)
    note(v, XD_VALIDITY_DEFLECTION, z, XD_VALIDITY_DEFLECTION_MAX,
         xd_beam_x(beam, i_z), NAN, cycle);
}

static void check_force(xd_validity *v, const xd_pass *pass, const xd_params *p,
                        double cycle) {
  const double F_0 = p->vehicle.wheel_load;
  size_t i_max = 0, i_min = 0;
  for (size_t k = 1; k < pass->n_t; ++k) {
    if (pass->contact_force[k] > pass->contact_force[i_max]) i_max = k;
    if (pass->contact_force[k] < pass->contact_force[i_min]) i_min = k;
  }
  if (pass->n_t == 0) return;
  double F = pass->contact_force[i_max];
  if (F > XD_VALIDITY_FORCE_RATIO * F_0)
    note(v, XD_VALIDITY_FORCE, F, XD_VALIDITY_FORCE_RATIO * F_0,
         pass->x_contact[i_max], pass->t[i_max], cycle);
  double T = -pass->contact_force[i_min];
  if (p->solver.contact == XD_CONTACT_RIGID &&
      T > XD_VALIDITY_TENSILE_TOL * F_0)
    note(v, XD_VALIDITY_TENSILE, T, 0.0, pass->x_contact[i_min], pass->t[i_min],
         cycle);
}

void xd_validity_check_pass(xd_validity *v, const xd_params *params,
                            const xd_beam *beam, const xd_pass *pass,
                            double cycle) {
  double dx = dx_allowed(params, pass);
  if (params->track.dx > dx)
    note(v, XD_VALIDITY_MESH, params->track.dx, dx,
         params->geometry.nose_position, NAN, cycle);
  /* a graded mesh (model-notes M1): its coarse cells, away from the dip,
   * still resolve the influence length */
  const double quarter = 0.25 * dx_allowed_bed(params, pass);
  if (beam && xd_beam_dx_max(beam) > quarter)
    note(v, XD_VALIDITY_MESH, xd_beam_dx_max(beam), quarter, NAN, NAN, cycle);
  check_deflection(v, beam, pass, cycle);
  check_force(v, pass, params, cycle);
}

int xd_validity_check_settlement(xd_validity *v, const double *s,
                                 const double *x, size_t n, double cycle,
                                 xd_error *err) {
  size_t i_s = 0;
  double s_max = 0.0;
  for (size_t i = 0; i < n; ++i)
    if (fabs(s[i]) > s_max) s_max = fabs(s[i]), i_s = i;
  if (s_max > XD_VALIDITY_SETTLEMENT_WARN)
    note(v, XD_VALIDITY_SETTLEMENT, s_max, XD_VALIDITY_SETTLEMENT_WARN, x[i_s],
         NAN, cycle);
  if (s_max > XD_VALIDITY_BALLAST_DEPTH)
    return xd_error_set(err, XD_ERR_SOLVER,
                        "lifecycle: at cycle %.0f the settlement is %.4g m at "
                        "x = %.4g m, deeper than the ballast layer (%.2g m): "
                        "outside the model's range of validity (docs/cases.md, "
                        "\"Range of validity\"): fewer longterm.cycles or a "
                        "smaller settlement rate",
                        cycle, s_max, x[i_s], XD_VALIDITY_BALLAST_DEPTH);
  return XD_OK;
}

void xd_validity_merge(xd_validity *a, const xd_validity *b) {
  for (int c = 0; c < XD_VALIDITY_N; ++c) {
    const xd_validity_item *it = &b->item[c];
    if (it->exceeded)
      note(a, (xd_validity_criterion)c, it->value, it->limit, it->x, it->t,
           it->cycle);
  }
}

int xd_validity_count(const xd_validity *v) {
  int n = 0;
  for (int c = 0; c < XD_VALIDITY_N; ++c)
    n += v->item[c].exceeded != 0;
  return n;
}

/* One criterion's sentence, with its place and, in a lifecycle, its cycle. */
static void sentence(const xd_validity_item *it, xd_validity_criterion c,
                     char *buf, size_t size) {
  char where[96];
  int n = snprintf(where, sizeof where, "at x = %.4g m", it->x);
  if (isfinite(it->t) && n > 0 && (size_t)n < sizeof where)
    n += snprintf(where + n, sizeof where - (size_t)n, ", t = %.4g s", it->t);
  if (it->cycle > 0.0 && n > 0 && (size_t)n < sizeof where)
    snprintf(where + n, sizeof where - (size_t)n, ", cycle %.0f", it->cycle);
  switch (c) {
  case XD_VALIDITY_MESH:
    snprintf(buf, size,
             "a mesh spacing of %.4g m (track.dx, or track.dx_max of a "
             "graded mesh) is coarser than %.4g m (a quarter of the bed's "
             "influence length 1/beta, and for track.dx a tenth of the dip "
             "length): the mesh does not resolve the pass",
             it->value, it->limit);
    break;
  case XD_VALIDITY_DEFLECTION:
    snprintf(buf, size,
             "rail deflection %.4g m %s beyond %.3g m, where a linear bed "
             "no longer holds",
             it->value, where, it->limit);
    break;
  case XD_VALIDITY_FORCE:
    snprintf(buf, size,
             "peak contact force %.4g N %s above %.4g N, %.3g times the "
             "static wheel load",
             it->value, where, it->limit, XD_VALIDITY_FORCE_RATIO);
    break;
  case XD_VALIDITY_TENSILE:
    snprintf(buf, size,
             "tensile rigid contact force %.4g N %s: the wheel would leave "
             "the rail, which solver.contact = rigid cannot represent (use "
             "solver.contact = hertz)",
             -it->value, where);
    break;
  case XD_VALIDITY_SETTLEMENT:
    snprintf(buf, size,
             "settlement %.4g m %s beyond %.3g m, the range the settlement "
             "laws were fitted to",
             it->value, where, it->limit);
    break;
  default:
    buf[0] = '\0';
  }
}

void xd_validity_text(const xd_validity *v, char *buf, size_t size) {
  size_t len = 0;
  if (size) buf[0] = '\0';
  for (int c = 0; c < XD_VALIDITY_N && len + 1 < size; ++c) {
    if (!v->item[c].exceeded) continue;
    char s[512];
    sentence(&v->item[c], (xd_validity_criterion)c, s, sizeof s);
    int n = snprintf(buf + len, size - len, "%s%s: %s", len ? "; " : "",
                     names[c], s);
    if (n < 0) break;
    len += (size_t)n < size - len ? (size_t)n : size - len - 1;
  }
}

void xd_validity_warn(const xd_validity *v, FILE *f) {
  if (!f) return;
  for (int c = 0; c < XD_VALIDITY_N; ++c) {
    if (!v->item[c].exceeded) continue;
    char s[512];
    sentence(&v->item[c], (xd_validity_criterion)c, s, sizeof s);
    fprintf(f, "crossdyn: warning: outside the model's range (%s): %s\n",
            names[c], s);
  }
}
