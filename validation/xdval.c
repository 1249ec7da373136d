/* crossdyn validation: shared helpers (closed forms, root finder, runners,
 * report plumbing). See xdval.h. */
#include "xdval.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>


double xdv_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- anchor 1 ----------------------------------------------------------- */
double xdv_beta(double k, double EI) { return pow(k / (4.0 * EI), 0.25); }
double xdv_vcr(double k, double EI, double m) {
  return pow(4.0 * k * EI / (m * m), 0.25);
}
double xdv_hetenyi_w(double P, double k, double EI, double x) {
  double b = xdv_beta(k, EI), s = b * fabs(x);
  return P * b / (2.0 * k) * exp(-s) * (cos(s) + sin(s));
}

/* ---- polynomial roots --------------------------------------------------- */
static double complex horner(size_t n, const double complex *c, double complex z,
                             double complex *dp, double *scale) {
  double complex p = c[n], d = 0.0;
  double sc = cabs(c[n]);
  for (size_t i = n; i-- > 0;) {
    d = d * z + p;
    p = p * z + c[i];
    sc = sc * cabs(z) + cabs(c[i]);
  }
  if (dp) *dp = d;
  if (scale) *scale = sc;
  return p;
}

double xdv_poly_roots(size_t n, const double complex *c, double complex *z) {
  if (n == 0 || n > 8 || c[n] == 0.0) return -1.0;
  /* starting points on a circle of the Cauchy-type radius, off the axes */
  double R = 0.0;
  for (size_t i = 0; i < n; ++i) R = fmax(R, pow(cabs(c[i] / c[n]), 1.0 / (double)(n - i)));
  R = fmax(R, 1e-3);
  for (size_t i = 0; i < n; ++i)
    z[i] = R * cexp(I * (2.0 * M_PI * (double)i / (double)n + 0.4));
  for (int it = 0; it < 500; ++it) {
    double change = 0.0;
    for (size_t i = 0; i < n; ++i) {
      double complex dp, p = horner(n, c, z[i], &dp, NULL);
      if (p == 0.0) continue;
      double complex ratio = p / dp, sum = 0.0;
      for (size_t j = 0; j < n; ++j)
        if (j != i) sum += 1.0 / (z[i] - z[j]);
      double complex w = ratio / (1.0 - ratio * sum); /* Aberth step */
      z[i] -= w;
      change = fmax(change, cabs(w) / fmax(cabs(z[i]), 1e-300));
    }
    if (change < 1e-15) break;
  }
  double worst = 0.0;
  for (size_t i = 0; i < n; ++i) {
    for (int it = 0; it < 3; ++it) { /* Newton polishing */
      double complex dp, p = horner(n, c, z[i], &dp, NULL);
      if (dp != 0.0) z[i] -= p / dp;
    }
    double sc;
    double complex p = horner(n, c, z[i], NULL, &sc);
    worst = fmax(worst, cabs(p) / sc);
  }
  return worst;
}

int xdv_csolve(size_t n, double complex *A, double complex *b) {
  if (n > 8) return -1;
  for (size_t k = 0; k < n; ++k) {
    size_t piv = k;
    for (size_t i = k + 1; i < n; ++i)
      if (cabs(A[i * n + k]) > cabs(A[piv * n + k])) piv = i;
    if (cabs(A[piv * n + k]) == 0.0) return -1;
    if (piv != k) {
      for (size_t j = 0; j < n; ++j) {
        double complex t = A[k * n + j];
        A[k * n + j] = A[piv * n + j], A[piv * n + j] = t;
      }
      double complex t = b[k];
      b[k] = b[piv], b[piv] = t;
    }
    for (size_t i = k + 1; i < n; ++i) {
      double complex f = A[i * n + k] / A[k * n + k];
      for (size_t j = k; j < n; ++j) A[i * n + j] -= f * A[k * n + j];
      b[i] -= f * b[k];
    }
  }
  for (size_t k = n; k-- > 0;) {
    double complex s = b[k];
    for (size_t j = k + 1; j < n; ++j) s -= A[k * n + j] * b[j];
    b[k] = s / A[k * n + k];
  }
  return 0;
}

/* ---- anchor 2 ----------------------------------------------------------- */
static double complex moving_wc(const xdv_moving *mv, double s) {
  if (s >= 0.0) return mv->A[0] * cexp(mv->g[0] * s) + mv->A[1] * cexp(mv->g[1] * s);
  return mv->A[2] * cexp(mv->g[2] * s) + mv->A[3] * cexp(mv->g[3] * s);
}
double xdv_moving_w(const xdv_moving *mv, double s) { return creal(moving_wc(mv, s)); }
double xdv_moving_w_imag(const xdv_moving *mv, double s) {
  return cimag(moving_wc(mv, s));
}

/* Golden-section refinement of an extremum of sign*w on [a, c]. */
static double golden(const xdv_moving *mv, double a, double c, double sign) {
  const double r = 0.5 * (sqrt(5.0) - 1.0);
  double x1 = c - r * (c - a), x2 = a + r * (c - a);
  double f1 = sign * xdv_moving_w(mv, x1), f2 = sign * xdv_moving_w(mv, x2);
  for (int it = 0; it < 200 && c - a > 1e-13; ++it) {
    if (f1 > f2) {
      c = x2, x2 = x1, f2 = f1;
      x1 = c - r * (c - a), f1 = sign * xdv_moving_w(mv, x1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + r * (c - a), f2 = sign * xdv_moving_w(mv, x2);
    }
  }
  return 0.5 * (a + c);
}

double xdv_moving_decay_length(const xdv_moving *mv, int side, double eps) {
  /* |w| <= (|A1| + |A2|) e^{-sigma |s|}, sigma the slowest decay rate */
  const double complex *g = side > 0 ? mv->g : mv->g + 2;
  const double complex *A = side > 0 ? mv->A : mv->A + 2;
  double sigma = fmin(fabs(creal(g[0])), fabs(creal(g[1])));
  double amp = cabs(A[0]) + cabs(A[1]);
  return log(amp / eps) / sigma;
}

int xdv_moving_init(double alpha, double b, xdv_moving *mv) {
  memset(mv, 0, sizeof *mv);
  mv->alpha = alpha, mv->b = b;
  /* g^4 + 4 a^2 g^2 - 8 a b g + 4 = 0 */
  double complex c[5] = {4.0, -8.0 * alpha * b, 4.0 * alpha * alpha, 0.0, 1.0};
  double complex z[4];
  mv->residual = xdv_poly_roots(4, c, z);
  if (mv->residual < 0.0 || mv->residual > 1e-12) return -1;
  for (int i = 1; i < 4; ++i) /* sort by real part */
    for (int j = i; j > 0 && creal(z[j]) < creal(z[j - 1]); --j) {
      double complex t = z[j];
      z[j] = z[j - 1], z[j - 1] = t;
    }
  if (!(creal(z[1]) < -1e-12 && creal(z[2]) > 1e-12)) return -1;
  memcpy(mv->g, z, sizeof z);
  /* continuity of w, w', w'' and the jump 8 of w''' at s = 0 */
  double complex M[16], rhs[4] = {0.0, 0.0, 0.0, 8.0};
  for (int r = 0; r < 4; ++r)
    for (int j = 0; j < 4; ++j)
      M[r * 4 + j] = (j < 2 ? 1.0 : -1.0) * cpow(z[j], (double)r);
  if (xdv_csolve(4, M, rhs) != 0) return -1;
  memcpy(mv->A, rhs, sizeof rhs);
  /* extrema: scan [-S, S] then refine */
  double S = fmax(xdv_moving_decay_length(mv, +1, 1e-8),
                  xdv_moving_decay_length(mv, -1, 1e-8));
  const double h = 1e-3;
  double smax = 0.0, smin = 0.0, wmax = -INFINITY, wmin = INFINITY;
  for (double s = -S; s <= S; s += h) {
    double w = xdv_moving_w(mv, s);
    if (w > wmax) wmax = w, smax = s;
    if (w < wmin) wmin = w, smin = s;
  }
  mv->s_max = golden(mv, smax - h, smax + h, +1.0);
  mv->w_max = xdv_moving_w(mv, mv->s_max);
  mv->s_min = golden(mv, smin - h, smin + h, -1.0);
  mv->w_min = xdv_moving_w(mv, mv->s_min);
  return 0;
}

/* ---- anchor 3 ----------------------------------------------------------- */
void xdv_fryba_init(double L, double EI, double m, double P, double v,
                    int n_modes, xdv_fryba *f) {
  f->L = L, f->EI = EI, f->m = m, f->P = P, f->v = v, f->n_modes = n_modes;
  f->omega = M_PI * v / L;
  f->omega1 = (M_PI / L) * (M_PI / L) * sqrt(EI / m);
  f->alpha = v / ((M_PI / L) * sqrt(EI / m));
  f->w0 = 2.0 * P * L * L * L / (pow(M_PI, 4) * EI);
}

double xdv_fryba_term(int n, double alpha, double omega, double omega1,
                      double t, double tol) {
  double dn = (double)n, th = dn * omega * t;
  if (fabs(alpha - dn) < tol) return (sin(th) - th * cos(th)) / (2.0 * pow(dn, 4));
  double omega_n = dn * dn * omega1;
  return (sin(th) - (alpha / dn) * sin(omega_n * t)) /
         (dn * dn * (dn * dn - alpha * alpha));
}

double xdv_fryba_w(const xdv_fryba *f, double x, double t) {
  double sum = 0.0;
  for (int n = 1; n <= f->n_modes; ++n)
    sum += xdv_fryba_term(n, f->alpha, f->omega, f->omega1, t, 1e-9) *
           sin((double)n * M_PI * x / f->L);
  return f->w0 * sum;
}

/* ---- passes ------------------------------------------------------------- */
xd_params xdv_paper_params(double length, double dx, double speed) {
  xd_params p;
  memset(&p, 0, sizeof p);
  snprintf(p.name, sizeof p.name, "validation");
  p.track = (xd_track_params){.length = length, .dx = dx,
                              .bending_stiffness = XDV_EI,
                              .mass_per_length = XDV_M,
                              .bed_stiffness = XDV_K,
                              .bed_viscosity = XDV_ETA,
                              .boundary = XD_BOUNDARY_SIMPLY_SUPPORTED};
  p.vehicle = (xd_vehicle_params){.wheel_load = XDV_F0,
                                  .unsprung_mass = XDV_MU, .speed = speed,
                                  .x_start = 5.0, .x_end = length - 5.0,
                                  .suspension_frequency = 1.5,
                                  .suspension_damping_ratio = 0.1,
                                  .gravity = 9.81};
  p.geometry.nose_position = 0.5 * length;
  p.geometry.dip_length = 2.0;
  p.geometry.wear_length = 0.5;
  p.geometry.wear_offset = 0.1;
  p.solver.method = XD_METHOD_NEWMARK_PAPER;
  p.solver.dt = dx / speed;
  p.solver.initial_state = XD_INIT_STATIC;
  p.solver.rtol = 1e-6;
  p.solver.atol = 1e-9;
  p.solver.atol_velocity = 1e-4;
  p.solver.max_order = 2;
  p.vehicle.wheel_radius = 0.46;
  p.output.every = 1;
  return p;
}

xd_params xdv_moving_force_params(double length, double dx, double EI,
                                  double m, double k, double c, double P,
                                  double v, double x_start, double x_end) {
  xd_params p = xdv_paper_params(length, dx, v);
  p.track.bending_stiffness = EI;
  p.track.mass_per_length = m;
  p.track.bed_stiffness = k;
  p.track.bed_viscosity = c;
  p.vehicle.wheel_load = P;
  p.vehicle.unsprung_mass = 0.0;
  p.vehicle.suspension_frequency = 0.0;
  p.vehicle.x_start = x_start;
  p.vehicle.x_end = x_end;
  p.geometry.dip_depth = 0.0;
  p.geometry.nose_position = 0.5 * length;
  return p;
}

void xdv_use_ida(xd_params *p, double rtol, double atol, double atol_v) {
  p->solver.method = XD_METHOD_IDA;
  p->solver.rtol = rtol;
  p->solver.atol = atol;
  p->solver.atol_velocity = atol_v;
  p->solver.max_order = 2;
  p->solver.output_interval = 0.0;
}

int xdv_run_pass(const xd_params *p, xdv_run *r) {
  xd_error err;
  xd_error_clear(&err);
  memset(r, 0, sizeof *r);
  double t0 = xdv_now();
  int rc = xd_beam_create_from_params(&p->track, &r->beam, &err);
  if (rc == XD_OK) rc = xd_geometry_create(&p->geometry, "validation", &r->geom, &err);
  if (rc == XD_OK)
    rc = xd_pass_create(xd_beam_num_nodes(r->beam), &r->pass, &err);
  if (rc == XD_OK) rc = xd_pass_run(p, r->beam, r->geom, r->pass, &err);
  r->wall = xdv_now() - t0;
  if (rc != XD_OK) fprintf(stderr, "pass failed (%d): %s\n", rc, err.msg);
  return rc;
}

void xdv_run_free(xdv_run *r) {
  xd_pass_destroy(&r->pass);
  xd_geometry_destroy(&r->geom);
  xd_beam_destroy(&r->beam);
}

size_t xdv_node(double x, double dx) { return (size_t)floor(x / dx + 0.5); }

/* ---- output ------------------------------------------------------------- */
int xdv_mkdir_p(const char *path) {
  char buf[4096];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *q = buf + 1; *q; ++q) {
    if (*q != '/') continue;
    *q = '\0';
    if (mkdir(buf, 0775) != 0 && errno != EEXIST) return -1;
    *q = '/';
  }
  if (mkdir(buf, 0775) != 0 && errno != EEXIST) return -1;
  return 0;
}

FILE *xdv_open(const char *dir, const char *name) {
  char path[4096 + 256];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  if (!f) fprintf(stderr, "cannot write %s: %s\n", path, strerror(errno));
  return f;
}

int xdv_plot(const char *src_dir, const char *study, const char *dir) {
  char cmd[8192 + 512];
  snprintf(cmd, sizeof cmd,
           "/usr/bin/python3 '%s/postprocess/plot_validation.py' %s '%s'",
           src_dir, study, dir);
  int rc = system(cmd);
  if (rc != 0) fprintf(stderr, "warning: plotting failed (%d): %s\n", rc, cmd);
  return rc;
}

size_t xdv_nonfinite(const double *v, size_t n) {
  size_t c = 0;
  for (size_t i = 0; i < n; ++i)
    if (!isfinite(v[i])) ++c;
  return c;
}

int xdv_case_params(const char *path, const char *const *sets, size_t n,
                    xd_params *p) {
  xd_case *c = NULL;
  xd_error err;
  xd_error_clear(&err);
  int rc = xd_case_load_file(path, &c, &err);
  for (size_t i = 0; rc == XD_OK && i < n; ++i) rc = xd_case_set(c, sets[i], &err);
  if (rc == XD_OK) rc = xd_case_resolve(c, p, NULL, &err);
  if (rc != XD_OK) fprintf(stderr, "case %s: %s\n", path, err.msg);
  xd_case_destroy(&c);
  return rc;
}
