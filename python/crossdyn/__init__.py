"""crossdyn: read and plot the HDF5 files of the crossdyn solver.

    import crossdyn
    ds = crossdyn.open("out.h5")              # /pass (or /longterm, ...)
    lt = crossdyn.open("life.h5", "longterm")  # one group as a Dataset
    idx = crossdyn.open("sweep-dir")          # a sweep's index.h5 /cases
    crossdyn.figures.plot_pass("out.h5", fmt="pdf")

Datasets are xarray Datasets with the file's dimension scales as
coordinates (x, t, cycle, ...), units and long_name as attributes, the
root attributes (provenance, CF) in ds.attrs["file_attrs"], and _FillValue
turned into NaN. File layout: docs/output.md; this package: docs/python.md.
"""
import os

__version__ = "0.1.0"

#: groups crossdyn.open tries, in this order, when none is named
GROUPS = ("pass", "longterm", "trajectory", "campaign", "record", "cases")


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


def open(path, group=None, engine=None):  # noqa: A001 (like xarray.open_*)
    """An xarray Dataset of one group of a crossdyn HDF5 file.

    path: a file, or a sweep's output folder (its index.h5 is read).
    group: "pass", "longterm", "longterm/jumps", "pass/fields", ...; None:
    the first of GROUPS the file has. The data are loaded (the file is
    closed on return)."""
    import h5py
    import xarray as xr
    if os.path.isdir(path):
        path = os.path.join(path, "index.h5")
    if group is None:
        have = groups(path)
        if not have:
            raise KeyError(f"{path}: none of the groups {', '.join(GROUPS)}")
        group = have[0]
    engine = engine or _engine()
    kw = {"phony_dims": "sort"} if engine == "h5netcdf" else {}
    with xr.open_dataset(path, group=group.strip("/"), engine=engine,
                         **kw) as ds:
        out = ds.load()
    with h5py.File(path, "r") as f:
        out.attrs["file_attrs"] = {k: (v.decode() if isinstance(v, bytes)
                                       else v) for k, v in f.attrs.items()
                                   if isinstance(v, (str, bytes))}
    out.attrs["group"] = "/" + group.strip("/")
    out.attrs["source_file"] = os.path.abspath(path)
    return out


from . import plot  # noqa: E402,F401
from . import figures  # noqa: E402,F401
