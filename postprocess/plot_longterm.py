#!/usr/bin/python3
"""Draw a crossdyn long-term run (/longterm, docs/output.md) as PNG:

  <stem>_profiles.png    settlement and bed stiffness along x at the
                         snapshot cycles (like the paper's Fig. 11)
  <stem>_nose.png        settlement under the crossing nose against tonnage
  <stem>_jumps.png       cycle-jump sizes against cycle, accepted/rejected

usage: /usr/bin/python3 postprocess/plot_longterm.py OUT.h5 [--outdir DIR]
       [--cycles 0,3e3,1e4,1e5,1e6,2e6]
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xdplot  # noqa: E402


def pick_rows(cycles, wanted):
    """Indices of the snapshot rows closest to the wanted cycles."""
    if not wanted:
        n = len(cycles)
        return sorted(set(np.linspace(0, n - 1, min(n, 7)).astype(int)))
    rows = []
    for c in wanted:
        i = int(np.argmin(np.abs(np.log1p(cycles) - np.log1p(c))))
        if i not in rows:
            rows.append(i)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("h5")
    ap.add_argument("--outdir", default=None)
    ap.add_argument("--cycles", default="",
                    help="snapshot cycles to draw, comma-separated")
    a = ap.parse_args()
    wanted = [float(c) for c in a.cycles.split(",") if c.strip()]
    with xdplot.open_result(a.h5) as f:
        if "/longterm/cycle" not in f:
            sys.exit(f"{a.h5}: no /longterm group (not a long-term run)")
        x = np.asarray(f["/mesh/x"][()], dtype=float)
        g = f["/longterm"]
        cyc = np.asarray(g["cycle"][()], dtype=float)
        mt = np.asarray(g["tonnage"][()], dtype=float)
        s = np.asarray(g["settlement"][()], dtype=float)
        k = np.asarray(g["stiffness"][()], dtype=float)
        x_nose = xdplot.nose_position(f)
        rows = pick_rows(cyc, wanted)

        fig, (ax1, ax2) = xdplot.figure(2, sharex=True)
        for i in rows:
            lab = f"n = {cyc[i]:.3g} ({mt[i]:.3g} Mt)"
            ax1.plot(x, 1e3 * s[i], lw=1.1, label=lab)
            ax2.plot(x, 1e-6 * k[i], lw=1.1, label=lab)
        ax1.invert_yaxis()
        ax1.set_ylabel("settlement s (mm, down)")
        ax2.set_ylabel("bed stiffness k_T (kN/mm^2)")
        ax2.set_xlabel("x (m)")
        for ax in (ax1, ax2):
            xdplot.mark_nose(ax, x_nose)
            ax.grid(alpha=0.3)
        ax1.legend(fontsize=7, ncol=2)
        xdplot.title(ax1, f, "settlement and stiffness profiles")
        xdplot.save(fig, xdplot.output_path(a.h5, a.outdir, "profiles"))

        fig, (ax,) = xdplot.figure(1)
        if x_nose is not None:
            p = int(np.argmin(np.abs(x - x_nose)))
            ax.plot(mt, 1e3 * s[:, p], "o-", ms=3, label=f"x = {x[p]:.2f} m")
        ax.plot(mt, 1e3 * np.nanmax(s, axis=1), "s--", ms=3,
                label="largest along the track")
        ax.set_xlabel("tonnage (Mt)")
        ax.set_ylabel("settlement (mm)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        xdplot.title(ax, f, "settlement under the nose")
        xdplot.save(fig, xdplot.output_path(a.h5, a.outdir, "nose"))

        fig, (ax,) = xdplot.figure(1)
        j = f["/longterm/jumps"]
        if len(j["dN"]) > 0:
            jc = np.asarray(j["jump_cycle"][()], dtype=float)
            dn = np.asarray(j["dN"][()], dtype=float)
            ok = np.asarray(j["accepted"][()], dtype=float) > 0.5
            ax.loglog(jc[ok] + 1, dn[ok], ".", ms=4, label="accepted")
            ax.loglog(jc[~ok] + 1, dn[~ok], "x", ms=4, label="rejected")
            ax.legend(fontsize=8)
        ax.set_xlabel("cycle N at the jump")
        ax.set_ylabel("jump size dN (cycles)")
        ax.grid(alpha=0.3, which="both")
        xdplot.title(ax, f, "cycle jumps")
        xdplot.save(fig, xdplot.output_path(a.h5, a.outdir, "jumps"))


if __name__ == "__main__":
    main()
