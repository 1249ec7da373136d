#!/usr/bin/python3
"""The figure of `crossdyn compare` (docs/compare.md; the figure is
crossdyn.figures.plot_compare).

usage: /usr/bin/python3 postprocess/plot_compare.py CMP.h5 [-o CMP.png]
                                                    [--format png|pdf|svg]

One panel per compared quantity: REF and OTHER on the common axis (left
scale) and OTHER - REF (right scale), with the relative norms in the panel
title. Written as CMP.png (or -o FILE, whose suffix picks the format
unless --format is given) via FILE.partial, renamed; prints nothing
(crossdyn compare, which runs it, reports the file).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xdplot  # noqa: E402,F401  (finds the crossdyn package)
from crossdyn import figures, plot  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cmp")
    plot.add_output_arguments(ap)
    a = ap.parse_args(argv)
    plot.ECHO = False
    try:
        figures.plot_compare(a.cmp, a.output, a.format)
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"plot_compare: {a.cmp}: {e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
