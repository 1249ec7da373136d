/** @file
 * @brief crossdyn: the underlay's settlement and stiffness over many wheel passages,
 * eq. (34)-(50) of the paper, model-notes K1-K8 and L1-L7.
 *
 * A settlement state holds, per beam node p = 0..N at x_p = p dx:
 *   H      load history max over all passes of the support load q_0 (N/m)
 *   s_T1   plastic settlement c_P1 H (m), eq. (41), (45)
 *   s_T2   viscoplastic settlement (1 - exp(c_P2 c)) s_T1 / 3 (m), (42), (46)
 *   s      total settlement s_T1 + s_T2 (m), (40), (47)
 *   kappa  curvature of the settlement line, smoothed over ell_kappa (1/m);
 *          kappa = -d2s/dx2 > 0 at a trough's centre (K3, K7)
 *   k_T    underlay stiffness for the next pass (N/m^2), eq. (49), K4, K5
 * Settlement is positive downward. Only the evaluated window [x_a, x_b]
 * (K8: the wheel run shrunk by the influence length at each end) is
 * meaningful: kappa is fitted from settlement inside it only, and outside
 * it kappa and k_T are held at their values at the nearest window edge.
 * The equations as implemented: docs/settlement.md. */
#ifndef CROSSDYN_SETTLEMENT_H
#define CROSSDYN_SETTLEMENT_H

#include "crossdyn/export.h"

#include <stddef.h>

#include "crossdyn/beam.h"
#include "crossdyn/error.h"
#include "crossdyn/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The long-term state of the underlay: load history, settlement,
 * curvature and stiffness per node, and the evaluated window. Opaque. */
typedef struct xd_settlement xd_settlement;

/* ---- settlement laws: a law is a row (docs/settlement.md) -------------- */

enum { XD_LAW_FIELDS_MAX = 4 }; /**< a law's own per-node fields, at most */

/** A per-node output field of a law (an HDF5 dataset under /longterm). */
typedef struct {
  /** @{ the dataset's name and its units and long_name attributes */
  const char *name, *units, *long_name;
  /** @} */
} xd_settlement_field;

/** The per-node arrays a law reads and writes (n entries each). H is the
 * load history max(q_0) of eq. (45), kept for every law; s = s_T1 + s_T2;
 * field[k] are the law's own fields. */
typedef struct {
  size_t n; /**< nodes */
  /** @{ load history (N/m), plastic, viscoplastic and total settlement (m) */
  double *H, *s_T1, *s_T2, *s;
  /** @} */
  double *field[XD_LAW_FIELDS_MAX]; /**< the law's own fields */
} xd_settlement_nodes;

/** A settlement law, the way gsl_odeiv2_step_type is a stepper: a name and
 * its operations. The rows are in xd_settlement_laws; a new law is one
 * source file with its row, one line in src/settlement/laws.c, and its
 * keys (params.h, src/io/case_keys.c). */
typedef struct {
  const char *name;      /**< the word of [settlement] law */
  const char *reference; /**< the source of its equation */
  /** 1: the state is the load history H and the cycle count (a restart
   * rebuilds it from H, eq. (45)); 0: the state is s itself */
  int history_state;
  size_t n_fields; /**< its own fields, besides plastic and viscoplastic */
  const xd_settlement_field *fields; /**< n_fields descriptions */
  /** its keys: finite and in range, else a message naming the key */
  int (*check)(const xd_settlement_params *sp, xd_error *err);
  /** s(N) at a fixed support load q (N/m) from s = 0 (m); 0 for q <= 0 */
  double (*closed_form)(const xd_settlement_params *sp, double q, double N);
  /** advance every node from cycle c_prev to c (c >= c_prev) under the
   * support-load envelope q (N/m) of the pass: the settlement of
   * c - c_prev cycles from the load history */
  void (*settle)(const xd_settlement_params *sp, xd_settlement_nodes *nd,
                 const double *q, double c_prev, double c);
  /** the jump controller's check (docs/longterm.md): the settlement (m) by
   * which node i would differ had dN cycles from the state nd been run
   * at q_act instead of the predicted q_pred */
  double (*miss)(const xd_settlement_params *sp, const xd_settlement_nodes *nd,
                 size_t i, double dN, double q_pred, double q_act);
  /** the settlement (m) that follows a load q within one pass: the s0 of
   * the loop's gain (stability.c) */
  double (*one_pass)(const xd_settlement_params *sp, double q);
} xd_settlement_law;

/** The rows, index = xd_settlement_law_id, NULL-terminated; and their
 * names in the same order (the words of the case key). */
extern XD_API const xd_settlement_law *const xd_settlement_laws[];
/** The laws' names, NULL-terminated, in the order of xd_settlement_laws. */
extern XD_API const char *const xd_settlement_law_words[];
/** The number of laws. */
extern XD_API const size_t xd_settlement_num_laws;

/** The law of a [settlement] section.
 * @param sp the section
 * @return the row of sp->law (the paper's for an index out of range) */
XD_API const xd_settlement_law *
xd_settlement_law_of(const xd_settlement_params *sp);

/* ---- pure functions --------------------------------------------------- */

/** Settlement at a fixed support load q (N/m) after c load cycles by the
 * case's law; the paper's is eq. (43):
 * s(c) = c_P1 q (1 + (1 - exp(c_P2 c))/3) (m).
 * @param sp the [settlement] section
 * @param q support load (N/m)
 * @param c load cycles
 * @return s (m); 0 for q <= 0 */
XD_API double xd_settlement_closed_form(const xd_settlement_params *sp,
                                        double q, double c);

/** Underlay stiffness (N/m^2) for settlement s (m) and curvature kappa (1/m),
 * eq. (49) with k_S = k_P = k_B0 (K4) and the clamps of K5:
 * k_T = min(b k_B0 / (2 + a), k_B0/2), a = clamp(1 - s/s_T0, 0, 1),
 * b = max(1 - kappa/kappa_0, 0). b = 0 is a void, k_T = 0.
 * @param sp the [settlement] section
 * @param s settlement (m)
 * @param kappa curvature (1/m)
 * @return k_T (N/m^2) */
XD_API double xd_settlement_stiffness_of(const xd_settlement_params *sp,
                                         double s, double kappa);

/** Tonnage (Mt) carried by `cycles` load cycles: one cycle is one axle
 * passage (L6), cycles * axle_load / 1e9 with axle_load in kg.
 * @param sp the [settlement] section
 * @param cycles load cycles
 * @return Mt */
XD_API double xd_settlement_tonnage(const xd_settlement_params *sp,
                                    double cycles);

/** Influence length 1/beta (m) of the new track, beta = (k/(4 EI))^(1/4)
 * with k = k_B0/3 (50) and EI = bending stiffness (N m^2).
 * @param sp the [settlement] section
 * @param EI bending stiffness (N m^2)
 * @return 1/beta (m) */
XD_API double xd_settlement_influence_length(const xd_settlement_params *sp,
                                             double EI);

/** Smoothed curvature (K7) of the line s (n nodes, spacing dx) from the
 * nodes i_a..i_b only: at each node of the window, a parabola fitted by
 * least squares with the triweight (1 - u^2)^3, u = (x - x_c)/ell, over
 * |x - x_c| < ell; kappa = -(its second derivative). x_c = x_p, except
 * within ell of a window edge, where the fit window is shifted inward to
 * lie in [x_a, x_b] (exact for any parabola up to the edge). Outside the
 * window kappa takes the value at the nearest edge.
 * @param n nodes of s and kappa
 * @param dx their spacing (m)
 * @param s the line (m)
 * @param i_a first node of the window
 * @param i_b last node of the window
 * @param ell the half-width (m); needs ell >= 2 dx and (i_b - i_a) dx >=
 *        2 ell
 * @param kappa n curvatures (1/m)
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT when ell or the window is too short;
 *         XD_ERR_NOMEM */
XD_API int xd_settlement_curvature_of(size_t n, double dx, const double *s,
                                      size_t i_a, size_t i_b, double ell,
                                      double *kappa, xd_error *err);
/** xd_settlement_curvature_of on a graded mesh (model-notes M6): the nodes
 * x and their weights r_j = ell_j / dx (xd_beam_row_weights) in the fit's
 * sums, which stay quadratures of the continuous fit.
 * @param n nodes @param x their positions (m) @param r their weights
 * @param s settlement (m) @param i_a window start @param i_b window end
 * @param ell curvature_length (m) @param kappa n curvatures (1/m)
 * @param err set on failure @return XD_OK or XD_ERR_INPUT */
XD_API int xd_settlement_curvature_on(size_t n, const double *x,
                                      const double *r, const double *s,
                                      size_t i_a, size_t i_b, double ell,
                                      double *kappa, xd_error *err);

/* ---- stability of the coupling loop (docs/longterm.md) ----------------- */

/** F(z), z = kap ell: the smoothed curvature (K7, dx -> 0) of cos(kap x)
 * over kap^2. F(0) = 1; it falls like z^-3 with sign changes.
 * @param z kap ell (-)
 * @return F(z) (-) */
XD_API double xd_settlement_curvature_transfer(double z);

/** T(kap): relative support-load ripple per relative stiffness ripple of
 * wavenumber kap (1/m) for a slow point load on a Winkler beam of stiffness
 * k (N/m^2) and bending stiffness EI (N m^2); T(0) = 1/4, T(inf) = 1.
 * @param kap wavenumber (1/m)
 * @param k bed stiffness (N/m^2)
 * @param EI bending stiffness (N m^2)
 * @return T (-) */
XD_API double xd_settlement_load_transfer(double kap, double k, double EI);

/** The ratchet (45) clips the negative half of a ripple, so the multiplier
 * per pass of the fundamental is |1 - G|/2: the loop is stable for G < 3. */
#define XD_LOOP_GAIN_LIMIT 3.0

/** The linear stability of the coupling loop (xd_settlement_loop_stability). */
typedef struct {
  double settlement;  /**< uniform settled s0 of a new straight track (m) */
  double stiffness;   /**< its k_T (N/m^2) */
  double gain;        /**< max over kap of G = (s0/kappa_0) kap^2 F T */
  double wavelength;  /**< 2 pi / kap at the maximum (m) */
  double curvature_length_min; /**< smallest ell with gain <= the limit (m) */
} xd_settlement_stability;

/** The linear gain of the map s -> kappa -> k_T -> q_0 -> s for a settlement
 * ripple on the settled straight track under the wheel load (N), with the
 * case's curvature_length. A crossing settles more than the straight track
 * (a larger s0), so it needs a longer curvature_length than this bound.
 * @param sp the [settlement] section
 * @param EI bending stiffness (N m^2)
 * @param wheel_load the static wheel load (N)
 * @param out the gain and what it is made of
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_settlement_loop_stability(const xd_settlement_params *sp,
                                        double EI, double wheel_load,
                                        xd_settlement_stability *out,
                                        xd_error *err);

/* ---- the state -------------------------------------------------------- */

/** The evaluated window (K8) of a case: [x_start + m L_i, x_end - m L_i],
 * m = settlement.window_margin, L_i = the influence length above.
 * @param p the resolved case
 * @param x_a the window's start (m)
 * @param x_b its end (m)
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT (naming the keys) if it is shorter than
 *         2 curvature_length */
XD_API int xd_settlement_window(const xd_params *p, double *x_a, double *x_b,
                                xd_error *err);

/** A new track (48), (50): H = s = kappa = 0, k_T = k_B0/3 everywhere.
 * n_nodes = N + 1 nodes of spacing dx; the window [x_a, x_b] (m) snaps
 * inward to nodes and must hold at least 2 ell_kappa.
 * @param sp the [settlement] section
 * @param n_nodes N + 1
 * @param dx node spacing (m)
 * @param x_a the window's start (m)
 * @param x_b its end (m)
 * @param out the new state (xd_settlement_destroy)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_settlement_create(const xd_settlement_params *sp, size_t n_nodes,
                                double dx, double x_a, double x_b,
                                xd_settlement **out, xd_error *err);
/** xd_settlement_create on a beam's mesh, uniform or graded (model-notes
 * M6): the window snaps inward to its nodes; the curvature fit weights each
 * node by its length.
 * @param sp the [settlement] section
 * @param beam the beam (its nodes are copied)
 * @param x_a the window's start (m)
 * @param x_b its end (m)
 * @param out the new state (xd_settlement_destroy)
 * @param err set on failure
 * @return XD_OK, XD_ERR_INPUT or XD_ERR_NOMEM */
XD_API int xd_settlement_create_on(const xd_settlement_params *sp,
                                   const xd_beam *beam, double x_a, double x_b,
                                   xd_settlement **out, xd_error *err);
/** The same from a resolved case: grid from [track], window from
 * xd_settlement_window.
 * @param p the resolved case
 * @param out the new state (xd_settlement_destroy)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_settlement_create_from_params(const xd_params *p,
                                            xd_settlement **out, xd_error *err);
/** Free a state and set *st to NULL (NULL and *st NULL allowed).
 * @param st the handle (*st is freed) */
XD_API void xd_settlement_destroy(xd_settlement **st);

/** Copy the whole state of src into dst (same node count), so that a
 * cycle-jump loop can save and restore it.
 * @param dst the copy
 * @param src the state
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT when the node counts differ */
XD_API int xd_settlement_copy(xd_settlement *dst, const xd_settlement *src,
                              xd_error *err);

/** After pass c (c >= 0 load cycles so far, real-valued for cycle jumps):
 * eq. (45) H = max(H, q_0), (41) s_T1 = c_P1 H, (46) s_T2, (47) s; then the
 * smoothed curvature (K7, K8) and the stiffness for the next pass (49).
 * @param st the state
 * @param q_0 the pass's support-load envelope (xd_pass.support_load_max,
 *        N/m), finite
 * @param n its entries (the state's n_nodes)
 * @param c load cycles so far
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT (n differs, a value not finite); another
 *         XD_ERR_* code otherwise */
XD_API int xd_settlement_update(xd_settlement *st, const double *q_0, size_t n,
                                double c, xd_error *err);

/** A restart (xd_longterm_run): the state after cycle c from the load
 * history H and the settlement s of a snapshot (n entries each). A law
 * whose state is H (the paper's) rebuilds everything from H and c, as
 * xd_settlement_update from a new track (s may then be NULL); the others
 * take s as it is.
 * @param st the state
 * @param H the snapshot's load history (N/m)
 * @param s its settlement (m), or NULL for a law whose state is H
 * @param n entries of H and s (the state's n_nodes)
 * @param c the snapshot's cycle
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_settlement_restore(xd_settlement *st, const double *H,
                                 const double *s, size_t n, double c,
                                 xd_error *err);

/** The jump check of node i (the law's miss): the settlement (m) by which
 * dN cycles from state st at the load q_act would differ from the same at
 * the predicted q_pred.
 * @param st the state
 * @param i the node
 * @param dN cycles of the jump
 * @param q_pred the predicted support load (N/m)
 * @param q_act the actual one (N/m)
 * @return the difference (m) */
XD_API double xd_settlement_jump_miss(const xd_settlement *st, size_t i,
                                      double dN, double q_pred, double q_act);

/** @param st the state @return its law */
XD_API const xd_settlement_law *
xd_settlement_law_of_state(const xd_settlement *st);
/** @param st the state @param k a field of its law (k < n_fields)
 * @return the field's n_nodes values */
XD_API const double *xd_settlement_law_field(const xd_settlement *st, size_t k);

/** Write k_T into the beam's bed stiffness (xd_beam_stiffness). The beam
 * must have the state's node count and dx.
 * @param st the state
 * @param beam the beam
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT when the grids differ */
XD_API int xd_settlement_apply(const xd_settlement *st, xd_beam *beam,
                               xd_error *err);

/** The wheel's path under L7 (`settlement.settlement_in_geometry`): s
 * held at its values at the window's edge nodes outside [i_a, i_b] (the
 * settlement line, K8); with `on` that line, with `rail` the rail's line
 * over the bed settled by it (xd_beam_rest_line, with the bed stiffness the
 * beam holds: call xd_settlement_apply first); with `gap` the straight
 * line through s at the window's edges (xd_settlement_gap opens the rest
 * under the rail); with `off` zeros.
 * @param sp the [settlement] section (its settlement_in_geometry)
 * @param beam the beam of the pass
 * @param i_a the window's first node
 * @param i_b its last node
 * @param s the settlement (m), n_nodes of the beam
 * @param path the path (m, downward), n_nodes; may not alias s for `rail`
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_settlement_path(const xd_settlement_params *sp,
                              const xd_beam *beam, size_t i_a, size_t i_b,
                              const double *s, double *path, xd_error *err);

/** The gap under the rail (B5): the [track]'s prescribed void, plus with
 * `settlement_in_geometry = gap` the settlement s (held outside the window)
 * less the straight line through its values at the window's edges (that
 * line is the wheel's path, xd_settlement_path: the track follows it).
 * @param sp the [settlement] section @param t the [track] section
 * @param beam the beam of the pass (its gap is set)
 * @param i_a the window's first node @param i_b its last node
 * @param s the settlement (m), n_nodes of the beam
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_settlement_gap(const xd_settlement_params *sp,
                             const xd_track_params *t, xd_beam *beam,
                             size_t i_a, size_t i_b, const double *s,
                             xd_error *err);

/** @param st the state @return the number of nodes, N + 1 */
XD_API size_t xd_settlement_num_nodes(const xd_settlement *st);
/** @param st the state @return the node spacing (m) */
XD_API double xd_settlement_dx(const xd_settlement *st);
/** @param st the state @return c of the last update (load cycles) */
XD_API double
xd_settlement_cycles(const xd_settlement *st);
/** The window's nodes.
 * @param st the state
 * @param i_a its first node
 * @param i_b its last node (inclusive) */
XD_API void xd_settlement_window_nodes(const xd_settlement *st, size_t *i_a,
                                       size_t *i_b);
/** @name Read-only views of the per-node arrays (n_nodes entries each)
 * @{ */
/** @param st the state @return the load history H (N/m) */
XD_API const double *xd_settlement_history(const xd_settlement *st);
/** @param st the state @return the plastic settlement s_T1 (m) */
XD_API const double *xd_settlement_plastic(const xd_settlement *st);
/** @param st the state @return the viscoplastic settlement s_T2 (m) */
XD_API const double *
xd_settlement_viscoplastic(const xd_settlement *st);
/** @param st the state @return the total settlement s (m) */
XD_API const double *xd_settlement_total(const xd_settlement *st);
/** The settlement line as the model uses it: s inside the window, held at
 * the edge value outside (for the wheel's path under L7).
 * @param st the state
 * @return the line (m) */
XD_API const double *xd_settlement_line(const xd_settlement *st);
/** @param st the state @return the smoothed curvature kappa (1/m) */
XD_API const double *
xd_settlement_curvature(const xd_settlement *st);
/** @param st the state @return the stiffness k_T for the next pass (N/m^2) */
XD_API const double *xd_settlement_stiffness(const xd_settlement *st);
/** @} */

#ifdef __cplusplus
}
#endif
#endif
