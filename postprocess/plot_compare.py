#!/usr/bin/python3
"""The figure of `crossdyn compare` (docs/compare.md).

usage: /usr/bin/python3 postprocess/plot_compare.py CMP.h5 [-o CMP.png]

One panel per compared quantity: REF and OTHER on the common axis (left
scale) and OTHER - REF (right scale), with the relative norms in the panel
title. Written as CMP.png.partial and renamed.
"""
import argparse
import os
import sys

import h5py
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xdplot  # noqa: E402,F401  (sets the Agg backend)

# display units: SI unit -> (factor, label)
SHOWN = {"N": (1e-3, "kN"), "N/m": (1e-3, "kN/m"), "m": (1e3, "mm"),
         "m/s": (1e3, "mm/s"), "s": (1.0, "s")}


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def panel(ax, g, name):
    axis = text(g.attrs["axis"])
    unit = text(g.attrs["units"])
    fa, ua = (1.0, "m") if axis != "t" else SHOWN["s"]
    fv, uv = SHOWN.get(unit, (1.0, unit))
    a = g[axis][:] * fa
    r, o = g["reference"][:] * fv, g["other"][:] * fv
    ax.plot(a, r, color="k", linewidth=1.2, label="REF")
    ax.plot(a, o, color="tab:red", linewidth=0.9, linestyle="--",
            label="OTHER (linear onto REF's axis)")
    ax.set_xlabel(xdplot.label(axis, ua))
    ax.set_ylabel(xdplot.label(name, uv))
    tw = ax.twinx()
    tw.plot(a, o - r, color="tab:blue", linewidth=0.6, alpha=0.6)
    tw.set_ylabel(xdplot.label("OTHER - REF", uv), color="tab:blue")

    def val(k):
        return float(g[k][()])
    ax.set_title("%s: L2 rel %.2e, max rel %.2e, peak rel %.2e, lag %.3g %s"
                 % (name, val("l2_rel"), val("max_rel"), val("peak_rel"),
                    val("lag") * fa, ua), fontsize=9)
    ax.legend(loc="upper left", fontsize=7)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cmp")
    ap.add_argument("-o", "--output")
    args = ap.parse_args()
    out = args.output or os.path.splitext(args.cmp)[0] + ".png"
    with h5py.File(args.cmp, "r") as f:
        c = f["/compare"]
        names = [n for n in text(c.attrs["quantities"]).split(",") if n]
        fig, axes = plt.subplots(len(names), 1, squeeze=False,
                                 figsize=(9.0, 2.9 * len(names) + 0.8))
        for ax, name in zip(axes[:, 0], names):
            panel(ax, c[name], name)
        case = text(c.attrs.get("case_name", "")) or "REF"
        fig.suptitle("%s: %s vs %s" % (case,
                                       os.path.basename(text(c.attrs["other"])),
                                       os.path.basename(text(c.attrs["reference"]))))
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.25 / (2.9 * len(names) + 0.8)))
    partial = out + ".partial"
    fig.savefig(partial, dpi=110, format="png")
    plt.close(fig)
    os.replace(partial, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
