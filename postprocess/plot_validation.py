#!/usr/bin/python3
"""Plots of the validation studies (validation/*.c).

Usage: /usr/bin/python3 postprocess/plot_validation.py STUDY DIR

STUDY is moving_force, ss_beam, hetenyi_ida, ida_vs_newmark, or a study
with its own module postprocess/plot_val_STUDY.py; DIR holds the
CSV files the study wrote; the PNG files are written next to them. The
studies call this script themselves after their runs.
"""
import functools
import glob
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






# --- study 1 ------------------------------------------------------------------
def moving_force(d):
    cf = read_csv(os.path.join(d, "closed_form.csv"))
    runs = read_csv(os.path.join(d, "runs.csv"))
    cases = [(a, b) for a in (0.3, 0.5, 0.8) for b in (0.1, 0.3)]
    styles = {"ida": ("C0", "o"), "newmark": ("C3", "x")}

    def run_info(solver, a, b):
        for i in range(len(runs["solver"])):
            if (runs["solver"][i] == solver and abs(runs["alpha"][i] - a) < 1e-9
                    and abs(runs["b"][i] - b) < 1e-9):
                return {k: runs[k][i] for k in runs}
        return None

    # envelopes along the beam
    fig, axes = plt.subplots(3, 2, figsize=(11, 9), squeeze=False)
    for ax, (a, b) in zip(axes.flat, cases):
        info = None
        for solver, (col, _) in styles.items():
            path = os.path.join(d, f"nodes_{solver}_a{a:.1f}_b{b:.1f}.csv")
            if not os.path.exists(path):
                continue
            n = read_csv(path)
            ax.plot(n["x"], n["dmax"], color=col, lw=0.9, label=f"{solver} max")
            ax.plot(n["x"], n["dmin"], color=col, lw=0.9, ls="--",
                    label=f"{solver} min")
            info = run_info(solver, a, b)
        if info is not None:
            ax.axhline(info["daf_cf"], color="k", lw=0.6, ls=":",
                       label="closed form max/min")
            ax.axhline(info["wmin_cf"], color="k", lw=0.6, ls=":")
            ax.axvspan(info["x_w0"], info["x_w1"], color="0.85",
                       label="DAF window")
            ax.axvline(info["x_end"], color="0.4", lw=0.8, ls="-.",
                       label="x_end")
        ax.set_title(f"alpha = {a}, b = {b}", fontsize=9)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("deflection / w0")
    axes[0, 0].legend(fontsize=6, loc="upper right")
    fig.suptitle("moving_force: per-node deflection envelopes, dx = 20 mm")
    fig.tight_layout()
    save(fig, os.path.join(d, "envelopes.png"))

    # profile: closed form and the frontal envelopes
    fig, axes = plt.subplots(3, 2, figsize=(11, 9), squeeze=False)
    for ax, (a, b) in zip(axes.flat, cases):
        m = (np.abs(cf["alpha"] - a) < 1e-9) & (np.abs(cf["b"] - b) < 1e-9)
        ax.plot(cf["s"][m], cf["w"][m], "k-", lw=1.0, label="closed form w(s)")
        first = True
        for solver, (col, mk) in styles.items():
            path = os.path.join(d, f"nodes_{solver}_a{a:.1f}_b{b:.1f}.csv")
            if not os.path.exists(path):
                continue
            n = read_csv(path)
            sel = np.isfinite(n["front_max_cf"]) & (n["s_end"] <= 10.0)
            if first:
                ax.plot(n["s_end"][sel], n["front_max_cf"][sel], "g-", lw=2.5,
                        alpha=0.35, label="closed form max/min over s' >= s")
                ax.plot(n["s_end"][sel], n["front_min_cf"][sel], "g-", lw=2.5,
                        alpha=0.35)
                first = False
            idx = np.flatnonzero(sel)[::12]
            ax.plot(n["s_end"][idx], n["dmax"][idx], mk, color=col, ms=3,
                    label=f"{solver} deflection_max, min ahead of x_end")
            ax.plot(n["s_end"][idx], n["dmin"][idx], mk, color=col, ms=3)
        ax.set_xlim(-10, 10)
        ax.set_title(f"alpha = {a}, b = {b}", fontsize=9)
        ax.set_xlabel("s = beta (x - v t)")
        ax.set_ylabel("w / w0")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=6, loc="lower left")
    fig.suptitle("moving_force: steady profile; solver envelopes ahead of the "
                 "load at the end of the pass")
    fig.tight_layout()
    save(fig, os.path.join(d, "profile.png"))

    # refinement
    r = read_csv(os.path.join(d, "refinement.csv"))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for i, key in enumerate(sorted(set(zip(r["solver"], r["alpha"], r["b"])))):
        solver, a, b = key
        m = (r["solver"] == solver) & (r["alpha"] == a) & (r["b"] == b)
        ls = "-" if solver == "ida" else "--"
        ax.loglog(r["dx"][m] * 1e3, np.abs(r["daf_err_signed"][m]), ls,
                  marker="o", ms=3, label=f"{solver} alpha {a} b {b}")
    dxs = np.unique(r["dx"])
    fd = np.unique(r["fd_w0"])
    ax.loglog(dxs * 1e3, fd, "k:", lw=1.5, label="(beta dx)^2/4")
    ax.axhline(5e-3, color="r", lw=0.8, label="tolerance 0.5 % (at 20 mm)")
    ax.set_xlabel("dx (mm)")
    ax.set_ylabel("|DAF error|")
    ax.set_title("moving_force: DAF error against dx")
    ax.legend(fontsize=6)
    ax.grid(alpha=0.3, which="both")
    save(fig, os.path.join(d, "refinement.png"))


# --- study 2 ------------------------------------------------------------------
def ss_beam(d):
    alphas = sorted(os.path.basename(p)[len("midspan_a"):-4]
                    for p in glob.glob(os.path.join(d, "midspan_a*.csv")))
    if not alphas:
        return
    fig, axes = plt.subplots(len(alphas), 3, figsize=(13, 3.6 * len(alphas)),
                             squeeze=False)
    marks = {"ida": ("C0", "o", "IDA"), "newmark": ("C3", "x", "newmark-paper")}
    for row, a in zip(axes, alphas):
        m = read_csv(os.path.join(d, f"midspan_a{a}.csv"))
        ax = row[0]
        ax.plot(m["vt_over_L"], m["closed_form"], "k-", lw=1.2,
                label="Fryba w(L/2, t), 200 modes")
        ax.axhline(m["ida_max"][0], color="C0", ls="--", lw=0.9,
                   label="IDA deflection_max at L/2")
        ax.axhline(m["newmark_max"][0], color="C3", ls=":", lw=1.2,
                   label="newmark-paper deflection_max at L/2")
        ax.set_xlabel("v t / L")
        ax.set_ylabel("w(L/2, t) / (P L^3/(48 EI))")
        ax.set_title(f"ss_beam: midspan history, alpha = {a}", fontsize=9)
        for ax, fname, xl, title in (
                (row[1], "contact", "v t / L", "under the load w(vt, t)"),
                (row[2], "envelope", "x / L", "envelope max_t w(x, t)")):
            c = read_csv(os.path.join(d, f"{fname}_a{a}.csv"))
            xcol = "vt_over_L" if fname == "contact" else "x_over_L"
            first = True
            for solver, (col, mk, name) in marks.items():
                sel = c["solver"] == solver
                if not np.any(sel):
                    continue
                if first:
                    ax.plot(c[xcol][sel], c["closed_form"][sel], "k-", lw=1.2,
                            label="Fryba, 200 modes")
                    first = False
                idx = np.flatnonzero(sel)
                idx = idx[::max(1, len(idx) // 50)]
                ax.plot(c[xcol][idx], c["solver_value"][idx], mk, color=col,
                        ms=3, label=name)
            ax.set_xlabel(xl)
            ax.set_ylabel("w / (P L^3/(48 EI))")
            ax.set_title(f"ss_beam: {title}, alpha = {a}", fontsize=9)
        for ax in row:
            ax.grid(alpha=0.3)
            ax.legend(fontsize=6)
    fig.tight_layout()
    save(fig, os.path.join(d, "ss_beam.png"))


# --- study 3 ------------------------------------------------------------------
def hetenyi_ida(d):
    c = read_csv(os.path.join(d, "static_order.csv"))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for xi in np.unique(c["xi"]):
        m = c["xi"] == xi
        ax.loglog(c["dx"][m] * 1e3, c["err_w_contact"][m], "o-", ms=3,
                  label=f"w at contact, xi = {xi:g}")
        ax.loglog(c["dx"][m] * 1e3, c["err_profile"][m], "s--", ms=3,
                  label=f"nodal profile (max), xi = {xi:g}")
    dx = np.unique(c["dx"])
    ax.loglog(dx * 1e3, 0.25 * (0.6363 * dx) ** 2, "k:",
              label="(beta dx)^2/4")
    ax.set_xlabel("dx (mm)")
    ax.set_ylabel("relative error / w0")
    ax.set_title("hetenyi_ida: static deflection with B-spline contact weights")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=6)
    save(fig, os.path.join(d, "static_order.png"))
    p = os.path.join(d, "dynamic.csv")
    if os.path.exists(p):
        c = read_csv(p)
        fig, ax = plt.subplots(figsize=(8, 3.8))
        ax.plot(c["x"], c["dmax_over_w0"], "C0-", lw=1.0,
                label="IDA deflection_max / w0")
        ax.plot(c["x"], c["hetenyi_over_w0"], "k:", lw=1.0,
                label="Hetenyi w0 (closed form)")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("deflection_max / w0")
        ax.set_title("hetenyi_ida: slow force (alpha = 0.01), IDA")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        save(fig, os.path.join(d, "dynamic.png"))


# --- study 4 ------------------------------------------------------------------
def ida_vs_newmark(d):
    runs = sorted(glob.glob(os.path.join(d, "nodes_*.csv")))
    if not runs:
        return
    dxs = sorted({os.path.basename(p).split("_dx")[1].split(".csv")[0]
                  for p in runs})
    for what, ylab, scale in (("support_load_max", "support load max (kN/m)", 1e-3),
                              ("deflection_max", "deflection max (mm)", 1e3),
                              ("deflection_min", "deflection min (mm)", 1e3)):
        fig, axes = plt.subplots(len(dxs), 1, figsize=(9, 3.4 * len(dxs)),
                                 squeeze=False)
        for ax, dx in zip(axes[:, 0], dxs):
            for p in runs:
                if f"_dx{dx}." not in p:
                    continue
                c = read_csv(p)
                name = os.path.basename(p).split("nodes_")[1].split("_dx")[0]
                ax.plot(c["x"], c[what] * scale, lw=0.9, label=name)
            ax.axvline(10.0, color="0.3", ls="--", lw=0.8,
                       label="crossing nose x = 10 m")
            ax.set_xlim(4, 26)
            ax.set_xlabel("x (m)")
            ax.set_ylabel(ylab)
            ax.set_title(f"ida_vs_newmark (paper case), dx = {dx} mm",
                         fontsize=9)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        fig.tight_layout()
        save(fig, os.path.join(d, f"{what}.png"))
    series = sorted(glob.glob(os.path.join(d, "series_*.csv")))
    fig, axes = plt.subplots(len(dxs), 1, figsize=(9, 3.4 * len(dxs)),
                             squeeze=False)
    for ax, dx in zip(axes[:, 0], dxs):
        for p in series:
            if f"_dx{dx}." not in p:
                continue
            c = read_csv(p)
            name = os.path.basename(p).split("series_")[1].split("_dx")[0]
            m = (c["x_contact"] > 8.5) & (c["x_contact"] < 13.0)
            ax.plot(c["x_contact"][m], c["contact_force"][m] * 1e-3,
                    lw=0.6 if "deftol" in name else 1.0,
                    label=name)
        ax.axvline(10.0, color="0.3", ls="--", lw=0.8)
        ax.set_xlabel("contact point x_c (m)")
        ax.set_ylabel("contact force F_C (kN)")
        ax.set_title(f"ida_vs_newmark (paper case): contact force near the "
                     f"nose, dx = {dx} mm", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, os.path.join(d, "contact_force.png"))


STUDIES = {"moving_force": moving_force, "ss_beam": ss_beam,
           "hetenyi_ida": hetenyi_ida, "ida_vs_newmark": ida_vs_newmark}


def study_plotter(name):
    """The plot function of a study: one of the above, or plot(dir) of the
    study's own module postprocess/plot_val_<name>.py (the long-term
    studies keep their plots there)."""
    if name in STUDIES:
        return STUDIES[name]
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                        "plot_val_%s.py" % name)
    if not os.path.exists(path):
        return None
    import importlib.util
    spec = importlib.util.spec_from_file_location("plot_val_" + name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.plot


if __name__ == "__main__":
    plotter = study_plotter(sys.argv[1]) if len(sys.argv) == 3 else None
    if plotter is None:
        sys.exit(__doc__)
    plotter(sys.argv[2])
