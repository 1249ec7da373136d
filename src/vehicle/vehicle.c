/* crossdyn: the wheel and its sprung mass, model-notes S3-S4. */
#include <math.h>

#include "core/math_impl.h"
#include "crossdyn/vehicle.h"

int xd_vehicle_init(const xd_vehicle_params *p, xd_vehicle *veh,
                    xd_error *err) {
  veh->F_0 = p->wheel_load;
  veh->m_U = p->unsprung_mass;
  veh->v = p->speed;
  veh->sprung = p->suspension_frequency > 0.0;
  veh->m_S = veh->k_S = veh->c_S = 0.0;
  if (p->unsprung_mass < 0.0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "[vehicle] unsprung_mass = %g kg: expected >= 0",
                        p->unsprung_mass);
  if (!veh->sprung) return XD_OK;
  /* S3: the sprung mass carries the rest of the static wheel force */
  veh->m_S = p->wheel_load / p->gravity - p->unsprung_mass;
  if (!(veh->m_S > 0.0))
    return xd_error_set(err, XD_ERR_INPUT,
                        "[vehicle] wheel_load = %g N gives a sprung mass "
                        "F_0/g - m_U = %g kg: expected > 0 (raise wheel_load "
                        "or set suspension_frequency = 0 Hz)",
                        p->wheel_load, veh->m_S);
  double omega = 2.0 * XD_PI * p->suspension_frequency;
  veh->k_S = veh->m_S * omega * omega;
  veh->c_S = 2.0 * p->suspension_damping_ratio * veh->m_S * omega;
  return XD_OK;
}

double xd_vehicle_suspension_force(const xd_vehicle *veh, double z_S,
                                   double zd_S, double z_U, double zd_U) {
  if (!veh->sprung) return veh->F_0;
  return veh->F_0 + veh->k_S * (z_S - z_U) + veh->c_S * (zd_S - zd_U);
}

double xd_hertz_constant_from_radius(double R) {
  if (!(R > 0.0)) return 0.0;
  double G = 3.86e-8 * pow(R, -0.115);
  return pow(G, -1.5);
}

double xd_vehicle_hertz_constant(const xd_vehicle_params *p) {
  if (p->hertz_stiffness > 0.0) /* k_H = 1.5 C_H^(2/3) F_0^(1/3) */
    return pow(p->hertz_stiffness / (1.5 * cbrt(p->wheel_load)), 1.5);
  return xd_hertz_constant_from_radius(p->wheel_radius);
}
