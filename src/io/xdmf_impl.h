/* crossdyn: XDMF sidecars for ParaView (private; docs/output.md, "ParaView").
 *
 * xd_xdmf_sidecar(PATH) reads the committed HDF5 file PATH and writes its
 * XDMF 2 sidecars (each as SIDECAR.partial, renamed) that reference PATH's
 * datasets (by file name only, so the files move together): PATH.xmf, the
 * profiles over x (the pass envelopes, /static, /pass/fields over t_field,
 * /longterm over cycle, /trajectory, /campaign and /compare over tonnage),
 * and PATH.probes.xmf, /pass/probes over (x_probe, t). A sidecar with no
 * grid is not written (a stale one is removed). */
#ifndef CROSSDYN_IO_XDMF_IMPL_H
#define CROSSDYN_IO_XDMF_IMPL_H

#include "crossdyn/error.h"

/* XD_OK; XD_ERR_IO naming the sidecar and the reason when one cannot be
 * written (PATH itself is never touched); XD_ERR_NOMEM. */
int xd_xdmf_sidecar(const char *h5path, xd_error *err);

#endif
