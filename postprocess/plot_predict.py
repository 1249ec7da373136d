#!/usr/bin/python3
"""Draw a crossdyn prediction (PRED.h5 of `crossdyn predict`,
docs/calibration.md): the predicted settlement at the nose against
tonnage (Mt) with the 5-95 % band of the parameter samples, the limit and
the tonnage at which it is reached (with its band); the campaigns' tonnages
marked; below, the campaigns' measured in-band nose depth growth against
the fitted one (what the fit saw).

usage: /usr/bin/python3 postprocess/plot_predict.py PRED.h5
       [-o FILE] [--format png|pdf|svg]
"""
import argparse
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xdplot  # noqa: E402,F401
from xdplot import plt  # noqa: E402

FILL = 9.969209968386869e36


def values(f, path):
    """A dataset as floats, its _FillValue as NaN."""
    v = np.asarray(f[path][()], dtype=float)
    v[np.abs(v) >= 0.5 * FILL] = np.nan
    return v


def attr(g, name):
    v = float(g.attrs[name])
    return np.nan if abs(v) >= 0.5 * FILL else v


def figure(path):
    with h5py.File(path, "r") as f:
        g = f["/predict"]
        mt = values(f, "/predict/tonnage") / 1e9
        s = values(f, "/predict/nose_settlement") * 1e3
        lo = values(f, "/predict/nose_settlement_5") * 1e3 \
            if "nose_settlement_5" in g else None
        hi = values(f, "/predict/nose_settlement_95") * 1e3 \
            if "nose_settlement_95" in g else None
        limit = attr(g, "limit") * 1e3
        axle = attr(g, "axle_load")
        at = attr(g, "cycles_at_limit") * axle / 1e9
        b5 = attr(g, "band_cycles_5") * axle / 1e9
        b95 = attr(g, "band_cycles_95") * axle / 1e9
        camp = "campaign_tonnage" in g
        if camp:
            ct = values(f, "/predict/campaign_tonnage") / 1e9
            cm = values(f, "/predict/campaign_nose_depth_measured") * 1e3
            cf = values(f, "/predict/campaign_nose_depth_fitted") * 1e3
    rows = 2 if camp else 1
    fig, axes = plt.subplots(rows, 1, figsize=(6.4, 3.2 * rows + 0.6),
                             squeeze=False)
    ax = axes[0][0]
    if lo is not None:
        ax.fill_between(mt, lo, hi, color="C0", alpha=0.25, lw=0,
                        label="5-95 %% of %d samples" % (s.shape[0] - 1))
    ax.plot(mt, s[0], color="C0", label="fitted parameters")
    ax.axhline(limit, color="C3", ls="--", lw=1,
               label="limit %.4g mm" % limit)
    if np.isfinite(at):
        ax.axvline(at, color="C3", lw=1)
        txt = "%.3g Mt" % at
        if np.isfinite(b5):
            ax.axvspan(b5, b95 if np.isfinite(b95) else mt[-1], color="C3",
                       alpha=0.1, lw=0)
            txt += " (%.3g-%s Mt)" % (b5, "%.3g" % b95 if np.isfinite(b95)
                                      else "beyond %.3g" % mt[-1])
        ax.annotate(txt, (at, limit), xytext=(5, -14),
                    textcoords="offset points", color="C3", fontsize=8)
    if camp:
        for t in ct:
            ax.axvline(t, color="0.6", lw=0.6, ls=":")
    ax.set_xscale("log")
    ax.set_xlabel("tonnage [Mt]")
    ax.set_ylabel("settlement at the nose [mm]")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(True, which="both", alpha=0.3)
    if camp:
        ax = axes[1][0]
        ax.plot(ct, cm, "o", color="k", ms=4, label="measured")
        ax.plot(ct, cf, "-", color="C0", label="fitted")
        ax.set_xlabel("tonnage [Mt]")
        ax.set_ylabel("in-band nose depth growth [mm]")
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pred")
    ap.add_argument("-o", dest="out")
    ap.add_argument("--format", choices=("png", "pdf", "svg"))
    a = ap.parse_args()
    fmt = a.format or (os.path.splitext(a.out)[1][1:] if a.out else "png")
    if fmt not in ("png", "pdf", "svg"):
        ap.error("-o %s: expected a .png, .pdf or .svg file" % a.out)
    out = a.out or os.path.splitext(a.pred)[0] + "." + fmt
    if a.out and a.format and not out.endswith("." + fmt):
        out = os.path.splitext(out)[0] + "." + fmt
    fig = figure(a.pred)
    fig.savefig(out, dpi=150)
    print("wrote", out)


if __name__ == "__main__":
    main()
