/* crossdyn converge: one pass per value of dx, dt or rtol, one HDF5 file
 * per run, and a CSV, a Markdown table and (with postprocess/
 * plot_converge.py) a log-log PNG of the differences and observed orders.
 *
 *   crossdyn converge [CASE] --dx LIST | --dt LIST | --rtol LIST
 *                     [--set section.key=value]... [-o PREFIX]
 *                     [--no-plot] [--quiet]
 *
 * LIST: comma-separated values, bare numbers in SI (m, s) or quantities
 * with units ("40 mm,20 mm,10 mm"), at least three, sorted. The method is
 * documented in docs/convergence.md. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli/cli_impl.h"
#include "cli/converge.h"
#include "crossdyn/crossdyn.h"


static const char cv_usage[] =
    "usage: crossdyn converge [CASE] (--dx LIST | --dt LIST | --rtol LIST)\n"
    "                         [--set section.key=value]... [-o PREFIX]\n"
    "                         [--no-plot] [--quiet]\n"
    "  LIST      comma-separated, sorted, >= 3 values; bare numbers are SI\n"
    "            (m, s), or give units: --dx \"40 mm,20 mm,10 mm\"\n"
    "  --dx      grid spacings (each a multiple of the finest; halve dx)\n"
    "  --dt      time steps of newmark-paper\n"
    "  --rtol    IDA tolerances; atol and atol_velocity scale with rtol\n"
    "  -o PREFIX writes PREFIX-<key><value>.h5 per run, PREFIX.csv,\n"
    "            PREFIX.md and PREFIX.png (default: <case name>-converge)\n"
    "  --no-plot skip the PNG (postprocess/plot_converge.py)\n";

typedef enum { CV_DX = 0, CV_DT = 1, CV_RTOL = 2 } cv_kind;
static const char *const cv_option[] = {"--dx", "--dt", "--rtol"};
static const char *const cv_key[] = {"track.dx", "solver.dt", "solver.rtol"};
static const char *const cv_tag[] = {"dx", "dt", "rtol"};
static const char *const cv_si[] = {"m", "s", ""};

typedef struct {
  const char *case_path, *prefix, *list_text;
  const char **sets;
  int n_sets, quiet, plot, kind;
  char *cmdline;
} cv_args;

typedef struct {
  double h, dx, dt, rtol, x0, x1;
  size_t n_nodes;
  double *q, *w; /* support_load_max, deflection_max */
  double *x;     /* the nodes (a graded mesh's are not k dx) */
  int graded;    /* M4: norms over the fine zone's shared nodes */
  double f0, f1; /* the fine zone */
  double peak_F, peak_F_x, peak_F_t, q_max, q_max_x, w_max, J, wall, cpu;
  xd_solver_stats st;
  xd_cv_norms dq, dw, sq, sw; /* vs the finest; vs the next finer run */
  char file[1024];
} cv_run;

static double clock_s(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
static double now_s(void) { return clock_s(CLOCK_MONOTONIC); }
static double cpu_s(void) { return clock_s(CLOCK_PROCESS_CPUTIME_ID); }



static int parse(int argc, char **argv, cv_args *a) {
  a->kind = -1;
  a->plot = 1;
  for (int i = 2; i < argc; ++i) {
    const char *s = argv[i];
    int k = -1;
    for (int j = 0; j < 3; ++j)
      if (strcmp(s, cv_option[j]) == 0) k = j;
    if (k >= 0) {
      if (a->kind >= 0) return xd_cli_usage("give one list only", s, cv_usage);
      if (i + 1 >= argc) return xd_cli_usage("a list is needed after", s, cv_usage);
      a->kind = k;
      a->list_text = argv[++i];
    } else if (strcmp(s, "--set") == 0 || strcmp(s, "-s") == 0) {
      if (i + 1 >= argc)
        return xd_cli_usage("--set needs section.key=value", NULL, cv_usage);
      a->sets[a->n_sets++] = argv[++i];
    } else if (strncmp(s, "--set=", 6) == 0) {
      a->sets[a->n_sets++] = s + 6;
    } else if (strcmp(s, "-o") == 0 || strcmp(s, "--output") == 0) {
      if (i + 1 >= argc) return xd_cli_usage("-o needs a prefix", NULL, cv_usage);
      a->prefix = argv[++i];
    } else if (strcmp(s, "--no-plot") == 0) {
      a->plot = 0;
    } else if (strcmp(s, "--quiet") == 0 || strcmp(s, "-q") == 0) {
      a->quiet = 1;
    } else if (s[0] == '-' && s[1]) {
      return xd_cli_usage("unknown option", s, cv_usage);
    } else if (!a->case_path) {
      a->case_path = s;
    } else {
      return xd_cli_usage("more than one case file given", s, cv_usage);
    }
  }
  if (a->kind < 0) return xd_cli_usage("give --dx, --dt or --rtol", NULL, cv_usage);
  return 0;
}

/* The --set assignment of one list item (a bare number gets the SI unit). */
static void item_assignment(int kind, const char *item, char *buf,
                            size_t n) {
  double v = 0.0;
  if (xd_cv_is_bare_number(item, &v) && cv_si[kind][0])
    snprintf(buf, n, "%s=%s %s", cv_key[kind], item, cv_si[kind]);
  else
    snprintf(buf, n, "%s=%s", cv_key[kind], item);
}

/* M4: on a graded mesh a dx refinement is the mapped one: dx_max and
 * grading - 1 scale with dx, so that the spacing function keeps its shape. */
static int set_mapped(xd_case *c, const xd_params *base, xd_params *p,
                      xd_error *err) {
  const double s = p->track.dx / base->track.dx;
  char buf[128];
  snprintf(buf, sizeof buf, "track.dx_max=%.17g m", base->track.dx_max * s);
  XD_TRY(xd_case_set(c, buf, err));
  snprintf(buf, sizeof buf, "track.grading=%.17g",
           1.0 + (base->track.grading - 1.0) * s);
  XD_TRY(xd_case_set(c, buf, err));
  return xd_case_resolve(c, p, NULL, err);
}

/* load -> --set -> the item's set (and scaled atol for rtol) -> resolve */
static int load_item(const cv_args *a, const char *item, const xd_params *base,
                     xd_case **c, xd_params *p, xd_error *err) {
  *c = NULL;
  XD_TRY(a->case_path ? xd_case_load_file(a->case_path, c, err)
                      : xd_case_load_default(c, err));
  for (int i = 0; i < a->n_sets; ++i) XD_TRY(xd_case_set(*c, a->sets[i], err));
  char buf[256];
  if (item) {
    item_assignment(a->kind, item, buf, sizeof buf);
    XD_TRY(xd_case_set(*c, buf, err));
  }
  if (item && a->kind == CV_RTOL && base) {
    double v = 0.0;
    if (!xd_cv_is_bare_number(item, &v) || !(v > 0.0))
      return xd_error_set(err, XD_ERR_INPUT,
                          "--rtol: '%s' is not a positive number", item);
    double s = v / base->solver.rtol;
    snprintf(buf, sizeof buf, "solver.atol=%.17g m", base->solver.atol * s);
    XD_TRY(xd_case_set(*c, buf, err));
    snprintf(buf, sizeof buf, "solver.atol_velocity=%.17g m/s",
             base->solver.atol_velocity * s);
    XD_TRY(xd_case_set(*c, buf, err));
  }
  XD_TRY(xd_case_resolve(*c, p, item ? NULL : stderr, err));
  if (item && a->kind == CV_DX && base && !xd_track_mesh_is_uniform(&base->track))
    XD_TRY(set_mapped(*c, base, p, err));
  return XD_OK;
}

static double swept_value(int kind, const xd_params *p) {
  return kind == CV_DX ? p->track.dx
         : kind == CV_DT ? p->solver.dt
                         : p->solver.rtol;
}

/* Resolve every item (values in SI) and check the list and the method. */
static int prepare(const cv_args *a, xd_cv_list *l, xd_params *base,
                   xd_error *err) {
  xd_case *c = NULL;
  int rc = load_item(a, NULL, NULL, &c, base, err);
  xd_case_destroy(&c);
  XD_TRY(rc);
  const xd_solver_type *type = xd_solver_of(base);
  int newmark = type && (type->caps & XD_SOLVER_FIXED_STEP);
  if (a->kind == CV_DT && !newmark)
    return xd_error_set(err, XD_ERR_INPUT,
                        "--dt: solver.dt is the step of the fixed-step "
                        "newmark-paper only; this case runs an adaptive "
                        "solver (sweep --rtol instead)");
  if (a->kind == CV_RTOL && newmark)
    return xd_error_set(err, XD_ERR_INPUT,
                        "--rtol: newmark-paper has no tolerance; set "
                        "solver.method=ida or sweep --dt");
  XD_TRY(xd_cv_split(a->list_text, l, err));
  for (size_t i = 0; i < l->n; ++i) {
    xd_params p;
    rc = load_item(a, l->item[i], base, &c, &p, err);
    xd_case_destroy(&c);
    if (rc != XD_OK)
      return xd_error_context(err, "%s value %zu of %zu ('%s')",
                              cv_option[a->kind], i + 1, l->n, l->item[i]);
    l->value[i] = swept_value(a->kind, &p);
  }
  XD_TRY(xd_cv_check(l, 3, cv_option[a->kind], err));
  if (a->kind == CV_DX) {
    for (size_t i = 0; i + 1 < l->n; ++i) {
      double r = l->value[i] / l->value[i + 1];
      if (fabs(r - round(r)) > 1e-6 * r)
        return xd_error_set(err, XD_ERR_INPUT,
                            "--dx: %g m is not a whole multiple of the next "
                            "finer %g m, so its nodes are not nodes of the "
                            "finer grids (halve dx)",
                            l->value[i], l->value[i + 1]);
    }
  }
  return XD_OK;
}

static void summarise(cv_run *r, const xd_pass *ps, const xd_params *p) {
  r->x0 = p->vehicle.x_start, r->x1 = p->vehicle.x_end;
  r->dx = p->track.dx, r->dt = p->solver.dt, r->rtol = p->solver.rtol;
  r->peak_F = -INFINITY, r->q_max = -INFINITY, r->w_max = -INFINITY;
  for (size_t i = 0; i < ps->n_t; ++i)
    if (ps->contact_force[i] > r->peak_F) {
      r->peak_F = ps->contact_force[i];
      r->peak_F_x = ps->x_contact[i], r->peak_F_t = ps->t[i];
    }
  for (size_t k = 0; k < ps->n_nodes; ++k) {
    double x = r->x[k];
    r->q[k] = ps->support_load_max[k], r->w[k] = ps->deflection_max[k];
    if (x < r->x0 - 1e-9 * r->dx || x > r->x1 + 1e-9 * r->dx) continue;
    if (r->q[k] > r->q_max) r->q_max = r->q[k], r->q_max_x = x;
    if (r->w[k] > r->w_max) r->w_max = r->w[k];
  }
  r->J = ps->nose_impulse, r->wall = ps->wall_time, r->st = ps->stats;
  if (r->st.steps == 0) r->st.steps = ps->n_steps;
}

/* One pass: beam, geometry, pass, HDF5 file. */
static int run_one(const cv_args *a, const char *item, const xd_params *base,
                   cv_run *r, xd_error *err) {
  xd_case *c = NULL;
  xd_params p;
  xd_beam *beam = NULL;
  xd_geometry *geom = NULL;
  xd_pass *ps = NULL;
  xd_output *out = NULL;
  int rc = load_item(a, item, base, &c, &p, err);
  if (rc == XD_OK) rc = xd_beam_create_from_params(&p.track, &beam, err);
  if (rc == XD_OK)
    rc = xd_beam_load_gap_table(beam, &p.track, xd_case_source(c), NULL, 0,
                                err);
  if (rc == XD_OK)
    rc = xd_geometry_create(&p.geometry, xd_case_source(c), &geom, err);
  if (rc == XD_OK) {
    xd_geometry_set_cycles(geom, p.geometry.wear_cycles);
    r->n_nodes = xd_beam_num_nodes(beam);
    r->q = xd_calloc(3 * r->n_nodes, sizeof *r->q, err);
    rc = r->q ? XD_OK : XD_ERR_NOMEM;
    r->w = r->q ? r->q + r->n_nodes : NULL;
    r->x = r->q ? r->q + 2 * r->n_nodes : NULL;
    if (r->x)
      memcpy(r->x, xd_beam_nodes(beam), r->n_nodes * sizeof *r->x);
    r->graded = !xd_beam_is_uniform(beam);
    r->f0 = p.track.fine_start, r->f1 = p.track.fine_end;
  }
  if (rc == XD_OK) rc = xd_pass_create(r->n_nodes, &ps, err);
  if (rc == XD_OK)
    rc = xd_cli_create_output(r->file, c, NULL, &p, beam, geom, a->cmdline,
                              &out, err);
  double c0 = cpu_s();
  if (rc == XD_OK) rc = xd_pass_run(&p, beam, geom, ps, err);
  r->cpu = cpu_s() - c0;
  if (rc == XD_OK) rc = xd_output_write_pass(out, "/pass", ps, err);
  if (rc == XD_OK) rc = xd_output_close(&out, err);
  xd_output_abort(&out, 0); /* a failed run leaves no file */
  if (rc == XD_OK) summarise(r, ps, &p);
  xd_pass_destroy(&ps);
  xd_geometry_destroy(&geom);
  xd_beam_destroy(&beam);
  xd_case_destroy(&c);
  if (rc != XD_OK)
    xd_error_context(err, "converge: the run %s = %s (%s)", cv_option[a->kind],
                     item, r->file);
  return rc;
}

/* The norms of a - b on a graded mesh: at a's nodes in [x0, x1] and in the
 * fine zone, whose nodes b shares (multiples of dx, M1). */
static void graded_diff(const cv_run *a, const double *va, const cv_run *b,
                        const double *vb, xd_cv_norms *out) {
  memset(out, 0, sizeof *out);
  const double lo = fmax(a->x0, a->f0), hi = fmin(a->x1, a->f1);
  const double eps = 1e-9 * a->dx;
  double sum = 0.0;
  size_t j = 0;
  for (size_t p = 0; p < a->n_nodes; ++p) {
    double x = a->x[p];
    if (x < lo - eps || x > hi + eps) continue;
    while (j + 1 < b->n_nodes && b->x[j] < x - eps) ++j;
    if (fabs(b->x[j] - x) > eps || !isfinite(va[p]) || !isfinite(vb[j])) {
      out->skipped++;
      continue;
    }
    double d = va[p] - vb[j];
    sum += d * d;
    out->linf = fmax(out->linf, fabs(d));
    out->ref = fmax(out->ref, fabs(vb[j]));
    out->n_used++;
  }
  out->l2 = sqrt(a->dx * sum);
}

static int compare(cv_run *r, size_t n, xd_error *err) {
  const cv_run *f = &r[n - 1];
  if (f->graded) {
    for (size_t i = 0; i < n; ++i) {
      graded_diff(&r[i], r[i].q, f, f->q, &r[i].dq);
      graded_diff(&r[i], r[i].w, f, f->w, &r[i].dw);
      if (i + 1 == n) break;
      graded_diff(&r[i], r[i].q, &r[i + 1], r[i + 1].q, &r[i].sq);
      graded_diff(&r[i], r[i].w, &r[i + 1], r[i + 1].w, &r[i].sw);
    }
    return XD_OK;
  }
  for (size_t i = 0; i < n; ++i) {
    XD_TRY(xd_cv_grid_diff(r[i].q, r[i].n_nodes, r[i].dx, f->q, f->n_nodes,
                           f->dx, r[i].x0, r[i].x1, &r[i].dq, err));
    XD_TRY(xd_cv_grid_diff(r[i].w, r[i].n_nodes, r[i].dx, f->w, f->n_nodes,
                           f->dx, r[i].x0, r[i].x1, &r[i].dw, err));
    if (i + 1 == n) break;
    const cv_run *g = &r[i + 1];
    XD_TRY(xd_cv_grid_diff(r[i].q, r[i].n_nodes, r[i].dx, g->q, g->n_nodes,
                           g->dx, r[i].x0, r[i].x1, &r[i].sq, err));
    XD_TRY(xd_cv_grid_diff(r[i].w, r[i].n_nodes, r[i].dx, g->w, g->n_nodes,
                           g->dx, r[i].x0, r[i].x1, &r[i].sw, err));
  }
  return XD_OK;
}

/* Orders, per row i: scalars from runs i-2, i-1, i; norms against the
 * finest from e_{i-1}/e_i; successive norms from d_{i-1}/d_i, d_i =
 * |run i - run i+1|. NaN where undefined. */
typedef struct {
  double F, q, w, J, dq2, dqm, dw2, dwm, sq2, sqm, sw2, swm;
} cv_orders;

static cv_orders orders_at(const cv_run *r, size_t n, size_t i) {
  cv_orders o;
  double *v = &o.F;
  for (size_t k = 0; k < sizeof o / sizeof o.F; ++k) v[k] = NAN;
  if (i >= 2) {
    const cv_run *a = &r[i - 2], *b = &r[i - 1], *c = &r[i];
    o.F = xd_cv_order3(a->peak_F, b->peak_F, c->peak_F, a->h, b->h, c->h);
    o.q = xd_cv_order3(a->q_max, b->q_max, c->q_max, a->h, b->h, c->h);
    o.w = xd_cv_order3(a->w_max, b->w_max, c->w_max, a->h, b->h, c->h);
    o.J = xd_cv_order3(a->J, b->J, c->J, a->h, b->h, c->h);
  }
  if (i >= 1 && i + 1 < n) {
    const cv_run *a = &r[i - 1], *b = &r[i];
    o.dq2 = xd_cv_order2(a->dq.l2, b->dq.l2, a->h, b->h);
    o.dqm = xd_cv_order2(a->dq.linf, b->dq.linf, a->h, b->h);
    o.dw2 = xd_cv_order2(a->dw.l2, b->dw.l2, a->h, b->h);
    o.dwm = xd_cv_order2(a->dw.linf, b->dw.linf, a->h, b->h);
    o.sq2 = xd_cv_order2(a->sq.l2, b->sq.l2, a->h, b->h);
    o.sqm = xd_cv_order2(a->sq.linf, b->sq.linf, a->h, b->h);
    o.sw2 = xd_cv_order2(a->sw.l2, b->sw.l2, a->h, b->h);
    o.swm = xd_cv_order2(a->sw.linf, b->sw.linf, a->h, b->h);
  }
  return o;
}

static int write_csv(const char *path, int kind, const cv_run *r, size_t n,
                     xd_error *err) {
  FILE *f = fopen(path, "w");
  if (!f)
    return xd_error_set(err, XD_ERR_IO, "converge: cannot write '%s'", path);
  fprintf(f, "param,value,dx,dt,rtol,nodes,steps,res_evals,jac_evals,"
             "lin_setups,err_test_fails,wall_time,cpu_time,peak_contact_force,"
             "peak_force_x,peak_force_t,max_support_load,max_support_load_x,"
             "max_deflection,nose_impulse,q_l2,q_max,q_ref,w_l2,w_max,w_ref,"
             "q_succ_l2,q_succ_max,w_succ_l2,w_succ_max,p_peak_force,"
             "p_max_support_load,p_max_deflection,p_nose_impulse,p_q_l2,"
             "p_q_max,p_w_l2,p_w_max,p_q_succ_l2,p_q_succ_max,p_w_succ_l2,"
             "p_w_succ_max,x_start,x_end,file\n");
  for (size_t i = 0; i < n; ++i) {
    const cv_run *x = &r[i];
    cv_orders o = orders_at(r, n, i);
    double sq2 = i + 1 < n ? x->sq.l2 : NAN, sqm = i + 1 < n ? x->sq.linf : NAN;
    double sw2 = i + 1 < n ? x->sw.l2 : NAN, swm = i + 1 < n ? x->sw.linf : NAN;
    fprintf(f, "%s,%.10g,%.10g,%.10g,%.10g,%zu,%ld,%ld,%ld,%ld,%ld,%.6g,%.6g,",
            cv_tag[kind], x->h, x->dx, x->dt, x->rtol, x->n_nodes, x->st.steps,
            x->st.res_evals, x->st.jac_evals, x->st.lin_setups,
            x->st.err_test_fails, x->wall, x->cpu);
    fprintf(f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,", x->peak_F,
            x->peak_F_x, x->peak_F_t, x->q_max, x->q_max_x, x->w_max, x->J);
    fprintf(f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,",
            x->dq.l2, x->dq.linf, x->dq.ref, x->dw.l2, x->dw.linf, x->dw.ref,
            sq2, sqm, sw2, swm);
    fprintf(f, "%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,",
            o.F, o.q, o.w, o.J, o.dq2, o.dqm, o.dw2, o.dwm, o.sq2, o.sqm,
            o.sw2, o.swm);
    fprintf(f, "%.10g,%.10g,%s\n", x->x0, x->x1, x->file);
  }
  int bad = ferror(f);
  if (fclose(f) != 0 || bad)
    return xd_error_set(err, XD_ERR_IO, "converge: write error on '%s'",
                        path);
  return XD_OK;
}

static void fmt_h(int kind, double h, char *buf, size_t n) {
  if (kind == CV_DX) snprintf(buf, n, "%g mm", 1e3 * h);
  else if (kind == CV_DT) snprintf(buf, n, "%.4g us", 1e6 * h);
  else snprintf(buf, n, "%g", h);
}

static void fmt_p(double p, char *buf, size_t n) {
  if (isfinite(p)) snprintf(buf, n, "%.2f", p);
  else snprintf(buf, n, "-");
}

static void write_md(FILE *f, const char *title, int kind, const cv_run *r,
                     size_t n) {
  char h[64];
  fprintf(f, "%s\n\n", title);
  fprintf(f, "| %s | nodes | steps | cpu (s) | peak F_C (kN) | at x (m) | "
             "max q (kN/m) | max w (mm) | J (N s) | \\|dq\\|_2 (kN/m m^1/2) | "
             "\\|dq\\|_max (kN/m) | \\|dw\\|_max (um) |\n",
          cv_tag[kind]);
  fprintf(f, "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < n; ++i) {
    const cv_run *x = &r[i];
    fmt_h(kind, x->h, h, sizeof h);
    fprintf(f, "| %s | %zu | %ld | %.3g | %.2f | %.3f | %.3f | %.4f | %.2f | "
               "%.4g | %.4g | %.4g |\n",
            h, x->n_nodes, x->st.steps, x->cpu, 1e-3 * x->peak_F,
            x->peak_F_x, 1e-3 * x->q_max, 1e3 * x->w_max, x->J,
            1e-3 * x->dq.l2, 1e-3 * x->dq.linf, 1e6 * x->dw.linf);
  }
  fprintf(f, "\nObserved orders (scalars: three successive runs; "
             "norms: e_{i-1}/e_i against the finest, and successive "
             "differences d_{i-1}/d_i):\n\n");
  fprintf(f, "| runs | p(F_C) | p(max q) | p(max w) | p(J) | p\\|dq\\|_2 | "
             "p\\|dq\\|_max | p\\|dw\\|_2 | p\\|dw\\|_max | p(succ q, 2) | "
             "p(succ q, max) | p(succ w, max) |\n");
  fprintf(f, "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (size_t i = 1; i < n; ++i) {
    cv_orders o = orders_at(r, n, i);
    double v[11] = {o.F, o.q, o.w, o.J, o.dq2, o.dqm, o.dw2, o.dwm,
                    o.sq2, o.sqm, o.swm};
    char a[64], b[64];
    fmt_h(kind, r[i - 1].h, a, sizeof a);
    fmt_h(kind, r[i].h, b, sizeof b);
    if (i >= 2) {
      char c0[64];
      fmt_h(kind, r[i - 2].h, c0, sizeof c0);
      fprintf(f, "| %s, %s, %s |", c0, a, b);
    } else {
      fprintf(f, "| %s, %s |", a, b);
    }
    for (int k = 0; k < 11; ++k) {
      char pb[32];
      fmt_p(v[k], pb, sizeof pb);
      fprintf(f, " %s |", pb);
    }
    fprintf(f, "\n");
  }
}

/* postprocess/plot_converge.py (xd_cli_find_script). */
static int find_script(char *buf, size_t n) {
  return xd_cli_find_script("plot_converge.py", buf, n);
}

static void plot(const char *csv, const char *png, const char *title,
                 int quiet) {
  char script[2048];
  if (!find_script(script, sizeof script)) {
    fprintf(stderr, "crossdyn: warning: postprocess/plot_converge.py not "
                    "found (set CROSSDYN_POSTPROCESS); no PNG\n");
    return;
  }
  const char *py = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3"
                                                         : "python3";
  fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    execlp(py, py, script, csv, "-o", png, "--title", title, (char *)NULL);
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) ||
      WEXITSTATUS(status) != 0)
    fprintf(stderr, "crossdyn: warning: %s %s failed; the CSV and the "
                    "Markdown are written, the PNG is not\n", py, script);
  else if (!quiet)
    printf("wrote %s\n", png);
}

static int finish(const cv_args *a, const char *prefix, const char *name,
                  cv_run *r, size_t n, xd_error *err) {
  XD_TRY(compare(r, n, err));
  char path[1100], png[1100], title[512];
  snprintf(path, sizeof path, "%s.csv", prefix);
  XD_TRY(write_csv(path, a->kind, r, n, err));
  snprintf(title, sizeof title, "%s: convergence in %s", name,
           cv_tag[a->kind]);
  char md[1100];
  snprintf(md, sizeof md, "%s.md", prefix);
  FILE *f = fopen(md, "w");
  if (!f)
    return xd_error_set(err, XD_ERR_IO, "converge: cannot write '%s'", md);
  char head[600];
  snprintf(head, sizeof head, "#### %s\n\n`%s`", title, a->cmdline);
  write_md(f, head, a->kind, r, n);
  if (fclose(f) != 0)
    return xd_error_set(err, XD_ERR_IO, "converge: write error on '%s'", md);
  if (!a->quiet) {
    printf("\n");
    write_md(stdout, title, a->kind, r, n);
    printf("\nwrote %s, %s\n", path, md);
  }
  if (a->plot) {
    snprintf(png, sizeof png, "%s.png", prefix);
    plot(path, png, title, a->quiet);
  }
  return XD_OK;
}

static int converge(cv_args *a, xd_error *err) {
  xd_cv_list l;
  xd_params base;
  XD_TRY(prepare(a, &l, &base, err));
  char prefix[900];
  if (a->prefix) snprintf(prefix, sizeof prefix, "%s", a->prefix);
  else snprintf(prefix, sizeof prefix, "%s-converge", base.name);
  cv_run *r = xd_calloc(l.n, sizeof *r, err);
  if (!r) return XD_ERR_NOMEM;
  int rc = XD_OK;
  for (size_t i = 0; rc == XD_OK && i < l.n; ++i) {
    r[i].h = l.value[i];
    snprintf(r[i].file, sizeof r[i].file, "%s-%s%g.h5", prefix,
             cv_tag[a->kind], l.value[i]);
    double t0 = now_s();
    rc = run_one(a, l.item[i], &base, &r[i], err);
    if (rc == XD_OK && !a->quiet)
      printf("%s = %-10s peak F_C %8.2f kN  max q %7.3f kN/m  steps %8ld  "
             "%6.2f s  %s\n",
             cv_tag[a->kind], l.item[i], 1e-3 * r[i].peak_F,
             1e-3 * r[i].q_max, r[i].st.steps, now_s() - t0, r[i].file);
    fflush(stdout);
  }
  if (rc == XD_OK) rc = finish(a, prefix, base.name, r, l.n, err);
  for (size_t i = 0; i < l.n; ++i) free(r[i].q);
  free(r);
  return rc;
}

int xd_cli_converge(int argc, char **argv) {
  for (int i = 2; i < argc; ++i)
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      fputs(cv_usage, stdout);
      return 0;
    }
  cv_args a;
  memset(&a, 0, sizeof a);
  a.sets = calloc((size_t)argc, sizeof *a.sets);
  a.cmdline = xd_cli_join_args(argc, argv);
  if (!a.sets || !a.cmdline) {
    free(a.sets), free(a.cmdline);
    fprintf(stderr, "crossdyn: error: out of memory\n");
    return 1;
  }
  int code = parse(argc, argv, &a);
  if (code == 0) {
    xd_error err;
    xd_error_clear(&err);
    code = converge(&a, &err) == XD_OK ? 0 : xd_cli_fail(&err);
  }
  free(a.sets);
  free(a.cmdline);
  return code;
}
