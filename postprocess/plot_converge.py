#!/usr/bin/env python3
"""Log-log plot of a `crossdyn converge` study (its CSV; docs/convergence.md).

Left: the support-load and deflection envelope differences against the
finest run (RMS = L2/sqrt(x_end - x_start) and max norms over the wheel's
run, relative to the finest envelope's maximum). Right: successive differences |q_i - q_{i+1}| of the
scalars (peak contact force, maximum support load, nose impulse), relative
to the finest value. Reference slopes 1 and 2.

usage: /usr/bin/python3 postprocess/plot_converge.py STUDY.csv [-o STUDY.png]
                                                     [--title TEXT]
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LABEL = {"dx": ("grid spacing dx", "m"), "dt": ("time step dt", "s"),
         "rtol": ("relative tolerance rtol", "-")}


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    cols = {}
    for key in rows[0]:
        vals = [r[key] for r in rows]
        try:
            cols[key] = np.array([float(v) for v in vals])
        except ValueError:
            cols[key] = vals
    return cols


def slope_guides(ax, h, y):
    """Lines of slope 1 and 2 through the first point of a series."""
    ok = np.isfinite(y) & (y > 0)
    if not ok.any():
        return
    h0, y0 = h[ok][0], y[ok][0]
    hh = np.array([h.min(), h.max()])
    for p, ls in ((1, ":"), (2, "--")):
        ax.loglog(hh, y0 * (hh / h0) ** p, color="0.6", ls=ls, lw=0.8,
                  label=f"slope {p}")


def positive(y):
    y = np.array(y, dtype=float)
    y[~(y > 0)] = np.nan
    return y


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("-o", "--output")
    ap.add_argument("--title")
    a = ap.parse_args()
    c = read_csv(a.csv)
    h = c["value"]
    param = c["param"][0]
    name, unit = LABEL.get(param, (param, ""))
    title = a.title or os.path.splitext(os.path.basename(a.csv))[0]
    out = a.output or os.path.splitext(a.csv)[0] + ".png"

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
    n = len(h)
    hc = h[: n - 1]  # the finest run has no difference against itself
    for key, ref, lab, mk in (("q_l2", "q_ref", "support load, RMS", "o-"),
                              ("q_max", "q_ref", "support load, max", "s-"),
                              ("w_l2", "w_ref", "deflection, RMS", "^-"),
                              ("w_max", "w_ref", "deflection, max", "v-")):
        y = c[key][: n - 1] / c[ref][n - 1]
        if key.endswith("l2"):  # L2 over the run -> RMS over the run
            y = y / np.sqrt(c["x_end"][0] - c["x_start"][0])
        ax1.loglog(hc, positive(y), mk, label=lab)
    slope_guides(ax1, hc, positive(c["q_max"][: n - 1] / c["q_ref"][n - 1]))
    ax1.set_xlabel(f"{name} ({unit})")
    ax1.set_ylabel("envelope difference vs finest / max envelope (-)")
    ax1.set_title("envelopes over [x_start, x_end]", fontsize=10)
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
        ax2.loglog(hc, positive(d), mk, label=lab)
    slope_guides(ax2, hc, positive(np.abs(np.diff(c["max_support_load"]))
                                   / abs(c["max_support_load"][-1])))
    ax2.set_xlabel(f"{name} of the coarser run ({unit})")
    ax2.set_ylabel("|q_i - q_(i+1)| / |q_finest| (-)")
    ax2.set_title("scalars, successive differences", fontsize=10)
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
