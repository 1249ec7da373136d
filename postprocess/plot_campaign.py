#!/usr/bin/python3
"""Draw a crossdyn campaign (CAMP.h5 of `crossdyn campaign`, docs/campaign.md):

  <stem>_growth.<fmt>   the measured growth d_k(x) since the first campaign
                        over x from the nose (like the paper's Fig. 12) and,
                        with a comparison, the simulated growth (Fig. 11) on
                        the same y axis
  <stem>_nose.<fmt>     the growth at the nose against tonnage: measured
                        points, simulated line

usage: /usr/bin/python3 postprocess/plot_campaign.py CAMP.h5
       [--format png|pdf|svg] [--outdir DIR]
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xdplot  # noqa: E402

FILL = 9.969209968386869e36


def values(f, path):
    """A dataset as floats, its _FillValue as NaN."""
    v = np.asarray(f[path][()], dtype=float)
    v[v >= 0.5 * FILL] = np.nan
    return v


def out_path(h5, outdir, suffix, fmt):
    return os.path.splitext(xdplot.output_path(h5, outdir, suffix))[0] + "." + fmt


def growth_figure(f, fmt, h5, outdir):
    x = values(f, "/campaign/x_from_nose")
    mt = values(f, "/campaign/tonnage_mt")
    d = values(f, "/campaign/growth") * 1e3
    sim = "/compare" in f
    ncol = 2 if sim else 1
    fig, axes = xdplot.plt.subplots(1, ncol, sharey=True,
                                    figsize=(6.0 * ncol, 4.2), squeeze=False)
    axes = axes[0]
    cmap = xdplot.plt.get_cmap("viridis")
    colors = [cmap(i / max(1, len(mt) - 1)) for i in range(len(mt))]
    panels = [(axes[0], d, "measured")]
    if sim:
        panels.append((axes[1], values(f, "/compare/growth_sim") * 1e3,
                       "simulated (" + f["/compare"].attrs.get("case_name", "")
                       + ")"))
    for ax, dd, what in panels:
        for k in range(len(mt)):
            ax.plot(x, dd[k], color=colors[k], linewidth=1.2,
                    label=f"{mt[k]:.4g} Mt")
        g = f["/campaign"].attrs
        ax.axvspan(g["reference_start"], g["reference_end"], color="0.9",
                   label="reference zone")
        ax.axvline(0.0, color="0.3", linestyle="--", linewidth=1.0,
                   label="crossing nose")
        ax.set_xlabel(xdplot.label("x from the nose", "m"))
        ax.set_title(f"{what}: growth since {mt[0]:.4g} Mt")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel(xdplot.label("settlement growth d_k (down)", "mm"))
    axes[0].invert_yaxis()  # settlement downward, like the paper's figures
    axes[-1].legend(fontsize=8, loc="lower right")
    fig.suptitle(f"campaign of crossing '{f.attrs.get('crossing', '')}'")
    return xdplot.save(fig, out_path(h5, outdir, "growth", fmt))


def nose_figure(f, fmt, h5, outdir):
    mt = values(f, "/campaign/tonnage_mt")
    fig, axes = xdplot.figure(1)
    ax = axes[0]
    ax.plot(mt, values(f, "/campaign/nose_depth") * 1e3, "o", color="C0",
            label="measured")
    if "/compare" in f:
        ax.plot(mt, values(f, "/compare/nose_depth_sim") * 1e3, "-",
                color="C1", label="simulated (band-passed z_U)")
    ax.set_xlabel(xdplot.label("tonnage", "Mt"))
    ax.set_ylabel(xdplot.label("growth at the nose since the first campaign",
                               "mm"))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"crossing '{f.attrs.get('crossing', '')}': growth at the "
                 f"nose")
    return xdplot.save(fig, out_path(h5, outdir, "nose", fmt))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("h5")
    ap.add_argument("--format", default="png", choices=["png", "pdf", "svg"])
    ap.add_argument("--outdir", default=None)
    a = ap.parse_args()
    with xdplot.open_result(a.h5) as f:
        if "/campaign" not in f:
            sys.exit(f"{a.h5}: no /campaign group: not a campaign file")
        growth_figure(f, a.format, a.h5, a.outdir)
        nose_figure(f, a.format, a.h5, a.outdir)


if __name__ == "__main__":
    main()
