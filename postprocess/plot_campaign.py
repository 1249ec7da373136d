#!/usr/bin/python3
"""Draw a crossdyn campaign (CAMP.h5 of `crossdyn campaign`, docs/campaign.md);
the figures are crossdyn.figures.plot_campaign:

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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xdplot  # noqa: E402,F401  (finds the crossdyn package)
from crossdyn import figures, plot  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("h5")
    plot.add_format_argument(ap)
    ap.add_argument("--outdir", default=None,
                    help="folder for the figures (default: next to CAMP.h5)")
    a = ap.parse_args(argv)
    try:
        figures.plot_campaign(a.h5, a.outdir, a.format)
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"plot_campaign: {a.h5}: {e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
