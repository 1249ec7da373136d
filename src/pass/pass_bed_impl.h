/* crossdyn (private): the support load on a tensionless bed (B1-B4): the
 * bilateral k z + eta z_t plus the law's correction at node i (0.0 on a
 * bilateral bed, and where the rail is in contact over no gap). */
#ifndef CROSSDYN_PASS_BED_IMPL_H
#define CROSSDYN_PASS_BED_IMPL_H

#include "beam/bed_impl.h"
#include "crossdyn/pass.h"

static inline double xd_pass_bed(const xd_pass *p, const double *k,
                                 const double *eta, size_t i, const double *z,
                                 const double *zd) {
  if (!p->bed_ws || i == 0 || i + 1 >= p->n_nodes) return 0.0; /* the ends
                                                  are held: no bed acts */
  return xd_bed_correction(k[i], eta[i], p->bed_ws[i], p->bed_gap[i],
                           p->bed_eps, z[i], zd[i], NULL, NULL);
}

#endif
