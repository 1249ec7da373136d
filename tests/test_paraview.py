#!/usr/bin/python3
"""The XDMF sidecars in ParaView (CTest `paraview`, label slow; needs
Debian's python3-paraview, else it is skipped with exit code 77).

For each FILE.xmf of a pass (envelopes, fields, probes), a lifecycle, a
trajectory and a campaign (with its --compare grid), pvpython (offscreen)
opens it with the XDMF reader, all grids at once, and reports

- the reader's time steps: they must be the union of the grids' time axes
  as h5py reads them from FILE (/pass/fields/t_field, /pass/t,
  /longterm/cycle, /campaign/tonnage_mt), exactly (the sidecar writes 17
  significant digits);
- at the first, a middle and the last time step of each grid's own axis,
  the fetched dataset block by block: the block names (the grids of
  docs/output.md that FILE has), each block's point count and x range (the
  grid's x dataset), its point-array names (every float (x) or (time, x)
  dataset of the grid's group) and each array's range, which must equal
  numpy's min/max of that row as h5py reads it, to 1e-12 relative.

A grid's block is empty at a time that is not on its own axis (ParaView's
XDMF 2 reader matches times exactly), so each grid is checked at its own
times only.  Records, compare files and sweep indexes must have no sidecar.

usage: test_paraview.py CROSSDYN WORKDIR"""
import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_netcdf_files  # noqa: E402

SKIP = 77  # CTest SKIP_RETURN_CODE: no pvpython
RTOL = 1e-12

# pvpython side: argv[1] the sidecar, argv[2] a JSON list of times.  Prints
# one line "JSON{...}": the reader's time steps and, per requested time,
# the top-level data time and per block its name, points, x range, arrays'
# ranges (a plain dataset, not a multiblock: one block named "").
PV = r'''
import json, sys
from paraview.simple import XDMFReader
from paraview import servermanager as sm
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet, vtkDataObject

def block(d):
    if d is None or d.GetNumberOfPoints() == 0:
        return None
    pd = d.GetPointData()
    b = d.GetBounds()
    return {"points": d.GetNumberOfPoints(), "x": [b[0], b[1]],
            "yz": [b[2], b[3], b[4], b[5]],
            "arrays": {pd.GetArrayName(i): list(pd.GetArray(i).GetRange())
                       for i in range(pd.GetNumberOfArrays())}}

r = XDMFReader(FileNames=[sys.argv[1]])
r.UpdatePipelineInformation()
out = {"times": [float(t) for t in r.TimestepValues]
       if r.TimestepValues else [], "at": []}
for t in json.loads(sys.argv[2]):
    r.UpdatePipeline(t)
    d = sm.Fetch(r)
    info = d.GetInformation()
    rec = {"t": t, "data_time": info.Get(vtkDataObject.DATA_TIME_STEP())
           if info.Has(vtkDataObject.DATA_TIME_STEP()) else None,
           "blocks": {}}
    if d.IsA("vtkMultiBlockDataSet"):
        for i in range(d.GetNumberOfBlocks()):
            name = d.GetMetaData(i).Get(vtkCompositeDataSet.NAME())
            rec["blocks"][name] = block(d.GetBlock(i))
    else:
        rec["blocks"][""] = block(d)
    out["at"].append(rec)
print("JSON" + json.dumps(out))
'''

# grid: (group, x dataset, time axis or None); docs/output.md's table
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
    """h5py's view of a grid: x, the time axis (or None) and {name: 2-D
    array (rows: time steps; one row without a time axis)}."""
    group, x, t = SPEC[grid]
    xs = np.asarray(f[x][()], dtype=float)
    ts = np.asarray(f[t][()], dtype=float) if t else None
    skip = {"x", x.split("/")[-1], (t or "").split("/")[-1]}
    arrays = {}
    for name, ds in f[group].items():
        if not isinstance(ds, h5py.Dataset) or ds.dtype.kind != "f" or \
                name in skip:
            continue
        if ts is None and ds.shape == xs.shape:
            arrays[name] = ds[()][None, :]
        elif ts is not None and ds.shape == (ts.size, xs.size):
            arrays[name] = ds[()]
    return xs, ts, arrays


def close(a, b):
    return abs(a - b) <= RTOL * max(1.0, abs(a), abs(b))


def sidecar_grids(xmf):
    """The top-level grid names of the sidecar itself."""
    dom = ET.parse(xmf).getroot().find("Domain")
    return [g.get("Name") for g in dom.findall("Grid")]


def check_sidecar(pvpython, kind, path, work):
    with h5py.File(path, "r") as f:
        want = {g: expected(f, g) for g in SPEC
                if SPEC[g][0] in f and SPEC[g][1] in f}
    want = {g: e for g, e in want.items() if e[2]}
    xmf = path + ".xmf"
    top = sidecar_grids(xmf)
    check("%s: the sidecar's grids are %s" % (kind, sorted(want)),
          sorted(top) == sorted(want), top)
    # each grid's rows to look at: first, middle, last of its own axis
    rows = {g: (sorted({0, e[1].size // 2, e[1].size - 1})
                if e[1] is not None else [0]) for g, e in want.items()}
    times = sorted({float(e[1][i]) for g, e in want.items()
                    if e[1] is not None for i in rows[g]}) or [0.0]
    script = os.path.join(work, "pv_load.py")
    with open(script, "w") as fh:
        fh.write(PV)
    p = subprocess.run([pvpython, "--force-offscreen-rendering", script,
                        xmf, json.dumps(times)], capture_output=True,
                       text=True, timeout=600)
    line = [ln for ln in p.stdout.splitlines() if ln.startswith("JSON")]
    check("%s: pvpython loads %s" % (kind, os.path.basename(xmf)),
          p.returncode == 0 and line, p.stderr[-600:])
    if not line:
        return
    got = json.loads(line[0][4:])

    axes = [e[1] for e in want.values() if e[1] is not None]
    union = np.unique(np.concatenate(axes)) if axes else np.zeros(0)
    pv_t = np.sort(np.asarray(got["times"], dtype=float))
    check("%s: the reader's %d time steps are the union of the grids' "
          "axes (%d)" % (kind, pv_t.size, union.size),
          pv_t.size == union.size and np.array_equal(pv_t, union),
          "%s ... vs %s ..." % (pv_t[:4], union[:4]))

    for at in got["at"]:
        t = at["t"]
        blocks = at["blocks"]
        if list(blocks) == [""]:  # one grid: a plain dataset
            blocks = {top[0] if len(top) == 1 else "?": blocks[""]}
        check("%s at t=%.17g: ParaView's blocks are the grids" % (kind, t),
              sorted(blocks) == sorted(want), sorted(blocks))
        if axes:
            check("%s at t=%.17g: the data time" % (kind, t),
                  at["data_time"] == t, at["data_time"])
        for g, (xs, ts, arrays) in want.items():
            if ts is None:
                i = 0
            else:
                hit = np.nonzero(ts == t)[0]
                if hit.size == 0 or hit[0] not in rows[g]:
                    continue  # not one of this grid's checked rows
                i = int(hit[0])
            b = blocks.get(g)
            what = "%s/%s row %d (t=%.17g)" % (kind, g, i, t)
            if b is None:
                check(what + ": a non-empty block", False, "missing")
                continue
            check(what + ": %d points, x range" % xs.size,
                  b["points"] == xs.size and close(b["x"][0], xs.min())
                  and close(b["x"][1], xs.max())
                  and all(v == 0.0 for v in b["yz"]), b)
            names = sorted(arrays)
            check(what + ": arrays %s" % ",".join(names),
                  sorted(b["arrays"]) == names, sorted(b["arrays"]))
            bad = {}
            for n in names:
                row = arrays[n][i]
                lo, hi = float(np.nanmin(row)), float(np.nanmax(row))
                r = b["arrays"].get(n)
                if r is None or not (close(r[0], lo) and close(r[1], hi)):
                    bad[n] = (r, [lo, hi])
            check(what + ": every range equals h5py's min/max", not bad,
                  bad)


def main():
    xd, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    pvpython = shutil.which("pvpython")
    if not pvpython:
        print("skipped: pvpython not found (apt-get install "
              "--no-install-recommends python3-paraview, or "
              "scripts/install-deps.sh --paraview)")
        return SKIP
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
