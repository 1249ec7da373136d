#!/usr/bin/python3
"""Log-log plot of a `crossdyn converge` study (its CSV; docs/convergence.md;
the figure is crossdyn.figures.plot_converge).

Left: the support-load and deflection envelope differences against the
finest run (RMS = L2/sqrt(x_end - x_start) and max norms over the wheel's
run, relative to the finest envelope's maximum). Right: successive
differences |q_i - q_{i+1}| of the scalars (peak contact force, maximum
support load, nose impulse), relative to the finest value. Reference
slopes 1 and 2.

usage: /usr/bin/python3 postprocess/plot_converge.py STUDY.csv [-o STUDY.png]
                                   [--format png|pdf|svg] [--title TEXT]

Prints nothing (crossdyn converge, which runs it, reports the file).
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
    plot.ECHO = False
    try:
        figures.plot_converge(a.csv, a.output, a.format, a.title)
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"plot_converge: {a.csv}: {e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
