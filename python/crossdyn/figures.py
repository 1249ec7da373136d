"""crossdyn.figures: the figures of crossdyn's files and studies.

Each figure has a builder that returns matplotlib Figures without writing
anything ({name: Figure}, or one Figure) and a plot_* function that writes
them in PNG, PDF or SVG and returns the paths; the command lines in
postprocess/ (plot_pass.py, plot_longterm.py, ...) call the plot_*
functions. Values are drawn in the display units of crossdyn.plot.DISPLAY
(kN, mm, N/mm^2, ...), converted from each dataset's units attribute.

    files:   pass_figures / plot_pass            one pass (/pass)
             longterm_figures / plot_longterm    a lifecycle (/longterm)
             campaign_figures / plot_campaign    a campaign (/campaign)
             compare_figure / plot_compare       crossdyn compare (/compare)
    studies: converge_figure / plot_converge     crossdyn converge's CSV
             workprecision_figure / plot_workprecision   its bench's CSV
             sweep_figure / plot_sweep           a sweep's index.h5
             settlement_laws_figure / plot_settlement_laws   lifecycles
                                                 of several laws
"""
import os
import sys

import numpy as np

from . import plot as P


def _save_all(figs, path, outdir, fmt):
    return [P.save(fig, P.output_path(path, outdir, name), fmt=fmt)
            for name, fig in figs.items()]


def _set_format(fmt):
    if fmt:
        P.set_format(fmt)
    return fmt or P.FORMAT


# ---- one pass ---------------------------------------------------------------

def _contact_force(name, d, x_nose):
    fig, (ax,) = P.figure()
    ax.plot(d["x_contact"], d["contact_force"] / 1e3, color="C0",
            linewidth=1.0, label="contact force $F_C$")
    P.mark_nose(ax, x_nose)
    ax.set_xlabel(P.label("contact point $x_c$", "m"))
    ax.set_ylabel(P.label("contact force $F_C$ (compression > 0)", "kN"))
    ax.set_title(f"{name}: contact force")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return fig


def _displacement(name, d, x_nose):
    fig, (ax,) = P.figure()
    ax.plot(d["x_contact"], d["wheel_displacement"] * 1e3, color="C1",
            linewidth=1.0, label="wheel $z_U$")
    ax.plot(d["x_contact"], d["rail_displacement"] * 1e3, color="C2",
            linewidth=1.0, label="rail at the contact $z_T(x_c)$")
    P.mark_nose(ax, x_nose)
    ax.invert_yaxis()  # downward displacement drawn downward
    ax.set_xlabel(P.label("contact point $x_c$", "m"))
    ax.set_ylabel(P.label("displacement, positive downward", "mm"))
    ax.set_title(f"{name}: wheel trajectory and rail displacement")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return fig


def _envelopes(name, d, x_nose):
    x = d["x"]
    fig, (ax_q, ax_z) = P.figure(2, sharex=True)
    ax_q.plot(x, P.finite(d["support_load_max"]) / 1e3, color="C3",
              linewidth=1.0, label=r"$\max_t\,(k z + \eta z_t)$, eq. (44)")
    P.mark_nose(ax_q, x_nose)
    ax_q.set_ylabel(P.label("support load envelope $q_0$", "kN/m"))
    ax_q.set_title(f"{name}: envelopes over the pass")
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
    return fig


def pass_figures(path, group="/pass"):
    """{"contact_force", "displacement", "envelopes": Figure} of a pass:
    F_C (kN) and z_U, z_T(x_c) (mm, downward) against x_c (m), the support
    load (kN/m) and deflection (mm) envelopes against x (m)."""
    with P.open_result(path) as f:
        if group not in f:
            raise KeyError(f"no {group} group (not a pass)")
        d = P.read_pass(f, group)
        x_nose = P.nose_position(f)
        name = P.case_name(f)
    if d["t"].size == 0:
        print(f"note: {group} in {path} has no samples", file=sys.stderr)
    return {"contact_force": _contact_force(name, d, x_nose),
            "displacement": _displacement(name, d, x_nose),
            "envelopes": _envelopes(name, d, x_nose)}


def plot_pass(path, outdir=None, group="/pass", fmt=None):
    """Write pass_figures(path) as <stem>_<name>.<fmt> next to the file
    (or in outdir); returns the paths."""
    fmt = _set_format(fmt)
    return _save_all(pass_figures(path, group), path, outdir, fmt)


# ---- a lifecycle ------------------------------------------------------------

def pick_rows(cycles, wanted):
    """Indices of the snapshot rows closest to the wanted cycles (log
    scale); none wanted: up to 7 rows spread over the run."""
    if not wanted:
        n = len(cycles)
        return sorted(set(np.linspace(0, n - 1, min(n, 7)).astype(int)))
    rows = []
    for c in wanted:
        i = int(np.argmin(np.abs(np.log1p(cycles) - np.log1p(c))))
        if i not in rows:
            rows.append(i)
    return rows


def longterm_figures(path, cycles=()):
    """{"profiles", "nose", "jumps": Figure} of a lifecycle: settlement
    (mm, downward) and bed stiffness k_T along x at the snapshot rows
    closest to cycles (the stiffness in the display unit of its units
    attribute: N/m^2 -> N/mm^2), the nose settlement against tonnage, the
    cycle jumps."""
    with P.open_result(path) as f:
        if "/longterm/cycle" not in f:
            raise KeyError("no /longterm group (not a long-term run)")
        x = np.asarray(f["/mesh/x"][()], dtype=float)
        g = f["/longterm"]
        cyc = np.asarray(g["cycle"][()], dtype=float)
        mt, mt_u = P.tonnage_mt(f, "/longterm/tonnage"), "Mt"
        s, s_u = P.display(g["settlement"][()],
                           P.units_of(f, "/longterm/settlement"))
        k, k_u = P.display(g["stiffness"][()],
                           P.units_of(f, "/longterm/stiffness"))
        x_nose = P.nose_position(f)
        name = P.case_name(f)
        j = f["/longterm/jumps"]
        jc = np.asarray(j["jump_cycle"][()], dtype=float)
        dn = np.asarray(j["dN"][()], dtype=float)
        acc = np.asarray(j["accepted"][()], dtype=float) > 0.5
    rows = pick_rows(cyc, list(cycles))
    out = {}

    fig, (ax1, ax2) = P.figure(2, sharex=True)
    for i, st in zip(rows, P.profile_styles(len(rows), len(x))):
        lab = f"$N$ = {cyc[i]:.3g} ({mt[i]:.3g} {mt_u})"
        ax1.plot(x, s[i], label=lab, **st)
        ax2.plot(x, k[i], label=lab, **st)
    ax1.invert_yaxis()
    ax1.set_ylabel(P.label("settlement $s$, downward", s_u))
    ax2.set_ylabel(P.label("bed stiffness $k_T$", k_u))
    ax2.set_xlabel(P.label("position along the track $x$", "m"))
    for ax in (ax1, ax2):
        P.mark_nose(ax, x_nose)
        ax.grid(alpha=0.3)
    # one legend for both panels, beside them: it covers no curve
    ax1.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0),
               borderaxespad=0.0)
    ax1.set_title(f"{name}: settlement and stiffness profiles")
    out["profiles"] = fig

    fig, (ax,) = P.figure(1)
    if x_nose is not None:
        p = int(np.argmin(np.abs(x - x_nose)))
        ax.plot(mt, s[:, p], "o-", ms=3, label=f"at the nose, x = {x[p]:.2f} m")
    ax.plot(mt, np.nanmax(s, axis=1), "s--", ms=3,
            label="largest along the track")
    # a log tonnage axis: the snapshots and the settlement's growth are
    # logarithmic in N, so the first Mt (most of the growth) spreads over
    # as many decades as it spans instead of a few pixels of a linear axis
    ax.set_xscale("log")
    ax.set_xlabel(P.label("tonnage, log scale", mt_u))
    ax.set_ylabel(P.label("settlement $s$", s_u))
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    ax.set_title(f"{name}: settlement under the nose")
    out["nose"] = fig

    fig, (ax,) = P.figure(1)
    if dn.size > 0:
        ax.loglog(jc[acc] + 1, dn[acc], ".", ms=4, label="accepted")
        ax.loglog(jc[~acc] + 1, dn[~acc], "x", ms=4, label="rejected")
        ax.legend(fontsize=8)
    ax.set_xlabel("load cycle $N$ at the jump")
    ax.set_ylabel(r"jump size $\Delta N$ (cycles)")
    ax.grid(alpha=0.3, which="both")
    ax.set_title(f"{name}: cycle jumps")
    out["jumps"] = fig
    return out


def plot_longterm(path, outdir=None, cycles=(), fmt=None):
    """Write longterm_figures(path, cycles) as <stem>_<name>.<fmt>; returns
    the paths."""
    fmt = _set_format(fmt)
    return _save_all(longterm_figures(path, cycles), path, outdir, fmt)


# ---- a campaign -------------------------------------------------------------

def campaign_figures(path):
    """{"growth", "nose": Figure} of a campaign file: the measured growth
    d_k(x) since the first campaign over x from the nose (the paper's
    Fig. 12) and, with a --compare, the simulated growth (Fig. 11) on the
    same axis; the growth at the nose against tonnage."""
    with P.open_result(path) as f:
        if "/campaign" not in f:
            raise KeyError("no /campaign group (not a campaign file)")
        x = P.filled(f, "/campaign/x_from_nose")
        mt = P.filled(f, "/campaign/tonnage_mt")
        d, d_u = P.display(P.filled(f, "/campaign/growth"),
                           P.units_of(f, "/campaign/growth"))
        nose, nose_u = P.display(P.filled(f, "/campaign/nose_depth"),
                                 P.units_of(f, "/campaign/nose_depth"))
        ga = f["/campaign"].attrs
        zone = (float(ga["reference_start"]), float(ga["reference_end"]))
        crossing = P.text(f.attrs.get("crossing", ""))
        sim = None
        if "/compare" in f:
            sim = {"growth": P.display(P.filled(f, "/compare/growth_sim"),
                                       P.units_of(f, "/compare/growth_sim"))[0],
                   "nose": P.display(P.filled(f, "/compare/nose_depth_sim"),
                                     P.units_of(f, "/compare/nose_depth_sim"))[0],
                   "case": P.text(f["/compare"].attrs.get("case_name", ""))}
            if "/compare/wear_nose_depth" in f:  # the wear apart
                for k, n in (("wear", "wear_nose_depth"),
                             ("settle", "settlement_nose_depth"),
                             ("settle_sim", "settlement_nose_depth_sim")):
                    sim[k] = P.display(P.filled(f, "/compare/" + n),
                                       P.units_of(f, "/compare/" + n))[0]
        band = (float(ga["lambda_min"]), float(ga["lambda_max"])) \
            if "lambda_min" in ga and "lambda_max" in ga else None
        runs = (np.asarray(f["/campaign/runs"][()], dtype=int)
                if "/campaign/runs" in f else None)
    out = {}
    ncol = 2 if sim else 1
    fig, axes = P.plt.subplots(1, ncol, sharey=True, figsize=(6.0 * ncol, 4.2),
                               squeeze=False)
    axes = axes[0]
    cmap = P.plt.get_cmap("viridis")
    colors = [cmap(i / max(1, len(mt) - 1)) for i in range(len(mt))]
    panels = [(axes[0], d, "measured")]
    if sim:
        panels.append((axes[1], sim["growth"],
                       "simulated" + (f" ({sim['case']})" if sim["case"]
                                      else "")))
    for ax, dd, what in panels:
        for i in range(len(mt)):
            ax.plot(x, dd[i], color=colors[i], linewidth=1.2,
                    label=f"{mt[i]:.4g} Mt")
        ax.axvspan(zone[0], zone[1], color="0.9", label="reference zone")
        ax.axvline(0.0, color="0.3", linestyle="--", linewidth=1.0,
                   label="crossing nose")
        ax.set_xlabel(P.label("position from the nose $x - x_{ED}$", "m"))
        ax.set_title(f"{what}: growth since {mt[0]:.4g} Mt")
        ax.grid(True, alpha=0.3)
    inb = f" in {band[0]:g}-{band[1]:g} m" if band else ""
    axes[0].set_ylabel(P.label("growth of the wheel's path $d_k$" + inb +
                               ", downward", d_u))
    axes[0].invert_yaxis()  # settlement downward, like the paper's figures
    axes[-1].legend(fontsize=8, loc="lower right")
    fig.suptitle(f"campaign of crossing '{crossing}'")
    out["growth"] = fig

    fig, (ax,) = P.figure(1)
    nruns = "" if runs is None or runs.max() <= 1 else \
        f", mean of {runs.max()} runs"
    ax.plot(mt, nose, "o", color="C0",
            label="measured: the wheel's path (settlement and wear)" + nruns)
    if sim:
        ax.plot(mt, sim["nose"], "-", color="C1",
                label="simulated wheel's path (lifecycle, band-passed)")
        if "wear" in sim:
            ax.plot(mt, sim["settle"], "s", color="C2", markerfacecolor="none",
                    label="measured less the case's wear: the settlement")
            ax.plot(mt, sim["settle_sim"], "--", color="C2",
                    label="simulated less the case's wear: the settlement")
            ax.plot(mt, sim["wear"], ":", color="C3",
                    label="the case's wear bump alone (G2, G3), band-passed")
    ax.set_xlabel(P.label("tonnage", "Mt"))
    ax.set_ylabel(P.label("growth at the nose since the first campaign",
                          nose_u))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    inband = f", band {band[0]:g}-{band[1]:g} m" if band else ""
    ax.set_title(f"crossing '{crossing}': growth at the nose{inband}",
                 fontsize=10)
    out["nose"] = fig
    return out


def plot_campaign(path, outdir=None, fmt=None):
    """Write campaign_figures(path) as <stem>_growth.<fmt> and
    <stem>_nose.<fmt>; returns the paths."""
    fmt = _set_format(fmt)
    return _save_all(campaign_figures(path), path, outdir, fmt)


# ---- crossdyn compare -------------------------------------------------------

def _compare_panel(ax, q, name):
    fa, ua = (1.0, "m") if q["axis"] != "t" else (1.0, "s")
    a = q["a"] * fa
    r, ur = P.display(q["reference"], q["units"])
    o, _ = P.display(q["other"], q["units"])
    ax.plot(a, r, color="k", linewidth=1.2, label="REF")
    ax.plot(a, o, color="tab:red", linewidth=0.9, linestyle="--",
            label="OTHER (linear onto REF's axis)")
    ax.set_xlabel(P.label(q["axis"], ua))
    ax.set_ylabel(P.label(name.replace("_", " "), ur))
    tw = ax.twinx()
    tw.plot(a, o - r, color="tab:blue", linewidth=0.6, alpha=0.6)
    tw.set_ylabel(P.label("OTHER - REF", ur), color="tab:blue")
    ax.set_title("%s: L2 rel %.2e, max rel %.2e, peak rel %.2e, lag %.3g %s"
                 % (name.replace("_", " "), q["l2_rel"], q["max_rel"],
                    q["peak_rel"], q["lag"] * fa, ua), fontsize=9)
    ax.legend(loc="upper left", fontsize=7)


def compare_figure(path):
    """The Figure of a `crossdyn compare` file: one panel per compared
    quantity, REF and OTHER on the common axis (left scale), OTHER - REF
    (right scale), the relative norms in the panel's title."""
    with P.open_result(path) as f:
        if "/compare" not in f or "quantities" not in f["/compare"].attrs:
            raise KeyError("no /compare group of crossdyn compare")
        c = f["/compare"]
        names = [n for n in P.text(c.attrs["quantities"]).split(",") if n]
        qs = {}
        for n in names:
            g = c[n]
            axis = P.text(g.attrs["axis"])
            qs[n] = {"axis": axis, "units": P.text(g.attrs["units"]),
                     "a": np.asarray(g[axis][()], dtype=float),
                     "reference": np.asarray(g["reference"][()], dtype=float),
                     "other": np.asarray(g["other"][()], dtype=float)}
            for k in ("l2_rel", "max_rel", "peak_rel", "lag"):
                qs[n][k] = float(g[k][()])
        case = P.text(c.attrs.get("case_name", "")) or "REF"
        other = os.path.basename(P.text(c.attrs.get("other", "")))
        ref = os.path.basename(P.text(c.attrs.get("reference", "")))
    h = 2.9 * len(names) + 0.8
    fig, axes = P.plt.subplots(len(names), 1, squeeze=False, figsize=(9.0, h))
    for ax, n in zip(axes[:, 0], names):
        _compare_panel(ax, qs[n], n)
    fig.suptitle(f"{case}: {other} vs {ref}")
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.25 / h))
    return fig


def plot_compare(path, output=None, fmt=None):
    """Write compare_figure(path) to output (default: CMP.<fmt> beside
    CMP.h5; its suffix picks the format when fmt is None); returns the
    path."""
    out, fmt = P.output_file(output, fmt, os.path.splitext(path)[0])
    return P.save(compare_figure(path), out, dpi=110, fmt=fmt)


# ---- a prediction (crossdyn predict) ------------------------------------------

_FILL = 9.969209968386869e36


def _pred_values(f, path):
    """A dataset as floats, its _FillValue as NaN."""
    v = np.asarray(f[path][()], dtype=float)
    v[np.abs(v) >= 0.5 * _FILL] = np.nan
    return v


def _pred_attr(g, name):
    v = float(g.attrs[name])
    return np.nan if abs(v) >= 0.5 * _FILL else v


def predict_figure(path):
    """The Figure of a `crossdyn predict` file (PRED.h5): the predicted
    settlement at the nose against tonnage with the band of the samples
    (its attribute band_coverage: 19/21 for 20 samples), the limit and the tonnage at it (with its band), the campaigns'
    tonnages marked; below, with a fit, the campaigns' measured in-band
    nose depth growth against the fitted one."""
    with P.open_result(path) as f:
        g = f["/predict"]
        mt = _pred_values(f, "/predict/tonnage") / 1e9
        s = _pred_values(f, "/predict/nose_settlement") * 1e3
        lo = _pred_values(f, "/predict/nose_settlement_5") * 1e3 \
            if "nose_settlement_5" in g else None
        hi = _pred_values(f, "/predict/nose_settlement_95") * 1e3 \
            if "nose_settlement_95" in g else None
        limit = _pred_attr(g, "limit") * 1e3
        axle = _pred_attr(g, "axle_load")
        at = _pred_attr(g, "cycles_at_limit") * axle / 1e9
        b5 = _pred_attr(g, "band_cycles_5") * axle / 1e9
        b95 = _pred_attr(g, "band_cycles_95") * axle / 1e9
        cover = float(g.attrs["band_coverage"]) \
            if "band_coverage" in g.attrs else 0.9
        camp = "campaign_tonnage" in g
        if camp:
            ct = _pred_values(f, "/predict/campaign_tonnage") / 1e9
            cm = _pred_values(f, "/predict/campaign_nose_depth_measured") * 1e3
            cf = _pred_values(f, "/predict/campaign_nose_depth_fitted") * 1e3
    rows = 2 if camp else 1
    fig, axes = P.plt.subplots(rows, 1, figsize=(6.4, 3.2 * rows + 0.6),
                             squeeze=False)
    ax = axes[0][0]
    if lo is not None:
        ax.fill_between(mt, lo, hi, color="C0", alpha=0.25, lw=0,
                        label="%.0f %% band, %d samples" % (
                            100 * cover, s.shape[0] - 1))
    ax.plot(mt, s[0], color="C0", label="fitted parameters")
    ax.axhline(limit, color="C3", ls="--", lw=1,
               label="limit %.4g mm" % limit)
    if np.isfinite(at):
        ax.axvline(at, color="C3", lw=1)
        txt = "%.3g Mt" % at
        if np.isfinite(b5):
            ax.axvspan(b5, b95 if np.isfinite(b95) else mt[-1], color="C3",
                       alpha=0.1, lw=0)
            txt += " (%.3g-%s Mt)" % (b5, "%.3g" % b95 if np.isfinite(b95)
                                      else "beyond %.3g" % mt[-1])
        ax.annotate(txt, (at, limit), xytext=(5, -14),
                    textcoords="offset points", color="C3", fontsize=8)
    if camp:
        for t in ct:
            ax.axvline(t, color="0.6", lw=0.6, ls=":")
    ax.set_xscale("log")
    ax.set_xlabel(P.label("tonnage, log scale", "Mt"))
    ax.set_ylabel(P.label("settlement at the nose", "mm"))
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(True, which="both", alpha=0.3)
    if camp:
        ax = axes[1][0]
        ax.plot(ct, cm, "o", color="k", ms=4, label="measured")
        ax.plot(ct, cf, "-", color="C0", label="fitted")
        ax.set_xlabel(P.label("tonnage", "Mt"))
        ax.set_ylabel(P.label("in-band nose depth growth", "mm"))
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def plot_predict(path, output=None, fmt=None):
    """Write predict_figure(path) to output (default: PRED.<fmt> beside
    PRED.h5; its suffix picks the format when fmt is None); returns the
    path."""
    out, fmt = P.output_file(output, fmt, os.path.splitext(path)[0])
    return P.save(predict_figure(path), out, dpi=150, fmt=fmt)


from .studies import (converge_figure, plot_converge,  # noqa: E402,F401
                      workprecision_figure, plot_workprecision,
                      sweep_figure, plot_sweep,
                      settlement_laws_figure, plot_settlement_laws)
