#!/usr/bin/python3
"""Work-precision diagram from bench_workprecision's CSV (docs/convergence.md;
the figure is crossdyn.figures.plot_workprecision).

Relative error against CPU time per pass, for the support-load envelope
(max norm over the wheel's run) and the peak contact force: ida (hertz) at
several rtol for max_order 2 and 5 and atol_velocity scaled by 0.1, 1, 10,
cvode and arkode (hertz) at the same rtol, and newmark-paper at several dt
(node-snapped rigid contact: its error against the ida reference keeps a
modelling part that dt does not remove).

usage: /usr/bin/python3 postprocess/plot_workprecision.py CSV [-o PNG]
                                   [--format png|pdf|svg] [--title TEXT]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xdplot  # noqa: E402,F401  (finds the crossdyn package)
from crossdyn import figures, plot  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    plot.add_output_arguments(ap)
    ap.add_argument("--title")
    a = ap.parse_args(argv)
    try:
        figures.plot_workprecision(a.csv, a.output, a.format, a.title)
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"plot_workprecision: {a.csv}: {e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
