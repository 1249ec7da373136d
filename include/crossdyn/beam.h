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
/** Free a beam and set *b to NULL (NULL and *b NULL allowed).
 * @param b the handle (*b is freed) */
XD_API void xd_beam_destroy(xd_beam **b);

/** @param b the beam @return N + 1, the number of nodes (ends included) */
XD_API size_t xd_beam_num_nodes(const xd_beam *b);
/** @param b the beam @return the grid spacing dx (m) */
XD_API double xd_beam_dx(const xd_beam *b);
/** @param b the beam @return the end conditions */
XD_API xd_boundary xd_beam_boundary(const xd_beam *b);
/** @param b the beam @param p node index (0..N) @return x_p = p dx (m) */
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
