#!/usr/bin/python3
"""Draw a crossdyn long-term run (/longterm, docs/output.md) as PNG (or
--format pdf, svg; the figures are crossdyn.figures.plot_longterm):

  <stem>_profiles.png    settlement and bed stiffness along x at the
                         snapshot cycles (like the paper's Fig. 11)
  <stem>_nose.png        settlement under the crossing nose against tonnage
  <stem>_jumps.png       cycle-jump sizes against cycle, accepted/rejected

usage: /usr/bin/python3 postprocess/plot_longterm.py OUT.h5 [--outdir DIR]
       [--cycles 0,3e3,1e4,1e5,1e6,2e6] [--format png|pdf|svg]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xdplot  # noqa: E402,F401  (finds the crossdyn package)
from crossdyn import figures  # noqa: E402
from crossdyn import plot  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("h5")
    ap.add_argument("--outdir", default=None)
    ap.add_argument("--cycles", default="",
                    help="snapshot cycles to draw, comma-separated")
    plot.add_format_argument(ap)
    a = ap.parse_args(argv)
    wanted = [float(c) for c in a.cycles.split(",") if c.strip()]
    try:
        figures.plot_longterm(a.h5, a.outdir, wanted, a.format)
    except (OSError, KeyError) as e:
        sys.exit(f"plot_longterm: {e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
