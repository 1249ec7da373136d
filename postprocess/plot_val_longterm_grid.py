"""Plots of the validation study longterm_grid (validation/longterm_grid.c).

plot(dir) reads the CSV files the study wrote in dir (profiles_*.csv,
diffs.csv, raw.csv) and writes PNG files there:
settlement_<cfg>.png, stiffness_<cfg>.png (profiles per dx and their
differences), curvature_<cfg>.png (raw against smoothed curvature per dx),
grid_differences.png, raw_ripple.png and ell2dx.png.
Called by postprocess/plot_validation.py longterm_grid DIR.
"""
import glob
import functools
import os
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xdplot  # noqa: E402

DPI = 90
read_csv = xdplot.read_csv
save = functools.partial(xdplot.save, dpi=DPI)
KAPPA0 = 2e-3   # 1/m, Table 3
KB0 = 4.8e7     # N/m^2, paper-consistent k_B0
NOSE = 10.0     # m
LABELS = {"nms": "newmark-paper, nose smoothed 0.2 m",
          "nm": "newmark-paper, sharp kink",
          "idah": "ida, Hertz contact, sharp kink"}
COLORS = {20.0: "C0", 10.0: "C1", 5.0: "C3", 40.0: "C2"}






def profiles(d, cfg):
    """{dx_mm: columns} for the default-ell runs of one configuration."""
    out = {}
    for p in glob.glob(os.path.join(d, "profiles_%s_dx*.csv" % cfg)):
        dx = float(os.path.basename(p).split("_dx")[1][:-4])
        out[dx] = read_csv(p)
    return dict(sorted(out.items(), reverse=True))


def at_cycle(c, cycle):
    m = c["cycle"] == cycle
    return {k: v[m] for k, v in c.items()}


def last_cycle(c):
    return np.max(c["cycle"])


def profile_plots(d, cfg):
    pr = profiles(d, cfg)
    if not pr:
        return
    cyc = min(last_cycle(c) for c in pr.values())
    first = 1.0
    for what, ylab, scale, fname in (
            ("settlement", "settlement s (mm)", 1e3, "settlement"),
            ("stiffness", "k_T (kN/mm^2)", 1e-9, "stiffness")):
        fig, axes = plt.subplots(3, 1, figsize=(10, 10))
        ax = axes[0]
        for dx, c in pr.items():
            for cy, ls in ((first, ":"), (cyc, "-")):
                a = at_cycle(c, cy)
                ax.plot(a["x"], a[what] * scale, ls, color=COLORS.get(dx),
                        lw=0.9, label="dx %g mm, cycle %.0f" % (dx, cy))
        if what == "stiffness":
            ax.axhline(KB0 / 2 * scale, color="0.5", lw=0.6, ls="--",
                       label="cap k_B0/2")
            ax.axhline(KB0 / 3 * scale, color="0.5", lw=0.6, ls="-.",
                       label="new track k_B0/3")
        ax.axvline(NOSE, color="0.3", ls="--", lw=0.6)
        ax.set_ylabel(ylab)
        ax.set_xlabel("x (m)")
        ax.set_title("longterm_grid, %s: %s profiles" % (LABELS.get(cfg, cfg),
                                                         what), fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
        ax = axes[1]
        for dx, c in pr.items():
            a = at_cycle(c, cyc)
            m = (a["x"] > NOSE - 2.0) & (a["x"] < NOSE + 3.0)
            ax.plot(a["x"][m], a[what][m] * scale, "-", color=COLORS.get(dx),
                    lw=0.9, label="dx %g mm" % dx)
        ax.axvline(NOSE, color="0.3", ls="--", lw=0.6)
        ax.set_ylabel(ylab)
        ax.set_xlabel("x (m)")
        ax.set_title("near the nose, cycle %.0f" % cyc, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
        # differences against the next finer grid on the 20 mm nodes
        ax = axes[2]
        dxs = list(pr.keys())
        for i in range(len(dxs) - 1):
            a = at_cycle(pr[dxs[i]], cyc)
            b = at_cycle(pr[dxs[i + 1]], cyc)
            xa = np.round(a["x"] / 0.02)
            xb = np.round(b["x"] / 0.02)
            ok_a = (np.abs(a["x"] / 0.02 - xa) < 1e-6) & (a["in_window"] > 0)
            ok_b = np.abs(b["x"] / 0.02 - xb) < 1e-6
            common, ia, ib = np.intersect1d(xa[ok_a], xb[ok_b],
                                            return_indices=True)
            va = a[what][ok_a][ia]
            vb = b[what][ok_b][ib]
            ref = np.max(np.abs(vb)) if what == "settlement" else KB0
            ax.plot(common * 0.02, (va - vb) / ref, lw=0.8,
                    label="dx %g - %g mm" % (dxs[i], dxs[i + 1]))
        ax.axvline(NOSE, color="0.3", ls="--", lw=0.6)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("difference / %s" % ("max s" if what == "settlement"
                                           else "k_B0"))
        ax.set_title("successive-grid differences on the 20 mm nodes in the "
                     "window, cycle %.0f" % cyc, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
        fig.tight_layout()
        save(fig, os.path.join(d, "%s_%s.png" % (fname, cfg)))


def curvature_plots(d, cfg):
    pr = profiles(d, cfg)
    if not pr:
        return
    cyc = min(last_cycle(c) for c in pr.values())
    fig, axes = plt.subplots(len(pr), 2, figsize=(13, 3.3 * len(pr)),
                             squeeze=False)
    for row, (dx, c) in zip(axes, pr.items()):
        a = at_cycle(c, cyc)
        w = a["in_window"] > 0
        ax = row[0]
        ax.plot(a["x"][w], a["kappa_raw"][w], color="0.6", lw=0.5,
                label="raw second difference")
        ax.plot(a["x"][w], a["kappa_smoothed"][w], "C3", lw=1.2,
                label="smoothed (library, ell = 4 m)")
        ax.axhline(KAPPA0, color="k", ls="--", lw=0.7, label="kappa_0")
        ax.set_yscale("symlog", linthresh=1e-4)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("kappa = -s'' (1/m)")
        vr = np.mean(a["stiffness_raw"][w][1:-1] == 0.0)
        ax.set_title("%s, dx = %g mm, cycle %.0f: raw kappa voids %.0f %% of "
                     "the window" % (cfg, dx, cyc, 100 * vr), fontsize=8)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="lower right")
        ax = row[1]
        m = w & (a["x"] > NOSE - 1.5) & (a["x"] < NOSE + 2.5)
        ax.plot(a["x"][m], a["stiffness_raw"][m] * 1e-9, color="0.6", lw=0.5,
                label="k_T from raw kappa (eq. 49)")
        ax.plot(a["x"][m], a["stiffness"][m] * 1e-9, "C3", lw=1.2,
                label="k_T, library (smoothed)")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("k_T (kN/mm^2)")
        ax.set_title("stiffness near the nose", fontsize=8)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    fig.tight_layout()
    save(fig, os.path.join(d, "curvature_%s.png" % cfg))


def difference_plot(d):
    p = os.path.join(d, "diffs.csv")
    if not os.path.exists(p):
        return
    c = read_csv(p)
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    for cfg in np.unique(c["cfg"]):
        for pr, mk in (("20-10", "o-"), ("10-5", "s--")):
            m = (c["cfg"] == cfg) & (c["pair"] == pr)
            cy = c["cycle"][m]
            axes[0].loglog(cy, c["ds"][m] / c["s_scale"][m], mk, ms=3,
                           label="%s, dx %s mm" % (cfg, pr))
            axes[1].loglog(cy, c["dkappa"][m] / KAPPA0, mk, ms=3,
                           label="%s, dx %s mm" % (cfg, pr))
            axes[2].loglog(cy, c["dk"][m] / KB0, mk, ms=3,
                           label="%s, dx %s mm" % (cfg, pr))
    for ax, t in zip(axes, ("settlement / max s", "curvature / kappa_0",
                            "stiffness / k_B0")):
        ax.set_xlabel("cycle")
        ax.set_ylabel("max difference, %s" % t)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=6)
    fig.suptitle("longterm_grid: successive-grid differences (20 mm nodes, "
                 "window)", fontsize=10)
    fig.tight_layout()
    save(fig, os.path.join(d, "grid_differences.png"))


def ripple_plot(d):
    p = os.path.join(d, "raw.csv")
    if not os.path.exists(p):
        return
    c = read_csv(p)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4))
    for cfg in np.unique(c["cfg"]):
        m0 = c["cfg"] == cfg
        cyc = np.max(c["cycle"][m0])
        for cy, ls in ((1.0, ":"), (cyc, "-")):
            m = m0 & (c["cycle"] == cy)
            if not np.any(m):
                continue
            o = np.argsort(c["dx"][m])
            dx = c["dx"][m][o] * 1e3
            axes[0].loglog(dx, c["max_raw"][m][o], "o" + ls, ms=4,
                           label="%s max |kappa_raw|, cycle %.0f" % (cfg, cy))
            axes[0].loglog(dx, c["rms_ripple"][m][o], "s" + ls, ms=3,
                           label="%s ripple rms, cycle %.0f" % (cfg, cy))
            axes[1].semilogx(dx, 100 * c["void_raw"][m][o], "o" + ls, ms=4,
                             label="%s raw, cycle %.0f" % (cfg, cy))
            axes[1].semilogx(dx, 100 * c["void_smooth"][m][o], "x" + ls,
                             ms=5, label="%s smoothed, cycle %.0f" % (cfg, cy))
    axes[0].axhline(KAPPA0, color="k", ls="--", lw=0.7, label="kappa_0")
    axes[0].set_xlabel("dx (mm)")
    axes[0].set_ylabel("curvature (1/m)")
    axes[0].set_title("raw curvature against dx", fontsize=9)
    axes[1].set_xlabel("dx (mm)")
    axes[1].set_ylabel("window nodes voided (%)")
    axes[1].set_title("k_T = 0 from eq. (49)", fontsize=9)
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=6)
    fig.tight_layout()
    save(fig, os.path.join(d, "raw_ripple.png"))


def ell2dx_plot(d):
    files = sorted(glob.glob(os.path.join(d, "profiles_*_ell2dx_dx*.csv")))
    if not files:
        return
    ref = profiles(d, "nms")
    fig, axes = plt.subplots(len(files), 2, figsize=(13, 3.4 * len(files)),
                             squeeze=False)
    for row, p in zip(axes, files):
        dx = float(os.path.basename(p).split("_dx")[1][:-4])
        c = read_csv(p)
        cyc = last_cycle(c)
        a = at_cycle(c, cyc)
        for ax, what, scale, ylab in ((row[0], "settlement", 1e3, "s (mm)"),
                                      (row[1], "stiffness", 1e-9,
                                       "k_T (kN/mm^2)")):
            ax.plot(a["x"], a[what] * scale, "C3", lw=0.7,
                    label="ell = 2 dx = %g mm, cycle %.0f" % (2 * dx, cyc))
            if dx in ref:
                b = ref[dx]
                bb = at_cycle(b, cyc) if np.any(b["cycle"] == cyc) else \
                    at_cycle(b, last_cycle(b))
                ax.plot(bb["x"], bb[what] * scale, "k", lw=0.9,
                        label="ell = 4 m, cycle %.0f" % bb["cycle"][0])
            ax.axvline(NOSE, color="0.3", ls="--", lw=0.6)
            ax.set_xlabel("x (m)")
            ax.set_ylabel(ylab)
            ax.set_title("nms, dx = %g mm: coupled loop with the shortest "
                         "curvature length" % dx, fontsize=8)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=6)
    fig.tight_layout()
    save(fig, os.path.join(d, "ell2dx.png"))


def plot(d):
    global NOSE
    p = os.path.join(d, "runs.csv")
    if os.path.exists(p):
        r = read_csv(p)
        if "nose" in r:
            NOSE = float(r["nose"][0])
    for cfg in ("nms", "nm", "idah"):
        profile_plots(d, cfg)
        curvature_plots(d, cfg)
    difference_plot(d)
    ripple_plot(d)
    ell2dx_plot(d)
