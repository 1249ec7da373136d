#!/usr/bin/env python3
"""Work-precision diagram from bench_workprecision's CSV (docs/convergence.md).

Relative error against CPU time per pass, for the support-load envelope
(max norm over the wheel's run) and the peak contact force: ida (hertz) at
several rtol for max_order 2 and 5 and atol_velocity scaled by 0.1, 1, 10,
cvode and arkode (hertz) at the same rtol, and newmark-paper at several dt (node-snapped rigid contact: its error
against the ida reference keeps a modelling part that dt does not remove).

usage: /usr/bin/python3 postprocess/plot_workprecision.py CSV [-o PNG]
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def series(rows):
    """Group rows by (method, max_order, atol_v_factor)."""
    out = {}
    for r in rows:
        if r["method"] == "newmark":
            key = "newmark-paper (dt = dx/v ... dx/8v)"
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


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("-o", "--output")
    a = ap.parse_args()
    rows = read(a.csv)
    out = a.output or os.path.splitext(a.csv)[0] + ".png"
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), sharex=True)
    marks = "os^vDx*PH"
    for (key, rs), mk in zip(sorted(series(rows).items()), marks):
        cpu = np.array([float(r["cpu_time"]) for r in rs])
        for ax, col in zip(axes, ("err_support_load", "err_peak_force")):
            e = np.array([float(r[col]) for r in rs])
            e[~(e > 0)] = np.nan
            ax.loglog(cpu, e, mk + "-", label=key, ms=5)
            if key.startswith("ida") and "x" not in key.split(",")[-1]:
                for c, y, r in zip(cpu, e, rs):
                    if key.endswith("2") and np.isfinite(y):
                        ax.annotate(f"{float(r['value']):.0e}", (c, y),
                                    fontsize=7, textcoords="offset points",
                                    xytext=(4, 2))
    titles = ("support-load envelope, max norm over [x_start, x_end]",
              "peak contact force")
    for ax, t in zip(axes, titles):
        ax.set_xlabel("CPU time per pass (s)")
        ax.set_ylabel("relative error vs ida rtol 1e-9 (-)")
        ax.set_title(t, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("paper-consistent, dx = 10 mm, Hertz reference: "
                 "work-precision")
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
