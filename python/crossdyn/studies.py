"""crossdyn.studies: the figures of studies over many runs (re-exported by
crossdyn.figures): a convergence study's CSV (crossdyn converge), the
work-precision CSV (bench_workprecision), a sweep's index.h5 (crossdyn
sweep) and the settlement laws on one lifecycle. Each has a *_figure
builder (a matplotlib Figure, nothing written) and a plot_* writer
(output path or default, PNG/PDF/SVG; returns the path written).
"""
import csv
import os

import h5py
import numpy as np

from . import plot as P


def _write(fig, output, fmt, default, dpi=150):
    out, fmt = P.output_file(output, fmt, default)
    return P.save(fig, out, dpi=dpi, fmt=fmt)


def read_csv_rows(path):
    """A CSV file with a header as a list of dicts."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_csv_columns(path):
    """A CSV file with a header as {column: array (floats where every
    value is a number, else str)}."""
    rows = read_csv_rows(path)
    if not rows:
        raise ValueError(f"{path}: no rows")
    cols = {}
    for key in rows[0]:
        vals = [r[key] for r in rows]
        try:
            cols[key] = np.array([float(v) for v in vals])
        except ValueError:
            cols[key] = np.array(vals)
    return cols


def _positive(y):
    y = np.array(y, dtype=float)
    y[~(y > 0)] = np.nan
    return y


# ---- crossdyn converge ------------------------------------------------------

#: the refined parameter of a convergence study -> (name, unit)
CONVERGE_PARAM = {"dx": ("grid spacing $\\Delta x$", "m"),
                  "dt": ("time step $\\Delta t$", "s"),
                  "rtol": ("relative tolerance rtol", "1")}


def _slope_guides(ax, h, y):
    """Lines of slope 1 and 2 through the first point of a series."""
    ok = np.isfinite(y) & (y > 0)
    if not ok.any():
        return
    h0, y0 = h[ok][0], y[ok][0]
    hh = np.array([h.min(), h.max()])
    for p, ls in ((1, ":"), (2, "--")):
        ax.loglog(hh, y0 * (hh / h0) ** p, color="0.6", ls=ls, lw=0.8,
                  label=f"slope {p}")


def converge_figure(csv_path, title=None):
    """Log-log Figure of a `crossdyn converge` study (its CSV;
    docs/convergence.md). Left: the support-load and deflection envelope
    differences against the finest run (RMS = L2/sqrt(x_end - x_start)
    and max norms over the wheel's run, relative to the finest envelope's
    maximum). Right: successive differences |q_i - q_(i+1)| of the scalars
    (peak contact force, maximum support load, maximum deflection, nose
    impulse) relative to the finest value. Reference slopes 1 and 2."""
    c = read_csv_columns(csv_path)
    h = c["value"]
    param = str(c["param"][0])
    name, unit = CONVERGE_PARAM.get(param, (param, ""))
    fig, (ax1, ax2) = P.plt.subplots(1, 2, figsize=(10, 4.2))
    n = len(h)
    hc = h[: n - 1]  # the finest run has no difference against itself
    for key, ref, lab, mk in (("q_l2", "q_ref", "support load, RMS", "o-"),
                              ("q_max", "q_ref", "support load, max", "s-"),
                              ("w_l2", "w_ref", "deflection, RMS", "^-"),
                              ("w_max", "w_ref", "deflection, max", "v-")):
        y = c[key][: n - 1] / c[ref][n - 1]
        if key.endswith("l2"):  # L2 over the run -> RMS over the run
            y = y / np.sqrt(c["x_end"][0] - c["x_start"][0])
        ax1.loglog(hc, _positive(y), mk, label=lab)
    _slope_guides(ax1, hc, _positive(c["q_max"][: n - 1] / c["q_ref"][n - 1]))
    ax1.set_xlabel(P.label(name, unit))
    ax1.set_ylabel("envelope difference to the finest run,\n"
                   "relative to its maximum")
    ax1.set_title("envelopes over [$x_{start}$, $x_{end}$]", fontsize=10)
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=8)
    for key, lab, mk in (("peak_contact_force", "peak contact force", "o-"),
                         ("max_support_load", "max support load", "s-"),
                         ("max_deflection", "max deflection", "^-"),
                         ("nose_impulse", "nose impulse", "d-")):
        q = c[key]
        if not np.any(np.abs(q) > 0):
            continue
        d = np.abs(np.diff(q)) / abs(q[-1])
        ax2.loglog(hc, _positive(d), mk, label=lab)
    _slope_guides(ax2, hc, _positive(np.abs(np.diff(c["max_support_load"]))
                                     / abs(c["max_support_load"][-1])))
    ax2.set_xlabel(P.label(name + " of the coarser run", unit))
    ax2.set_ylabel(r"$|q_i - q_{i+1}|\, /\, |q_{finest}|$")
    ax2.set_title("scalars, successive differences", fontsize=10)
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8)
    fig.suptitle(title or os.path.splitext(os.path.basename(csv_path))[0])
    fig.tight_layout()
    return fig


def plot_converge(csv_path, output=None, fmt=None, title=None):
    """Write converge_figure (default STUDY.<fmt> beside STUDY.csv)."""
    return _write(converge_figure(csv_path, title), output, fmt,
                  os.path.splitext(csv_path)[0], dpi=110)


# ---- bench_workprecision ----------------------------------------------------

def _wp_series(rows):
    """The CSV's rows grouped by (method, max_order, atol_v_factor)."""
    out = {}
    for r in rows:
        if r["method"] == "newmark":
            key = r"newmark-paper ($\Delta t = \Delta x/v$ ... $\Delta x/8v$)"
        elif r["method"] in ("cvode", "arkode"):
            key = {"cvode": "cvode hertz (BDF, max_order 2)",
                   "arkode": "arkode hertz (ESDIRK, order 3)"}[r["method"]]
        else:
            fav = float(r["atol_v_factor"])
            key = f"ida hertz, max_order {r['max_order']}"
            if fav != 1.0:
                key += f", atol_velocity x {fav:g}"
        out.setdefault(key, []).append(r)
    return out


def workprecision_figure(csv_path, title=None):
    """Work-precision Figure from bench_workprecision's CSV
    (docs/convergence.md): the relative error of the support-load envelope
    (max norm over the wheel's run) and of the peak contact force against
    CPU time per pass, one line per method (ida by max_order and
    atol_velocity factor, cvode, arkode, newmark-paper over dt); the ida
    max_order 2 points are annotated with their rtol."""
    rows = read_csv_rows(csv_path)
    if not rows:
        raise ValueError(f"{csv_path}: no rows")
    fig, axes = P.plt.subplots(1, 2, figsize=(11, 4.4), sharex=True)
    marks = "os^vDx*PH"
    for (key, rs), mk in zip(sorted(_wp_series(rows).items()), marks):
        cpu = np.array([float(r["cpu_time"]) for r in rs])
        for ax, col in zip(axes, ("err_support_load", "err_peak_force")):
            e = _positive([float(r[col]) for r in rs])
            ax.loglog(cpu, e, mk + "-", label=key, ms=5)
            if key.startswith("ida") and key.endswith("max_order 2"):
                for cc, y, r in zip(cpu, e, rs):
                    if np.isfinite(y):
                        ax.annotate(f"{float(r['value']):.0e}", (cc, y),
                                    fontsize=7, textcoords="offset points",
                                    xytext=(4, 2))
    titles = ("support-load envelope, max norm over [$x_{start}$, $x_{end}$]",
              "peak contact force")
    for ax, t in zip(axes, titles):
        ax.set_xlabel(P.label("CPU time per pass", "s"))
        ax.set_ylabel("relative error to the reference")
        ax.set_title(t, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(title or "paper-consistent, $\\Delta x$ = 10 mm, Hertz "
                 "contact, reference ida rtol 1e-9: work-precision")
    fig.tight_layout()
    return fig


def plot_workprecision(csv_path, output=None, fmt=None, title=None):
    """Write workprecision_figure (default CSV's stem .<fmt>)."""
    return _write(workprecision_figure(csv_path, title), output, fmt,
                  os.path.splitext(csv_path)[0], dpi=110)


# ---- a sweep's index ----------------------------------------------------------

#: the sweep figure's display units (the axes are case keys, which the
#: cases write in km/h, kN/mm^2 as the paper does)
SWEEP_DISPLAY = dict(P.DISPLAY, **{"m/s": (3.6, "km/h"),
                                   "N/m^2": (1e-9, "kN/mm^2")})


def _sweep_metric(f, name):
    if name.startswith("nose_settlement@"):
        cyc = float(name.split("@", 1)[1])
        cycles = f["/metrics/snapshot_cycle"][()]
        hit = np.nonzero(np.isclose(cycles, cyc, rtol=1e-9, atol=0.5))[0]
        if not len(hit):
            raise KeyError("no snapshot at cycle %g (have: %s)"
                           % (cyc, ", ".join("%g" % c for c in cycles)))
        return (np.asarray(f["/metrics/nose_settlement_at"][:, hit[0]], float),
                P.units_of(f, "/metrics/nose_settlement_at") or "m")
    for group in ("/metrics/", "/cases/"):
        if group + name in f:
            ds = f[group + name]
            return np.asarray(ds[()], float), P.text(ds.attrs.get("units", ""))
    raise KeyError("no metric '%s' in the index (have: %s)"
                   % (name, ", ".join(sorted(f["/metrics"]))))


def _sweep_axis(f, key):
    if key not in f["/axes"]:
        raise KeyError("the sweep does not vary '%s' (axes: %s)"
                       % (key, ", ".join(sorted(f["/axes"]))))
    ds = f["/axes"][key]
    if ds.dtype.kind in "OSU":
        return np.asarray(ds.asstr()[()]), ""
    return np.asarray(ds[()], float), P.text(ds.attrs.get("units", ""))


def _line_plot(ax, x, xu, y, ylab, others, key):
    groups = {}
    for i in range(len(x)):
        groups.setdefault(tuple(float(o[i]) if o.dtype.kind == "f" else o[i]
                                for o in others[1]), []).append(i)
    for g, idx in sorted(groups.items(), key=lambda kv: str(kv[0])):
        idx = sorted(idx, key=lambda i: x[i])
        name = ", ".join("%s = %.4g %s" % (k, v, P.unit_text(u))
                         if isinstance(v, float) else "%s = %s" % (k, v)
                         for k, v, u in zip(others[0], g, others[2]))
        ax.plot(x[idx], y[idx], "o-", ms=4, label=name or None)
    ax.set_xlabel(P.label(key, xu))
    ax.set_ylabel(ylab)
    if len(groups) > 1:
        ax.legend(fontsize=7)


def _map_plot(fig, ax, x1, x2, y, keys, units, ylab):
    u1, u2 = np.unique(x1), np.unique(x2)
    grid = len(u1) * len(u2) == len(y) and len(set(zip(x1, x2))) == len(y)
    if grid:
        z = np.full((len(u2), len(u1)), np.nan)
        for a, b, v in zip(x1, x2, y):
            z[np.searchsorted(u2, b), np.searchsorted(u1, a)] = v
        im = ax.imshow(z, origin="lower", aspect="auto", cmap="viridis",
                       extent=(-0.5, len(u1) - 0.5, -0.5, len(u2) - 0.5))
        ax.set_xticks(range(len(u1)), ["%.4g" % v for v in u1])
        ax.set_yticks(range(len(u2)), ["%.4g" % v for v in u2])
        for j in range(len(u2)):
            for i in range(len(u1)):
                if np.isfinite(z[j, i]):
                    ax.text(i, j, "%.4g" % z[j, i], ha="center", va="center",
                            fontsize=8, color="w")
    else:
        im = ax.scatter(x1, x2, c=y, cmap="viridis", s=40)
    fig.colorbar(im, ax=ax, label=ylab)
    ax.set_xlabel(P.label(keys[0], units[0]))
    ax.set_ylabel(P.label(keys[1], units[1]))


def sweep_index(sweep_dir):
    """DIR/index.h5 of a sweep (a KeyError naming the command otherwise)."""
    path = os.path.join(sweep_dir, "index.h5")
    if not os.path.exists(path):
        raise KeyError("%s: no index.h5 (crossdyn sweep SWEEP.ini -o %s "
                       "writes it)" % (sweep_dir, sweep_dir))
    return path


def sweep_figure(sweep_dir, x, y, logx=False, logy=False):
    """A metric y of a sweep's index against one axis key x (a str, or a
    list of one or two keys: two give a 2-D map, cells for a product grid,
    coloured points otherwise). y: peak_contact_force, max_support_load,
    contact_force_first, contact_force_last, nose_settlement, passes,
    wall_time, ... or nose_settlement@CYCLE. One line per combination of
    the other axes; only cases with status done are drawn, the title says
    how many are not. Values in SWEEP_DISPLAY's units."""
    keys = [x] if isinstance(x, str) else list(x)
    if len(keys) not in (1, 2):
        raise ValueError("one or two axis keys")
    with h5py.File(sweep_index(sweep_dir), "r") as f:
        status = np.asarray(f["/cases/status"].asstr()[()])
        yv, yu = _sweep_metric(f, y)
        axes = [_sweep_axis(f, k) for k in keys]
        others = [k for k in f["/axes"] if k not in keys]
        other_vals = [_sweep_axis(f, k) for k in others]
        name = P.text(f.attrs.get("sweep_name", os.path.basename(
            os.path.abspath(sweep_dir))))
    done = (status == "done") & np.isfinite(yv)
    yv, yu = P.display(yv, yu, SWEEP_DISPLAY)
    xs = [P.display(v, u, SWEEP_DISPLAY) if v.dtype.kind == "f" else (v, u)
          for v, u in axes]
    ov = [P.display(v, u, SWEEP_DISPLAY)[0] if v.dtype.kind == "f" else v
          for v, u in other_vals]
    ou = [P.display(v[:1], u, SWEEP_DISPLAY)[1] if v.dtype.kind == "f"
          else "" for v, u in other_vals]
    sel = np.nonzero(done)[0]
    fig, ax = P.plt.subplots(figsize=(7, 4.8))
    ylab = P.label(y.replace("_", " "), yu)
    if len(keys) == 1:
        _line_plot(ax, xs[0][0][sel], xs[0][1], yv[sel], ylab,
                   (others, [o[sel] for o in ov], ou), keys[0])
    else:
        _map_plot(fig, ax, xs[0][0][sel], xs[1][0][sel], yv[sel], keys,
                  [xs[0][1], xs[1][1]], ylab)
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    missing = len(status) - len(sel)
    ax.set_title("sweep %s: %s%s" % (name, y.replace("_", " "),
                                     "" if not missing else
                                     " (%d of %d cases not done)"
                                     % (missing, len(status))))
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def plot_sweep(sweep_dir, x, y, output=None, fmt=None, logx=False,
               logy=False):
    """Write sweep_figure (default DIR/sweep_<metric>_<key>[_<key2>].<fmt>)."""
    keys = [x] if isinstance(x, str) else list(x)
    default = os.path.join(sweep_dir, "sweep_%s_%s" % (
        y.replace("@", "_at_"), "_".join(keys)))
    return _write(sweep_figure(sweep_dir, keys, y, logx, logy), output, fmt,
                  default, dpi=120)


# ---- settlement laws ---------------------------------------------------------

#: the paper's Table 5: the initial intensity at 1 Mt (mm)
TABLE5 = {"initial, theory (5.5 mm)": 5.5, "initial, measured (7.8 mm)": 7.8}


def _law_run(path):
    with P.open_result(path) as f:
        x = np.asarray(f["/mesh/x"][()], float)
        nose = float(f[P.NOSE_PARAM][()])
        mt = P.tonnage_mt(f, "/longterm/tonnage")
        s, s_u = P.display(f["/longterm/settlement"][()],
                           P.units_of(f, "/longterm/settlement"))
    p = int(np.argmin(np.abs(x - nose)))
    return x - nose, mt, s, s_u, p


def settlement_laws_figure(runs, title=None, xlim=(-8.0, 14.0)):
    """The settlement laws on one lifecycle: runs is a list of (law,
    FILE.h5). Left: settlement at the crossing nose against tonnage (Mt,
    log axis) with the paper's Table 5 initial intensities at 1 Mt; right:
    the settlement profile at the last snapshot over x from the nose (in
    xlim)."""
    fig, (a1, a2) = P.plt.subplots(1, 2, figsize=(13, 5))
    last_mt, s_u, case = None, "mm", ""
    for law, path in runs:
        x, mt, s, s_u, p = _law_run(path)
        if not case:
            with P.open_result(path) as f:
                case = P.case_name(f)
        line, = a1.semilogx(mt, s[:, p], lw=1.5, label=law)
        a2.plot(x, s[-1], color=line.get_color(), lw=1.2, label=law)
        last_mt = mt[-1]
    for lab, v in TABLE5.items():
        a1.plot([1.0], [v], "k" + ("o" if "theory" in lab else "s"),
                ms=6, label="Table 5 " + lab)
    a1.set_xlabel(P.label("tonnage", "Mt"))
    a1.set_ylabel(P.label("settlement at the nose $s(x_{ED})$", s_u))
    a1.set_title(title or f"{case}: nose settlement by law")
    a1.grid(alpha=0.3, which="both")
    a1.legend(fontsize=8)
    if xlim:
        a2.set_xlim(*xlim)
    a2.set_xlabel(P.label("position from the nose $x - x_{ED}$, travel ->",
                          "m"))
    a2.set_ylabel(P.label("settlement at the last snapshot", s_u))
    a2.set_title("settlement profiles at %.3g Mt" % last_mt
                 if last_mt is not None else "settlement profiles")
    a2.axvline(0, color="0.3", ls="--", lw=0.8)
    a2.grid(alpha=0.3)
    a2.legend(fontsize=8)
    return fig


def plot_settlement_laws(runs, output, fmt=None, title=None):
    """Write settlement_laws_figure(runs) to output."""
    return _write(settlement_laws_figure(runs, title), output, fmt,
                  "settlement_laws")
