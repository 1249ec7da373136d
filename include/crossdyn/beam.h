/** @file
 * @brief crossdyn: the rail as a finite-difference Euler-Bernoulli beam on a
 * viscoelastic bed, eq. (1)-(4), (10)-(13).
 *
 * Nodes p = 0..N at x_p = p dx (N = L/dx cells). The end nodes carry z = 0;
 * the unknowns are the interior nodes 1..N-1. Per node: mass per length m,
 * bed stiffness k, bed viscosity eta and bending stiffness EI (S1). The
 * bending operator is (EI z_xx)_xx discretised as moments at the nodes,
 * which reduces to the 5-point stencil (3) for constant EI; the boundaries
 * (S2) enter through ghost nodes: simply supported z_{-1} = -z_1,
 * clamped z_{-1} = +z_1. */
#ifndef CROSSDYN_BEAM_H
#define CROSSDYN_BEAM_H

#include "crossdyn/export.h"

#include <stddef.h>

#include "crossdyn/error.h"
#include "crossdyn/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The rail as a finite-difference beam: N + 1 nodes x_p = p dx and the
 * per-node fields (mass, bed stiffness and viscosity, EI). Opaque. */
typedef struct xd_beam xd_beam;

/** A beam of n_cells cells of length dx, all fields zero.
 * @param n_cells N, the number of cells
 * @param dx cell length (m)
 * @param bc end conditions
 * @param out the new beam (xd_beam_destroy)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_beam_create(size_t n_cells, double dx, xd_boundary bc,
                          xd_beam **out, xd_error *err);
/** A beam from [track]: checks that dx divides length into whole cells and
 * fills uniform fields.
 * @param t the resolved [track] section
 * @param out the new beam (xd_beam_destroy)
 * @param err set on failure
 * @return XD_OK, XD_ERR_INPUT (dx does not divide the length) or
 *         XD_ERR_NOMEM */
XD_API int xd_beam_create_from_params(const xd_track_params *t, xd_beam **out,
                                      xd_error *err);
/** A beam on given nodes (uniform or graded; model-notes M1-M5), all
 * fields zero. The finest spacing is its dx.
 * @param n_cells N
 * @param x N + 1 increasing node positions (m; copied)
 * @param bc end conditions
 * @param out the new beam (xd_beam_destroy)
 * @param err set on failure
 * @return XD_OK, XD_ERR_INPUT (nodes not increasing) or XD_ERR_NOMEM */
XD_API int xd_beam_create_mesh(size_t n_cells, const double *x, xd_boundary bc,
                               xd_beam **out, xd_error *err);
/** The nodes of [track]'s mesh (M1): x_p = p dx when the mesh is uniform
 * (dx_max = dx, or a fine zone over the whole track), else the fine zone at
 * dx and the spacing growing smoothly to dx_max outside it, no two
 * neighbouring cells further apart in length than `grading` (M2).
 * @param t the resolved [track] section
 * @param x the N + 1 nodes (malloc'ed; free)
 * @param n_cells N
 * @param err set on failure
 * @return XD_OK, XD_ERR_INPUT or XD_ERR_NOMEM */
XD_API int xd_track_mesh(const xd_track_params *t, double **x, size_t *n_cells,
                         xd_error *err);
/** @param t the resolved [track] section @return N, the cells of its mesh
 * (the uniform count when the mesh cannot be built) */
XD_API size_t xd_track_mesh_cells(const xd_track_params *t);
/** @param t the resolved [track] section @return 1 when its mesh is
 * uniform */
XD_API int xd_track_mesh_is_uniform(const xd_track_params *t);

/** Free a beam and set *b to NULL (NULL and *b NULL allowed).
 * @param b the handle (*b is freed) */
XD_API void xd_beam_destroy(xd_beam **b);

/** @param b the beam @return N + 1, the number of nodes (ends included) */
XD_API size_t xd_beam_num_nodes(const xd_beam *b);
/** @param b the beam @return the grid spacing dx (m): the finest on a
 * graded mesh */
XD_API double xd_beam_dx(const xd_beam *b);
/** @param b the beam @return the coarsest spacing (m; dx when uniform) */
XD_API double xd_beam_dx_max(const xd_beam *b);
/** @param b the beam @return 1 when x_p = p dx (today's grid) */
XD_API int xd_beam_is_uniform(const xd_beam *b);
/** @param b the beam @return the N + 1 node positions (m) */
XD_API const double *xd_beam_nodes(const xd_beam *b);
/** The row weights r_p = ell_p / dx of the rail's equations (M3): ell_p =
 * (h_{p-1} + h_p) / 2 is the length node p stands for; 1 on a uniform grid.
 * The mass, damping and bed rows of node p carry r_p; the bending rows are
 * xd_beam_stiffness_diagonals'.
 * @param b the beam @return N + 1 weights */
XD_API const double *xd_beam_row_weights(const xd_beam *b);
/** The cell [x_i, x_{i+1}] holding x, clamped to 0..N-1.
 * @param b the beam @param x position (m) @return i */
XD_API size_t xd_beam_cell(const xd_beam *b, double x);
/** The mesh coordinate xi(x) (node p at xi = p) and its derivatives: x/dx on
 * a uniform grid, the natural cubic spline through (x_p, p) on a graded one
 * (C2; M5).
 * @param b the beam @param x position (m)
 * @param xi the coordinate @param dxi d xi/dx (1/m) @param d2xi (1/m^2) */
XD_API void xd_beam_coordinate(const xd_beam *b, double x, double *xi,
                               double *dxi, double *d2xi);
/** @param b the beam @return the end conditions */
XD_API xd_boundary xd_beam_boundary(const xd_beam *b);
/** @param b the beam @param p node index (0..N) @return x_p (m; p dx on a
 * uniform grid) */
XD_API double xd_beam_x(const xd_beam *b, size_t p);

/** @name Per-node fields (N + 1 entries each), writable: the bed a pass sees
 * @{ */
/** @param b the beam @return the mass per length m (kg/m) */
XD_API double *xd_beam_mass(xd_beam *b);
/** @param b the beam @return the bed stiffness k (N/m^2) */
XD_API double *xd_beam_stiffness(xd_beam *b);
/** @param b the beam @return the bed viscosity eta (N s/m^2) */
XD_API double *xd_beam_viscosity(xd_beam *b);
/** @param b the beam @return the bending stiffness EI (N m^2) */
XD_API double *xd_beam_ei(xd_beam *b);
/** @} */
/** @name The same fields read-only
 * @{ */
/** @param b the beam @return the mass per length m (kg/m) */
XD_API const double *xd_beam_mass_c(const xd_beam *b);
/** @param b the beam @return the bed stiffness k (N/m^2) */
XD_API const double *xd_beam_stiffness_c(const xd_beam *b);
/** @param b the beam @return the bed viscosity eta (N s/m^2) */
XD_API const double *xd_beam_viscosity_c(const xd_beam *b);
/** @param b the beam @return the bending stiffness EI (N m^2) */
XD_API const double *xd_beam_ei_c(const xd_beam *b);
/** @} */

/** Set every node's fields to the same values.
 * @param b the beam
 * @param m mass per length (kg/m)
 * @param k bed stiffness (N/m^2)
 * @param eta bed viscosity (N s/m^2)
 * @param EI bending stiffness (N m^2) */
XD_API void xd_beam_set_uniform(xd_beam *b, double m, double k, double eta,
                                double EI);

/** Bending operator only, (EI z_xx)_xx at nodes 1..N-1 (N/m per m of beam).
 * @param b the beam
 * @param z N + 1 displacements (m; z[0] and z[N] used as given)
 * @param out N + 1 values: out[p] for p = 1..N-1, out[0] = out[N] = 0 */
XD_API void xd_beam_apply_bending(const xd_beam *b, const double *z,
                                  double *out);

/** Stiffness matrix K (bending + diag k) of the interior unknowns
 * i = p - 1 = 0..N-2 as three diagonals of the symmetric pentadiagonal:
 * d0[i] = K(i,i), d1[i] = K(i,i+1), d2[i] = K(i,i+2) (N-1 entries each,
 * trailing ones zero). Units N/m^2 per m (line load per displacement).
 * On a graded mesh the rows are scaled by r_p (M3): K = G^T diag(c) G +
 * diag(r k), symmetric; the load of a row is then F w_p / dx for a point
 * force F with weight w_p, as on a uniform grid.
 * @param b the beam
 * @param d0 N - 1 main diagonal entries
 * @param d1 N - 1 first super-diagonal entries
 * @param d2 N - 1 second super-diagonal entries
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_beam_stiffness_diagonals(const xd_beam *b, double *d0, double *d1,
                                       double *d2, xd_error *err);

/** The node nearest to x (the paper's operation vector delta, eq. (7)).
 * @param b the beam
 * @param x position (m)
 * @return the node index, clamped to 1..N-1 */
XD_API size_t xd_beam_nearest_node(const xd_beam *b, double x);

/** Static deflection under a point load shared by n_load nodes:
 * K z = P/dx sum w_i e_{node_i}.
 * @param b the beam
 * @param n_load number of loaded nodes
 * @param nodes their indices (1..N-1)
 * @param w their weights (sum 1)
 * @param P the load (N, downward)
 * @param z N + 1 deflections (m, downward; ends zero)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_beam_static(const xd_beam *b, size_t n_load, const size_t *nodes,
                          const double *w, double P, double *z, xd_error *err);

/** @name The tensionless bed (docs/model.md, "Tensionless bed", B1-B5)
 * @{ */
/** The bed's law: bilateral (the default of xd_beam_create: k z + eta z_t)
 * or tensionless, k f(w - g) + eta h z_t with f the max(0, .) regularised
 * over eps (B1, B3), the rail hanging under its weight q over the gap g
 * (xd_beam_gap; zero from create).
 * @param b the beam @param tensionless 0 bilateral, 1 tensionless
 * @param q the hanging weight per length (N/m, >= 0)
 * @param eps the regularisation width (m; 0 = the exact law) */
XD_API void xd_beam_set_bed(xd_beam *b, int tensionless, double q,
                            double eps);
/** @param b the beam @return 1 when its bed is tensionless */
XD_API int xd_beam_is_tensionless(const xd_beam *b);
/** @param b the beam @return the hanging weight per length q (N/m) */
XD_API double xd_beam_hanging_load(const xd_beam *b);
/** @param b the beam @return the regularisation width (m) */
XD_API double xd_beam_bed_smoothing(const xd_beam *b);
/** @param b the beam @return the gap under the rail, N + 1 values (m,
 * >= 0), writable */
XD_API double *xd_beam_gap(xd_beam *b);
/** @param b the beam @return the gap, read-only */
XD_API const double *xd_beam_gap_c(const xd_beam *b);
/** The prescribed gap at the beam's nodes: the void of [track]
 * (void_start, void_end, void_depth, void_shape; B5) plus the measured gap
 * table loaded by xd_beam_load_gap_table (B6), if any.
 * @param b the beam @param t the resolved [track] section
 * @param g N + 1 gap values (m) */
XD_API void xd_beam_void_gap(const xd_beam *b, const xd_track_params *t,
                             double *g);
/** Load [track] gap_table (B6) into a tensionless beam: the table (x, g >=
 * 0, linear between its points, its end values held beyond) at the nodes,
 * added by xd_beam_void_gap from now on, and the beam's gap reset to it.
 * No-op when t names no table.
 * @param b the beam @param t the resolved [track] section
 * @param case_file names the case in messages
 * @param text the table's bytes (e.g. embedded in an output file), or NULL
 *        to read the file t->gap_table names
 * @param len their number
 * @param err set on failure
 * @return XD_OK, XD_ERR_INPUT (the table cannot be read or is bad, naming
 *         the case, the key and the line) or XD_ERR_NOMEM */
XD_API int xd_beam_load_gap_table(xd_beam *b, const xd_track_params *t,
                                  const char *case_file, const char *text,
                                  size_t len, xd_error *err);
/** The gap table's bytes as read (to embed in outputs).
 * @param b the beam @param len receives their number (0 when none)
 * @return the bytes (owned by b), or NULL when no table is loaded */
XD_API const char *xd_beam_gap_table_text(const xd_beam *b, size_t *len);
/** The bilateral self-weight line w_s, (K_b + diag(r k)) w_s = r q (B2):
 * the origin of the solvers' z on a tensionless bed (w = z + w_s).
 * @param b the beam @param ws N + 1 values (m, downward; zero ends)
 * @param err set on failure @return XD_OK or an XD_ERR_* code */
XD_API int xd_beam_self_weight_line(const xd_beam *b, double *ws,
                                    xd_error *err);
/** Static deflection under a point load on the beam's bed: xd_beam_static
 * on a bilateral bed; on a tensionless one the rail under its weight and
 * the load over the gap, by Newton's method on the regularised law (eps >
 * 0) or the active-set method on the exact one (eps = 0). z is from the
 * self-weight line (w = z + w_s: equal to the bilateral z where the rail
 * stays in contact over no gap).
 * @param b the beam
 * @param n_load number of loaded nodes @param nodes their indices
 * @param w their weights (sum 1) @param P the load (N, downward)
 * @param eps the law's regularisation width (m; 0 = exact)
 * @param z N + 1 deflections from w_s (m, downward; ends zero)
 * @param ws N + 1 values of w_s (m), or NULL
 * @param err set on failure
 * @return XD_OK, XD_ERR_SOLVER (no convergence) or another XD_ERR_* */
XD_API int xd_beam_static_bed(const xd_beam *b, size_t n_load,
                              const size_t *nodes, const double *w, double P,
                              double eps, double *z, double *ws,
                              xd_error *err);
/** @} */

/** The unloaded beam's line over a bed whose rest position is s (L7,
 * `settlement_in_geometry = rail`): (K_bend + diag k) w = diag(k) s at the
 * interior nodes with the bed stiffness the beam holds, w = s at the two
 * end nodes. The rail follows settlement longer than the influence length
 * 1/beta and bridges shorter one: for a uniform beam the transfer is
 * k / (k + EI xi^4) (docs/settlement.md, "Settlement in the wheel's path").
 * @param b the beam (its k and EI)
 * @param s N + 1 rest positions of the bed (m, downward)
 * @param w N + 1 beam positions (m, downward); may not alias s
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_beam_rest_line(const xd_beam *b, const double *s, double *w,
                             xd_error *err);

#ifdef __cplusplus
}
#endif
#endif
