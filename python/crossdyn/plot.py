"""crossdyn.plot: shared helpers for the figures (and postprocess/ scripts).

Reading a crossdyn HDF5 file (layout: docs/output.md) with h5py, labelling
axes from the datasets' units/long_name, marking the crossing nose and writing
PNG, PDF or SVG files (FORMAT, set by --format). matplotlib is switched to the Agg backend on import, so the
scripts run without a display.
"""
import os

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is set)

NOSE_PARAM = "/input/parameters/geometry/nose_position"
FORMATS = ("png", "pdf", "svg")
FORMAT = "png"  # the format save() writes; set_format() changes it


def set_format(fmt):
    """Make save() write fmt ("png", "pdf" or "svg")."""
    global FORMAT
    if fmt not in FORMATS:
        raise ValueError(f"format {fmt!r}: not one of {', '.join(FORMATS)}")
    FORMAT = fmt


def add_format_argument(ap):
    """--format png|pdf|svg on an argparse parser."""
    ap.add_argument("--format", default="png", choices=FORMATS,
                    help="figure format (png, pdf or svg; default png)")


def open_result(path):
    """Open a crossdyn HDF5 file read-only."""
    return h5py.File(path, "r")


def case_name(f):
    """The case name (root attribute case_name), or the file stem."""
    name = f.attrs.get("case_name", "")
    if isinstance(name, bytes):
        name = name.decode("utf-8", "replace")
    return name or os.path.splitext(os.path.basename(f.filename))[0]


def nose_position(f):
    """The crossing nose x_ED (m) from the resolved parameters, or None."""
    if NOSE_PARAM not in f:
        return None
    value = float(f[NOSE_PARAM][()])
    return value if np.isfinite(value) else None


def read(f, path):
    """A dataset as a float array with its units and long_name."""
    ds = f[path]
    return (np.asarray(ds[()], dtype=float), ds.attrs.get("units", ""),
            ds.attrs.get("long_name", ds.name))


def read_pass(f, group="/pass"):
    """The datasets of a pass group and /mesh/x, as float arrays (keys are
    the dataset names; "x" is the mesh)."""
    out = {"x": np.asarray(f["/mesh/x"][()], dtype=float)}
    for name, ds in f[group].items():
        if isinstance(ds, h5py.Dataset) and name != "x":
            out[name] = np.asarray(ds[()], dtype=float)
    return out


def finite(values):
    """values with non-finite entries (untouched envelopes) as NaN."""
    values = np.array(values, dtype=float)
    values[~np.isfinite(values)] = np.nan
    return values


def label(text, unit):
    """An axis label 'text (unit)'."""
    return f"{text} ({unit})" if unit else text


def mark_nose(ax, x_nose):
    """A vertical dashed line at the crossing nose (when known)."""
    if x_nose is not None:
        ax.axvline(x_nose, color="0.3", linestyle="--", linewidth=1.0,
                   label=f"crossing nose x = {x_nose:g} m")


def title(ax, f, what):
    ax.set_title(f"{case_name(f)}: {what}")


def output_path(h5_path, outdir, suffix):
    """<outdir or the file's folder>/<file stem>_<suffix>.png (the
    extension becomes FORMAT's in save())"""
    stem = os.path.splitext(os.path.basename(h5_path))[0]
    folder = outdir or os.path.dirname(os.path.abspath(h5_path))
    os.makedirs(folder, exist_ok=True)
    return os.path.join(folder, f"{stem}_{suffix}.png")


def read_csv(path):
    """A CSV file with a header as a dict of columns (floats where possible)."""
    import csv
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    cols = {}
    for j, name in enumerate(head):
        vals = [r[j] for r in body]
        try:
            cols[name] = np.array([float(v) for v in vals])
        except ValueError:
            cols[name] = np.array(vals)
    return cols


def save(fig, path, dpi=150):
    """Write fig in FORMAT (path's extension replaced), close it, print and
    return the path written."""
    root, ext = os.path.splitext(path)
    if ext.lower() in (".png", ".pdf", ".svg"):
        path = root + "." + FORMAT
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    print(path)
    return path


def figure(nrows=1, sharex=False):
    """A figure with nrows axes stacked vertically (list of axes)."""
    fig, axes = plt.subplots(nrows, 1, sharex=sharex,
                             figsize=(8.0, 3.2 * nrows + 0.6), squeeze=False)
    return fig, [a for a in axes[:, 0]]
