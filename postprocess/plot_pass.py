#!/usr/bin/python3
"""Plot one wheel passage from a crossdyn HDF5 file.

Usage: /usr/bin/python3 postprocess/plot_pass.py OUT.h5 [--outdir DIR]
                                                       [--group /pass]

Writes three PNG files next to OUT.h5 (or in DIR) and prints their paths:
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
import xdplot  # noqa: E402


def plot_contact_force(f, d, x_nose, path):
    fig, (ax,) = xdplot.figure()
    ax.plot(d["x_contact"], d["contact_force"] / 1e3, color="C0",
            linewidth=1.0, label="contact force $F_C$")
    xdplot.mark_nose(ax, x_nose)
    ax.set_xlabel(xdplot.label("contact point $x_c$", "m"))
    ax.set_ylabel(xdplot.label("contact force $F_C$ (compression > 0)", "kN"))
    xdplot.title(ax, f, "contact force")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return xdplot.save(fig, path)


def plot_displacement(f, d, x_nose, path):
    fig, (ax,) = xdplot.figure()
    ax.plot(d["x_contact"], d["wheel_displacement"] * 1e3, color="C1",
            linewidth=1.0, label="wheel $z_U$")
    ax.plot(d["x_contact"], d["rail_displacement"] * 1e3, color="C2",
            linewidth=1.0, label="rail at contact $z_T(x_c)$")
    xdplot.mark_nose(ax, x_nose)
    ax.invert_yaxis()  # downward displacement drawn downward
    ax.set_xlabel(xdplot.label("contact point $x_c$", "m"))
    ax.set_ylabel(xdplot.label("displacement, positive downward", "mm"))
    xdplot.title(ax, f, "wheel trajectory and rail displacement")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return xdplot.save(fig, path)


def plot_envelopes(f, d, x_nose, path):
    x = d["x"]
    fig, (ax_q, ax_z) = xdplot.figure(2, sharex=True)
    ax_q.plot(x, xdplot.finite(d["support_load_max"]) / 1e3, color="C3",
              linewidth=1.0, label=r"$\max_t\,(k z + \eta z_t)$, eq. (44)")
    xdplot.mark_nose(ax_q, x_nose)
    ax_q.set_ylabel(xdplot.label("support load envelope", "kN/m"))
    xdplot.title(ax_q, f, "envelopes over the pass")
    ax_q.grid(True, alpha=0.3)
    ax_q.legend(loc="best", fontsize="small")
    ax_z.plot(x, xdplot.finite(d["deflection_max"]) * 1e3, color="C0",
              linewidth=1.0, label=r"$\max_t z$")
    ax_z.plot(x, xdplot.finite(d["deflection_min"]) * 1e3, color="C4",
              linewidth=1.0, linestyle="--", label=r"$\min_t z$")
    xdplot.mark_nose(ax_z, x_nose)
    ax_z.invert_yaxis()
    ax_z.set_xlabel(xdplot.label("position along the track $x$", "m"))
    ax_z.set_ylabel(xdplot.label("rail deflection, positive downward", "mm"))
    ax_z.grid(True, alpha=0.3)
    ax_z.legend(loc="best", fontsize="small")
    return xdplot.save(fig, path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", help="crossdyn HDF5 output")
    ap.add_argument("--outdir", help="folder for the PNG files "
                    "(default: next to the HDF5 file)")
    ap.add_argument("--group", default="/pass", help="pass group (/pass)")
    args = ap.parse_args(argv)
    try:
        with xdplot.open_result(args.file) as f:
            d = xdplot.read_pass(f, args.group)
            x_nose = xdplot.nose_position(f)
            if d["t"].size == 0:
                print(f"note: {args.group} in {args.file} has no samples",
                      file=sys.stderr)
            out = lambda s: xdplot.output_path(args.file, args.outdir, s)  # noqa
            plot_contact_force(f, d, x_nose, out("contact_force"))
            plot_displacement(f, d, x_nose, out("displacement"))
            plot_envelopes(f, d, x_nose, out("envelopes"))
    except (OSError, KeyError) as e:
        print(f"plot_pass: {args.file}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
