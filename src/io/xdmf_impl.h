/* crossdyn: XDMF sidecars for ParaView (private; docs/output.md, "ParaView").
 *
 * xd_xdmf_sidecar(PATH) reads the committed HDF5 file PATH and writes
 * PATH.xmf (as PATH.xmf.partial, renamed) describing its fields over x as
 * XDMF 2 grids that reference PATH's datasets (by file name only, so the two
 * files move together): the pass envelopes, /pass/fields over t_field,
 * /pass/probes over (x_probe, t), /longterm over cycle, /trajectory and
 * /campaign (+ /compare) over tonnage. A file with none of them gets no
 * sidecar (a stale PATH.xmf is removed). */
#ifndef CROSSDYN_IO_XDMF_IMPL_H
#define CROSSDYN_IO_XDMF_IMPL_H

#include "crossdyn/error.h"

/* XD_OK; XD_ERR_IO naming PATH.xmf and the reason when it cannot be written
 * (PATH itself is never touched); XD_ERR_NOMEM. */
int xd_xdmf_sidecar(const char *h5path, xd_error *err);

#endif
