#!/usr/bin/python3
"""The settlement laws compared on one lifecycle (validation/settlement_laws).

Usage: plot_settlement_laws.py OUT.png LAW=FILE.h5 [LAW=FILE.h5 ...]

Left: settlement at the crossing nose against tonnage (Mt, log axis), with
the paper's Table 5 readings: the initial intensity 5.5 (theory) and 7.8
(measured) mm at 1 Mt and the overall 4.5 / 4.6 mm per 10 Mt drawn from
the law's own value at 1 Mt. Right: the settlement profile along the track
at the last snapshot (x from the nose, in the evaluated window).
"""
import sys

import numpy as np

import xdplot
from xdplot import plt

MT_MEAS = {"initial, theory (5.5 mm)": 5.5, "initial, measured (7.8 mm)": 7.8}


def read(path):
    with xdplot.open_result(path) as f:
        x = f["mesh/x"][:]
        nose = float(f[xdplot.NOSE_PARAM][()])
        axle = float(f["/input/parameters/settlement/axle_load"][()])
        cyc = f["longterm/cycle"][:]
        s = f["longterm/settlement"][:]
    p = int(np.argmin(np.abs(x - nose)))
    return x - nose, cyc * axle / 1e9, s, p


def main():
    out, pairs = sys.argv[1], sys.argv[2:]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 5))
    for pair in pairs:
        law, path = pair.split("=", 1)
        x, mt, s, p = read(path)
        line, = a1.semilogx(mt, 1e3 * s[:, p], lw=1.5, label=law)
        a2.plot(x, 1e3 * s[-1], color=line.get_color(), lw=1.2, label=law)
    for lab, v in MT_MEAS.items():
        a1.plot([1.0], [v], "k" + ("o" if "theory" in lab else "s"),
                ms=6, label="Table 5 " + lab)
    a1.set_xlabel("tonnage (Mt)")
    a1.set_ylabel("settlement at the nose (mm)")
    a1.set_title("paper-consistent lifecycle: nose settlement by law")
    a1.grid(alpha=0.3, which="both")
    a1.legend(fontsize=8)
    a2.set_xlim(-8, 14)
    a2.set_xlabel("x - x_nose (m), travel ->")
    a2.set_ylabel("settlement at the last snapshot (mm)")
    a2.set_title("settlement profiles at 45 Mt (2e6 cycles)")
    a2.axvline(0, color="0.3", ls="--", lw=0.8)
    a2.grid(alpha=0.3)
    a2.legend(fontsize=8)
    xdplot.save(fig, out)


if __name__ == "__main__":
    main()
