"""Plots of the validation study longterm_jumps (validation/longterm_jumps.c).

plot(dir) reads the CSV files the study wrote into dir and writes PNG files
next to them: part1_errors.png, part1_profiles.png, part2a.png, part2b.png.
Called by postprocess/plot_validation.py longterm_jumps DIR.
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






def _part1(d):
    e = _read(os.path.join(d, "part1_errors.csv"))
    tols = sorted(set(e["tolerance"]), reverse=True)
    cycles = sorted(set(e["cycle"]))
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    ax = axes[0]
    for c in cycles:
        m = e["cycle"] == c
        ax.loglog(e["tolerance"][m], np.maximum(e["settlement_err"][m], 1e-12),
                  "o-", label=f"N = {c:.0f}")
    ax.set_xlabel("longterm.tolerance")
    ax.set_ylabel("max |s - s_brute| / max s (window), floored 1e-12")
    ax.set_title("settlement error against brute force", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    ax = axes[1]
    for c in cycles:
        m = e["cycle"] == c
        ax.loglog(e["tolerance"][m], np.maximum(e["stiffness_err"][m], 1e-12),
                  "o-", label=f"N = {c:.0f}")
    ax.set_xlabel("longterm.tolerance")
    ax.set_ylabel("max |k_T - k_T,brute| / k_B0, floored 1e-12")
    ax.set_title("stiffness error against brute force", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax = axes[2]
    jp = os.path.join(d, "jumps.csv")
    if os.path.exists(jp):
        j = _read(jp)
        for t in tols:
            tag = "p1_tol%g" % t
            m = j["run"] == tag
            if not m.any():
                continue
            acc = m & (j["accepted"] > 0.5)
            rej = m & (j["accepted"] < 0.5)
            line, = ax.loglog(j["cycle"][acc], j["dN"][acc], ".-", lw=0.7,
                              label=f"tol {t:g}")
            ax.loglog(j["cycle"][rej], j["dN"][rej], "x",
                      color=line.get_color())
    ax.set_xlabel("cycle N before the jump")
    ax.set_ylabel("jump dN (x: rejected)")
    ax.set_title("part 1 jump sizes", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    _save(fig, os.path.join(d, "part1_errors.png"))

    p = _read(os.path.join(d, "part1_profiles.csv"))
    cyc = sorted(set(p["cycle"]))
    fig, axes = plt.subplots(2, len(cyc), figsize=(5 * len(cyc), 7),
                             squeeze=False)
    for k, c in enumerate(cyc):
        for run in dict.fromkeys(p["run"]):
            m = (p["run"] == run) & (p["cycle"] == c)
            lw = 1.6 if run == "off" else 0.8
            ls = "-" if run == "off" else "--"
            axes[0, k].plot(p["x"][m], p["settlement_mm"][m], lw=lw, ls=ls,
                            label=run)
            axes[1, k].plot(p["x"][m], p["stiffness_kN_mm2"][m], lw=lw, ls=ls,
                            label=run)
        axes[0, k].set_title(f"N = {c:.0f}", fontsize=9)
        axes[0, k].set_ylabel("settlement s (mm)")
        axes[1, k].set_ylabel("k_T (kN/mm^2)")
        axes[1, k].set_xlabel("x (m)")
        for a in axes[:, k]:
            a.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    _save(fig, os.path.join(d, "part1_profiles.png"))


def _part2(d, name, out, title):
    path = os.path.join(d, name)
    if not os.path.exists(path):
        return
    c = _read(path)
    key = "closed_form_mm" if "closed_form_mm" in c else "reference_mm"
    runs = list(dict.fromkeys(c["tolerance" if "tolerance" in c else "run"]))
    col = "tolerance" if "tolerance" in c else "run"
    fig, axes = plt.subplots(1, 2, figsize=(12, 4))
    first = True
    for r in runs:
        m = c[col] == r
        N, s, ref = c["cycle"][m], c["settlement_mm"][m], c[key][m]
        o = np.argsort(N)
        N, s, ref = N[o], s[o], ref[o]
        if first:
            axes[0].semilogx(N, ref, "k-", lw=1.5, label="reference")
            first = False
        lab = f"tol {r:g}" if col == "tolerance" else str(r)
        axes[0].semilogx(N, s, ".", ms=4, label=lab)
        err = np.abs(s - ref) * 1e3  # um
        axes[1].loglog(N, np.maximum(err, 1e-9), ".-", lw=0.7, label=lab)
    axes[0].set_xlabel("cycle N")
    axes[0].set_ylabel("settlement at the window centre (mm)")
    axes[0].set_title(title, fontsize=9)
    axes[0].legend(fontsize=7)
    axes[0].grid(alpha=0.3, which="both")
    axes[1].set_xlabel("cycle N")
    axes[1].set_ylabel("|s - reference|, floored at 1e-9 um (um)")
    axes[1].grid(alpha=0.3, which="both")
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    _save(fig, os.path.join(d, out))


def plot(d):
    if os.path.exists(os.path.join(d, "part1_errors.csv")):
        _part1(d)
    _part2(d, "part2a_centre.csv", "part2a.png",
           "2a: fixed load, against (43)")
    _part2(d, "part2b_centre.csv", "part2b.png",
           "2b: straight track, against the scalar recurrence")
