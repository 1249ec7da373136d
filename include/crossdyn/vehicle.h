/** @file
 * @brief crossdyn: the vehicle reduced to one wheel (model-notes S3-S4).
 *
 * Unsprung mass m_U in contact with the rail; a sprung mass
 * m_S = F_0/g - m_U on a suspension of natural frequency f_S and damping
 * ratio zeta_S rides on it. f_S = 0 gives a constant load F_0. */
#ifndef CROSSDYN_VEHICLE_H
#define CROSSDYN_VEHICLE_H

#include "crossdyn/export.h"

#include "crossdyn/error.h"
#include "crossdyn/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The wheel model derived from [vehicle] (xd_vehicle_init). */
typedef struct {
  double F_0;   /**< static wheel force (N) */
  double m_U;   /**< unsprung mass (kg) */
  double m_S;   /**< sprung mass (kg); 0 for a constant load */
  double k_S;   /**< suspension stiffness (N/m) */
  double c_S;   /**< suspension damping (N s/m) */
  int sprung;   /**< 1 when the sprung mass is modelled */
  double v;     /**< speed (m/s) */
} xd_vehicle;

/** Derive the wheel model from [vehicle].
 * @param p the resolved [vehicle] section
 * @param veh filled on success
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT when F_0/g <= m_U with a suspension */
XD_API int xd_vehicle_init(const xd_vehicle_params *p, xd_vehicle *veh,
                           xd_error *err);

/** S4: downward force on the wheel from its own weight and the suspension,
 * F_susp = F_0 + k_S (z_S - z_U) + c_S (zd_S - zd_U); F_0 when not sprung.
 * z_S, z_U are absolute displacements (static equilibrium z_S = z_U).
 * @param veh the wheel model
 * @param z_S sprung mass displacement (m, downward)
 * @param zd_S its velocity (m/s)
 * @param z_U wheel displacement (m, downward)
 * @param zd_U its velocity (m/s)
 * @return F_susp (N, downward) */
XD_API double xd_vehicle_suspension_force(const xd_vehicle *veh, double z_S,
                                          double zd_S, double z_U, double zd_U);

/** Hertz constant C_H (N/m^1.5) of a wheel of radius R (m) on a rail, from
 * the empirical deflection constant G = 3.86e-8 R^(-0.115) m/N^(2/3)
 * (Jenkins et al. 1974, as used by Esveld): delta = G F^(2/3), so
 * F = C_H delta^(3/2) with C_H = G^(-3/2).
 * @param R wheel radius (m)
 * @return C_H (N/m^1.5) */
XD_API double xd_hertz_constant_from_radius(double R);

/** C_H from [vehicle]: from hertz_stiffness (linearised at F_0) when > 0,
 * else from wheel_radius.
 * @param p the resolved [vehicle] section
 * @return C_H (N/m^1.5) */
XD_API double xd_vehicle_hertz_constant(const xd_vehicle_params *p);

#ifdef __cplusplus
}
#endif
#endif
