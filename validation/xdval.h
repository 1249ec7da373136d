/* crossdyn validation: shared helpers of the studies in validation/.
 *
 * The closed forms of anchors 1-3 (docs/model-notes.md, "Validation
 * anchors") are implemented here, in the validation code, never in the
 * solver; plus a small complex polynomial root finder (Aberth-Ehrlich with
 * Newton polishing) for the characteristic quartic of anchor 2, runners for
 * a pass built by hand, and report/CSV/plot plumbing. */
#ifndef XDVAL_H
#define XDVAL_H

#include <complex.h>
#include <stddef.h>
#include <stdio.h>

#include "crossdyn/contact.h" /* not in crossdyn.h */
#include "crossdyn/crossdyn.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Table 1 of the paper in SI, written out by hand (not read from a case). */
#define XDV_F0 1.0e5   /* N */
#define XDV_MU 2000.0  /* kg */
#define XDV_M 480.0    /* kg/m */
#define XDV_EI 2.44e7  /* N m^2 */
#define XDV_K 1.6e7    /* N/m^2 */
#define XDV_ETA 1.67e5 /* N s/m^2 */

double xdv_now(void); /* monotonic wall clock (s) */

/* ---- anchor 1: Hetenyi, static point load on an infinite Winkler beam ---- */
double xdv_beta(double k, double EI);                 /* (k/(4EI))^(1/4) */
double xdv_vcr(double k, double EI, double m);        /* (4kEI/m^2)^(1/4) */
double xdv_hetenyi_w(double P, double k, double EI, double x);

/* ---- polynomial roots ---------------------------------------------------- */
/* All n roots of sum_{i=0..n} c[i] z^i (c[n] != 0, n <= 8) by Aberth-Ehrlich
 * iteration and Newton polishing. Returns the largest |p(z)| / sum |c_i||z|^i
 * over the roots (a backward-error measure), or -1 on failure. */
double xdv_poly_roots(size_t n, const double complex *c, double complex *z);

/* Solve the n x n complex system A x = b (row-major, n <= 8) by Gaussian
 * elimination with partial pivoting; A and b are overwritten. Returns 0, or
 * -1 when singular. */
int xdv_csolve(size_t n, double complex *A, double complex *b);

/* ---- anchor 2: constant force moving on a damped Winkler beam ----------- */
typedef struct {
  double alpha, b;        /* v/v_cr, c/c_cr */
  double complex g[4];    /* roots sorted by real part: g[0], g[1] ahead
                             (Re < 0), g[2], g[3] behind (Re > 0) */
  double complex A[4];
  double residual;        /* backward error of the roots */
  double s_max, w_max;    /* argmax and max of w(s) (w normalised by w0) */
  double s_min, w_min;    /* argmin and min */
} xdv_moving;

/* Roots, constants, max and min. Returns 0, or -1 (roots on the imaginary
 * axis, singular system). */
int xdv_moving_init(double alpha, double b, xdv_moving *mv);
/* w(s)/w0 with s = beta (x - v t) (s >= 0 ahead of the load). */
double xdv_moving_w(const xdv_moving *mv, double s);
/* The imaginary part of the sum (should vanish; a check). */
double xdv_moving_w_imag(const xdv_moving *mv, double s);
/* Distance (in s) beyond which |w| < eps ahead (side > 0) or behind. */
double xdv_moving_decay_length(const xdv_moving *mv, int side, double eps);

/* ---- anchor 3: Fryba, constant force crossing a simply supported beam ---- */
typedef struct {
  double L, EI, m, P, v;
  double alpha, omega, omega1, w0; /* w0 = 2 P L^3 / (pi^4 EI) */
  int n_modes;
} xdv_fryba;
void xdv_fryba_init(double L, double EI, double m, double P, double v,
                    int n_modes, xdv_fryba *f);
/* w(x, t) (m) while the force is on the span, 0 <= v t <= L. */
double xdv_fryba_w(const xdv_fryba *f, double x, double t);
/* One modal term [sin(n w t) - (a/n) sin(w_n t)]/(n^2 (n^2 - a^2)), with the
 * resonant limit (sin th - th cos th)/(2 n^4) when |a - n| < tol. */
double xdv_fryba_term(int n, double alpha, double omega, double omega1,
                      double t, double tol);

/* ---- passes built by hand ----------------------------------------------- */
/* Table 1's track and wheel (the tests' xd_paper_params, copied): beam of
 * length L, spacing dx, speed v, SS ends, suspension 1.5 Hz, nose at L/2. */
xd_params xdv_paper_params(double length, double dx, double speed);

/* A constant force P moving on a uniform bed (m_U = 0, no suspension, no
 * geometry error), newmark-paper by default. */
xd_params xdv_moving_force_params(double length, double dx, double EI,
                                  double m, double k, double c, double P,
                                  double v, double x_start, double x_end);

/* Set the IDA solver with the given tolerances (max order 2, output at node
 * crossings). */
void xdv_use_ida(xd_params *p, double rtol, double atol, double atol_v);

typedef struct {
  xd_beam *beam;
  xd_geometry *geom;
  xd_pass *pass;
  double wall; /* s, whole run including set-up */
} xdv_run;

/* Build beam + geometry from p and run a pass; on failure prints the error
 * to stderr and returns its code. */
int xdv_run_pass(const xd_params *p, xdv_run *r);
void xdv_run_free(xdv_run *r);

/* Resolve the case file path with the KEY=VALUE overrides sets[0..n-1]
 * into *p; prints the message and returns nonzero on error. */
int xdv_case_params(const char *path, const char *const *sets, size_t n,
                    xd_params *p);

/* Index of the node nearest to x on a grid of spacing dx. */
size_t xdv_node(double x, double dx);

/* ---- output ------------------------------------------------------------- */
int xdv_mkdir_p(const char *path);
/* fopen of dir/name for writing; prints the failure. */
FILE *xdv_open(const char *dir, const char *name);
/* Run /usr/bin/python3 <src>/postprocess/plot_validation.py study dir.
 * Returns the exit status (a warning is printed when it fails). */
int xdv_plot(const char *src_dir, const char *study, const char *dir);

/* Count of non-finite values among n. */
size_t xdv_nonfinite(const double *v, size_t n);

#endif
