"""crossdyn.plot: shared helpers for the figures (and postprocess/ scripts).

Reading a crossdyn HDF5 file (layout: docs/output.md) with h5py, the
display units of the figures (display(): SI -> kN, mm, N/mm^2, ...),
labelling axes, marking the crossing nose and writing PNG, PDF or SVG files
(save(); FORMAT, set by --format, or the suffix of -o FILE). matplotlib is
switched to the Agg backend on import, so the scripts run without a display.
"""
import os

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
matplotlib.rcParams["svg.hashsalt"] = "crossdyn"  # reproducible SVG ids
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is set)

NOSE_PARAM = "/input/parameters/geometry/nose_position"
FORMATS = ("png", "pdf", "svg")
FORMAT = "png"  # the format save() writes; set_format() changes it
ECHO = True  # save() prints each path it writes


def set_format(fmt):
    """Make save() write fmt ("png", "pdf" or "svg")."""
    global FORMAT
    if fmt not in FORMATS:
        raise ValueError(f"format {fmt!r}: not one of {', '.join(FORMATS)}")
    FORMAT = fmt


def add_format_argument(ap, default="png"):
    """--format png|pdf|svg on an argparse parser."""
    ap.add_argument("--format", default=default, choices=FORMATS,
                    help="figure format (png, pdf or svg; default png%s)"
                    % ("" if default else ", or the suffix of -o"))


def add_output_arguments(ap, what="the figure"):
    """-o/--output FILE and --format png|pdf|svg (default: FILE's suffix,
    else png); resolve them with output_file()."""
    ap.add_argument("-o", "--output", help=f"{what} (its suffix .png, .pdf "
                    "or .svg picks the format)")
    add_format_argument(ap, default=None)


def format_of(path):
    """"png", "pdf" or "svg" from path's suffix, else None."""
    ext = os.path.splitext(path or "")[1].lower().lstrip(".")
    return ext if ext in FORMATS else None


def output_file(output, fmt, default):
    """The path to write and its format from -o OUTPUT and --format FMT:
    FMT, else OUTPUT's suffix, else png; OUTPUT (default: DEFAULT with
    the format's suffix) gets the format's suffix when it has none of
    png/pdf/svg. A FMT that contradicts OUTPUT's suffix is a ValueError."""
    have = format_of(output)
    if fmt and have and fmt != have:
        raise ValueError(f"--format {fmt} but -o {output} ends in .{have}")
    fmt = fmt or have or "png"
    if fmt not in FORMATS:
        raise ValueError(f"format {fmt!r}: not one of {', '.join(FORMATS)}")
    path = output or default
    if format_of(path):
        path = os.path.splitext(path)[0]
    return path + "." + fmt, fmt


#: SI unit (as the files' units attribute spells it) -> (factor, unit
#: shown): the figures' display units, as the paper writes them
DISPLAY = {"N": (1e-3, "kN"), "N/m": (1e-3, "kN/m"),
           "N/m^2": (1e-6, "N/mm^2"), "m": (1e3, "mm"),
           "m/s": (1e3, "mm/s"), "m/s^2": (1.0, "m/s^2"), "s": (1.0, "s"),
           "kg": (1e-3, "t"), "Mt": (1.0, "Mt"), "1": (1.0, "")}


def text(v):
    """An attribute as str (h5py gives bytes or str)."""
    return v.decode("utf-8", "replace") if isinstance(v, bytes) else str(v)


def display(values, units, table=None):
    """values (in units, SI as in the file) in the figures' display unit:
    (values x factor, unit shown); units not in the table stay as they
    are."""
    units = text(units) if units is not None else ""
    factor, shown = (table or DISPLAY).get(units, (1.0, units))
    return np.asarray(values, dtype=float) * factor, shown


def units_of(f, path):
    """The units attribute of a dataset ("" when it has none)."""
    return text(f[path].attrs.get("units", ""))


def tonnage_mt(f, path):
    """A tonnage dataset in Mt, the figures' unit: the files hold kg (SI;
    lifecycles written before that hold Mt, and say so in units)."""
    v = np.asarray(f[path][()], dtype=float)
    u = units_of(f, path)
    if u == "kg":
        return v / 1e9
    if u == "Mt":
        return v
    raise ValueError(f"{path}: tonnage in units {u!r}, expected kg or Mt")


def unit_text(unit):
    """A unit as mathtext for a label: N/mm^2 -> N/mm$^2$."""
    import re
    return re.sub(r"\^(-?[0-9]+)", r"$^{\1}$", unit)


def filled(f, path):
    """A dataset as floats with its _FillValue (never reached) as NaN."""
    ds = f[path]
    v = np.array(ds[()], dtype=float)
    fill = ds.attrs.get("_FillValue")
    if fill is not None:
        v[v == float(np.asarray(fill).ravel()[0])] = np.nan
    v[~np.isfinite(v)] = np.nan
    return v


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


def label(what, unit):
    """An axis label 'what (unit)', unit in mathtext (N/mm$^2$)."""
    return f"{what} ({unit_text(unit)})" if unit and unit != "1" else what


#: line styles and markers of the profiles of several snapshots, cycled
PROFILE_STYLES = ("-", "--", "-.", ":")
PROFILE_MARKERS = ("o", "s", "^", "v", "D", "P", "X")


def profile_styles(n, npoints):
    """plot() keywords for n profiles of npoints each (the snapshots of a
    lifecycle, earliest first) that stay distinguishable where two lie on
    each other: colours along viridis, a line style and a marker of their
    own (about 12 per curve, evenly spaced on the page whatever the mesh's
    grading, staggered between the curves), and the earlier curves wider
    and beneath the later ones, so that a later curve over an earlier one
    leaves it showing at both sides. npoints: unused, kept for callers."""
    import matplotlib
    cmap = matplotlib.colormaps["viridis"]
    step = 1.0 / 12  # of the axes' diagonal, in display space
    out = []
    for i in range(n):
        t = i / max(1, n - 1)
        out.append({"color": cmap(0.92 * t), "lw": 2.8 - 1.8 * t,
                    "ls": PROFILE_STYLES[i % len(PROFILE_STYLES)],
                    "marker": PROFILE_MARKERS[i % len(PROFILE_MARKERS)],
                    "ms": 4.5, "markevery": (step * i / max(1, n), step),
                    "zorder": 2 + i})
    return out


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


def save(fig, path, dpi=150, fmt=None):
    """Write fig in fmt (default FORMAT; path's .png/.pdf/.svg suffix
    replaced, else one appended) as PATH.partial renamed to PATH, close
    it, print (if ECHO) and return the path written."""
    fmt = fmt or FORMAT
    if fmt not in FORMATS:
        raise ValueError(f"format {fmt!r}: not one of {', '.join(FORMATS)}")
    root = os.path.splitext(path)[0] if format_of(path) else path
    path = root + "." + fmt
    partial = path + ".partial"
    try:
        fig.savefig(partial, dpi=dpi, bbox_inches="tight", format=fmt,
                    metadata=_METADATA[fmt])
        os.replace(partial, path)
    finally:
        plt.close(fig)
        if os.path.exists(partial):
            os.remove(partial)
    if ECHO:
        print(path)
    return path


# no creation date or software version in the files: the same figure
# from the same data is the same file
_METADATA = {"png": {"Software": None},
             "pdf": {"Creator": None, "Producer": None,
                     "CreationDate": None},
             "svg": {"Creator": None, "Date": None}}


def figure(nrows=1, sharex=False):
    """A figure with nrows axes stacked vertically (list of axes)."""
    fig, axes = plt.subplots(nrows, 1, sharex=sharex,
                             figsize=(8.0, 3.2 * nrows + 0.6), squeeze=False)
    return fig, [a for a in axes[:, 0]]
