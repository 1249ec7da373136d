"""Plots of validation/longterm_straight.c (called by plot_validation.py).

plot(d) reads the CSV files the study wrote into d and writes
partA_profiles.png, gain_curves.png, spread.png and partB_profiles.png.
"""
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
_read = xdplot.read_csv
_save = functools.partial(xdplot.save, dpi=DPI)






def _profiles(d, tags, out, title, mark=False):
    tags = [t for t in tags if os.path.exists(os.path.join(d, f"profile_{t}.csv"))]
    if not tags:
        return
    fig, axes = plt.subplots(len(tags), 2, figsize=(12, 3.0 * len(tags)),
                             squeeze=False)
    for row, t in zip(axes, tags):
        c = _read(os.path.join(d, f"profile_{t}.csv"))
        w = c["in_window"] > 0.5
        cols = [("first", "after pass 1", "C0")]
        if mark:
            cols.append(("mark", "after pass 30", "C2"))
        cols.append(("last", "last snapshot", "C3"))
        for key, lab, col in cols:
            row[0].plot(c["x"][w], 1e3 * c["s_" + key][w], color=col, lw=0.9,
                        label=lab)
            row[1].plot(c["x"][w], 1e-9 * c["k_" + key][w], color=col, lw=0.9,
                        label=lab)
        row[0].set_ylabel("settlement s (mm)")
        row[1].set_ylabel("k_T (kN/mm^2)")
        for ax in row:
            ax.set_xlabel("x, evaluated window (m)")
            ax.set_title(f"longterm_straight: {t}", fontsize=9)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    _save(fig, os.path.join(d, out))


def plot(d):
    _profiles(d, ["A_short", "A_40m_1e4", "A_40m_2e6"], "partA_profiles.png",
              "K8: straight track, no geometry error (dip 0, wear 0)")
    _profiles(d, ["consistent_ell4.0", "consistent_ell2.0",
                  "consistent_ell1.5", "literal_ell1.0"],
              "partB_profiles.png",
              "loop stability: stable (ell 4 m) and unstable ell, 1e4 cycles",
              mark=True)
    p = os.path.join(d, "gain_curves.csv")
    if os.path.exists(p):
        g = _read(p)
        presets = [x for x in ("consistent", "literal") if np.any(g["preset"] == x)]
        fig, axes = plt.subplots(1, len(presets), figsize=(12, 4.5), squeeze=False)
        for ax, pr in zip(axes[0], presets):
            m = g["preset"] == pr
            for ell in np.unique(g["ell"][m]):
                mm = m & (g["ell"] == ell)
                ax.semilogy(g["lambda"][mm], np.maximum(g["G"][mm], 1e-3), lw=1.0,
                            label=f"ell = {ell:g} m")
            ax.axhline(3.0, color="k", ls="--", lw=0.8, label="G = 3")
            ax.axhspan(2.0, 4.0, color="0.9", label="marginal [2, 4]")
            ax.set_ylim(1e-2, 200)
            ax.set_xlabel("ripple wavelength lambda = 2 pi/kap (m)")
            ax.set_ylabel("gain G")
            ax.set_title(f"longterm_straight: G(lambda), paper-{pr}", fontsize=9)
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=7)
        fig.tight_layout()
        _save(fig, os.path.join(d, "gain_curves.png"))
    tags = sorted(f[len("series_"):-4] for f in os.listdir(d)
                  if f.startswith("series_") and not f.startswith("series_A_"))
    if tags:
        fig, axes = plt.subplots(1, 2, figsize=(13, 4.8))
        for t in tags:
            c = _read(os.path.join(d, f"series_{t}.csv"))
            ls = "-" if t.startswith("consistent") else "--"
            n = c["cycle"] <= 30
            axes[0].semilogy(c["cycle"][n], 1e6 * c["s_spread"][n], ls,
                             marker="o", ms=2, lw=0.9, label=t)
            axes[1].loglog(c["cycle"], 1e6 * c["s_spread"], ls, marker="o",
                           ms=2, lw=0.9, label=t)
        axes[0].set_xlabel("pass (= cycle, cycle_jump off)")
        axes[1].set_xlabel("cycle (adaptive jumps after 30)")
        for ax in axes:
            ax.set_ylabel("settlement spread over the window (um)")
            ax.set_title("longterm_straight: spread max - min of s", fontsize=9)
            ax.grid(alpha=0.3, which="both")
        axes[0].legend(fontsize=7)
        fig.tight_layout()
        _save(fig, os.path.join(d, "spread.png"))
