#!/usr/bin/python3
"""Any metric of a crossdyn sweep against its axes (docs/sweeps.md; the
figure is crossdyn.figures.plot_sweep).

usage: /usr/bin/python3 postprocess/plot_sweep.py DIR --x KEY [--x KEY2]
           --y METRIC [-o OUT.png] [--format png|pdf|svg] [--logx] [--logy]

DIR is the sweep's directory (DIR/index.h5). KEY is a key that the sweep
varies (vehicle.speed, settlement.ballast_stiffness, ...). METRIC is one of
the index's metrics: peak_contact_force, max_support_load,
contact_force_first, contact_force_last, nose_settlement, passes,
wall_time, or nose_settlement@CYCLE (at a snapshot cycle, e.g.
nose_settlement@1e6). One --x: the metric against the axis, one line per
combination of the other axes; two --x: a 2-D map (cells for a product
grid, coloured points otherwise, e.g. Latin hypercube samples). Only cases
with status done are drawn; the figure says how many are missing. Writes
DIR/sweep_<metric>_<key>[_<key2>].png unless -o is given (its suffix picks
the format unless --format is given).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xdplot  # noqa: E402,F401  (finds the crossdyn package)
from crossdyn import figures, plot  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--x", action="append", required=True,
                    help="an axis key (twice: a 2-D map)")
    ap.add_argument("--y", required=True, help="a metric of the index")
    plot.add_output_arguments(ap)
    ap.add_argument("--logx", action="store_true")
    ap.add_argument("--logy", action="store_true")
    a = ap.parse_args(argv)
    if len(a.x) > 2:
        ap.error("one or two --x")
    try:
        figures.plot_sweep(a.dir, a.x, a.y, a.output, a.format, a.logx,
                           a.logy)
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"plot_sweep: {e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
