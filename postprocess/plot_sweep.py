#!/usr/bin/python3
"""Any metric of a crossdyn sweep against its axes (docs/sweeps.md).

usage: /usr/bin/python3 postprocess/plot_sweep.py DIR --x KEY [--x KEY2]
           --y METRIC [-o OUT.png] [--logx] [--logy]

DIR is the sweep's directory (DIR/index.h5). KEY is a key that the sweep
varies (vehicle.speed, settlement.ballast_stiffness, ...). METRIC is one of
the index's metrics: peak_contact_force, max_support_load,
contact_force_first, contact_force_last, nose_settlement, passes,
wall_time, or nose_settlement@CYCLE (at a snapshot cycle, e.g.
nose_settlement@1e6). One --x: the metric against the axis, one line per
combination of the other axes; two --x: a 2-D map (cells for a product
grid, coloured points otherwise, e.g. Latin hypercube samples). Only cases
with status done are drawn; the figure says how many are missing. Writes
DIR/sweep_<metric>_<key>[_<key2>].png unless -o is given.
"""
import argparse
import os
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# SI unit -> (factor, display unit)
DISPLAY = {"m/s": (3.6, "km/h"), "m": (1e3, "mm"), "N": (1e-3, "kN"),
           "N/m": (1e-3, "kN/m"), "N/m^2": (1e-9, "kN/mm^2"),
           "kg": (1e-3, "t"), "s": (1.0, "s")}


def display(values, units):
    f, u = DISPLAY.get(units, (1.0, units))
    return np.asarray(values, float) * f, u


def label(name, units):
    return "%s (%s)" % (name, units) if units else name


def read_metric(f, name):
    if name.startswith("nose_settlement@"):
        cyc = float(name.split("@", 1)[1])
        cycles = f["/metrics/snapshot_cycle"][()]
        hit = np.nonzero(np.isclose(cycles, cyc, rtol=1e-9, atol=0.5))[0]
        if not len(hit):
            sys.exit("plot_sweep: no snapshot at cycle %g (have: %s)"
                     % (cyc, ", ".join("%g" % c for c in cycles)))
        return f["/metrics/nose_settlement_at"][:, hit[0]], "m"
    for group in ("/metrics/", "/cases/"):
        if group + name in f:
            ds = f[group + name]
            return np.asarray(ds[()], float), ds.attrs.get("units", "")
    sys.exit("plot_sweep: no metric '%s' in the index (have: %s)"
             % (name, ", ".join(sorted(f["/metrics"]))))


def read_axis(f, key):
    if "/axes/" + key not in f["/"] and key not in f["/axes"]:
        sys.exit("plot_sweep: the sweep does not vary '%s' (axes: %s)"
                 % (key, ", ".join(sorted(f["/axes"]))))
    ds = f["/axes"][key]
    if ds.dtype.kind in "OSU":
        return np.asarray(ds.asstr()[()]), ""
    return np.asarray(ds[()], float), ds.attrs.get("units", "")


def line_plot(ax, x, xu, y, yu, others, key):
    groups = {}
    for i in range(len(x)):
        groups.setdefault(tuple(float(o[i]) if o.dtype.kind == "f" else o[i]
                                for o in others[1]), []).append(i)
    for g, idx in sorted(groups.items(), key=lambda kv: str(kv[0])):
        idx = sorted(idx, key=lambda i: x[i])
        name = ", ".join("%s = %.4g %s" % (k, v, u) if isinstance(v, float)
                         else "%s = %s" % (k, v)
                         for k, v, u in zip(others[0], g, others[2]))
        ax.plot(x[idx], y[idx], "o-", ms=4, label=name or None)
    ax.set_xlabel(label(key, xu))
    ax.set_ylabel(yu)
    if len(groups) > 1:
        ax.legend(fontsize=7)


def map_plot(fig, ax, x1, x2, y, keys, units, yname):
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
    fig.colorbar(im, ax=ax, label=yname)
    ax.set_xlabel(label(keys[0], units[0]))
    ax.set_ylabel(label(keys[1], units[1]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--x", action="append", required=True,
                    help="an axis key (twice: a 2-D map)")
    ap.add_argument("--y", required=True, help="a metric of the index")
    ap.add_argument("-o", "--output")
    ap.add_argument("--logx", action="store_true")
    ap.add_argument("--logy", action="store_true")
    a = ap.parse_args()
    if len(a.x) > 2:
        sys.exit("plot_sweep: one or two --x")
    path = os.path.join(a.dir, "index.h5")
    if not os.path.exists(path):
        sys.exit("plot_sweep: %s: no index.h5 (crossdyn sweep SWEEP.ini -o "
                 "%s --index writes it)" % (a.dir, a.dir))
    with h5py.File(path, "r") as f:
        status = np.asarray(f["/cases/status"].asstr()[()])
        y, yu = read_metric(f, a.y)
        axes = [read_axis(f, k) for k in a.x]
        others = [k for k in f["/axes"] if k not in a.x]
        other_vals = [read_axis(f, k) for k in others]
        name = f.attrs.get("sweep_name", os.path.basename(a.dir))
    done = (status == "done") & np.isfinite(y)
    y, yu = display(y, yu)
    xs = [display(v, u) if u or v.dtype.kind == "f" else (v, u)
          for v, u in axes]
    ov = [display(v, u)[0] if v.dtype.kind == "f" else v
          for v, u in other_vals]
    ou = [display(v[:1], u)[1] if v.dtype.kind == "f" else ""
          for v, u in other_vals]
    sel = np.nonzero(done)[0]
    fig, ax = plt.subplots(figsize=(7, 4.8))
    yname = label(a.y, yu)
    if len(a.x) == 1:
        line_plot(ax, xs[0][0][sel], xs[0][1], y[sel], yname,
                  (others, [o[sel] for o in ov], ou), a.x[0])
    else:
        map_plot(fig, ax, xs[0][0][sel], xs[1][0][sel], y[sel], a.x,
                 [xs[0][1], xs[1][1]], yname)
    if a.logx:
        ax.set_xscale("log")
    if a.logy:
        ax.set_yscale("log")
    missing = len(status) - len(sel)
    ax.set_title("sweep %s: %s%s" % (name, a.y, "" if not missing else
                                     " (%d of %d cases not done)"
                                     % (missing, len(status))))
    ax.grid(True, alpha=0.3)
    out = a.output or os.path.join(
        a.dir, "sweep_%s_%s.png" % (a.y.replace("@", "_at_"),
                                    "_".join(a.x)))
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print("wrote %s" % out)


if __name__ == "__main__":
    main()
