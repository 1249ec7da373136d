#!/usr/bin/python3
"""CF and netCDF readers on every kind of crossdyn output (docs/output.md):
ncdump -h reads each file, xarray.open_dataset(path, group=G) reads every
group with both the netcdf4 and the h5netcdf engines; the root attributes
Conventions, title, source, history; every numeric dataset has a non-empty
units ("1" when dimensionless) and no string dataset has one; the counts
are integers; no NaN or inf except the documented _FillValue; the CF
attributes cell_methods (the envelopes and other maxima), featureType
(probes, records, trajectories) and one tonnage unit (kg) in every kind;
no phony dimensions (every dataset's dimensions are named scales), and
FIT.h5's and PRED.h5's variables on the dimensions docs/calibration.md
names.

usage: test_netcdf.py CROSSDYN WORKDIR"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
import xarray as xr

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_netcdf_files  # noqa: E402

FAILS = []


def check(what, ok, detail=""):
    print("%s  %s%s" % ("ok  " if ok else "FAIL", what,
                        "" if ok else ": %s" % (detail,)))
    if not ok:
        FAILS.append(what)


def all_groups(f):
    out = ["/"]
    f.visititems(lambda n, o: out.append("/" + n)
                 if isinstance(o, h5py.Group) else None)
    return out


def check_file(kind, path):
    with h5py.File(path, "r") as f:
        for a in ("Conventions", "title", "source", "history"):
            v = f.attrs.get(a, "")
            check("%s: root attribute %s" % (kind, a), isinstance(v, str)
                  and v != "", repr(v))
        check("%s: Conventions CF-1.8" % kind,
              f.attrs.get("Conventions") == "CF-1.8")
        bad = []

        def visit(name, o):
            if not isinstance(o, h5py.Dataset) or o.dtype.kind not in "fiu":
                return
            u = o.attrs.get("units", None)
            if u is None or u == "":
                bad.append((name, "units %r" % (u,)))
            v = np.asarray(o[()], dtype=float)
            if v.size and not np.all(np.isfinite(v)) and \
                    not name.startswith("metrics/"):
                bad.append((name, "non-finite"))
        f.visititems(visit)
        check("%s: every numeric dataset has units, finite values" % kind,
              not bad, bad[:5])
        strs = []
        f.visititems(lambda n, o: strs.append(n)
                     if isinstance(o, h5py.Dataset) and o.dtype.kind in "OSU"
                     and "units" in o.attrs else None)
        check("%s: no string dataset has a units attribute" % kind,
              not strs, strs[:5])
        groups = all_groups(f)
    p = subprocess.run(["ncdump", "-h", path], capture_output=True,
                       text=True)
    check("%s: ncdump -h" % kind, p.returncode == 0 and
          "Conventions = \"CF-1.8\"" in p.stdout, p.stderr[-300:])
    dims, var_dims = {}, {}
    for engine in ("netcdf4", "h5netcdf"):
        errs = []
        for g in groups:
            try:
                # h5netcdf refuses a dataset without dimension scales
                with xr.open_dataset(path, group=None if g == "/" else g,
                                     engine=engine) as ds:
                    ds.load()
                    dims[(engine, g)] = set(ds.sizes)
                    var_dims.update({(engine, g, v): ds[v].dims
                                     for v in ds.variables})
            except Exception as e:  # noqa: BLE001 (report any reader error)
                errs.append((g, repr(e)[:200]))
        check("%s: xarray %s reads all %d groups" % (kind, engine,
                                                     len(groups)),
              not errs, errs[:3])
    # netcdf4 names a dimension without a scale phony_dim_N
    phony = sorted({(g, d) for (e, g), ds in dims.items() for d in ds
                    if d.startswith("phony_dim")})
    check("%s: no phony dimensions (netcdf4)" % kind, not phony, phony[:5])
    if kind in WANT_DIMS:
        want = WANT_DIMS[kind]
        got = {(e, g, v): var_dims.get((e, g, v))
               for e in ("netcdf4", "h5netcdf") for (g, v) in want}
        check("%s: the named dimensions of %s with both engines"
              % (kind, ", ".join(sorted({g for g, _ in want}))),
              all(got[(e, g, v)] == want[(g, v)] for (e, g, v) in got),
              {k: d for k, d in got.items() if d != want[k[1:]]})
    if kind == "sweep_index":  # one dimension over the cases, in every group
        want = {"/cases": {"case"}, "/axes": {"case"},
                "/metrics": {"case", "snapshot_cycle"}}
        check("sweep_index: the dimensions case (and snapshot_cycle) in "
              "/cases, /axes, /metrics with both engines",
              all(dims.get((e, g)) == d for e in ("netcdf4", "h5netcdf")
                  for g, d in want.items()), dims)


#: variables' dimensions as both engines must give them (docs/calibration.md)
WANT_DIMS = {
    "fit": {("/fit", "value"): ("parameter",),
            ("/fit", "standard_error"): ("parameter",),
            ("/fit", "covariance"): ("parameter", "parameter2"),
            ("/fit", "correlation"): ("parameter", "parameter2"),
            ("/fit", "nose_depth_measured"): ("tonnage",),
            ("/fit", "rms"): ("tonnage",),
            ("/fit", "residual"): ("residual_index",),
            ("/history", "value"): ("evaluation", "parameter"),
            ("/history", "ssr"): ("evaluation",)},
    "predict": {("/predict", "nose_settlement"): ("run", "cycle"),
                ("/predict", "nose_settlement_5"): ("cycle",),
                ("/predict", "tonnage"): ("cycle",),
                ("/predict", "cycles_at_limit"): ("run",),
                ("/predict", "value"): ("run", "parameter"),
                ("/predict", "campaign_nose_depth_fitted"):
                    ("campaign_tonnage",)}}


def check_fit_scales(files):
    """The scales hold what they name: the keys of /fit's attribute keys
    (FIT.h5 and PRED.h5), the run index 0..N-1 over the fit and its
    predict.samples=2 samples; a 1 x 1 covariance of one key, in its unit
    squared."""
    with h5py.File(files["fit"], "r") as f:
        txt = lambda v: v.decode() if isinstance(v, bytes) else v  # noqa
        keys = txt(f["/fit"].attrs["keys"]).split(",")
        units = txt(f["/fit"].attrs["units"])
        cov = f["/fit/covariance"]
        check("fit: /parameter holds the keys %s, /parameter2 the same"
              % keys, list(f["/parameter"].asstr()[()]) == keys and
              list(f["/parameter2"].asstr()[()]) == keys)
        check("fit: the covariance of 1 key is 1 x 1 in (%s)^2" % units,
              len(keys) == 1 and cov.shape == (1, 1) and
              txt(cov.attrs["units"]) == "(%s)^2" % units,
              (cov.shape, cov.attrs.get("units")))
        check("fit: residual_index 0..m-1 over the residual vector",
              np.array_equal(f["/fit/residual_index"][()],
                             np.arange(f["/fit/residual"].shape[0])))
    with h5py.File(files["predict"], "r") as f:
        check("predict: /parameter holds the fit's keys, /predict/run 0, 1, 2",
              list(f["/parameter"].asstr()[()]) == keys and
              np.array_equal(f["/predict/run"][()], [0, 1, 2]))


def check_integers(files):
    with h5py.File(files["lifecycle"], "r") as f:
        for n in ("passes", "rejected", "jumps_logged", "jumps/accepted"):
            check("lifecycle: /longterm/%s is int64" % n,
                  f["longterm/" + n].dtype == np.int64)
        fill = f["longterm/wheel_trajectory"].attrs.get("_FillValue")
        check("lifecycle: wheel_trajectory _FillValue 9.97e36",
              fill is not None and abs(float(np.ravel(fill)[0]) /
                                       9.969209968386869e36 - 1) < 1e-15)
    with h5py.File(files["pass"], "r") as f:
        st = f["pass/solver_stats"]
        check("pass: solver_stats counts are int64",
              all(st[n].dtype == np.int64 for n in
                  ("steps", "res_evals", "nonlin_iters", "last_order")) and
              st["last_step"].dtype == np.float64)
        check("pass: envelopes carry _FillValue",
              "_FillValue" in f["pass/support_load_max"].attrs)
    ds = xr.open_dataset(files["lifecycle"], group="longterm",
                         engine="h5netcdf")
    check("xarray: longterm passes as integers",
          ds["passes"].dtype.kind == "i", ds["passes"].dtype)
    ds.close()


def check_cf(files):
    """cell_methods on the extrema, featureType, tonnage in kg."""
    want = {"pass": {"pass/support_load_max": "t: maximum",
                     "pass/deflection_max": "t: maximum",
                     "pass/deflection_min": "t: minimum"},
            "lifecycle": {"longterm/support_load_max": "t: maximum",
                          "longterm/support_load_prev": "t: maximum",
                          "longterm/load_history_max": "t: maximum",
                          "longterm/contact_force_max": "t: maximum"},
            "sweep_index": {"metrics/peak_contact_force": "t: maximum",
                            "metrics/max_support_load":
                                "t: maximum x: maximum"}}
    for kind, dsets in want.items():
        with h5py.File(files[kind], "r") as f:
            got = {n: f[n].attrs.get("cell_methods") for n in dsets}
        check("%s: cell_methods on the extrema" % kind, got == dsets, got)
    with h5py.File(files["pass"], "r") as f:
        check("pass: /pass/probes featureType timeSeries",
              f["pass/probes"].attrs.get("featureType") == "timeSeries",
              f["pass/probes"].attrs.get("featureType"))
        check("pass: no cell_methods on the time series",
              "cell_methods" not in f["pass/contact_force"].attrs)
    for kind in ("record", "trajectory"):
        with h5py.File(files[kind], "r") as f:
            check("%s: root featureType trajectory" % kind,
                  f.attrs.get("featureType") == "trajectory",
                  f.attrs.get("featureType"))
    with h5py.File(files["lifecycle"], "r") as f, \
            h5py.File(files["campaign"], "r") as c:
        lt, ct = f["longterm/tonnage"], c["campaign/tonnage"]
        check("tonnage in kg in lifecycles and campaigns",
              lt.attrs.get("units") == "kg" and ct.attrs.get("units") == "kg",
              (lt.attrs.get("units"), ct.attrs.get("units")))
        cyc = f["longterm/cycle"][()]
        axle = f["input/parameters/settlement/axle_load"][()]
        check("lifecycle: tonnage = cycle x axle load (kg), exactly",
              np.array_equal(lt[()], cyc * axle), (lt[()], cyc * axle))
        check("campaign: tonnage_mt = tonnage / 1e9 (Mt, for display)",
              c["campaign/tonnage_mt"].attrs.get("units") == "Mt" and
              np.array_equal(c["campaign/tonnage_mt"][()], ct[()] / 1e9))


def check_old_tonnage(xd, files, work):
    """A --restart of a lifecycle written before the tonnage was in kg
    (units Mt) goes on in Mt: one unit per dataset."""
    old = os.path.join(work, "old-mt.h5")
    shutil.copy(files["lifecycle"], old)
    with h5py.File(old, "r+") as f:
        d = f["longterm/tonnage"]
        d[...] = d[()] / 1e9
        d.attrs["units"] = "Mt"
    test_netcdf_files._run([xd, "run", "--quiet", "--set",
                            "longterm.cycles=3000", "--set",
                            "longterm.snapshot_cycles=1000,2000",
                            "--restart", old], work)
    with h5py.File(old, "r") as f:
        t, cyc = f["longterm/tonnage"], f["longterm/cycle"][()]
        axle = f["input/parameters/settlement/axle_load"][()]
        check("restart of an old (Mt) lifecycle: its new rows in Mt",
              t.attrs.get("units") == "Mt" and cyc[-1] == 3000 and
              np.allclose(t[()], cyc * axle / 1e9, rtol=1e-15, atol=0),
              (t.attrs.get("units"), t[-3:], cyc[-3:]))


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    xd, work = os.path.abspath(sys.argv[1]), sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    files = test_netcdf_files.make(xd, work)
    files.update(test_netcdf_files.make_fit(xd, work))
    for kind, path in files.items():
        check_file(kind, path)
    check_fit_scales(files)
    check_integers(files)
    check_cf(files)
    check_old_tonnage(xd, files, work)
    print("%d failed" % len(FAILS))
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
