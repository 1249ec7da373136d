#!/usr/bin/python3
"""The settlement laws compared on one lifecycle (validation/settlement_laws;
the figure is crossdyn.figures.plot_settlement_laws).

Usage: plot_settlement_laws.py OUT.png LAW=FILE.h5 [LAW=FILE.h5 ...]
                               [--format png|pdf|svg] [--title TEXT]

Left: settlement at the crossing nose against tonnage (Mt, log axis), with
the paper's Table 5 initial intensities at 1 Mt: 5.5 (theory) and 7.8
(measured) mm. Right: the settlement profile along the track at the last
snapshot (x from the nose, -8 m to 14 m). OUT's suffix picks the format
unless --format is given.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xdplot  # noqa: E402,F401  (finds the crossdyn package)
from crossdyn import figures, plot  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("output")
    ap.add_argument("runs", nargs="+", metavar="LAW=FILE.h5")
    plot.add_format_argument(ap, default=None)
    ap.add_argument("--title")
    a = ap.parse_args(argv)
    runs = []
    for pair in a.runs:
        law, sep, path = pair.partition("=")
        if not sep or not law or not path:
            ap.error(f"{pair}: not LAW=FILE.h5")
        runs.append((law, path))
    try:
        figures.plot_settlement_laws(runs, a.output, a.format, a.title)
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"plot_settlement_laws: {e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
