#!/usr/bin/python3
"""The XDMF sidecars in ParaView (label slow; needs Debian's
python3-paraview): pvpython, offscreen, loads each FILE.xmf of a pass
(envelopes, fields, probes), a lifecycle, a trajectory and a campaign,
grid by grid, and prints the arrays' ranges at the first and last time
step and the time steps; they must equal h5py's reading of FILE.

usage: test_paraview.py CROSSDYN WORKDIR"""
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_netcdf_files  # noqa: E402

PV = r'''
import json, sys
from paraview.simple import XDMFReader, UpdatePipeline
out = {}
r = XDMFReader(FileNames=[sys.argv[1]])
grids = list(r.GetProperty("GridInfo"))[::2]
for g in grids:
    r.GridStatus = [g]
    r.UpdatePipelineInformation()
    ts = list(r.TimestepValues) if r.TimestepValues else []
    rec = {"times": ts, "ranges": []}
    for t in ([ts[0], ts[-1]] if ts else [0.0]):
        r.UpdatePipeline(t)
        pdi = r.GetPointDataInformation()
        rec["ranges"].append({k: list(pdi[k].GetRange()) for k in pdi.keys()})
    out[g] = rec
print("JSON" + json.dumps(out))
'''

SPEC = {"pass": ("/pass", "/mesh/x", None),
        "pass_fields": ("/pass/fields", "/mesh/x", "/pass/fields/t_field"),
        "pass_probes": ("/pass/probes", "/pass/probes/x_probe", "/pass/t"),
        "longterm": ("/longterm", "/mesh/x", "/longterm/cycle"),
        "trajectory": ("/trajectory", "/trajectory/x", None),
        "campaign": ("/campaign", "/campaign/x", "/campaign/tonnage_mt"),
        "compare": ("/compare", "/campaign/x", "/campaign/tonnage_mt")}
FAILS = []


def check(what, ok, detail=""):
    print("%s  %s%s" % ("ok  " if ok else "FAIL", what,
                        "" if ok else ": %s" % (detail,)))
    if not ok:
        FAILS.append(what)


def expected(f, grid):
    group, x, t = SPEC[grid]
    nx = f[x].shape[0]
    arrays = {}
    for name, ds in f[group].items():
        if not isinstance(ds, h5py.Dataset) or ds.dtype.kind != "f" or \
                name in ("x", x.split("/")[-1], (t or "").split("/")[-1]):
            continue
        v = ds[()]
        if t is None and v.shape == (nx,):
            arrays[name] = [v]
        elif t is not None and v.shape == (f[t].shape[0], nx):
            arrays[name] = [v[0], v[-1]]
    return arrays, (f[t][()] if t else None)


def close(a, b):
    return abs(a - b) <= 1e-12 * max(1.0, abs(a), abs(b))


def check_sidecar(pvpython, kind, path, work):
    script = os.path.join(work, "pv_load.py")
    with open(script, "w") as fh:
        fh.write(PV)
    p = subprocess.run([pvpython, "--force-offscreen-rendering", script,
                        path + ".xmf"], capture_output=True, text=True,
                       timeout=600)
    line = [ln for ln in p.stdout.splitlines() if ln.startswith("JSON")]
    check("%s: pvpython loads %s.xmf" % (kind, os.path.basename(path)),
          p.returncode == 0 and line, p.stderr[-400:])
    if not line:
        return
    got = json.loads(line[0][4:])
    with h5py.File(path, "r") as f:
        want = [g for g in SPEC if SPEC[g][0] in f and SPEC[g][1] in f]
        check("%s: grids %s" % (kind, want), sorted(got) == sorted(
            g for g in want if expected(f, g)[0]), sorted(got))
        for g in got:
            arrays, t = expected(f, g)
            rec = got[g]
            if t is not None:
                check("%s/%s: %d time steps equal %s" % (
                    kind, g, len(t), SPEC[g][2]),
                    len(rec["times"]) == len(t) and
                    np.allclose(rec["times"], t, rtol=1e-15, atol=0))
            for i, ranges in enumerate(rec["ranges"]):
                names_ok = sorted(ranges) == sorted(arrays)
                vals_ok = names_ok and all(
                    close(ranges[n][0], float(np.min(arrays[n][min(i, len(arrays[n]) - 1)]))) and
                    close(ranges[n][1], float(np.max(arrays[n][min(i, len(arrays[n]) - 1)])))
                    for n in arrays)
                check("%s/%s: arrays %s, ranges equal h5py (step %s)" % (
                    kind, g, ",".join(sorted(arrays)), "last" if i else
                    "first"), vals_ok, ranges)


def main():
    xd, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    pvpython = shutil.which("pvpython")
    if not pvpython:
        print("pvpython not found: apt-get install --no-install-recommends "
              "python3-paraview")
        return 1
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    files = test_netcdf_files.make(xd, work)
    for kind in ("pass", "lifecycle", "trajectory", "campaign"):
        check_sidecar(pvpython, kind, files[kind], work)
    for kind in ("record", "compare", "sweep_index"):
        check("%s: no sidecar (no fields over x)" % kind,
              not os.path.exists(files[kind] + ".xmf"))
    print("%d failed" % len(FAILS))
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
