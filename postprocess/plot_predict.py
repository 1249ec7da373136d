#!/usr/bin/python3
"""Draw a crossdyn prediction (PRED.h5 of `crossdyn predict`,
docs/calibration.md); the figure is crossdyn.figures.plot_predict: the
predicted settlement at the nose against tonnage (Mt) with the band
of the parameter samples, the limit and the tonnage at which it is reached
(with its band), the campaigns' tonnages marked; below, the campaigns'
measured in-band nose depth growth against the fitted one.

usage: /usr/bin/python3 postprocess/plot_predict.py PRED.h5
       [-o FILE] [--format png|pdf|svg]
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
    ap.add_argument("pred")
    plot.add_output_arguments(ap)
    a = ap.parse_args(argv)
    try:
        figures.plot_predict(a.pred, a.output, a.format)
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"plot_predict: {a.pred}: {e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
