#!/usr/bin/python3
"""The XDMF sidecars in ParaView (CTest `paraview`, label slow; needs
Debian's python3-paraview and xvfb, else it is skipped with exit code 77).

Each sidecar (FILE.xmf: the profiles; FILE.probes.xmf: the probes) of a
pass (envelopes, fields, probes), a `static` file, a lifecycle, a trajectory and a campaign
(with its --compare grid) is opened by pvpython with the XDMF reader, all
grids at once (without a DISPLAY the test runs itself under one `xvfb-run
-a`: Debian's ParaView renders through X), and checked against h5py reading FILE (an
independent reader of the same file):

- the top-level grids are those of docs/output.md that FILE has, in the
  sidecar they belong to;
- frames: the reader's time steps are exactly the values of the one time
  dataset of that sidecar (/pass/fields/t_field, /pass/t, /longterm/cycle,
  /campaign/tonnage_mt) and as many; a sidecar without one has none;
- at every time step (the 1 s pass below: the first, a middle and the last)
  every grid's block is there: its point count and x range (the grid's x
  dataset), its topology (a profile: one VTK_POLY_LINE through all points
  in the order of x; the probes: one VTK_POLY_VERTEX cell of one point per
  probe), its point
  arrays named "NAME [UNITS]" after every float (x) or (time, x) dataset of
  the grid's group and its `units` attribute, each array's range equal to
  numpy's min/max of that row, to 1e-12 relative;
- size: FILE.xmf is at most 10 % of FILE for every kind; for the 1 s pass
  of docs/output.md (the default case, 1 ms fields, two probes) FILE.xmf and
  FILE.probes.xmf together are at most 10 % of FILE;
- rendering: the middle frame of each sidecar, coloured by its first array,
  saved as a PNG; the pixels that differ from the white background must be
  one run of columns over at least half the width for a profile (a line),
  one run per probe for the probes (separate points).

Records, compare files and sweep indexes must have no sidecar.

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

SKIP = 77  # CTest SKIP_RETURN_CODE: no pvpython or no xvfb-run
RTOL = 1e-12
SIZE_BOUND = 0.10
VTK_POLY_VERTEX, VTK_POLY_LINE = 2, 4

# pvpython side: argv[1] the sidecar, argv[2] a JSON list of time-step
# indices ("all" for every one), argv[3] the PNG to render.  Prints one line
# "JSON{...}": the reader's time steps and, per requested step, per block
# its name, points, x range, cells, arrays' ranges (a plain dataset, not a
# multiblock: one block named "").
PV = r'''
import json, sys
from paraview.simple import (XDMFReader, GetActiveViewOrCreate, Show,
                             ColorBy, Render, SaveScreenshot)
from paraview import servermanager as sm
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet, vtkDataObject

def cells(d):
    n = d.GetNumberOfCells()
    types = sorted({d.GetCellType(i) for i in range(n)})
    c0 = []
    if n:
        ids = d.GetCell(0).GetPointIds()
        c0 = [ids.GetId(i) for i in range(ids.GetNumberOfIds())]
    xs = [d.GetPoint(i)[0] for i in c0]
    return {"n": n, "types": types, "c0_ids_in_order":
            c0 == list(range(len(c0))), "c0_points": len(c0),
            "c0_x_increasing": all(b > a for a, b in zip(xs, xs[1:]))}

def block(d):
    if d is None or d.GetNumberOfPoints() == 0:
        return None
    pd = d.GetPointData()
    b = d.GetBounds()
    return {"points": d.GetNumberOfPoints(), "x": [b[0], b[1]],
            "yz": [b[2], b[3], b[4], b[5]], "cells": cells(d),
            "arrays": {pd.GetArrayName(i): list(pd.GetArray(i).GetRange())
                       for i in range(pd.GetNumberOfArrays())}}

r = XDMFReader(FileNames=[sys.argv[1]])
r.UpdatePipelineInformation()
ts = [float(t) for t in r.TimestepValues] if r.TimestepValues else []
out = {"times": ts, "at": []}
want = json.loads(sys.argv[2])
steps = range(len(ts)) if want == "all" else want
for k in (steps if ts else [None]):
    t = ts[k] if k is not None else 0.0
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

v = GetActiveViewOrCreate("RenderView")
v.ViewSize = [640, 360]
v.OrientationAxesVisibility = 0
if hasattr(v, "UseColorPaletteForBackground"):
    v.UseColorPaletteForBackground = 0
v.Background = [1.0, 1.0, 1.0]
if ts:
    v.ViewTime = ts[len(ts) // 2]
s = Show(r, v)
arrays = r.PointData.keys()
if arrays:
    ColorBy(s, ("POINTS", arrays[0]))
    s.RescaleTransferFunctionToDataRange(True, False)
s.LineWidth = 3.0
s.PointSize = 8.0
v.ResetCamera()
Render(v)
SaveScreenshot(sys.argv[3], v, ImageResolution=[640, 360])
out["png"] = sys.argv[3]
print("JSON" + json.dumps(out))
'''

# grid: (group, x dataset, time axis or None, sidecar suffix);
# docs/output.md's table
SPEC = {"pass": ("/pass", "/mesh/x", None, ".xmf"),
        "static": ("/static", "/mesh/x", None, ".xmf"),
        "pass_fields": ("/pass/fields", "/mesh/x", "/pass/fields/t_field",
                        ".xmf"),
        "pass_probes": ("/pass/probes", "/pass/probes/x_probe", "/pass/t",
                        ".probes.xmf"),
        "longterm": ("/longterm", "/mesh/x", "/longterm/cycle", ".xmf"),
        "trajectory": ("/trajectory", "/trajectory/x", None, ".xmf"),
        "campaign": ("/campaign", "/campaign/x", "/campaign/tonnage_mt",
                     ".xmf"),
        "compare": ("/compare", "/campaign/x", "/campaign/tonnage_mt",
                    ".xmf")}
SUFFIXES = (".xmf", ".probes.xmf")
FAILS = []


def check(what, ok, detail=""):
    print("%s  %s%s" % ("ok  " if ok else "FAIL", what,
                        "" if ok else ": %s" % (detail,)))
    if not ok:
        FAILS.append(what)


def units(ds):
    u = ds.attrs.get("units")
    if isinstance(u, bytes):
        u = u.decode()
    return u


def expected(f, grid):
    """h5py's view of a grid: x, the time axis (or None) and {label: 2-D
    array (rows: time steps; one row without a time axis)}, label
    "NAME [UNITS]"."""
    group, x, t, _ = SPEC[grid]
    xs = np.asarray(f[x][()], dtype=float)
    ts = np.asarray(f[t][()], dtype=float) if t else None
    skip = {"x", x.split("/")[-1], (t or "").split("/")[-1]}
    arrays = {}
    for name, ds in f[group].items():
        if not isinstance(ds, h5py.Dataset) or ds.dtype.kind != "f" or \
                name in skip:
            continue
        label = "%s [%s]" % (name, units(ds)) if units(ds) else name
        if ts is None and ds.shape == xs.shape:
            arrays[label] = ds[()][None, :]
        elif ts is not None and ds.shape == (ts.size, xs.size):
            arrays[label] = ds[()]
    return xs, ts, arrays


def close(a, b):
    return abs(a - b) <= RTOL * max(1.0, abs(a), abs(b))


def sidecar_grids(xmf):
    """The top-level grid names of the sidecar itself."""
    dom = ET.parse(xmf).getroot().find("Domain")
    return [g.get("Name") for g in dom.findall("Grid")]


def png_runs(png):
    """The runs of image columns that hold a pixel differing from the white
    background: [(first, last), ...], and the image width."""
    import matplotlib.image as mpimg
    img = mpimg.imread(png)[:, :, :3]
    cols = np.nonzero((np.abs(img - 1.0) > 0.05).any(axis=2).any(axis=0))[0]
    runs = []
    for c in cols:
        if runs and c == runs[-1][1] + 1:
            runs[-1][1] = c
        else:
            runs.append([c, c])
    return runs, img.shape[1]


def block_problems(b, xs, arrays, i, probes):
    """What is wrong with one fetched block (row i of the grid): []."""
    if b is None:
        return ["no block (or no points)"]
    bad = []
    if not (b["points"] == xs.size and close(b["x"][0], xs.min())
            and close(b["x"][1], xs.max()) and
            all(v == 0.0 for v in b["yz"])):
        bad.append("points/bounds %s" % b)
    c = b["cells"]
    if probes and not (c["n"] == xs.size and c["types"] == [VTK_POLY_VERTEX]
                       and c["c0_points"] == 1):
        bad.append("not %d one-point cells: %s" % (xs.size, c))
    if not probes and not (c["n"] == 1 and c["types"] == [VTK_POLY_LINE]
                           and c["c0_points"] == xs.size
                           and c["c0_ids_in_order"]
                           and c["c0_x_increasing"]):
        bad.append("not one polyline through the points in x order: %s" % c)
    if sorted(b["arrays"]) != sorted(arrays):
        bad.append("arrays %s" % sorted(b["arrays"]))
    for n in sorted(arrays):
        row = arrays[n][i]
        lo, hi = float(np.nanmin(row)), float(np.nanmax(row))
        r = b["arrays"].get(n)
        if r is None or not (close(r[0], lo) and close(r[1], hi)):
            bad.append("%s range %s, h5py %s" % (n, r, [lo, hi]))
    return bad


def run_pv(pv, kind, xmf, steps, work):
    script = os.path.join(work, "pv_load.py")
    with open(script, "w") as fh:
        fh.write(PV)
    png = os.path.join(work, "%s%s.png" % (kind, os.path.basename(xmf)
                                          .split(".h5")[-1]))
    p = subprocess.run(pv + [script, xmf, json.dumps(steps), png],
                       capture_output=True, text=True, timeout=900)
    line = [ln for ln in p.stdout.splitlines() if ln.startswith("JSON")]
    check("%s: pvpython loads and renders %s" % (kind, os.path.basename(xmf)),
          p.returncode == 0 and line and os.path.exists(png),
          "exit %d: %s ... %s" % (p.returncode, p.stderr[:400],
                                  p.stderr[-400:]))
    return json.loads(line[0][4:]) if line else None


def check_sidecar(pv, kind, path, suffix, work, every=True):
    """One sidecar FILE+suffix of FILE=path; every: check every time step
    (else the first, a middle and the last)."""
    with h5py.File(path, "r") as f:
        want = {g: expected(f, g) for g in SPEC
                if SPEC[g][3] == suffix and SPEC[g][0] in f
                and SPEC[g][1] in f}
    want = {g: e for g, e in want.items() if e[2]}
    xmf = path + suffix
    if not want:
        check("%s: no %s sidecar (no such grid)" % (kind, suffix),
              not os.path.exists(xmf))
        return
    top = sidecar_grids(xmf)
    check("%s%s: the sidecar's grids are %s" % (kind, suffix, sorted(want)),
          sorted(top) == sorted(want), top)
    axes = {SPEC[g][2]: e[1] for g, e in want.items() if e[1] is not None}
    check("%s%s: at most one time axis (%s)" % (kind, suffix, sorted(axes)),
          len(axes) <= 1)
    axis = next(iter(axes.values())) if axes else np.zeros(0)
    n = axis.size
    steps = "all" if every else sorted({0, n // 2, max(n - 1, 0)})
    got = run_pv(pv, kind, xmf, steps, work)
    if not got:
        return
    pv_t = np.asarray(got["times"], dtype=float)
    check("%s%s: %d frames, exactly the values of %s (%d)"
          % (kind, suffix, pv_t.size, sorted(axes) or "no time axis", n),
          pv_t.size == n and np.array_equal(pv_t, axis),
          "%s ... vs %s ..." % (pv_t[:4], axis[:4]))
    rows = range(n) if every else steps
    check("%s%s: %d frames fetched" % (kind, suffix, len(rows) or 1),
          len(got["at"]) == (len(rows) or 1), len(got["at"]))
    bad = {g: [] for g in want}
    for k, at in zip(rows if n else [0], got["at"]):
        blocks = at["blocks"]
        if list(blocks) == [""]:  # one grid: a plain dataset
            blocks = {top[0] if len(top) == 1 else "?": blocks[""]}
        if sorted(blocks) != sorted(want) or (n and at["data_time"] !=
                                              axis[k]):
            bad[next(iter(want))].append(
                "frame %d: blocks %s, data time %s" % (k, sorted(blocks),
                                                       at["data_time"]))
        for g, (xs, ts, arrays) in want.items():
            i = k if ts is not None else 0
            bad[g] += ["frame %d: %s" % (k, e) for e in block_problems(
                blocks.get(g), xs, arrays, i, suffix == ".probes.xmf")]
    for g, (xs, ts, arrays) in want.items():
        check("%s%s %s, %s: %d points, %s, arrays %s, ranges = h5py's"
              % (kind, suffix, g, "every frame" if every and n else
                 "frames %s" % (list(rows) if n else "(static)"), xs.size,
                 "vertices" if suffix == ".probes.xmf" else "one polyline",
                 ", ".join(sorted(arrays))), not bad[g],
              "%d problems, first %s" % (len(bad[g]), bad[g][:3]))
    runs, width = png_runs(got["png"])
    if suffix == ".probes.xmf":
        xs = want["pass_probes"][0]
        check("%s%s: the PNG shows %d separate points" % (kind, suffix,
                                                           xs.size),
              len(runs) == np.unique(xs).size, runs)
    else:
        check("%s%s: the PNG shows a line (one run of columns over >= half "
              "of %d px)" % (kind, suffix, width),
              len(runs) == 1 and runs[0][1] - runs[0][0] + 1 >= width / 2,
              runs)


def check_size(kind, path, suffixes):
    h5 = os.path.getsize(path)
    xmf = sum(os.path.getsize(path + s) for s in suffixes
              if os.path.exists(path + s))
    check("%s: %s %d B <= %.0f %% of the HDF5 file's %d B (%.2f %%)"
          % (kind, " + ".join("FILE" + s for s in suffixes), xmf,
             100 * SIZE_BOUND, h5, 100.0 * xmf / h5),
          xmf <= SIZE_BOUND * h5)


def pass_1s(xd, work):
    """docs/output.md's 1 s pass: the default case with 1 ms fields and two
    probes (3001 samples, 1081 snapshots)."""
    path = os.path.join(work, "pass_1s.h5")
    p = subprocess.run([xd, "run", "--set", "output.field_interval=1 ms",
                        "--set", "output.probes=115 m, 120 m", "-o", path,
                        "-q"], cwd=work, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("run: exit %d: %s" % (p.returncode, p.stderr))
    return path


def static_file(xd, work):
    """`crossdyn static` of the paper case: /static over /mesh/x."""
    path = os.path.join(work, "static.h5")
    p = subprocess.run([xd, "static", test_netcdf_files.common.PAPER, "-o",
                        path, "-q"], cwd=work, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("static: exit %d: %s" % (p.returncode, p.stderr))
    return path


def main():
    xd, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    pvpython, xvfb = shutil.which("pvpython"), shutil.which("xvfb-run")
    if not pvpython or not xvfb:
        print("skipped: %s not found (apt-get install --no-install-recommends "
              "python3-paraview xvfb, or scripts/install-deps.sh --paraview)"
              % ("pvpython" if not pvpython else "xvfb-run"))
        return SKIP
    if not os.environ.get("DISPLAY"):  # one X server for the whole test
        if os.environ.get("XD_TEST_PARAVIEW_XVFB"):
            print("FAIL  xvfb-run gave no DISPLAY")
            return 1
        os.environ["XD_TEST_PARAVIEW_XVFB"] = "1"
        sys.stdout.flush()
        os.execv(xvfb, [xvfb, "-a", "-s", "-screen 0 1024x768x24 -noreset",
                        sys.executable, os.path.abspath(__file__)] +
                 sys.argv[1:])
    pv = [pvpython]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    files = test_netcdf_files.make(xd, work)
    files["static"] = static_file(xd, work)
    for kind in ("pass", "static", "lifecycle", "trajectory", "campaign"):
        for suffix in SUFFIXES:
            check_sidecar(pv, kind, files[kind], suffix, work)
        check_size(kind, files[kind], (".xmf",))
    big = pass_1s(xd, work)
    for suffix in SUFFIXES:
        check_sidecar(pv, "pass_1s", big, suffix, work, every=False)
    check_size("pass_1s", big, SUFFIXES)
    p = files["pass"]
    if os.path.exists(p + ".probes.xmf"):
            print("info  pass: FILE.probes.xmf is %.1f %% of FILE (%d B per "
              "sample of /pass/t)" % (
                  100.0 * os.path.getsize(p + ".probes.xmf")
                  / os.path.getsize(p), os.path.getsize(p + ".probes.xmf")
                  // h5py.File(p, "r")["/pass/t"].size))
    for kind in ("record", "compare", "sweep_index"):
        for suffix in SUFFIXES:
            check("%s: no %s sidecar (no fields over x)" % (kind, suffix),
                  not os.path.exists(files[kind] + suffix))
    print("%d failed" % len(FAILS))
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
