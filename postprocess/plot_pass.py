#!/usr/bin/python3
"""Plot one wheel passage from a crossdyn HDF5 file.

Usage: /usr/bin/python3 postprocess/plot_pass.py OUT.h5 [--outdir DIR] [--format png|pdf|svg]
                                                       [--group /pass]

Writes three PNG (or PDF, SVG) files next to OUT.h5 (or in DIR) and prints their paths:
  <stem>_contact_force.png  contact force F_C (kN) against x_c (m)
  <stem>_displacement.png   wheel z_U and rail z_T(x_c) (mm, positive
                            downward, drawn downward) against x_c (m)
  <stem>_envelopes.png      support-load envelope max_t (k z + eta z_t)
                            (kN/m) and deflection envelopes (mm) against x (m)
A dashed line marks the crossing nose (/input/parameters/geometry/
nose_position) when the file has it.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xdplot  # noqa: E402,F401  (finds the crossdyn package)
from crossdyn import figures  # noqa: E402
from crossdyn import plot  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", help="crossdyn HDF5 output")
    ap.add_argument("--outdir", help="folder for the figures "
                    "(default: next to the HDF5 file)")
    ap.add_argument("--group", default="/pass", help="pass group (/pass)")
    plot.add_format_argument(ap)
    args = ap.parse_args(argv)
    try:
        figures.plot_pass(args.file, args.outdir, args.group, args.format)
    except (OSError, KeyError) as e:
        print(f"plot_pass: {args.file}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
