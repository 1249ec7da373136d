"""crossdyn.figures: the figures of a pass and of a lifecycle.

plot_pass(path) and plot_longterm(path) write their figures next to the
file (or in outdir) in crossdyn.plot.FORMAT and return the paths; the
command lines postprocess/plot_pass.py and plot_longterm.py call them.
"""
import sys

import numpy as np

from . import plot as P


def plot_contact_force(f, d, x_nose, path):
    fig, (ax,) = P.figure()
    ax.plot(d["x_contact"], d["contact_force"] / 1e3, color="C0",
            linewidth=1.0, label="contact force $F_C$")
    P.mark_nose(ax, x_nose)
    ax.set_xlabel(P.label("contact point $x_c$", "m"))
    ax.set_ylabel(P.label("contact force $F_C$ (compression > 0)", "kN"))
    P.title(ax, f, "contact force")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return P.save(fig, path)


def plot_displacement(f, d, x_nose, path):
    fig, (ax,) = P.figure()
    ax.plot(d["x_contact"], d["wheel_displacement"] * 1e3, color="C1",
            linewidth=1.0, label="wheel $z_U$")
    ax.plot(d["x_contact"], d["rail_displacement"] * 1e3, color="C2",
            linewidth=1.0, label="rail at contact $z_T(x_c)$")
    P.mark_nose(ax, x_nose)
    ax.invert_yaxis()  # downward displacement drawn downward
    ax.set_xlabel(P.label("contact point $x_c$", "m"))
    ax.set_ylabel(P.label("displacement, positive downward", "mm"))
    P.title(ax, f, "wheel trajectory and rail displacement")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return P.save(fig, path)


def plot_envelopes(f, d, x_nose, path):
    x = d["x"]
    fig, (ax_q, ax_z) = P.figure(2, sharex=True)
    ax_q.plot(x, P.finite(d["support_load_max"]) / 1e3, color="C3",
              linewidth=1.0, label=r"$\max_t\,(k z + \eta z_t)$, eq. (44)")
    P.mark_nose(ax_q, x_nose)
    ax_q.set_ylabel(P.label("support load envelope", "kN/m"))
    P.title(ax_q, f, "envelopes over the pass")
    ax_q.grid(True, alpha=0.3)
    ax_q.legend(loc="best", fontsize="small")
    ax_z.plot(x, P.finite(d["deflection_max"]) * 1e3, color="C0",
              linewidth=1.0, label=r"$\max_t z$")
    ax_z.plot(x, P.finite(d["deflection_min"]) * 1e3, color="C4",
              linewidth=1.0, linestyle="--", label=r"$\min_t z$")
    P.mark_nose(ax_z, x_nose)
    ax_z.invert_yaxis()
    ax_z.set_xlabel(P.label("position along the track $x$", "m"))
    ax_z.set_ylabel(P.label("rail deflection, positive downward", "mm"))
    ax_z.grid(True, alpha=0.3)
    ax_z.legend(loc="best", fontsize="small")
    return P.save(fig, path)



def plot_pass(path, outdir=None, group="/pass", fmt=None):
    """The contact force, displacement and envelope figures of a pass."""
    if fmt:
        P.set_format(fmt)
    with P.open_result(path) as f:
        d = P.read_pass(f, group)
        x_nose = P.nose_position(f)
        if d["t"].size == 0:
            print(f"note: {group} in {path} has no samples", file=sys.stderr)
        out = lambda s: P.output_path(path, outdir, s)  # noqa: E731
        return [plot_contact_force(f, d, x_nose, out("contact_force")),
                plot_displacement(f, d, x_nose, out("displacement")),
                plot_envelopes(f, d, x_nose, out("envelopes"))]


def pick_rows(cycles, wanted):
    """Indices of the snapshot rows closest to the wanted cycles."""
    if not wanted:
        n = len(cycles)
        return sorted(set(np.linspace(0, n - 1, min(n, 7)).astype(int)))
    rows = []
    for c in wanted:
        i = int(np.argmin(np.abs(np.log1p(cycles) - np.log1p(c))))
        if i not in rows:
            rows.append(i)
    return rows




def plot_longterm(path, outdir=None, cycles=(), fmt=None):
    """The settlement/stiffness profiles, the nose settlement against
    tonnage and the cycle jumps of a lifecycle."""
    if fmt:
        P.set_format(fmt)
    wanted = list(cycles)
    written = []
    with P.open_result(path) as f:
        if "/longterm/cycle" not in f:
            raise KeyError(f"{path}: no /longterm group (not a long-term run)")
        x = np.asarray(f["/mesh/x"][()], dtype=float)
        g = f["/longterm"]
        cyc = np.asarray(g["cycle"][()], dtype=float)
        mt = np.asarray(g["tonnage"][()], dtype=float)
        s = np.asarray(g["settlement"][()], dtype=float)
        k = np.asarray(g["stiffness"][()], dtype=float)
        x_nose = P.nose_position(f)
        rows = pick_rows(cyc, wanted)

        fig, (ax1, ax2) = P.figure(2, sharex=True)
        for i in rows:
            lab = f"n = {cyc[i]:.3g} ({mt[i]:.3g} Mt)"
            ax1.plot(x, 1e3 * s[i], lw=1.1, label=lab)
            ax2.plot(x, 1e-6 * k[i], lw=1.1, label=lab)
        ax1.invert_yaxis()
        ax1.set_ylabel("settlement $s$ (mm, downward)")
        ax2.set_ylabel("bed stiffness $k_T$ (N/mm$^2$)")  # k in N/m^2 x 1e-6
        ax2.set_xlabel("position along the track $x$ (m)")
        for ax in (ax1, ax2):
            P.mark_nose(ax, x_nose)
            ax.grid(alpha=0.3)
        ax1.legend(fontsize=7, ncol=2)
        P.title(ax1, f, "settlement and stiffness profiles")
        written.append(P.save(fig, P.output_path(path, outdir, "profiles")))

        fig, (ax,) = P.figure(1)
        if x_nose is not None:
            p = int(np.argmin(np.abs(x - x_nose)))
            ax.plot(mt, 1e3 * s[:, p], "o-", ms=3, label=f"x = {x[p]:.2f} m")
        ax.plot(mt, 1e3 * np.nanmax(s, axis=1), "s--", ms=3,
                label="largest along the track")
        ax.set_xlabel("tonnage (Mt)")
        ax.set_ylabel("settlement (mm)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        P.title(ax, f, "settlement under the nose")
        written.append(P.save(fig, P.output_path(path, outdir, "nose")))

        fig, (ax,) = P.figure(1)
        j = f["/longterm/jumps"]
        if len(j["dN"]) > 0:
            jc = np.asarray(j["jump_cycle"][()], dtype=float)
            dn = np.asarray(j["dN"][()], dtype=float)
            ok = np.asarray(j["accepted"][()], dtype=float) > 0.5
            ax.loglog(jc[ok] + 1, dn[ok], ".", ms=4, label="accepted")
            ax.loglog(jc[~ok] + 1, dn[~ok], "x", ms=4, label="rejected")
            ax.legend(fontsize=8)
        ax.set_xlabel("load cycle $N$ at the jump")
        ax.set_ylabel(r"jump size $\Delta N$ (cycles)")
        ax.grid(alpha=0.3, which="both")
        P.title(ax, f, "cycle jumps")
        written.append(P.save(fig, P.output_path(path, outdir, "jumps")))
    return written
