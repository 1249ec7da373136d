/* crossdyn io/units: quantities with units ("2.44e10 kN*mm^2") -> SI,
 * through udunits2. A small object holds the unit system; no global state
 * of ours (udunits' message handler is set to ut_ignore, so it prints
 * nothing). */
#ifndef CROSSDYN_IO_UNITS_IMPL_H
#define CROSSDYN_IO_UNITS_IMPL_H

#include <stddef.h>

#include "crossdyn/error.h"

typedef struct xd_units xd_units;

int xd_units_create(xd_units **out, xd_error *err);
void xd_units_destroy(xd_units **u);

/* Convert value in unit `from` to unit `to`. On failure returns
 * XD_ERR_INPUT and writes the reason (no file or key: the caller adds
 * those) into why, for example "has dimension of N/m, expected N/m^2
 * (force per length per length)". */
int xd_units_convert(xd_units *u, double value, const char *from,
                     const char *to, double *out, char *why, size_t n);

/* Parse "number unit" and convert to si_unit; si_unit "" means a
 * dimensionless number (a unit is then accepted only if dimensionless). */
int xd_units_parse_quantity(xd_units *u, const char *text,
                            const char *si_unit, double *out, char *why,
                            size_t n);

/* Plain words for an SI unit string ("N/m^2" -> "force per length per
 * length"); "" when unknown. */
const char *xd_units_describe(const char *si_unit);

#endif
