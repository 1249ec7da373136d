#!/usr/bin/python3
"""The crossdyn Python package: pip install ./python --target TMP (offline,
no build isolation), import it from there, open every group kind with
crossdyn.open (values equal h5py's), and every figure of crossdyn.figures
on real files of the crossdyn program (a pass, a lifecycle, a campaign
with --compare, a compare file, a sweep, a convergence study, a small
work-precision table of crossdyn runs, the lifecycles of two settlement
laws):

- each figure's builder draws the data as h5py (or the CSV) gives them, in
  the display unit the figure's axis label names (kN, mm, N/mm^2, km/h),
  to 1e-12 relative; the long-term stiffness axis is N/mm^2 of the file's
  N/m^2 values (1 N/mm^2 = 1e6 N/m^2), never kN/mm^2;
- every figure's data lines (Line2D data read back from the Figure; the
  predict figure's band from its polygon) equal the file's datasets in the
  unit the axis names, to 1e-12 relative; the lifecycle's tonnage axis is
  logarithmic; the profiles' curves differ in line style, marker and
  width, and their legend is outside the axes;
- every axis label writes its unit as "(unit)" at its end: no [unit], no
  qualifier inside the parentheses ("(mm, down)"), no "(-)", no bare
  unit; in the figure objects and, read from the source, in every label
  call of postprocess/ and python/crossdyn/;
- crossdyn.open of FIT.h5 and PRED.h5: the values equal h5py's, over the
  named dimensions (parameter with the keys, tonnage, run, cycle);
- each plot_* function writes PNG and PDF, and its postprocess/ command
  line writes SVG (--format svg) and picks the format from -o's suffix;
  every file is valid and non-trivial: the PNG signature, a decodable
  image of at least 400 x 250 pixels, more than 1 % of them drawn and
  0.05 % in colour (the data lines; axes, text and grids are grey);
  %PDF- ... %%EOF with a page and a coloured stroke or fill in its
  content; an <svg> root with more than 20 drawn elements, one coloured.

usage: test_package.py CROSSDYN WORKDIR"""
import csv
import os
import re
import shutil
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
POST = os.path.join(ROOT, "postprocess")
sys.path.insert(0, os.path.join(ROOT, "tests"))
import test_netcdf_files  # noqa: E402
sys.path.insert(0, os.path.join(ROOT, "tests", "faults"))
import common  # noqa: E402  (the paper case)

FAILS = []
RTOL = 1e-12


def check(what, ok, detail=""):
    print("%s  %s%s" % ("ok  " if ok else "FAIL", what,
                        "" if ok else ": %s" % (detail,)))
    if not ok:
        FAILS.append(what)


def run(cmd, cwd):
    # the files of the paper-consistent case (tests/faults/common.py): the
    # package reads them the same on every case, and they are quick to make
    cmd = cmd[:1] + common.with_paper(cmd[1:])
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s: exit %d: %s" % (" ".join(cmd), p.returncode,
                                                 p.stderr[-400:]))
    return p


# ---- files the figures need beyond test_netcdf_files ------------------------

def make_more(xd, work, files):
    """A convergence study (3 grids), a work-precision table of real runs
    (ida, cvode, newmark-paper against an ida rtol 1e-8 reference; the
    bench's CSV columns, errors computed here with h5py) and a short
    lifecycle of a second settlement law."""
    import h5py
    import numpy as np
    j = lambda n: os.path.join(work, n)  # noqa: E731
    run([xd, "converge", "--dx", "0.04,0.02,0.01", "--no-plot", "--quiet",
         "-o", j("conv")], work)
    files["converge"] = j("conv.csv")
    base = ["--set", "track.dx=40 mm", "--quiet"]
    hertz = ["--set", "solver.contact=hertz"]
    runs = [("ref", "ida", 1e-8, hertz + ["--set", "solver.rtol=1e-8",
                                          "--set", "solver.atol=1e-11 m",
                                          "--set",
                                          "solver.atol_velocity=1e-6 m/s"])]
    for rtol in (1e-4, 1e-5, 1e-6):
        runs.append(("ida", "ida", rtol, hertz + ["--set",
                                                  "solver.rtol=%g" % rtol]))
    for rtol in (1e-4, 1e-5):
        runs.append(("cvode", "cvode", rtol,
                     hertz + ["--set", "solver.rtol=%g" % rtol]))
    for k in (1, 2):  # dt = dx/v, dx/(2v); v = 100 km/h (the default)
        dt = 0.04 / (100 / 3.6) / k
        runs.append(("newmark", "newmark-paper", dt,
                     ["--set", "solver.dt=%.17g s" % dt]))
    got = []
    for i, (tag, method, value, sets) in enumerate(runs):
        out = j("wp%d.h5" % i)
        run([xd, "run", "--set", "solver.method=" + method, "-o", out]
            + base + sets, work)
        with h5py.File(out, "r") as f:
            x = f["/pass/x"][()]
            x0 = float(f["/input/parameters/vehicle/x_start"][()])
            x1 = float(f["/input/parameters/vehicle/x_end"][()])
            q = f["/pass/support_load_max"][()]
            inside = (x >= x0) & (x <= x1)
            got.append((tag, value, q[inside],
                        float(np.max(f["/pass/contact_force"][()])),
                        float(f["/pass"].attrs["wall_time"]),
                        int(f["/pass"].attrs["n_steps"])))
    ref = got[0]
    with open(j("wp.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["method", "value", "max_order", "atol_v_factor",
                    "cpu_time", "wall_time", "steps", "peak_contact_force",
                    "q_ref", "err_support_load", "err_peak_force"])
        for tag, value, q, peak, wall, steps in got[1:]:
            w.writerow([tag, "%.6g" % value, 2, 1, "%.6g" % wall,
                        "%.6g" % wall, steps, "%.10g" % peak,
                        "%.10g" % np.max(ref[2]),
                        "%.6g" % (np.max(np.abs(q - ref[2]))
                                  / np.max(ref[2])),
                        "%.6g" % (abs(peak - ref[3]) / ref[3])])
    files["workprecision"] = j("wp.csv")
    run([xd, "run", "--set", "longterm.cycles=10", "--set",
         "longterm.snapshot_cycles=5,10", "--set", "settlement.law=sato",
         "-o", j("sato.h5")], work)
    files["sato"] = j("sato.h5")


# ---- validity of the written files ------------------------------------------

def _colour(rgb):
    """Whether an (r, g, b) in [0, 1] is a colour, not white/grey/black
    (the data lines are coloured; frames, ticks, text and grids are not)."""
    return max(rgb) - min(rgb) > 0.15


def valid(path, fmt):
    """None if path is a valid, non-trivial figure file of fmt, else why:
    the format's signature and structure, and coloured ink (a figure with
    axes but no data has none)."""
    import re
    import zlib
    import matplotlib.image
    import numpy as np
    if not os.path.isfile(path):
        return "not written"
    data = open(path, "rb").read()
    if fmt == "png":
        if not data.startswith(b"\x89PNG\r\n\x1a\n") or data[12:16] != b"IHDR":
            return "no PNG signature"
        w, h = struct.unpack(">II", data[16:24])
        img = np.asarray(matplotlib.image.imread(path))[..., :3]
        ink = float(np.mean(np.any(img < 0.9, axis=-1)))
        colour = float(np.mean(img.max(axis=-1) - img.min(axis=-1) > 0.15))
        if img.shape[:2] != (h, w) or w < 400 or h < 250 or ink < 0.01 \
                or colour < 5e-4:
            return "%dx%d, %.4f drawn, %.4f in colour" % (w, h, ink, colour)
    elif fmt == "pdf":
        if not data.startswith(b"%PDF-") or b"%%EOF" not in data[-32:] \
                or b"/Type /Page" not in data:
            return "not a PDF with a page (%d bytes)" % len(data)
        ops = []
        # up to endstream, the end-of-line before it included: a compressed
        # stream may end in the byte 13 itself, and decompressobj leaves
        # what follows the stream's end aside
        for m in re.finditer(rb"stream\r?\n(.*?)endstream", data, re.S):
            try:
                ops += re.findall(rb"([0-9.]+) ([0-9.]+) ([0-9.]+) (?:RG|rg)",
                                  zlib.decompressobj().decompress(m.group(1)))
            except zlib.error:
                pass
        if not any(_colour([float(v) for v in op]) for op in ops):
            return "no coloured ink in the page (%d colour operators)" % len(ops)
    else:
        try:
            root = ET.fromstring(data)
        except ET.ParseError as e:
            return "not XML: %s" % e
        ns = "{http://www.w3.org/2000/svg}"
        drawn = sum(1 for e in root.iter() if e.tag in (
            ns + "path", ns + "use", ns + "line", ns + "polyline",
            ns + "rect", ns + "text"))
        colours = re.findall(r"(?:stroke|fill): #([0-9a-f]{6})",
                             data.decode("utf-8", "replace"))
        if root.tag != ns + "svg" or drawn <= 20 or not any(
                _colour([int(c[i:i + 2], 16) / 255 for i in (0, 2, 4)])
                for c in colours):
            return "root %s, %d drawn elements, colours %s" % (
                root.tag, drawn, sorted(set(colours)))
    return None


# ---- the figures' data against h5py and the CSV -----------------------------

def same(a, b):
    import numpy as np
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.allclose(
        a, b, rtol=RTOL, atol=0, equal_nan=True))


def data_lines(ax):
    """The data lines of an axes (not the nose marker or guides)."""
    return [ln for ln in ax.get_lines()
            if not ln.get_label().startswith(("crossing nose", "slope"))]


def check_data(crossdyn, files):
    """Each builder against h5py/CSV; returns nothing, records checks."""
    import h5py
    import numpy as np
    import matplotlib.pyplot as plt
    F = crossdyn.figures

    figs = F.pass_figures(files["pass"])
    with h5py.File(files["pass"], "r") as f:
        xc, fc = f["/pass/x_contact"][()], f["/pass/contact_force"][()]
        unit = f["/pass/contact_force"].attrs["units"]
    ln = data_lines(figs["contact_force"].axes[0])[0]
    ylab = figs["contact_force"].axes[0].get_ylabel()
    check("pass_figures: F_C in kN = h5py's N / 1e3 over x_c",
          unit in ("N", b"N") and "(kN)" in ylab and same(ln.get_xdata(), xc)
          and same(ln.get_ydata(), fc / 1e3), ylab)
    for fig in figs.values():
        plt.close(fig)

    figs = F.longterm_figures(files["lifecycle"], cycles=(1, 2000))
    with h5py.File(files["lifecycle"], "r") as f:
        k = f["/longterm/stiffness"][()]
        k_units = f["/longterm/stiffness"].attrs["units"]
        s = f["/longterm/settlement"][()]
        cyc = f["/longterm/cycle"][()]
    ax_s, ax_k = figs["profiles"].axes[:2]
    lk, ls = data_lines(ax_k), data_lines(ax_s)
    rows = [0, len(cyc) - 1]
    check("longterm_figures: rows at cycles 1 and 2000",
          cyc[0] == 1 and cyc[-1] == 2000 and len(lk) == 2 and len(ls) == 2,
          (cyc[[0, -1]], len(lk)))
    check("longterm_figures: stiffness axis N/mm^2 = h5py's N/m^2 x 1e-6",
          k_units in ("N/m^2", b"N/m^2") and "N/mm$^{2}$" in
          ax_k.get_ylabel() and "kN" not in ax_k.get_ylabel() and
          len(lk) == 2 and all(same(lk[i].get_ydata(), k[r] * 1e-6)
                               for i, r in enumerate(rows)),
          (k_units, ax_k.get_ylabel(),
           [float(np.max(ln.get_ydata())) for ln in lk],
           float(np.max(k))))
    check("longterm_figures: settlement in mm = h5py's m x 1e3",
          "(mm)" in ax_s.get_ylabel() and len(ls) == 2 and
          all(same(ls[i].get_ydata(), s[r] * 1e3) for i, r in enumerate(rows)),
          ax_s.get_ylabel())
    for fig in figs.values():
        plt.close(fig)

    figs = F.campaign_figures(files["campaign"])
    with h5py.File(files["campaign"], "r") as f:
        g = f["/campaign/growth"][()]
        gs = f["/compare/growth_sim"][()]
        xn = f["/campaign/x_from_nose"][()]
    m, sim = (data_lines(a) for a in figs["growth"].axes[:2])
    check("campaign_figures: measured and simulated growth in mm over x "
          "from the nose",
          len(m) == len(g) and len(sim) == len(gs) and
          all(same(m[i].get_ydata(), g[i] * 1e3) and
              same(m[i].get_xdata(), xn) for i in range(len(g))) and
          all(same(sim[i].get_ydata(), gs[i] * 1e3) for i in range(len(gs))),
          (len(m), len(sim)))
    for fig in figs.values():
        plt.close(fig)

    fig = F.compare_figure(files["compare"])
    with h5py.File(files["compare"], "r") as f:
        c = f["/compare"]
        names = [n for n in c.attrs["quantities"].split(",") if n] \
            if isinstance(c.attrs["quantities"], str) else \
            [n for n in c.attrs["quantities"].decode().split(",") if n]
        ref0 = c[names[0]]["reference"][()]
        u0 = c[names[0]].attrs["units"]
    ln = data_lines(fig.axes[0])[0]
    factor = {"N": 1e-3, "N/m": 1e-3, "m": 1e3}.get(
        u0.decode() if isinstance(u0, bytes) else u0)
    check("compare_figure: a panel per quantity, REF in display units",
          factor is not None and len(fig.axes) == 2 * len(names) and
          same(ln.get_ydata(), ref0 * factor), (u0, len(fig.axes)))
    plt.close(fig)

    fig = F.converge_figure(files["converge"])
    with open(files["converge"], newline="") as fh:
        rows_c = list(csv.DictReader(fh))
    h = np.array([float(r["value"]) for r in rows_c])
    qmax = np.array([float(r["q_max"]) for r in rows_c])
    qref = float(rows_c[-1]["q_ref"])
    lines = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    ln = lines.get("support load, max")
    check("converge_figure: support load max-norm difference / finest max "
          "over the coarser dx",
          ln is not None and same(ln.get_xdata(), h[:-1]) and
          same(ln.get_ydata(), qmax[:-1] / qref), sorted(lines))
    plt.close(fig)

    fig = F.workprecision_figure(files["workprecision"])
    with open(files["workprecision"], newline="") as fh:
        rows_w = list(csv.DictReader(fh))
    ida = [r for r in rows_w if r["method"] == "ida"]
    ln = [ln for ln in fig.axes[1].get_lines()
          if ln.get_label().startswith("ida")]
    check("workprecision_figure: ida's peak-force error over CPU time",
          len(ln) == 1 and same(ln[0].get_xdata(),
                                [float(r["cpu_time"]) for r in ida])
          and same(ln[0].get_ydata(),
                   [float(r["err_peak_force"]) for r in ida]),
          [x.get_label() for x in fig.axes[1].get_lines()])
    plt.close(fig)

    sweep = os.path.dirname(files["sweep_index"])
    fig = F.sweep_figure(sweep, "vehicle.speed", "peak_contact_force")
    with h5py.File(files["sweep_index"], "r") as f:
        v = f["/axes/vehicle.speed"][()]
        pk = f["/metrics/peak_contact_force"][()]
    ln = fig.axes[0].get_lines()
    o = np.argsort(v)
    check("sweep_figure: peak contact force (kN) over the speed (km/h)",
          len(ln) == 1 and "(km/h)" in fig.axes[0].get_xlabel() and
          "(kN)" in fig.axes[0].get_ylabel() and
          same(ln[0].get_xdata(), v[o] * 3.6) and
          same(ln[0].get_ydata(), pk[o] / 1e3),
          (fig.axes[0].get_xlabel(), fig.axes[0].get_ylabel()))
    plt.close(fig)

    runs = [("paper", files["lifecycle"]), ("sato", files["sato"])]
    fig = F.settlement_laws_figure(runs)
    ok = True
    for i, (law, path) in enumerate(runs):
        with h5py.File(path, "r") as f:
            x = f["/mesh/x"][()]
            nose = f["/input/parameters/geometry/nose_position"][()]
            p = int(np.argmin(np.abs(x - nose)))
            mt = f["/longterm/tonnage"][()] / 1e9      # kg -> Mt
            assert f["/longterm/tonnage"].attrs["units"] == "kg"
            s = f["/longterm/settlement"][()]
        ln = fig.axes[0].get_lines()[i]
        ok = ok and ln.get_label() == law and same(ln.get_xdata(), mt) and \
            same(ln.get_ydata(), s[:, p] * 1e3)
    check("settlement_laws_figure: nose settlement (mm) over tonnage (Mt) "
          "per law", ok)
    plt.close(fig)


# ---- axis labels: "(unit)" at the end -----------------------------------------

_U = (r"(?:mm|m|um|kN|kN/m|N|N/m|[k]?N/mm(?:\^2|\$\^\{2\}\$)|Mt|t|s|"
      r"km/h|m/s|mm/s|m/s(?:\^2|\$\^\{2\}\$)|1/m|Hz|%)")
_BAD_ANY = ((re.compile(r"\[\s*" + _U + r"\s*\]"), "a unit in [ ]"),
            (re.compile(r"\(\s*" + _U + r"\s*[,;]"),
             "a qualifier inside the unit's ( )"),
            (re.compile(r"\(-\)"), "(-) for a dimensionless number"))
_UNIT_PAREN = re.compile(r"\(\s*" + _U + r"\s*\)")
LABEL_CALLS = ("set_xlabel", "set_ylabel", "xlabel", "ylabel")


def label_problem(text, is_label=True):
    """Why an axis label (or any text, is_label False: the first three
    rules) does not write its unit as "(unit)" at its end; None if it
    does."""
    for rx, why in _BAD_ANY:
        if rx.search(text):
            return why
    if not is_label:
        return None
    if re.fullmatch(r"\s*" + _U + r"\s*", text):
        return "a bare unit, no quantity"
    for m in _UNIT_PAREN.finditer(text):
        if text[m.end():].strip():
            return "text after the unit's ( )"
    return None


def _literal(node):
    """The text of a label argument as far as the source gives it (an
    f-string's fields as {}, a % format's template, P.label(what, unit)
    as label() writes it), or None."""
    import ast
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.JoinedStr):
        return "".join(v.value if isinstance(v, ast.Constant) else "{}"
                       for v in node.values)
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mod):
        return _literal(node.left)
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
        a, b = _literal(node.left), _literal(node.right)
        return None if a is None or b is None else a + b
    name = getattr(node, "func", None)
    if isinstance(node, ast.Call) and getattr(name, "attr", getattr(
            name, "id", "")) == "label" and len(node.args) == 2:
        w, u = _literal(node.args[0]), _literal(node.args[1])
        if w is not None and u is not None:
            return w + (" (%s)" % u if u and u != "1" else "")
    return None


def source_label_problems(paths):
    """FILE:LINE: text: why, for every label call (set_xlabel, ...) of the
    sources that breaks label_problem, and every other string (docstrings
    aside) with a [unit], a "(unit, ...)" or a "(-)"."""
    import ast
    out = set()
    for p in paths:
        tree = ast.parse(open(p).read(), p)
        docs = {id(n.body[0].value) for n in ast.walk(tree)
                if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef))
                and n.body and isinstance(n.body[0], ast.Expr)}
        for node in ast.walk(tree):
            f = getattr(node, "func", None)
            if isinstance(node, ast.Call) and node.args and getattr(
                    f, "attr", getattr(f, "id", "")) in LABEL_CALLS:
                t = _literal(node.args[0])
                why = t is not None and label_problem(t)
            elif isinstance(node, ast.Constant) and \
                    isinstance(node.value, str) and id(node) not in docs:
                t, why = node.value, label_problem(node.value, False)
            else:
                continue
            if why:
                out.add("%s:%d: %r: %s" % (os.path.relpath(p, ROOT),
                                           node.lineno, t, why))
    return sorted(out)


def figure_label_problems(fig):
    """label_problem of every axis label of a Figure (twin axes and
    colour bars included)."""
    out = []
    for ax in fig.axes:
        for t in (ax.get_xlabel(), ax.get_ylabel()):
            why = t and label_problem(t)
            if why:
                out.append((t, why))
    return out


def check_label_rules():
    """The rules fail on the forms they forbid (so that passing means
    something) and the static scan over postprocess/ and python/crossdyn/."""
    import glob
    bad = ["tonnage [Mt]", "settlement s (mm, down)", "x (m), travel ->",
           "gain G (-)", "1/m", "k_T [kN/mm^2]"]
    good = ["settlement s, downward (mm)", "tonnage, log scale (Mt)",
            "bed stiffness $k_T$ (N/mm$^{2}$)", "s = beta (x - v t)",
            "load cycle $N$ at the jump", "curvature (1/m)"]
    check("label rules: refuse %s, accept %s" % (bad, good),
          all(label_problem(b) for b in bad) and
          not any(label_problem(g) for g in good),
          {t: label_problem(t) for t in bad + good})
    srcs = sorted(glob.glob(os.path.join(POST, "*.py")) +
                  glob.glob(os.path.join(ROOT, "python", "crossdyn", "*.py")))
    probs = source_label_problems(srcs)
    check("every axis label in postprocess/ and python/crossdyn/ (%d files) "
          "writes (unit) at its end" % len(srcs), len(srcs) > 10 and
          not probs, probs[:8])


# ---- the figures not covered above: every data line against h5py -------------

def _lines_equal(lines, want):
    """lines (Line2D) against want [(label or None, x, y)], in order."""
    if len(lines) != len(want):
        return False
    return all((lab is None or ln.get_label() == lab) and
               same(ln.get_xdata(), x) and same(ln.get_ydata(), y)
               for ln, (lab, x, y) in zip(lines, want))


def check_more_data(crossdyn, files):
    import h5py
    import numpy as np
    import matplotlib.pyplot as plt
    F = crossdyn.figures
    problems = []

    def labels_of(name, fig):
        problems.extend((name,) + p for p in figure_label_problems(fig))

    def fin(v):
        v = np.array(v, dtype=float)
        v[~np.isfinite(v)] = np.nan
        return v

    figs = F.pass_figures(files["pass"])
    with h5py.File(files["pass"], "r") as f:
        g = {k: f["/pass/" + k][()] for k in (
            "x_contact", "wheel_displacement", "rail_displacement",
            "support_load_max", "deflection_max", "deflection_min")}
        units = {k: f["/pass/" + k].attrs["units"] for k in (
            "wheel_displacement", "support_load_max", "deflection_max")}
        x = f["/mesh/x"][()]
    xc = g["x_contact"]
    ax = figs["displacement"].axes[0]
    check("pass displacement: z_U and z_T(x_c) in mm = h5py's m x 1e3 "
          "over x_c", units["wheel_displacement"] in ("m", b"m") and
          "(mm)" in ax.get_ylabel() and _lines_equal(data_lines(ax), [
              (None, xc, g["wheel_displacement"] * 1e3),
              (None, xc, g["rail_displacement"] * 1e3)]), ax.get_ylabel())
    aq, az = figs["envelopes"].axes[:2]
    check("pass envelopes: q0 in kN/m (N/m / 1e3), deflection max and min "
          "in mm, over x", units["support_load_max"] in ("N/m", b"N/m") and
          "(kN/m)" in aq.get_ylabel() and "(mm)" in az.get_ylabel() and
          _lines_equal(data_lines(aq),
                       [(None, x, fin(g["support_load_max"]) / 1e3)]) and
          _lines_equal(data_lines(az), [
              (None, x, fin(g["deflection_max"]) * 1e3),
              (None, x, fin(g["deflection_min"]) * 1e3)]),
          (aq.get_ylabel(), az.get_ylabel()))
    for n, fig in figs.items():
        labels_of("pass " + n, fig)
        plt.close(fig)

    figs = F.longterm_figures(files["lifecycle"], cycles=(1, 1000, 2000))
    with h5py.File(files["lifecycle"], "r") as f:
        x = f["/mesh/x"][()]
        s = f["/longterm/settlement"][()]
        mt = f["/longterm/tonnage"][()] / 1e9     # kg -> Mt
        assert f["/longterm/tonnage"].attrs["units"] in ("kg", b"kg")
        nose = float(f["/input/parameters/geometry/nose_position"][()])
        j = f["/longterm/jumps"]
        jc, dn = j["jump_cycle"][()], j["dN"][()]
        acc = j["accepted"][()] > 0.5
    p = int(np.argmin(np.abs(x - nose)))
    ax = figs["nose"].axes[0]
    check("longterm nose: s at the node nearest x_ED and the largest s (mm) "
          "over tonnage (Mt, kg / 1e9) on a log axis",
          ax.get_xscale() == "log" and "(Mt)" in ax.get_xlabel() and
          "(mm)" in ax.get_ylabel() and _lines_equal(data_lines(ax), [
              (None, mt, s[:, p] * 1e3),
              (None, mt, np.nanmax(s, axis=1) * 1e3)]),
          (ax.get_xscale(), ax.get_xlabel()))
    ax = figs["jumps"].axes[0]
    check("longterm jumps: accepted and rejected dN over the jump cycle + 1",
          _lines_equal(ax.get_lines(), [
              ("accepted", jc[acc] + 1, dn[acc]),
              ("rejected", jc[~acc] + 1, dn[~acc])]) if dn.size else
          not ax.get_lines(), [ln.get_label() for ln in ax.get_lines()])
    ax1, ax2 = figs["profiles"].axes[:2]
    pl = data_lines(ax1)
    styles = [(ln.get_linestyle(), ln.get_marker(), ln.get_linewidth())
              for ln in pl]
    leg = ax1.get_legend()
    fig = figs["profiles"]
    fig.canvas.draw()
    inside = leg is not None and ax1.get_window_extent().overlaps(
        leg.get_window_extent())
    check("longterm profiles: 3 snapshots, each its own line style, marker "
          "and width, the earlier wider and beneath (zorder); the legend "
          "outside the axes", len(pl) == 3 and len(set(styles)) == 3 and
          len({st[0] for st in styles}) == 3 and
          len({st[1] for st in styles}) == 3 and
          all(pl[i].get_linewidth() > pl[i + 1].get_linewidth() and
              pl[i].get_zorder() < pl[i + 1].get_zorder() for i in range(2))
          and leg is not None and not inside, (styles, inside))
    for n, f_ in figs.items():
        labels_of("longterm " + n, f_)
        plt.close(f_)

    figs = F.campaign_figures(files["campaign"])
    def unfilled(d):  # the dataset with its _FillValue as NaN
        v = fin(d[()])
        if "_FillValue" in d.attrs:
            v[v == float(np.ravel(d.attrs["_FillValue"])[0])] = np.nan
        return v
    with h5py.File(files["campaign"], "r") as f:
        mtc = f["/campaign/tonnage"][()] / 1e9
        nd = unfilled(f["/campaign/nose_depth"])
        nds = unfilled(f["/compare/nose_depth_sim"])
    ax = figs["nose"].axes[0]
    ln = ax.get_lines()
    check("campaign nose: measured and simulated growth at the nose (mm) "
          "over tonnage (Mt)", len(ln) >= 2 and "(mm)" in ax.get_ylabel()
          and _lines_equal(ln[:2], [(None, mtc, nd * 1e3),
                                    (None, mtc, nds * 1e3)]), len(ln))
    for n, f_ in figs.items():
        labels_of("campaign " + n, f_)
        plt.close(f_)

    fig = F.compare_figure(files["compare"])
    with h5py.File(files["compare"], "r") as f:
        c = f["/compare"]
        names = [q for q in crossdyn.plot.text(
            c.attrs["quantities"]).split(",") if q]
        want, twins = [], []
        for q in names:
            u = crossdyn.plot.text(c[q].attrs["units"])
            k = {"N": 1e-3, "N/m": 1e-3, "m": 1e3, "m/s": 1e3}[u]
            a = c[q][crossdyn.plot.text(c[q].attrs["axis"])][()]
            r, o = c[q]["reference"][()] * k, c[q]["other"][()] * k
            want.append([(None, a, r), (None, a, o)])
            twins.append([(None, a, o - r)])
    ok = len(fig.axes) == 2 * len(names) and all(
        _lines_equal(fig.axes[i].get_lines(), want[i]) and
        _lines_equal(fig.axes[len(names) + i].get_lines(), twins[i])
        for i in range(len(names)))
    check("compare_figure: REF, OTHER and OTHER - REF of every quantity "
          "(%s) in display units" % ", ".join(names), ok)
    labels_of("compare", fig)
    plt.close(fig)

    fig = F.predict_figure(files["predict"])
    with h5py.File(files["predict"], "r") as f:
        g = f["/predict"]
        mtp = g["tonnage"][()] / 1e9
        sp = g["nose_settlement"][()] * 1e3
        lo, hi = g["nose_settlement_5"][()] * 1e3, \
            g["nose_settlement_95"][()] * 1e3
        lim = float(g.attrs["limit"]) * 1e3
        ct = g["campaign_tonnage"][()] / 1e9
        cm = g["campaign_nose_depth_measured"][()] * 1e3
        cf = g["campaign_nose_depth_fitted"][()] * 1e3
    a0, a1 = fig.axes[:2]
    curve = [ln for ln in a0.get_lines()
             if ln.get_label() == "fitted parameters"]
    limit = [ln for ln in a0.get_lines() if ln.get_label().startswith(
        "limit")]
    band = [pc for pc in a0.collections if "band" in pc.get_label()]
    vert = band[0].get_paths()[0].vertices if band else np.zeros((0, 2))

    def on(xs, ys):  # every (x, y) a vertex of the band's polygon
        return all(np.any(np.isclose(vert[:, 0], xx, rtol=RTOL, atol=0) &
                          np.isclose(vert[:, 1], yy, rtol=RTOL, atol=0))
                   for xx, yy in zip(xs, ys))
    check("predict_figure: the fit's nose settlement (mm) over tonnage (Mt, "
          "kg / 1e9, log axis), the band's polygon through the 5 and 95 "
          "curves, the limit; below, the campaigns measured and fitted",
          len(curve) == 1 and same(curve[0].get_xdata(), mtp) and
          same(curve[0].get_ydata(), sp[0]) and len(limit) == 1 and
          same(limit[0].get_ydata(), [lim, lim]) and len(band) == 1 and
          on(mtp, lo) and on(mtp, hi) and a0.get_xscale() == "log" and
          _lines_equal(a1.get_lines(), [("measured", ct, cm),
                                        ("fitted", ct, cf)]) and
          "(mm)" in a0.get_ylabel() and "(Mt)" in a0.get_xlabel(),
          (len(curve), len(band), a0.get_xlabel(), a0.get_ylabel()))
    labels_of("predict", fig)
    plt.close(fig)

    for name, build in (
            ("converge", lambda: F.converge_figure(files["converge"])),
            ("workprecision",
             lambda: F.workprecision_figure(files["workprecision"])),
            ("sweep", lambda: F.sweep_figure(
                os.path.dirname(files["sweep_index"]), "vehicle.speed",
                "peak_contact_force")),
            ("settlement_laws", lambda: F.settlement_laws_figure(
                [("paper", files["lifecycle"]), ("sato", files["sato"])]))):
        fig = build()
        labels_of(name, fig)
        plt.close(fig)
    check("every figure's axis labels write (unit) at their end", not
          problems, problems[:6])


def check_open_fit(crossdyn, files):
    import h5py
    import numpy as np
    fit = crossdyn.open(files["fit"])
    pred = crossdyn.open(files["predict"])
    with h5py.File(files["fit"], "r") as f:
        keys = crossdyn.plot.text(f["/fit"].attrs["keys"]).split(",")
        v, cov = f["/fit/value"][()], f["/fit/covariance"][()]
        ton, dm = f["/fit/tonnage"][()], f["/fit/nose_depth_measured"][()]
    with h5py.File(files["predict"], "r") as f:
        ns, cyc = f["/predict/nose_settlement"][()], f["/predict/cycle"][()]
        pv = f["/predict/value"][()]
    check("open(FIT.h5): /fit over parameter (the keys), parameter2, "
          "tonnage; values equal h5py's",
          fit.attrs["group"] == "/fit" and
          list(fit["parameter"].values) == keys and
          fit["value"].dims == ("parameter",) and
          np.array_equal(fit["value"].values, v) and
          fit["covariance"].dims == ("parameter", "parameter2") and
          np.array_equal(fit["covariance"].values, cov) and
          np.array_equal(fit["tonnage"].values, ton) and
          fit["nose_depth_measured"].dims == ("tonnage",) and
          np.array_equal(fit["nose_depth_measured"].values, dm),
          {k: fit[k].dims for k in fit.variables})
    check("open(PRED.h5): /predict over run, cycle, parameter; values equal "
          "h5py's",
          pred.attrs["group"] == "/predict" and
          pred["nose_settlement"].dims == ("run", "cycle") and
          np.array_equal(pred["nose_settlement"].values, ns) and
          np.array_equal(pred["cycle"].values, cyc) and
          list(pred["run"].values) == list(range(ns.shape[0])) and
          list(pred["parameter"].values) == keys and
          np.array_equal(pred["value"].values, pv),
          {k: pred[k].dims for k in pred.variables})


# ---- writing every figure -----------------------------------------------------

def check_writers(crossdyn, files, work):
    F = crossdyn.figures
    crossdyn.plot.ECHO = False
    sweep = os.path.dirname(files["sweep_index"])
    runs = [("paper", files["lifecycle"]), ("sato", files["sato"])]
    for fmt in ("png", "pdf"):
        d = os.path.join(work, "fig_" + fmt)
        os.makedirs(d, exist_ok=True)
        o = lambda n: os.path.join(d, n)  # noqa: E731
        written = {
            "plot_pass": F.plot_pass(files["pass"], d, fmt=fmt),
            "plot_longterm": F.plot_longterm(files["lifecycle"], d, fmt=fmt),
            "plot_campaign": F.plot_campaign(files["campaign"], d, fmt=fmt),
            "plot_compare": [F.plot_compare(files["compare"], o("cmp"), fmt)],
            "plot_converge": [F.plot_converge(files["converge"], o("conv"),
                                              fmt)],
            "plot_workprecision": [F.plot_workprecision(
                files["workprecision"], o("wp"), fmt)],
            "plot_sweep": [F.plot_sweep(sweep, "vehicle.speed",
                                        "peak_contact_force", o("sw"), fmt)],
            "plot_settlement_laws": [F.plot_settlement_laws(
                runs, o("laws"), fmt)],
            "plot_predict": [F.plot_predict(files["predict"], o("pred"),
                                            fmt)]}
        counts = {"plot_pass": 3, "plot_longterm": 3, "plot_campaign": 2}
        for name, paths in written.items():
            bad = {p: valid(p, fmt) for p in paths}
            bad = {p: why for p, why in bad.items() if why or
                   not p.endswith("." + fmt)}
            check("%s(..., %s): %d valid %s files" % (
                name, fmt, counts.get(name, 1), fmt.upper()),
                len(paths) == counts.get(name, 1) and not bad, bad or paths)

    # the command lines: --format svg, and -o's suffix picks the format
    d = os.path.join(work, "fig_cli")
    os.makedirs(d, exist_ok=True)
    o = lambda n: os.path.join(d, n)  # noqa: E731
    stem = lambda k: os.path.splitext(os.path.basename(files[k]))[0]  # noqa
    py = sys.executable
    clis = [
        ("plot_pass.py", [files["pass"], "--outdir", d, "--format", "svg"],
         [o(stem("pass") + "_%s.svg" % s) for s in
          ("contact_force", "displacement", "envelopes")]),
        ("plot_longterm.py", [files["lifecycle"], "--outdir", d, "--format",
                              "svg", "--cycles", "1,2000"],
         [o(stem("lifecycle") + "_%s.svg" % s) for s in
          ("profiles", "nose", "jumps")]),
        ("plot_campaign.py", [files["campaign"], "--outdir", d, "--format",
                              "svg"],
         [o(stem("campaign") + "_%s.svg" % s) for s in ("growth", "nose")]),
        ("plot_compare.py", [files["compare"], "-o", o("cmp.svg")],
         [o("cmp.svg")]),
        ("plot_converge.py", [files["converge"], "-o", o("conv"), "--format",
                              "svg", "--title", "convergence"],
         [o("conv.svg")]),
        ("plot_workprecision.py", [files["workprecision"], "-o",
                                   o("wp.svg")], [o("wp.svg")]),
        ("plot_sweep.py", [sweep, "--x", "vehicle.speed", "--y",
                           "peak_contact_force", "-o", o("sw.svg")],
         [o("sw.svg")]),
        ("plot_predict.py", [files["predict"], "-o", o("pred.svg")],
         [o("pred.svg")]),
        ("plot_settlement_laws.py", [o("laws.svg"),
                                     "paper=" + files["lifecycle"],
                                     "sato=" + files["sato"]],
         [o("laws.svg")])]
    for script, args, outs in clis:
        p = subprocess.run([py, os.path.join(POST, script)] + args,
                           capture_output=True, text=True, cwd=work)
        bad = {x: valid(x, "svg") for x in outs}
        bad = {x: why for x, why in bad.items() if why}
        check("%s: SVG (%s)" % (script, " ".join(
            a for a in args if a.startswith("-"))),
            p.returncode == 0 and not bad, (p.returncode, p.stderr[-300:],
                                            bad))
    p = subprocess.run([py, os.path.join(POST, "plot_compare.py"),
                        files["compare"], "-o", o("x.png"), "--format",
                        "pdf"], capture_output=True, text=True, cwd=work)
    check("plot_compare.py -o x.png --format pdf: refused (exit != 0), "
          "nothing written", p.returncode != 0 and "--format pdf" in
          p.stderr and not os.path.exists(o("x.png"))
          and not os.path.exists(o("x.pdf")), (p.returncode, p.stderr))


def main():
    xd, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    target = os.path.join(work, "site")
    p = subprocess.run([sys.executable, "-m", "pip", "install", "--no-index",
                        "--no-build-isolation", "--no-deps", "--target",
                        target, os.path.join(ROOT, "python")],
                       capture_output=True, text=True, cwd=work)
    check("pip install ./python --target", p.returncode == 0,
          p.stderr[-500:])
    sys.path.insert(0, target)
    import crossdyn
    import crossdyn.figures
    import h5py
    import numpy as np
    check("imported from the install", crossdyn.__file__.startswith(target),
          crossdyn.__file__)
    check("the install has every module", all(os.path.isfile(os.path.join(
        target, "crossdyn", m)) for m in ("__init__.py", "plot.py",
                                          "figures.py", "studies.py")))
    files = test_netcdf_files.make(xd, work)
    files.update(test_netcdf_files.make_fit(xd, work))
    make_more(xd, work, files)
    cases = [("pass", None, "pass", "contact_force"),
             ("pass", "pass/fields", "pass/fields", "z"),
             ("lifecycle", None, "longterm", "settlement"),
             ("trajectory", None, "trajectory", "z"),
             ("campaign", None, "campaign", "growth")]
    for kind, group, h5group, var in cases:
        ds = crossdyn.open(files[kind], group)
        with h5py.File(files[kind], "r") as f:
            ref = f[h5group + "/" + var][()]
        check("open(%s, %s).%s equals h5py" % (kind, group, var),
              ds.attrs["group"] == "/" + h5group and
              np.array_equal(ds[var].values, ref))
    idx = crossdyn.open(os.path.dirname(files["sweep_index"]))
    with h5py.File(files["sweep_index"], "r") as f:
        speed = f["/axes/vehicle.speed"][()]
        peak = f["/metrics/peak_contact_force"][()]
        ncase = len(f["/case"][()])
    check("open(sweep dir): cases, metrics and axes over case",
          idx.attrs["group"] == "/cases+/metrics+/axes"
          and "status" in idx and list(idx["case"].values) == list(range(ncase))
          and np.array_equal(idx["vehicle.speed"].values, speed)
          and np.array_equal(idx["peak_contact_force"].values, peak))
    cmp = crossdyn.open(files["compare"])
    with h5py.File(files["compare"], "r") as f:
        qs = [q for q in f["compare"] if isinstance(f["compare"][q], h5py.Group)]
        l2 = [f["compare"][q]["l2"][()] for q in qs]
    check("open(compare): the scalar metrics over quantity",
          cmp.attrs["group"] == "/compare" and list(cmp["quantity"].values) == qs
          and np.array_equal(cmp["l2"].values, l2) and "units" in cmp)
    check_open_fit(crossdyn, files)
    check_data(crossdyn, files)
    check_more_data(crossdyn, files)
    check_label_rules()
    check_writers(crossdyn, files, work)
    print("%d failed" % len(FAILS))
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
