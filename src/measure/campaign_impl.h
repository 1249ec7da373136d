/* crossdyn measure/campaign (private): the lifecycle file as the campaign
 * comparison reads it (src/io/campaign_io.c), shared with campaign.c. */
#ifndef CROSSDYN_MEASURE_CAMPAIGN_IMPL_H
#define CROSSDYN_MEASURE_CAMPAIGN_IMPL_H

#include <stddef.h>

#include "crossdyn/campaign.h"
#include "crossdyn/geometry.h"

typedef struct {
  size_t n_snap, n_nodes;
  double *cycle; /* n_snap, increasing */
  double *x;     /* n_nodes, m (/mesh/x) */
  double *wheel; /* n_snap x n_nodes, m; NAN outside the wheel's run */
  double axle_load, speed, nose_position; /* kg, m/s, m */
  char case_name[XD_NAME_MAX];
  xd_geometry_params wear; /* the case's wear bump (G2, G3): nose_position,
                              wear_rate, wear_length, wear_offset */
} xd_campaign_life;

/* Read /longterm/cycle, /longterm/wheel_trajectory (its _FillValue as
 * NAN), /mesh/x and the run's axle load, speed, nose position and wear;
 * XD_ERR_INPUT naming the file and the dataset. */
int xd_campaign_life_read(const char *path, xd_campaign_life *L,
                          xd_error *err);
void xd_campaign_life_free(xd_campaign_life *L);

/* Linear interpolation of (xs, ys), n >= 2 uniform nodes from xs0 at
 * spacing h, at x (clamped to the ends). */
double xd_campaign_interp_uniform(double xs0, double h, const double *ys,
                                  size_t n, double x);

#endif
