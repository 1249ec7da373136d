/* crossdyn: the digital filters of the trajectory chain (private).
 *
 * Design by liquid-dsp (single precision: Butterworth second-order
 * sections, Kaiser-window FIR), application here in double precision:
 * zero-phase second-order sections (transposed direct form II, forward then
 * backward, odd reflection padding, steady-state initial conditions) and a
 * zero-phase decimating FIR (symmetric, odd length, only every M-th output
 * computed). Every magnitude below is computed in double from the float
 * coefficients actually used. Frequencies are normalised to the sample rate
 * of the signal the filter runs on (0 < f < 0.5). docs/trajectory.md. */
#ifndef CROSSDYN_MEASURE_FILTER_IMPL_H
#define CROSSDYN_MEASURE_FILTER_IMPL_H

#include <stddef.h>

#include "crossdyn/error.h"

#define XD_SOS_MAX 8 /* sections of a cascade: order <= 8 for HP and LP */

/* A cascade of second-order sections H = prod (b0 + b1 z^-1 + b2 z^-2) /
 * (1 + a1 z^-1 + a2 z^-2); a first-order section has b2 = a2 = 0. */
typedef struct {
  size_t n;
  double b[XD_SOS_MAX][3];
  double a[XD_SOS_MAX][3]; /* a[k][0] = 1 */
} xd_sos;

/* The band-pass of one stage: a Butterworth high-pass at f_lo cascaded with
 * a Butterworth low-pass at f_hi, each of the given order. */
typedef struct {
  xd_sos sos;
  long order;
  double f_lo, f_hi; /* normalised -3 dB edges of the two halves */
} xd_bandpass;

/* The anti-alias FIR of the decimation: h[0..len-1], len odd, symmetric,
 * normalised to a DC gain of 1. */
typedef struct {
  size_t len, M; /* taps, decimation factor */
  double *h;
} xd_fir_decim;

/* Design the band-pass with liquid_iirdes (LIQUID_IIRDES_BUTTER, SOS);
 * XD_ERR_INPUT when 0 < f_lo < f_hi < 0.5 or 1 <= order <= 8 fails,
 * XD_ERR_LIB when liquid refuses. */
int xd_bandpass_design(long order, double f_lo, double f_hi, xd_bandpass *bp,
                       xd_error *err);

/* |H(e^{i 2 pi f})| of the designed (float) coefficients, in double. */
double xd_sos_mag(const xd_sos *s, double f);

/* The ideal magnitude the design aims at: the bilinear-transformed
 * Butterworth high-pass times low-pass,
 *   |H|^2 = 1/(1 + (tan(pi f_lo)/tan(pi f))^(2n)) / (1 + (tan(pi f)/tan(pi f_hi))^(2n)). */
double xd_bandpass_ideal(const xd_bandpass *bp, double f);

/* The largest | |H_designed| - |H_ideal| | over 0 < f < 0.5 (a log grid
 * dense around the edges). */
double xd_bandpass_deviation(const xd_bandpass *bp);

/* Zero-phase application in double, in place: x[0..n-1] is copied into
 * work (n + 2 npad doubles) with npad odd-reflected samples at each end
 * (npad <= n - 1), filtered forward then backward, and copied back. */
void xd_sos_filtfilt(const xd_sos *s, double *x, size_t n, size_t npad,
                     double *work);

/* Padding that lets the slowest pole settle: about three periods of f_lo,
 * at most n - 1 samples. */
size_t xd_bandpass_padding(const xd_bandpass *bp, size_t n);

/* Design the decimating anti-alias FIR with liquid_firdes_kaiser: pass
 * band 0..f_pass, stop band from f_stop (normalised to the input rate),
 * attenuation As (dB). */
int xd_fir_decim_design(size_t M, double f_pass, double f_stop, double As,
                        xd_fir_decim *d, xd_error *err);
void xd_fir_decim_free(xd_fir_decim *d);

/* Its zero-phase magnitude |sum h_k cos(2 pi f (k - c))| (f normalised to
 * the input rate). */
double xd_fir_mag(const xd_fir_decim *d, double f);

/* out[j] = sum_i h[i] xp[j M + i], j < n_out: xp is the input padded with
 * (len - 1)/2 samples before its first sample (and as many after its
 * last), so out[j] is the filtered input at sample j M. */
void xd_fir_decim_apply(const xd_fir_decim *d, const double *xp,
                        size_t n_out, double *out);

#endif
