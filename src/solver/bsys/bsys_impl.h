/* crossdyn (private): the beam, wheel and sprung mass as one residual system
 * F(t, y, y') = 0 for IDA (issue #3). Layout of y (n = N - 1 interior nodes):
 *   y[0 .. n-1]    z_p   rail displacement, nodes p = 1..N-1
 *   y[n .. 2n-1]   u_p   rail velocity
 *   y[2n], y[2n+1] z_S, u_S  sprung mass (trivial rows without suspension)
 *   y[2n+2], y[2n+3] z_U, u_U wheel (Hertz contact; trivial rows if rigid)
 * The Jacobian dF/dy + c_j dF/dy' has one fixed sparsity pattern (CSC) for
 * every contact position: rail rows couple within |i - j| <= 3 (bending: 2;
 * the moving contact's four nodes: 3), the vehicle rows and columns are
 * dense over the rail velocity rows. See docs/model.md. */
#ifndef CROSSDYN_BSYS_IMPL_H
#define CROSSDYN_BSYS_IMPL_H

#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>
#include <sundials/sundials_types.h>

#include "crossdyn/contact.h"
#include "crossdyn/geometry.h"
#include "crossdyn/params.h"
#include "crossdyn/solver.h"
#include "crossdyn/vehicle.h"

typedef struct {
  size_t N, n;           /* cells, interior nodes */
  sunindextype nv;       /* 2n + 4 */
  double dx, v, x0;
  const double *m, *eta, *k; /* per node (N + 1): m, eta the rows' r_p m_p,
                                r_p eta_p (M3); k the bed's */
  double *rows;          /* owns m and eta */
  const xd_beam *beam;   /* its mesh (contact weights) */
  double *K0, *K1, *K2;  /* stiffness diagonals over the unknowns */
  xd_vehicle veh;
  const xd_geometry *geom;
  int hertz;             /* 0 rigid, 1 Hertz */
  double C_H;            /* Hertz constant (N/m^1.5) */
  int side;              /* geometry at the kink: -1 left limit, +1 right */
  const char *name;      /* the integrator, for messages ("IDA", "CVODE") */
  /* the tensionless bed (B1-B4; bed_impl.h): rk the rows' r_p k_p, ws the
   * self-weight line, gap the beam's, eps the law's width */
  int tensionless;
  double *rk, *ws;       /* N + 1 each, in rows (owned) */
  const double *gap;
  double eps;
} xd_bsys;

/* Indices of the vehicle unknowns. */
#define XD_IZS(s) ((sunindextype)(2 * (s)->n))
#define XD_IUS(s) ((sunindextype)(2 * (s)->n + 1))
#define XD_IZU(s) ((sunindextype)(2 * (s)->n + 2))
#define XD_IUU(s) ((sunindextype)(2 * (s)->n + 3))

/* What the wheel sees at time t: contact weights (restricted to the
 * unknowns), rail w, its total time derivative, geometry error and its
 * time derivatives along the path. */
typedef struct {
  double x_c;
  long idx[4];      /* unknown index of each weight's node, -1 if fixed */
  double B[4], dB[4], d2B[4];
  double w, wd;     /* rail at the contact and d/dt along the path */
  double zE, zEd, zEdd;
} xd_contact_state;

/* Hertz contact: the penetration delta = z_U - w(x_c) - z_E(x_c) of the
 * wheel into the rail (contact while delta > 0). */
static inline double xd_bsys_penetration(const xd_bsys *s,
                                         const xd_contact_state *c,
                                         const double *y) {
  return y[XD_IZU(s)] - c->w - c->zE;
}

int xd_bsys_init(xd_bsys *s, const xd_params *par, const xd_beam *beam,
                 const xd_geometry *geom, xd_error *err);
void xd_bsys_free(xd_bsys *s);

void xd_bsys_contact(const xd_bsys *s, double t, const double *y,
                     xd_contact_state *c);
/* Contact force F_C (N) and the wheel's displacement from y, y' at t. */
double xd_bsys_contact_force(const xd_bsys *s, double t, const double *y,
                             const double *yp, double *z_U);

/* The tensionless bed's correction added to the rail rows ru (B4). */
void xd_bsys_bed_rows(const xd_bsys *s, const double *z, const double *u,
                      double *ru);

/* F(t, y, y') into r (length nv). */
void xd_bsys_residual(const xd_bsys *s, double t, const double *y,
                      const double *yp, double *r);

/* Number of nonzeros of the pattern, and the pattern itself. */
sunindextype xd_bsys_nnz(const xd_bsys *s);
void xd_bsys_pattern(const xd_bsys *s, sunindextype *colptr,
                     sunindextype *rowind);
/* Values of dF/dy + cj dF/dy' in the pattern (values zeroed first). */
void xd_bsys_jacobian(const xd_bsys *s, double t, double cj, const double *y,
                      const double *yp, const sunindextype *colptr,
                      const sunindextype *rowind, double *values);

/* Initial state (static deflection under F_0 with the contact weights at
 * x_start, or rest) into y; zbuf has N + 1 entries (scratch). */
int xd_bsys_initial_state(const xd_bsys *s, const xd_params *par,
                          const xd_beam *beam, double *y, double *zbuf,
                          xd_error *err);

/* The rigid wheel at the nose kink: its vertical velocity must jump by
 * v * jump (jump = slope of z_E right minus left). Momentum balance over
 * the impulse J (up on the wheel, down on the rail through the weights):
 *   m_U dz_U' = -J,  m_p du_p = J B_p / dx,  dz_U' = sum B_p du_p + v jump,
 * so J = -v jump / (1/m_U + sum B_p^2 / (dx m_p)). Updates the rail
 * velocities in y and returns J (0 for Hertz contact or m_U = 0). */
double xd_bsys_kink_impulse(const xd_bsys *s, double t, double jump,
                            double *y);

/* XD_ERR_SOLVER: "<name>: <what> failed at t = .., contact at x = .. (flag):
 * msg"; frees flag_name (SUNDIALS' *GetReturnFlagName allocates it). */
int xd_bsys_fail(const xd_bsys *s, const char *what, double t,
                 char *flag_name, const char *msg, xd_error *err);
/* The wheel's acceleration d2 z_U / dt2 from the state (yp: the
 * integrator's y', used only for a massless Hertz wheel; may be NULL). */
double xd_bsys_wheel_accel(const xd_bsys *s, double t, const double *y,
                           const double *yp);

/* The time line of a pass: its end, the output interval (solver.
 * output_interval, or dx/v: every node crossing), the number of outputs,
 * and the time of the nose kink with its slope jump (t_kink < 0: none). */
typedef struct {
  double t_end, dt_out, t_kink, jump;
  long n_out;
} xd_bsys_schedule;
void xd_bsys_schedule_of(const xd_bsys *s, const xd_params *par,
                         const xd_beam *beam, const xd_geometry *geom,
                         xd_bsys_schedule *out);

/* Diagonal of dF/dy' for Hertz contact (the constant mass matrix of the
 * ODE form M y' = -F(t, y, 0)), entry i. */
double xd_bsys_mass(const xd_bsys *s, sunindextype i);

/* Point the operations of serial vector v (and of its future clones) at
 * the kernels of bsys_nvec.c, bitwise equal to SUNDIALS' own but compiled
 * with optimisation (Debian's libraries are not). Call it on every vector
 * made by N_VNew_Serial for the integrator (y, y', atol, id, ...) before
 * IDAInit/CVodeInit: operations dispatch on the output vector's table, so
 * IDAGetSolution(.., yp) runs the library's own loops unless yp is done
 * too. 0, or -1 if v is not a serial vector (left unchanged). */
int xd_bsys_nvector_fast(N_Vector v);
/* The same for a CSC matrix of the Jacobian: its zeroing (SUNMatZero) by
 * memset; 0, or -1 if A is not sparse. */
int xd_bsys_matrix_fast(SUNMatrix A);
/* Between these, the linear combinations of the fast vectors wait and are
 * then made together, in blocks (the interpolations of one span read the
 * integrator's history once): the results are those of each alone. Only
 * N_VLinearCombination may be called in between (its outputs are not
 * ready before _end). */
void xd_bsys_lc_batch_begin(void);
void xd_bsys_lc_batch_end(void);

#endif
