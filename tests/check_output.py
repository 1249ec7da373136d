#!/usr/bin/python3
"""Check a crossdyn HDF5 file the way its users read it (docs/output.md).

Usage: check_output.py FILE.h5

With h5py: every root attribute and every dataset's units/long_name is a str
(a string dataset has long_name and no units),
/mesh/x and /pass/t are dimension scales, the time series in /pass are over
/pass/t and the per-node datasets over /mesh/x (via the dims API), and the
time axis is extendible, chunked and compressed. When xarray is importable,
the groups are also opened with xarray (h5netcdf and/or netcdf4 engine) and
their dimensions checked; otherwise that part is skipped with a note.
Exits 1 on any failure. Run by CTest after test_output wrote the file.
"""
import importlib.util
import sys

import h5py

ROOT_ATTRS = ("crossdyn_version", "git_commit", "sundials_version",
              "hdf5_version", "command_line", "created_utc", "case_name")
SERIES = ("x_contact", "contact_force", "wheel_displacement",
          "rail_displacement", "sprung_displacement")
NODAL = ("support_load_max", "deflection_max", "deflection_min")
UNITS = {"t": "s", "x_contact": "m", "contact_force": "N",
         "wheel_displacement": "m", "rail_displacement": "m",
         "sprung_displacement": "m", "support_load_max": "N/m",
         "deflection_max": "m", "deflection_min": "m"}

failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
    return cond


def check_h5py(path):
    with h5py.File(path, "r") as f:
        for name in ROOT_ATTRS:
            if check(name in f.attrs, f"root attribute {name} missing"):
                check(isinstance(f.attrs[name], str),
                      f"root attribute {name} is {type(f.attrs[name])}, "
                      "not str")

        datasets = []
        f.visititems(lambda n, o: datasets.append(n)
                     if isinstance(o, h5py.Dataset) else None)
        check(len(datasets) >= 12, f"only {len(datasets)} datasets")
        for name in datasets:
            attrs = f[name].attrs
            text = f[name].dtype.kind in "OSU"  # strings: no units (CF)
            for key in ("long_name",) if text else ("units", "long_name"):
                if check(key in attrs, f"/{name}: attribute {key} missing"):
                    check(isinstance(attrs[key], str),
                          f"/{name}: {key} is {type(attrs[key])}, not str")
            if text:
                check("units" not in attrs,
                      f"/{name}: a string dataset with units "
                      f"{attrs.get('units')!r}")
            check(attrs.get("long_name", "") != "",
                  f"/{name}: empty long_name")

        mesh_x, t = f["/mesh/x"], f["/pass/t"]
        check(h5py.h5ds.is_scale(mesh_x.id), "/mesh/x is not a scale")
        check(h5py.h5ds.is_scale(t.id), "/pass/t is not a scale")
        check(t.maxshape == (None,), f"/pass/t maxshape {t.maxshape}")
        check(t.chunks is not None and t.chunks[0] >= 1,
              f"/pass/t chunks {t.chunks}")
        check(t.compression == "gzip" and t.shuffle,
              f"/pass/t compression {t.compression}, shuffle {t.shuffle}")
        for name, unit in UNITS.items():
            ds = f["/pass/" + name]
            check(ds.attrs.get("units") == unit,
                  f"/pass/{name}: units {ds.attrs.get('units')!r}, "
                  f"expected {unit!r}")
        for name in SERIES:
            ds = f["/pass/" + name]
            check(ds.shape == t.shape, f"/pass/{name} shape {ds.shape}")
            check(len(ds.dims[0]) >= 1 and ds.dims[0][0].id == t.id,
                  f"/pass/{name}: dim 0 is not /pass/t")
            check(ds.maxshape == (None,), f"/pass/{name} not extendible")
        for name in NODAL:
            ds = f["/pass/" + name]
            check(ds.shape == mesh_x.shape, f"/pass/{name} shape {ds.shape}")
            check(len(ds.dims[0]) >= 1 and ds.dims[0][0].id == mesh_x.id,
                  f"/pass/{name}: dim 0 is not /mesh/x")
        case = f["/input/case"].asstr()[()]
        check(isinstance(case, str) and "[track]" in case,
              "/input/case does not hold the case text")
        check("n_steps" in f["/pass"].attrs and
              "wall_time" in f["/pass"].attrs,
              "/pass lacks n_steps or wall_time")
        return len(datasets)


def check_xarray(path):
    if importlib.util.find_spec("xarray") is None:
        print("note: xarray is not importable; skipped the xarray check")
        return
    import xarray as xr
    engines = [e for e, mod in (("h5netcdf", "h5netcdf"),
                                ("netcdf4", "netCDF4"))
               if importlib.util.find_spec(mod) is not None]
    if not engines:
        print("note: xarray has neither h5netcdf nor netCDF4; skipped")
        return
    for engine in engines:
        try:
            with xr.open_dataset(path, engine=engine, group="pass") as ds:
                check(ds["contact_force"].dims == ("t",),
                      f"xarray/{engine}: contact_force dims "
                      f"{ds['contact_force'].dims}")
                check(ds["support_load_max"].dims == ("x",),
                      f"xarray/{engine}: support_load_max dims "
                      f"{ds['support_load_max'].dims}")
                check(ds["contact_force"].attrs.get("units") == "N",
                      f"xarray/{engine}: contact_force units")
                check("t" in ds.coords and "x" in ds.coords,
                      f"xarray/{engine}: coords {list(ds.coords)}")
            with xr.open_dataset(path, engine=engine, group="mesh") as ds:
                check(ds["x"].attrs.get("units") == "m",
                      f"xarray/{engine}: /mesh/x units")
            with xr.open_dataset(path, engine=engine) as ds:
                check(ds.attrs.get("case_name", "") != "",
                      f"xarray/{engine}: root case_name")
            print(f"xarray ({engine}): /pass, /mesh and / open")
        except Exception as e:  # any failure to open is a failure
            failures.append(f"xarray/{engine}: {type(e).__name__}: {e}")


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        n = check_h5py(argv[1])
        print(f"h5py: {n} datasets checked in {argv[1]}")
    except (OSError, KeyError) as e:
        failures.append(f"h5py: {type(e).__name__}: {e}")
    check_xarray(argv[1])
    for msg in failures:
        print("FAIL:", msg)
    print("check_output:", "failed" if failures else "passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
