"""crossdyn: read and plot the HDF5 files of the crossdyn solver.

    import crossdyn
    ds = crossdyn.open("out.h5")              # /pass (or /longterm, ...)
    lt = crossdyn.open("life.h5", "longterm")  # one group as a Dataset
    idx = crossdyn.open("sweep-dir")          # a sweep: cases, metrics, axes
    fit = crossdyn.open("FIT.h5")             # /fit over parameter, tonnage
    pred = crossdyn.open("PRED.h5")           # /predict over run, cycle
    cmp = crossdyn.open("CMP.h5")             # compare: metrics per quantity
    crossdyn.figures.plot_pass("out.h5", fmt="pdf")

Datasets are xarray Datasets with the file's dimension scales as
coordinates (x, t, cycle, ...), units and long_name as attributes, the
root attributes (provenance, CF) in ds.attrs["file_attrs"], and _FillValue
turned into NaN. File layout: docs/output.md; this package: docs/python.md.
"""
import os

__version__ = "0.1.0"

#: groups crossdyn.open tries, in this order, when none is named
GROUPS = ("pass", "longterm", "trajectory", "campaign", "record", "fit",
          "predict", "compare", "cases")


def _engine():
    try:
        import h5netcdf  # noqa: F401
        return "h5netcdf"
    except ImportError:
        return "netcdf4"


def groups(path):
    """The top-level groups of a crossdyn file that open() knows."""
    import h5py
    with h5py.File(path, "r") as f:
        return [g for g in GROUPS if g in f]


def _file_attrs(path):
    import h5py
    with h5py.File(path, "r") as f:
        return {k: (v.decode() if isinstance(v, bytes) else v)
                for k, v in f.attrs.items() if isinstance(v, (str, bytes))}


def _group(path, group, engine):
    import xarray as xr
    engine = engine or _engine()
    # phony_dims: files written before their writers named every dimension
    kw = {"phony_dims": "sort"} if engine == "h5netcdf" else {}
    with xr.open_dataset(path, group=group.strip("/"), engine=engine,
                         **kw) as ds:
        return _outer_coords(path, group, ds.load())


def _outer_coords(path, group, ds):
    """ds with the coordinates of its dimensions whose scale lives in a
    group above (netCDF's scoping; xarray gives a group's own variables
    only): FIT.h5's and PRED.h5's /parameter, a sweep's /case."""
    import h5py
    missing = [d for d in ds.dims if d not in ds.coords]
    if not missing:
        return ds
    parts = [p for p in group.strip("/").split("/") if p]
    with h5py.File(path, "r") as f:
        for d in missing:
            for k in range(len(parts) - 1, -1, -1):
                name = "/" + "/".join(parts[:k] + [d])
                o = f.get(name)
                if not isinstance(o, h5py.Dataset) or o.ndim != 1 or \
                        o.shape[0] != ds.sizes[d]:
                    continue
                v = o.asstr()[()] if o.dtype.kind in "OS" else o[()]
                attrs = {a: (x.decode() if isinstance(x, bytes) else x)
                         for a, x in o.attrs.items()
                         if a in ("units", "long_name")}
                ds = ds.assign_coords({d: (d, v, attrs)})
                break
    return ds


def _done(out, path, group):
    out.attrs["file_attrs"] = _file_attrs(path)
    out.attrs["group"] = group
    out.attrs["source_file"] = os.path.abspath(path)
    return out


def _sweep(path, engine):
    """/cases, /metrics and /axes of a sweep's index.h5 over `case`."""
    import h5py
    import xarray as xr
    parts = []
    with h5py.File(path, "r") as f:
        names = [g for g in ("cases", "metrics", "axes") if g in f]
        case = f["case"][()] if "case" in f else None
    for g in names:
        ds = _group(path, g, engine)
        ds.attrs = {}
        parts.append(ds)
    out = xr.merge(parts, compat="identical", combine_attrs="drop")
    if case is not None and "case" in out.dims:
        out = out.assign_coords(case=("case", case))
    return _done(out, path, "+".join("/" + g for g in names))


def _compare(path, engine):
    """The scalar metrics of a compare file over `quantity` (one per
    subgroup of /compare); a quantity's series: open(path, "compare/Q")."""
    import h5py
    import numpy as np
    import xarray as xr
    with h5py.File(path, "r") as f:
        g = f["compare"]
        qs = [q for q in g if isinstance(g[q], h5py.Group)]
        keys = sorted({k for q in qs for k, d in g[q].items()
                       if isinstance(d, h5py.Dataset) and d.shape == ()})
        data = {k: ("quantity", np.array(
            [float(g[q][k][()]) if k in g[q] else np.nan for q in qs]))
            for k in keys}
        for a in ("units", "axis"):
            vals = [g[q].attrs.get(a, "") for q in qs]
            data[a] = ("quantity", np.array(
                [v.decode() if isinstance(v, bytes) else str(v)
                 for v in vals], dtype=object))
        gattrs = {k: (v.decode() if isinstance(v, bytes) else v)
                  for k, v in g.attrs.items() if isinstance(v, (str, bytes))}
    out = xr.Dataset(data, coords={"quantity": qs}, attrs=gattrs)
    return _done(out, path, "/compare")


def open(path, group=None, engine=None):  # noqa: A001 (like xarray.open_*)
    """An xarray Dataset of one group of a crossdyn HDF5 file.

    path: a file, or a sweep's output folder (its index.h5 is read).
    group: "pass", "longterm", "longterm/jumps", "pass/fields", "fit",
    "predict", "compare/contact_force", ...; None: the first of GROUPS the
    file has, where a sweep's index gives /cases, /metrics and /axes merged
    over `case`, and a compare file the scalar metrics of every quantity
    over `quantity`. The data are loaded (the file is closed on return)."""
    if os.path.isdir(path):
        path = os.path.join(path, "index.h5")
    if group is None:
        have = groups(path)
        if not have:
            raise KeyError(f"{path}: none of the groups {', '.join(GROUPS)}")
        if have[0] == "cases":
            return _sweep(path, engine)
        if have[0] == "compare":
            return _compare(path, engine)
        group = have[0]
    return _done(_group(path, group, engine), path, "/" + group.strip("/"))

from . import plot  # noqa: E402,F401
from . import figures  # noqa: E402,F401
