/* crossdyn calibrate (private): shared by calibrate.c, predict.c and
 * calib_io.c. */
#ifndef CROSSDYN_CALIBRATE_IMPL_H
#define CROSSDYN_CALIBRATE_IMPL_H

#include <hdf5.h>
#include <stddef.h>

#include "crossdyn/calibrate.h"
#include "crossdyn/campaign.h"

/* The measured campaign of CAMP.h5: its /campaign/source trajectories (as
 * given, or beside CAMP.h5) and [campaign] attributes, built again. */
int xd_calib_campaign_read(const char *camp, xd_campaign **out,
                           xd_error *err);
void xd_calib_free_paths(char **paths, size_t n);

int xd_calib_h5_vec(hid_t f, const char *path, const double *v, size_t n,
                    const char *units, const char *long_name);
int xd_calib_h5_mat(hid_t f, const char *path, const double *v, size_t r,
                    size_t c, const char *units, const char *long_name);
int xd_calib_h5_meta(hid_t f, const char *path, const char *units,
                     const char *long_name);
/* Dimension scales of FIT.h5 and PRED.h5 (-1 on failure): the dataset at
 * path made the scale of dimension name; a new scale 0, 1, .. n-1 (int64,
 * units "1"); a new scale of the n keys in joined ("a.b,c.d", variable-
 * length UTF-8 text, long_name and no units); scale attached to dimension
 * dim of the dataset at path. */
int xd_calib_h5_set_scale(hid_t f, const char *path, const char *name);
int xd_calib_h5_index_scale(hid_t f, const char *path, const char *name,
                            size_t n, const char *long_name);
int xd_calib_h5_keys_scale(hid_t f, const char *path, const char *name,
                           const char *joined, size_t n,
                           const char *long_name);
int xd_calib_h5_attach(hid_t f, const char *path, unsigned dim,
                       const char *scale);
/* Every dataset's dimensions as named scales: FIT.h5 of n keys (joined
 * by "," in keys), m residuals, n_hist evaluations (0: no /history);
 * PRED.h5 of runs runs (the fit and its samples), n keys, n_camp
 * campaigns, band: the band's curves exist (samples). */
int xd_calib_fit_scales(hid_t f, size_t n, size_t m, size_t n_hist,
                        const char *keys);
int xd_calib_pred_scales(hid_t f, size_t runs, size_t n, size_t n_camp,
                         int band, const char *keys);
int xd_calib_h5_read_vec(hid_t f, const char *file, const char *path,
                         double *v, size_t n, xd_error *err);

/* A key "section.key" of a numeric kind: its SI value in p, its unit and
 * range; XD_ERR_INPUT naming the key when unknown or not numeric. */
int xd_calib_key(const char *name, const xd_params *p, double *value,
                 const char **units, double *lo, double *hi, xd_error *err);

/* The runs' overrides ("section.key=value", calibrate and predict): a copy
 * of s appended to the list (*list, *n); XD_ERR_NOMEM. */
int xd_calib_add_fixed(char ***list, size_t *n, const char *s, xd_error *err);
/* 1 when one of the n sets "KEY=VALUE" gives key ("section.key"): the
 * user's override wins over the command's default for it. */
int xd_calib_has_set(const char *const *sets, size_t n, const char *key);

/* Run the cases of sw in dir with the options' runner (and barrier). */
int xd_calib_run_sweep(const xd_sweep *sw, const char *dir,
                       xd_sweep_runner run, void *ctx, xd_calib_sweep_fn fn,
                       void (*barrier)(void),
                       const volatile sig_atomic_t *stop,
                       xd_sweep_result *res, xd_error *err);

#endif
