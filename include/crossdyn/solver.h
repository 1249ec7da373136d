/** @file
 * @brief crossdyn: how a solver of one wheel passage plugs in.
 *
 * A solver is a row of a table (xd_solver_type): its name (the word of
 * `[solver] method`), its capabilities, and a run function. The run
 * function emits what it computes through a sink (xd_sink) that it does not
 * own: series samples with the nodal state, the state or whole integrator
 * steps for the envelopes, field snapshots, contact events, its statistics.
 * The pass results container (pass.h) is the default sink; another sink
 * (a streaming writer, a test's recorder) takes the same calls.
 *
 * Adding a solver: one source file with its run function, one row in
 * src/solver/registry.c (docs/model.md, "Adding a solver", shows the ARKODE
 * row as the example). The capability rules (which contact a solver
 * supports, whether it needs a wheel mass) live in xd_solver_check, which
 * xd_pass_run and the case checks both call. Models: PETSc's TSRegister,
 * SUNDIALS' ops tables, GSL's gsl_odeiv2_step_type. */
#ifndef CROSSDYN_SOLVER_H
#define CROSSDYN_SOLVER_H

#include "crossdyn/export.h"

#include <signal.h>
#include <stddef.h>

#include "crossdyn/beam.h"
#include "crossdyn/error.h"
#include "crossdyn/geometry.h"
#include "crossdyn/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Integrator statistics (adaptive solvers; the fixed-step scheme fills
 * steps and last_step only). */
typedef struct {
  /** @{ steps taken; residual (right-hand side) and Jacobian evaluations,
   * linear solver setups, nonlinear iterations and failures, error test
   * failures, restarts at known events (the nose kink): the integrator's
   * own counters */
  long steps, res_evals, jac_evals, lin_setups, nonlin_iters, nonlin_fails,
      err_test_fails, restarts;
  /** @} */
  double last_step; /**< s */
  int last_order;   /**< the method order of the last step */
} xd_solver_stats;

/** One sample of the series at the contact. */
typedef struct {
  double t;                   /**< s */
  double x_contact;           /**< m */
  double contact_force;       /**< N, positive in compression */
  double wheel_displacement;  /**< z_U (m), downward */
  double rail_displacement;   /**< z_T at the contact (m), downward */
  double sprung_displacement; /**< z_S (m), downward (0 without suspension) */
  double wheel_acceleration;  /**< d2 z_U / dt2 (m/s^2), downward */
} xd_sample;

/** One integrator step as the envelopes see it: for `count` nodes from node
 * `first`, the values and time derivatives at both ends of [t_a, t_a + h]
 * of the displacement z and of the velocity unknown u (arrays indexed
 * from 0 = node `first`). The support load is q = k z + eta u, with
 * q_t = k z_t + eta u_t. */
typedef struct {
  /** @{ the nodes: `count` from node `first` */
  size_t first, count;
  /** @} */
  double h; /**< s */
  /** @{ [0]: t_a, [1]: t_a + h */
  const double *z[2], *z_t[2], *u[2], *u_t[2];
  /** @} */
} xd_pass_span;

/** What a sink does with a solver's results. Nodal arrays have N + 1
 * entries (the beam's nodes, ends included). */
typedef struct {
  /** a series sample with the nodal state z, z_t at its time */
  int (*sample)(void *ctx, const xd_sample *s, const double *z,
                const double *zd, xd_error *err);
  /** one state (fixed-step scheme, a restart) into the envelopes */
  void (*fold_state)(void *ctx, const double *z, const double *zd);
  /** a whole integrator step into the envelopes (adaptive solvers) */
  void (*fold_span)(void *ctx, const xd_pass_span *sp);
  /** a snapshot of the rail at t */
  int (*field)(void *ctx, double t, const double *z, const double *zd,
               xd_error *err);
  /** loss (kind -1) or regain (+1) of contact at t, x */
  int (*event)(void *ctx, double t, double x, int kind, xd_error *err);
  /** the rigid wheel's impulse at the nose kink (N s) and where (m) */
  void (*impulse)(void *ctx, double J, double x);
  /** at the end (also of a failed run): statistics, steps, solver seconds */
  void (*finish)(void *ctx, const xd_solver_stats *st, double wall_time);
} xd_sink_ops;

/** Where a solver's results go: the operations and their context. */
typedef struct {
  const xd_sink_ops *ops; /**< the operations */
  void *ctx;              /**< passed to each operation */
  double field_interval; /**< s: snapshots wanted every this; 0 = none */
  /** a flag (a signal handler's) that, once non-zero, stops the solver
   * with XD_ERR_INTERRUPTED; NULL = never */
  const volatile sig_atomic_t *stop;
} xd_sink;

/** What every solver calls on each new state.
 * @param sink the sink (its stop flag)
 * @param z displacements (n nodes)
 * @param zd velocities (n nodes)
 * @param n nodes
 * @param t time (s)
 * @param x_c contact point (m)
 * @param solver the solver's name, for the message
 * @param err set on failure
 * @return XD_OK; XD_ERR_SOLVER when a value of z, zd is not finite, naming
 *         t, x_c and the node; XD_ERR_INTERRUPTED when the sink's stop flag
 *         is set */
XD_API int xd_sink_check_state(const xd_sink *sink, const double *z,
                               const double *zd, size_t n, double t, double x_c,
                               const char *solver, xd_error *err);

/** Capabilities of a solver. */
enum {
  XD_SOLVER_RIGID = 1u << 0,      /**< rigid contact (the paper's) */
  XD_SOLVER_HERTZ = 1u << 1,      /**< Hertz contact with loss of contact */
  XD_SOLVER_ADAPTIVE = 1u << 2,   /**< error-controlled steps: rtol, atol */
  XD_SOLVER_DENSE = 1u << 3,      /**< dense output: exact envelopes */
  XD_SOLVER_FIXED_STEP = 1u << 4, /**< solver.dt is its step */
  XD_SOLVER_WHEEL_MASS = 1u << 5, /**< needs unsprung_mass > 0 (an ODE with
                                     the wheel's mass on the diagonal) */
  XD_SOLVER_GRADED = 1u << 6,     /**< runs on a graded mesh ([track]
                                     dx_max > dx; model-notes M1-M5) */
  XD_SOLVER_TENSIONLESS = 1u << 7, /**< runs on a tensionless bed ([track]
                                      bed = tensionless; B1-B5) */
  XD_SOLVER_EXACT_BED = 1u << 8    /**< takes the tensionless bed's exact
                                      law (e = 0, an active set; B3), not
                                      the regularised one of [track]
                                      bed_smoothing: the pass's support
                                      load takes e = 0 too */
};

/** A solver's run function: one pass of params on the beam and geometry,
 * its results into sink; XD_OK or an XD_ERR_* code with err set. */
typedef int (*xd_solver_run_fn)(const xd_params *params, const xd_beam *beam,
                                const xd_geometry *geom, xd_sink *sink,
                                xd_error *err);

/** A row of the solver registry. */
typedef struct {
  const char *name;    /**< the case word: `[solver] method = NAME` */
  unsigned caps;       /**< XD_SOLVER_* */
  xd_solver_run_fn run; /**< the solver */
  const char *summary; /**< one line for docs and --help */
} xd_solver_type;

/** The registry: rows in a fixed order (the row's index is the value of
 * `[solver] method` in xd_params; XD_METHOD_* name the first three:
 * newmark-paper, ida, cvode; row 3 is arkode).
 * @return the number of rows */
XD_API size_t xd_solver_count(void);
/** @param index a row index @return the row, or NULL when index >=
 * xd_solver_count() */
XD_API const xd_solver_type *xd_solver_at(size_t index);
/** @param name a case word ("ida", ...) @return its row, or NULL */
XD_API const xd_solver_type *xd_solver_find(const char *name);
/** @param params a resolved case
 * @return the row of params->solver.method (NULL when out of range) */
XD_API const xd_solver_type *xd_solver_of(const xd_params *params);
/** The names in row order, NULL-terminated (the words of the case key). */
extern XD_API const char *const xd_solver_words[];

/** The capability rules, in one place.
 * @param type the solver's row (NULL: an unknown method)
 * @param params the resolved case
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT naming [solver] method (and the key that
 *         conflicts) when the case asks what the solver cannot do */
XD_API int xd_solver_check(const xd_solver_type *type, const xd_params *params,
                           xd_error *err);

#ifdef __cplusplus
}
#endif
#endif
