/** @file
 * @brief crossdyn: a measuring campaign, the wheel trajectories of one crossing at
 * growing tonnage (issue #9, docs/campaign.md), and their comparison with a
 * simulated lifecycle.
 *
 *   trajectories (TRAJ.h5, `crossdyn trajectory`) sorted by tonnage
 *   -> a common x grid (the overlap of their valid parts, the first's nodes)
 *   -> each levelled on the reference zone (its mean there subtracted)
 *   -> growth d_k(x) = z_k(x) - z_1(x), per campaign: depth at the nose,
 *      trough position, length of the settlement wave, growth rate, and
 *      the Table 5 intensities that a campaign can give.
 *
 * All values SI inside: x in m, tonnage in kg (1 Mt = 1e9 kg), growth
 * rates in m/kg (1 mm/Mt = 1e-12 m/kg). Where a quantity is undefined (the
 * first campaign's trough, the growth rate before the first campaign) it
 * holds XD_CAMPAIGN_NONE, written as the files' _FillValue. */
#ifndef CROSSDYN_CAMPAIGN_H
#define CROSSDYN_CAMPAIGN_H

#include "crossdyn/export.h"

#include <stddef.h>

#include "crossdyn/error.h"
#include "crossdyn/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/** An undefined value (netCDF's default fill for doubles, as XD_FILL_VALUE
 * of docs/output.md). */
#define XD_CAMPAIGN_NONE 9.9692099683868690e+36

/** One trajectory file as read (the layout of `crossdyn trajectory`). */
typedef struct {
  char path[XD_PATH_MAX];     /**< the file */
  char crossing[XD_NAME_MAX]; /**< root attribute crossing */
  char date[64];              /**< root attribute date */
  char record_sha256[80];     /**< the record's hash (root attribute) */
  char filter[XD_NAME_MAX];   /**< the band-pass in words (attribute) */
  double tonnage;       /**< kg (root attribute tonnage_kg) */
  double nose_position; /**< m in the file's x */
  xd_trajectory_params band; /**< lambda_min, lambda_max, order, taper, dx */
  double v_mean;                      /**< m/s */
  /** @{ m: the part of the record the trajectory kept */
  double x_first_valid, x_last_valid;
  /** @} */
  size_t n; /**< points of x and z */
  /** @{ m; z positive downward (a trough is positive) */
  double *x, *z;
  /** @} */
} xd_campaign_input;

/** Read a trajectory file.
 * @param path TRAJ.h5
 * @param in filled (xd_campaign_input_free)
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT naming the file and the attribute or
 *         dataset when it is not a trajectory (missing /trajectory/x or z,
 *         an attribute missing or of the wrong kind, x not uniform at dx, a
 *         value not finite, no nose_position) */
XD_API int xd_campaign_input_read(const char *path, xd_campaign_input *in,
                                  xd_error *err);
/** Free the arrays of in (not in itself) and set them to NULL.
 * @param in the struct whose arrays are freed */
XD_API void xd_campaign_input_free(xd_campaign_input *in);

/** Table 5 readings a campaign can give (docs/campaign.md). The has_ flags
 * say whether the campaigns span the tonnage a reading needs. */
typedef struct {
  double overall; /**< m/kg: (D_n - D_1) / (T_n - T_1), first to last */
  double initial; /**< m/kg: (D_2 - D_1) / (T_2 - T_1), first two */
  int has_O_b; /**< O_b is defined */
  double O_b; /**< m/kg: (D_n - D(1 Mt)) / (T_n - 1 Mt), needs T_1 <= 1 Mt */
  int has_I_c1; /**< I_c1 is defined */
  double I_c1; /**< m: D(T_1 + 1 Mt) - D_1, needs T_n >= T_1 + 1 Mt */
} xd_campaign_intensity;

/** The simulated side (--compare LIFE.h5). */
typedef struct {
  char path[XD_PATH_MAX];      /**< LIFE.h5 */
  char case_name[XD_NAME_MAX]; /**< its case */
  /** @{ kg, m/s, m (the run's) */
  double axle_load, speed, nose_position;
  /** @} */
  double *cycle;       /**< n_camp: load cycles at each campaign's tonnage */
  /** @{ n_camp x n_x, levelled band-passed z_U, growth */
  double *z, *growth;
  /** @} */
  /** @{ n_camp: the features of the simulated growth (as xd_campaign's) */
  double *nose_depth, *trough_position, *trough_depth, *wave_length;
  /** @} */
  double *rms;             /**< m: RMS over x of d_k - d_sim_k */
  double *nose_depth_diff; /**< m: measured minus simulated */
  double *trough_diff;     /**< m: measured minus simulated (NONE at k = 1) */
  xd_campaign_intensity intensity; /**< the simulated Table 5 readings */
  /** @{ n_camp x n_x: the case's wear bump alone (G2, G3 at each campaign's
   * cycles), band-passed and levelled as the measurements, and its growth */
  double *wear_z, *wear_growth;
  /** @} */
  /** @{ n_camp, m: the wear's growth at the nose; the measured and the
   * simulated growth at the nose less it (the settlement's part) */
  double *wear_nose_depth, *settlement_nose_depth, *settlement_nose_depth_sim;
  /** @} */
  /** @{ m/kg: the Table 5 readings of the settlement's part */
  xd_campaign_intensity settlement_intensity, settlement_intensity_sim;
  /** @} */
} xd_campaign_sim;

/** A campaign: the trajectories of one crossing on a common grid, levelled,
 * their growth and its features (docs/campaign.md). */
typedef struct {
  /** @{ campaigns (trajectories) and grid nodes */
  size_t n_camp, n_x;
  /** @} */
  xd_campaign_input *in; /**< n_camp, sorted by tonnage */
  xd_campaign_params p;  /**< the [campaign] section used */
  double dx;         /**< m */
  double nose;       /**< m: the nose in x (the first trajectory's) */
  double *x;         /**< n_x, m: the first trajectory's x */
  double *x_rel;     /**< n_x, m: x - nose */
  double *tonnage;   /**< n_camp, kg */
  double *offset;    /**< n_camp, m: each one's mean over the reference zone */
  /** @{ n_camp x n_x (row k = campaign k): levelled z, growth d_k */
  double *z, *growth;
  /** @} */
  double *nose_depth;            /**< n_camp, m: d_k at the node nearest nose */
  double *trough_position;       /**< n_camp, m from the nose */
  double *trough_depth;          /**< n_camp, m: d_k there */
  double *wave_length;           /**< n_camp, m */
  double *growth_rate;           /**< n_camp, m/kg: from campaign k-1 */
  size_t i_nose;                 /**< node of the nose */
  /** @{ nodes of the reference zone */
  size_t ref_lo, ref_hi;
  /** @} */
  xd_campaign_intensity intensity; /**< the measured Table 5 readings */
  xd_campaign_sim *sim; /**< NULL without a comparison */
  size_t n_in;   /**< trajectory files read (in), >= n_camp */
  /** @{ n_camp: the first of in (sorted) and the number of runs averaged
   * into each campaign (the runs of one tonnage, docs/campaign.md) */
  size_t *first, *runs;
  /** @} */
} xd_campaign;

/** The campaign of the n trajectory files (read, checked, sorted, on the
 * common grid, levelled, analysed).
 * @param paths the trajectory files
 * @param n their number (>= 2)
 * @param p the [campaign] section
 * @param out the new campaign (xd_campaign_destroy)
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT, naming the file and the attribute (or the
 *         [campaign] key), when n < 2, a file is not a trajectory, the
 *         crossings or bands differ, two have the same tonnage, the valid
 *         parts do not overlap, or the reference zone is not inside the
 *         common grid; another XD_ERR_* code otherwise */
XD_API int xd_campaign_build(const char *const *paths, size_t n,
                             const xd_campaign_params *p, xd_campaign **out,
                             xd_error *err);
/** Free a campaign and set *c to NULL (NULL and *c NULL allowed).
 * @param c the handle (*c is freed) */
XD_API void xd_campaign_destroy(xd_campaign **c);

/** The analysis of one growth curve d over x_rel (n nodes, nose at node
 * i_nose): depth at the nose, trough position (largest d within +-
 * search_half_width of the nose, refined by a parabola through the three
 * nodes around it) and its depth, and the wave length (the extent of the
 * connected region around the trough where d > wave_fraction times the
 * trough depth, its ends by linear interpolation, cut at the grid's
 * ends).
 * @param x_rel positions from the nose (m)
 * @param d the growth (m)
 * @param n nodes
 * @param i_nose the nose's node
 * @param p search_half_width and wave_fraction
 * @param nose_depth d at the nose (m)
 * @param trough the trough's position from the nose (m), or
 *        XD_CAMPAIGN_NONE when d has no positive maximum in the window
 * @param trough_depth d there (m), or XD_CAMPAIGN_NONE
 * @param wave the wave length (m), or XD_CAMPAIGN_NONE */
XD_API void xd_campaign_features(const double *x_rel, const double *d, size_t n,
                                 size_t i_nose, const xd_campaign_params *p,
                                 double *nose_depth, double *trough,
                                 double *trough_depth, double *wave);

/** The Table 5 readings of a nose depth series, by linear interpolation in
 * T between campaigns.
 * @param T tonnages (kg), increasing
 * @param D nose depths (m)
 * @param n their number (>= 2)
 * @param out the readings */
XD_API void xd_campaign_intensities(const double *T, const double *D, size_t n,
                                    xd_campaign_intensity *out);

/** The simulated campaigns of the lifecycle file LIFE.h5 (docs/campaign.md):
 * /longterm/wheel_trajectory at cycles = tonnage / axle_load (linear in
 * log(cycle) between the two snapshots around it), put through the
 * trajectories' band-pass (xd_trajectory_bandpass_x over the wheel's run,
 * v = the run's speed, 2 lambda_max dropped at each end), resampled onto
 * the campaign's grid (aligned at the nose), levelled on the same zone and
 * taken relative to the simulated first campaign.
 * @param c the campaign; its sim is set
 * @param life_path LIFE.h5
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT naming the file and the dataset, or the
 *         tonnage outside the run's snapshots, or the campaign's grid
 *         outside the run's filtered part; another XD_ERR_* code
 *         otherwise */
XD_API int xd_campaign_compare(xd_campaign *c, const char *life_path,
                               xd_error *err);

/** Write CAMP.h5 (as PATH.partial, renamed on success; the layout of
 * docs/campaign.md).
 * @param path the file
 * @param c the campaign
 * @param command_line the command, for the history attribute
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_campaign_write(const char *path, const xd_campaign *c,
                             const char *command_line, xd_error *err);

#ifdef __cplusplus
}
#endif
#endif
