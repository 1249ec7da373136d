/** @file
 * @brief crossdyn: the moving contact point between nodes (issue #3, item 2).
 *
 * The rail under the wheel is sampled with the cubic B-spline
 * quasi-interpolant of the nodal values, w(x_c) = sum_k B_k(xi) z_{i0+k},
 * k = 0..3, over the four nodes around x_c (xi = (x_c - x_{i0+1})/dx in
 * [0, 1)); the contact force goes to the same nodes with the same weights,
 * so that the contact force does the same work on the rail as on the wheel.
 * The weights are C2 in x_c (no jump when x_c crosses a node), local, sum to
 * one and reproduce linear fields exactly (second order otherwise). */
#ifndef CROSSDYN_CONTACT_H
#define CROSSDYN_CONTACT_H

#include "crossdyn/export.h"

#include <stddef.h>

#include "crossdyn/beam.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The cubic B-spline weights of a contact point and their derivatives. */
typedef struct {
  long i0;       /**< first of the four nodes (may be < 1 or > N-1 near ends) */
  double B[4];   /**< weights */
  double dB[4];  /**< d B / d x_c (1/m) */
  double d2B[4]; /**< d^2 B / d x_c^2 (1/m^2) */
} xd_contact_weights;

/** Weights for the contact point x_c on a grid of spacing dx.
 * @param dx grid spacing (m)
 * @param x_c contact point (m from the beam's start)
 * @param w filled with the four nodes' weights and derivatives */
XD_API void xd_contact_weights_eval(double dx, double x_c,
                                    xd_contact_weights *w);

/** Weights for the contact point x_c on the beam's mesh: those of
 * xd_contact_weights_eval on a uniform grid; on a graded mesh the uniform
 * B-spline in the mesh coordinate xi(x) (xd_beam_coordinate), with the
 * chain rule for the x derivatives: C2 in x_c (model-notes M5).
 * @param b the beam
 * @param x_c contact point (m from the beam's start)
 * @param w filled with the four nodes' weights and derivatives */
XD_API void xd_contact_weights_on(const xd_beam *b, double x_c,
                                  xd_contact_weights *w);

/** Weights restricted to the beam's unknowns: nodes outside 1..N-1 carry
 * z = 0 and get weight 0 (for xd_beam_static).
 * @param b the beam
 * @param x_c contact point (m)
 * @param nodes the active entries' node indices
 * @param w the active entries' weights
 * @return the number of active entries (0..4) */
XD_API size_t xd_contact_load_nodes(const xd_beam *b, double x_c,
                                    size_t nodes[4], double w[4]);

#ifdef __cplusplus
}
#endif
#endif
