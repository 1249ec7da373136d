#!/usr/bin/python3
"""The reproduction of the seed paper's section 4 (docs/reproduction.md):
figures and Markdown tables from the runs of validation/reproduction/run.sh.

usage: /usr/bin/python3 postprocess/plot_reproduction.py [DIR]
       [--imgdir docs/img] [--mdout DIR/tables] [--presets A,B]

DIR (default build/reproduction) holds <preset>_<variant>.h5 and runs.csv.
Only runs listed in runs.csv (finished, whatever their exit code) are read,
so the script can run while run.sh is still busy.

Figures (imgdir): reproduction_fig10.png (geometry error and wheel path),
reproduction_fig11.png (settlement and stiffness profiles),
reproduction_parts.png (inhomogeneous and secondary settlement),
reproduction_nose.png (settlement at the nose against Mt and cycles),
reproduction_sensitivity.png (nose settlement of every variant).
Tables (mdout, Markdown fragments): statements.md, table5.md,
sensitivity.md, runs.md, shift.md; and metrics.csv.

Definitions (all x relative to the nose, positive = direction of travel):
  s_nose(n)   settlement at the node nearest the nose
  s_far(n)    mean settlement over x in [-8, -6] m (before the crossing,
              outside the trough; inside the evaluated window of both presets)
  d(x, n)     = s(x, n) - s_far(n), the inhomogeneous settlement
  sec(x)      = s(x, 2e6) - s(x, 1e4), the secondary settlement
  s(n) at a tonnage that is not a snapshot: linear interpolation in log n
  between the (about 40) snapshots.
"""
import argparse
import csv
import os
import sys

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import xdplot  # noqa: E402
from xdplot import plt  # noqa: E402

PRESETS = ["paper-consistent", "paper-literal"]
SUFFIX = ""  # image names: "" for PRESETS, "_" + the presets for --presets
FIG_N = [1, 3e3, 1e4, 1e5, 1e6, 2e6]
AXLES = {"22.5 t": 22.5e3, "15 t": 15e3}
FAR = (-8.0, -6.0)
N_INIT = 1e4


class Run:
    def __init__(self, path, row):
        self.path, self.row = path, row
        self.name = row["name"]
        self.preset = row["preset"]
        self.variant = self.name[len(self.preset) + 1:]
        self.rc = int(row["rc"])
        self.wall = float(row["wall_s"])
        with xdplot.open_result(path) as f:
            self.x_nose = xdplot.nose_position(f)
            self.x = np.asarray(f["/mesh/x"][()], float) - self.x_nose
            g = f["/longterm"]
            rd = lambda k: np.asarray(g[k][()], float)  # noqa: E731
            self.cyc = rd("cycle")
            self.s = rd("settlement")
            self.k = rd("stiffness")
            self.ge = rd("geometry_error")
            self.wt = rd("wheel_trajectory")
            self.fmax = rd("contact_force_max")
            self.passes = rd("passes")
            self.rejected = rd("rejected")
            self.q = rd("support_load_max")
            par = f["/input/parameters"]
            self.axle = float(par["settlement/axle_load"][()])
            self.speed = float(par["vehicle/speed"][()]) * 3.6
            self.dx = float(par["track/dx"][()]) * 1e3
            self.ell = float(par["settlement/curvature_length"][()])
            self.tol = float(par["longterm/tolerance"][()])
            self.commit = f.attrs.get("git_commit", "")
            self.kB0 = float(par["settlement/ballast_stiffness"][()])
            self.sT0 = float(par["settlement/settlement_limit"][()])
            ei = float(par["track/bending_stiffness"][()])
            xs = float(par["vehicle/x_start"][()])
            xe = float(par["vehicle/x_end"][()])
            m = float(par["settlement/window_margin"][()])
        li = (4 * ei / (self.kB0 / 3)) ** 0.25
        self.win = (self.x >= xs + m * li - self.x_nose) & \
                   (self.x <= xe - m * li - self.x_nose)
        self.p = int(np.argmin(np.abs(self.x)))
        self.far = (self.x >= FAR[0]) & (self.x <= FAR[1])
        self.complete = self.rc == 0 and self.cyc[-1] >= 2e6 - 0.5

    # --- helpers -----------------------------------------------------------
    def row_of(self, n):
        i = int(np.argmin(np.abs(np.log(self.cyc) - np.log(n))))
        return i if abs(self.cyc[i] - n) <= 1e-6 * n + 0.5 else None

    def at(self, field, n):
        """field (n_s, N+1) at cycle n, linear in log n between snapshots."""
        c = np.log(self.cyc)
        ln = np.log(max(n, 1.0))
        if ln > c[-1] + 1e-12:
            return np.full(field.shape[1], np.nan)
        j = int(np.searchsorted(c, ln))
        if j == 0 or abs(c[j] - ln) < 1e-12:
            return field[min(j, len(c) - 1)]
        w = (ln - c[j - 1]) / (c[j] - c[j - 1])
        return (1 - w) * field[j - 1] + w * field[j]

    def s_at(self, n):
        return self.at(self.s, n)

    def nose(self, n):
        return self.s_at(n)[self.p]

    def sfar(self, n):
        return float(np.mean(self.s_at(n)[self.far]))

    def inh(self, n):
        return self.s_at(n) - self.sfar(n)

    def cycles_of_mt(self, mt, axle):
        return mt * 1e9 / axle

    def voided(self):
        """cycles of the first snapshot with a void (k_T = 0) in the window,
        or None"""
        for i, c in enumerate(self.cyc):
            if np.any(self.k[i][self.win] <= 0.0):
                return c
        return None


def load_runs(d):
    path = os.path.join(d, "runs.csv")
    if not os.path.exists(path):
        sys.exit(f"{path}: missing (run validation/reproduction/run.sh {d})")
    runs = {}
    with open(path) as fh:
        for row in csv.DictReader(fh):
            h5 = os.path.join(d, row["name"] + ".h5")
            if not os.path.exists(h5):
                print(f"{h5}: missing, skipped")
                continue
            try:
                runs[row["name"]] = Run(h5, row)
            except (OSError, KeyError) as e:
                print(f"{h5}: unreadable ({e}), skipped")
    return runs


def fmt(v, nd=2):
    if v is None or not np.isfinite(v):
        return "-"
    return f"{v:.{nd}f}"


def md_table(head, rows):
    out = ["| " + " | ".join(head) + " |",
           "|" + "|".join("---" for _ in head) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out) + "\n"


# --- metrics ---------------------------------------------------------------
def metrics(r, axle):
    """Table 5 readings and the sensitivity metrics for one run and one axle
    load (kg). mm, mm per 10 Mt, mm per 1 Mt."""
    n_end = r.cyc[-1]
    mt_end = n_end * axle / 1e9
    n1 = r.cycles_of_mt(1.0, axle)
    s_end, s_1 = r.nose(n_end), r.nose(1)
    m = {}
    m["O_a"] = 1e3 * (s_end - s_1) / mt_end * 10
    m["O_b"] = 1e3 * (s_end - r.nose(n1)) / (mt_end - 1.0) * 10
    m["O_c"] = 1e3 * s_end / mt_end * 10
    m["I_a"] = 1e3 * r.nose(n1)
    m["I_b"] = 1e3 * r.inh(n1)[r.p]
    m["I_c"] = 1e3 * (r.nose(n1) - s_1)
    return m


def shape(r, n):
    """Peak x, centroid and half-width of d(x, n) in the window (m)."""
    d = np.where(r.win, r.inh(n), np.nan)
    i = int(np.nanargmax(d))
    dp = np.clip(np.nan_to_num(d), 0.0, None)
    xc = float(np.sum(r.x * dp) / np.sum(dp))
    above = np.where(d >= 0.5 * d[i])[0]
    return r.x[i], xc, r.x[above[0]], r.x[above[-1]], 1e3 * d[i]


# --- figures ---------------------------------------------------------------
def nlab(n):
    """1, 3e3, 1e4, 2e6"""
    if n < 10:
        return f"{n:g}"
    return f"{n:.0e}".replace("e+0", "e")


def colors(n):
    return plt.cm.viridis(np.linspace(0.0, 0.9, n))


def fig10(base, img):
    fig, axes = plt.subplots(2, len(PRESETS), figsize=(6 * len(PRESETS), 7), squeeze=False)
    for col, pre in enumerate(PRESETS):
        r = base.get(pre)
        if r is None:
            continue
        ax1, ax2 = axes[0, col], axes[1, col]
        for c, n in zip(colors(len(FIG_N)), FIG_N):
            i = r.row_of(n)
            if i is None:
                continue
            lab = f"n = {nlab(n)}"
            ax1.plot(r.x, 1e3 * r.ge[i], color=c, lw=1.2, label=lab)
            ax2.plot(r.x, 1e3 * r.wt[i], color=c, lw=1.2, label=lab)
        ax1.set_xlim(-1.5, 1.5)
        ax2.set_xlim(-3, 6)
        ax1.invert_yaxis()
        ax2.invert_yaxis()
        ax1.set_ylabel("geometry error z_E, downward (mm)")
        ax2.set_ylabel("wheel trajectory z_U, downward (mm)")
        ax2.set_xlabel("position from the nose x - x_nose, travel -> (m)")
        ax1.set_title(f"{pre}: geometry error (Fig. 10)")
        ax2.set_title(f"{pre}: wheel trajectory")
        for a in (ax1, ax2):
            a.axvline(0, color="0.3", ls="--", lw=0.8)
            a.grid(alpha=0.3)
        ax1.legend(fontsize=7)
    xdplot.save(fig, os.path.join(img, "reproduction_fig10%s.png" % SUFFIX))


def fig11(base, img):
    fig, axes = plt.subplots(2, len(PRESETS), figsize=(6 * len(PRESETS), 7), squeeze=False, sharex=True)
    for col, pre in enumerate(PRESETS):
        r = base.get(pre)
        if r is None:
            continue
        ax1, ax2 = axes[0, col], axes[1, col]
        ax1.plot(r.x, 0 * r.x, color="0.6", lw=1, label="n = 0")
        ax2.plot(r.x, np.full_like(r.x, r.kB0 / 3 * 1e-9), color="0.6",
                 lw=1, label="n = 0")
        for c, n in zip(colors(len(FIG_N)), FIG_N):
            i = r.row_of(n)
            if i is None:
                continue
            lab = f"n = {nlab(n)} ({n * 22.5e3 / 1e9:.3g} Mt at 22.5 t)"
            ax1.plot(r.x, 1e3 * r.s[i], color=c, lw=1.2, label=lab)
            ax2.plot(r.x, 1e-9 * r.k[i], color=c, lw=1.2, label=lab)
        xw = r.x[r.win]
        for a in (ax1, ax2):
            a.axvline(0, color="0.3", ls="--", lw=0.8)
            a.axvspan(r.x[0], xw[0], color="0.9")
            a.axvspan(xw[-1], r.x[-1], color="0.9")
            a.grid(alpha=0.3)
        ax1.invert_yaxis()
        ax1.set_ylabel("settlement s, downward (mm)")
        ax2.set_ylabel("bed stiffness k_T (kN/mm^2)")
        ax2.set_xlabel("x - x_nose, travel ->; grey: outside the window (m)")
        ax1.set_title(f"{pre}: settlement (Fig. 11)")
        ax2.set_title(f"{pre}: stiffness")
        ax1.legend(fontsize=7)
        ax1.set_xlim(-10, 16)
    xdplot.save(fig, os.path.join(img, "reproduction_fig11%s.png" % SUFFIX))


def fig_parts(base, img):
    fig, axes = plt.subplots(2, len(PRESETS), figsize=(6 * len(PRESETS), 7), squeeze=False, sharex=True)
    for col, pre in enumerate(PRESETS):
        r = base.get(pre)
        if r is None:
            continue
        ax1, ax2 = axes[0, col], axes[1, col]
        for c, n in zip(colors(len(FIG_N)), FIG_N):
            if r.row_of(n) is None:
                continue
            d = np.where(r.win, r.inh(n), np.nan)
            ax1.plot(r.x, 1e3 * d, color=c, lw=1.2,
                     label=f"n = {nlab(n)}")
        n_end = r.cyc[-1]
        sec = np.where(r.win, r.s_at(n_end) - r.s_at(N_INIT), np.nan)
        ax2.plot(r.x, 1e3 * sec, color="C3", lw=1.3,
                 label=f"s({n_end:.0e}) - s(1e4)".replace("e+0", "e"))
        for a in (ax1, ax2):
            a.axvline(0, color="0.3", ls="--", lw=0.8)
            a.axvspan(-5, 0, color="C1", alpha=0.08)
            a.axvspan(0, 10, color="C2", alpha=0.08)
            a.grid(alpha=0.3)
        ax1.invert_yaxis()
        ax2.invert_yaxis()
        ax1.set_ylabel("s - s_far, downward (mm)")
        ax2.set_ylabel("secondary settlement, downward (mm)")
        ax2.set_xlabel("x - x_nose, travel ->; shaded: 5 m before to "
                       "10 m after the nose (m)")
        ax1.set_title(f"{pre}: inhomogeneous settlement")
        ax2.set_title(f"{pre}: secondary settlement")
        ax1.legend(fontsize=7)
        ax2.legend(fontsize=7)
        ax1.set_xlim(-10, 16)
    xdplot.save(fig, os.path.join(img, "reproduction_parts%s.png" % SUFFIX))


def fig_nose(base, img):
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.2))
    for pre, c in zip(PRESETS, ("C0", "C3", "C2")):
        r = base.get(pre)
        if r is None:
            continue
        sn = 1e3 * r.s[:, r.p]
        sf = 1e3 * np.array([np.mean(row[r.far]) for row in r.s])
        mt = r.cyc * 22.5e3 / 1e9
        ax1.plot(mt, sn, "-", color=c, label=f"{pre}: nose")
        ax1.plot(mt, sf, ":", color=c, label=f"{pre}: far (x in [-8,-6] m)")
        ax2.semilogx(r.cyc, sn, "o-", ms=2.5, color=c, label=f"{pre}: nose")
        ax2.semilogx(r.cyc, sn - sf, "s--", ms=2.5, color=c,
                     label=f"{pre}: nose - far")
    ax1.set_xlabel("tonnage at 22.5 t axles (Mt)")
    sec = ax1.secondary_xaxis("top", functions=(lambda m: m * 15 / 22.5,
                                                lambda m: m * 22.5 / 15))
    sec.set_xlabel("tonnage at 15 t axles (Mt)")
    ax2.set_xlabel("load cycles n, axle passes")
    for a in (ax1, ax2):
        a.set_ylabel("settlement (mm)")
        a.grid(alpha=0.3, which="both")
        a.legend(fontsize=7)
    ax2.axvline(1e4, color="0.5", lw=0.8, ls="--")
    xdplot.save(fig, os.path.join(img, "reproduction_nose%s.png" % SUFFIX))


def fig_sens(runs, img):
    fig, axes = plt.subplots(2, len(PRESETS), figsize=(6 * len(PRESETS), 8), squeeze=False)
    for col, pre in enumerate(PRESETS):
        ax, bx = axes[0, col], axes[1, col]
        rs = [r for r in runs.values() if r.preset == pre]
        order = lambda r: SENS_ORDER.index(r.variant) \
            if r.variant in SENS_ORDER else 99  # noqa: E731
        for r in sorted(rs, key=order):
            ls = "-" if r.variant == "base" else "--"
            lw = 2.0 if r.variant == "base" else 1.0
            kw = dict(color="k", ls=":", lw=1.0) if "tol" in r.variant \
                else dict(ls=ls, lw=lw)
            lab = SENS_LABEL.get(r.variant, r.variant) + \
                ("" if r.complete else f" (rc {r.rc})")
            ax.semilogx(r.cyc, 1e3 * r.s[:, r.p], label=lab, **kw)
            bx.plot(r.x, 1e3 * np.where(r.win, r.s[-1], np.nan), label=lab,
                    **kw)
        ax.set_title(f"{pre}: settlement at the nose")
        ax.set_xlabel("load cycles n")
        ax.set_ylabel("s_nose (mm)")
        bx.set_title(f"{pre}: settlement at the last cycle")
        bx.set_xlabel("position from the nose x - x_nose, travel -> (m)")
        bx.set_ylabel("s, downward (mm)")
        bx.set_xlim(-6, 10)
        bx.invert_yaxis()
        bx.axvline(0, color="0.3", ls="--", lw=0.8)
        for a in (ax, bx):
            a.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    xdplot.save(fig, os.path.join(img, "reproduction_sensitivity%s.png" % SUFFIX))


# --- tables ----------------------------------------------------------------
def table_statements(base):
    rows = []
    for pre in PRESETS:
        r = base.get(pre)
        if r is None:
            continue
        ne = r.cyc[-1]
        n015 = r.cycles_of_mt(0.15, 22.5e3)
        d1, d4, de = (r.inh(n)[r.p] for n in (1, N_INIT, ne))
        d015 = r.inh(n015)[r.p]
        s1, s4, se = (r.nose(n) for n in (1, N_INIT, ne))
        dmax = lambda n: np.nanmax(np.where(r.win, r.inh(n), np.nan))  # noqa
        rows.append((pre, "(a)", "d_nose(1e4) / d_nose(2e6)",
                     fmt(d4 / de), f"{1e3 * d4:.2f} / {1e3 * de:.2f} mm"))
        rows.append((pre, "(a)", "d_nose(6667) / d_nose(2e6) (0.15 Mt at "
                     "22.5 t)", fmt(d015 / de), ""))
        n272 = r.cycles_of_mt(27.2, 22.5e3)
        rows.append((pre, "(a)", "d_nose(1e4) / d_nose(27.2 Mt) (the "
                     "measured lifecycle; 22.5 t: n = 1.21e6)",
                     fmt(d4 / r.inh(n272)[r.p]), ""))
        rows.append((pre, "(a)", "max_x d(1e4) / max_x d(2e6)",
                     fmt(dmax(N_INIT) / dmax(ne)),
                     f"{1e3 * dmax(N_INIT):.2f} / {1e3 * dmax(ne):.2f} mm"))
        rows.append((pre, "(a)", "s_nose(1e4) / s_nose(2e6)", fmt(s4 / se),
                     f"{1e3 * s4:.2f} / {1e3 * se:.2f} mm"))
        rows.append((pre, "(a)", "d_nose(1) / d_nose(2e6) (after one pass)",
                     fmt(d1 / de), f"{1e3 * d1:.2f} mm at n = 1"))
        rows.append((pre, "(a)", "(s_nose(1e4) - s_nose(1)) / (s_nose(2e6) "
                     "- s_nose(1))", fmt((s4 - s1) / (se - s1)),
                     f"{1e3 * (s4 - s1):.2f} / {1e3 * (se - s1):.2f} mm"))
        xp, xc, xl, xr, dp = shape(r, N_INIT)
        rows.append((pre, "(b)", "d(x, 1e4): peak x; centroid; half-max "
                     "extent (m)", f"{xp:+.2f}; {xc:+.2f}; [{xl:+.2f}, "
                     f"{xr:+.2f}]", f"peak {dp:.2f} mm"))
        dd = np.clip(np.where(r.win, r.inh(N_INIT), 0.0), 0, None)
        frac = np.sum(dd[np.abs(r.x) <= 1.0]) / np.sum(dd)
        rows.append((pre, "(b)", "share of the area of d(x, 1e4) within "
                     "+-1 m of the nose", fmt(frac), ""))
        sec = np.where(r.win, r.s_at(ne) - r.s_at(N_INIT), np.nan)
        secf = float(np.mean(sec[r.far]))
        ex = sec - secf
        i = int(np.nanargmax(ex))
        rows.append((pre, "(c)", "sec(x) = s(2e6) - s(1e4): far value; peak "
                     "x; peak", f"{1e3 * secf:.2f} mm; {r.x[i]:+.2f} m; "
                     f"{1e3 * sec[i]:.2f} mm", ""))
        band = lambda a, b: 1e3 * float(np.nanmean(  # noqa: E731
            ex[(r.x >= a) & (r.x <= b)]))
        rows.append((pre, "(c)", "mean of sec - far over [-5,0], [0,+5], "
                     "[+5,+10], [+10,+15] m (mm)",
                     f"{band(-5, 0):.2f}, {band(0, 5):.2f}, "
                     f"{band(5, 10):.2f}, {band(10, 15):.2f}", ""))
        above = np.where(ex >= 0.1 * ex[i])[0]
        rows.append((pre, "(c)", "extent where sec - far >= 10 % of its peak"
                     " (m)", f"[{r.x[above[0]]:+.2f}, {r.x[above[-1]]:+.2f}]",
                     ""))
    return md_table(["preset", "statement", "quantity", "value", "numbers"],
                    rows)


def table_shift(base):
    rows = []
    for pre in PRESETS:
        r = base.get(pre)
        if r is None:
            continue
        for n in FIG_N:
            i = r.row_of(n)
            if i is None:
                continue
            xp, xc, xl, xr, dp = shape(r, n)
            ge = r.ge[i]
            ig = int(np.nanargmax(ge))
            wt = np.where(np.isfinite(r.wt[i]), r.wt[i], -np.inf)
            iw = int(np.argmax(np.where(np.abs(r.x) < 3, wt, -np.inf)))
            rows.append((pre, nlab(n),
                         fmt(1e3 * r.s[i][r.p]), fmt(dp), f"{xp:+.2f}",
                         f"{xc:+.2f}", f"[{xl:+.2f}, {xr:+.2f}]",
                         f"{1e3 * ge[ig]:.2f} at {r.x[ig]:+.2f}",
                         f"{1e3 * wt[iw]:.2f} at {r.x[iw]:+.2f}",
                         fmt(1e-9 * np.min(r.k[i][r.win]), 4),
                         fmt(1e-3 * r.fmax[i], 0)))
    return md_table(["preset", "n", "s_nose (mm)", "max d (mm)",
                     "x of max d (m)", "centroid of d (m)",
                     "half-max extent of d (m)", "max z_E (mm) at x (m)",
                     "max z_U near nose (mm) at x (m)",
                     "min k_T (kN/mm^2)", "max F_C (kN)"], rows)


def table5(base):
    rows = []
    for pre in PRESETS:
        r = base.get(pre)
        if r is None:
            continue
        for al, a in AXLES.items():
            m = metrics(r, a)
            rows.append((pre, al, fmt(m["O_a"]), fmt(m["O_b"]), fmt(m["O_c"]),
                         fmt(m["I_a"]), fmt(m["I_b"]), fmt(m["I_c"])))
    rows.append(("paper: theory / measurement", "?", "4.5 / 4.6", "", "",
                 "5.5 / 7.8", "", ""))
    rows.append(("Xin et al. (theory); Plasek & Hruzikova (measured)", "",
                 "3.39 (P&H)", "", "", "4.8 (Xin)", "", ""))
    return md_table(["run", "axle load", "O_a overall (mm/10 Mt)", "O_b",
                     "O_c", "I_a initial (mm/1 Mt)", "I_b", "I_c"], rows)


SENS_ORDER = ["v80", "base", "v120", "v160", "dx40", "dx20", "ell3", "ell5",
              "tol1e-3", "v160-tol1e-3", "dx40-tol1e-3"]
SENS_LABEL = {"v80": "80 km/h", "base": "100 km/h, 10 mm, 4 m (base)",
              "v120": "120 km/h", "v160": "160 km/h", "dx40": "dx 40 mm",
              "dx20": "dx 20 mm", "ell3": "curvature_length 3 m",
              "ell5": "curvature_length 5 m",
              "tol1e-3": "base, jump tolerance 1e-3",
              "v160-tol1e-3": "160 km/h, jump tolerance 1e-3",
              "dx40-tol1e-3": "dx 40 mm, jump tolerance 1e-3"}


def table_sens(runs):
    rows = []
    for pre in PRESETS:
        for v in SENS_ORDER:
            r = runs.get(f"{pre}_{v}")
            if r is None:
                continue
            m = metrics(r, 22.5e3)
            m15 = metrics(r, 15e3)
            ne = r.cyc[-1]
            sw = np.where(r.win, r.s[-1], np.nan)
            i = int(np.nanargmax(sw))
            vd = r.voided()
            status = "ok" if r.complete else f"rc {r.rc}, stopped at " \
                f"{ne:.3g}"
            if vd is not None:
                nv = sum(np.any(k[r.win] <= 0.0) for k in r.k)
                lv = np.sum(r.k[-1][r.win] <= 0.0) * r.dx * 1e-3
                status += (f"; void (k_T = 0) from n = {nlab(vd)}, in {nv} "
                           f"of {len(r.cyc)} snapshots, {lv:.2f} m at the "
                           "end")
            rows.append((pre, SENS_LABEL[v], fmt(1e3 * r.nose(ne)),
                         f"{1e3 * sw[i]:.2f} at {r.x[i]:+.2f}",
                         fmt(r.inh(N_INIT)[r.p] / r.inh(ne)[r.p]),
                         fmt(m["O_a"]), fmt(m15["O_a"]), fmt(m["O_c"]),
                         fmt(m["I_a"]), fmt(m["I_b"]), fmt(m15["I_b"]),
                         fmt(1e-3 * r.fmax[0], 0), fmt(1e-3 * r.fmax[-1], 0),
                         status))
    return md_table(["preset", "variant", "s_nose(end) (mm)",
                     "max s (mm) at x (m)", "d_nose(1e4)/d_nose(end)",
                     "O_a 22.5 t", "O_a 15 t", "O_c 22.5 t",
                     "I_a 22.5 t", "I_b 22.5 t", "I_b 15 t",
                     "F_C max n=1 (kN)", "F_C max end (kN)", "status"], rows)


def table_runs(runs):
    rows = []
    for r in sorted(runs.values(), key=lambda r: (r.preset,
                                                   SENS_ORDER.index(r.variant)
                                                   if r.variant in SENS_ORDER
                                                   else 99)):
        rows.append((r.name, f"{r.speed:.0f}", f"{r.dx:.0f}", f"{r.ell:g}",
                     f"{r.tol:g}", f"{r.cyc[-1]:.3g}", f"{r.passes[-1]:.0f}",
                     f"{r.rejected[-1]:.0f}", f"{r.wall:.0f}", r.rc,
                     r.row.get("binary_sha1", "") or "-"))
    return md_table(["run", "speed (km/h)", "dx (mm)", "curvature_length (m)",
                     "jump tolerance", "cycles reached", "passes",
                     "rejected jumps", "wall time (s)", "exit code",
                     "program sha1"], rows)


def write_csv(runs, path):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["name", "axle_kg", "O_a", "O_b", "O_c", "I_a", "I_b",
                    "I_c", "s_nose_end_mm", "fmax_first_kN", "fmax_end_kN",
                    "passes", "rejected", "wall_s", "rc"])
        for r in runs.values():
            for a in AXLES.values():
                m = metrics(r, a)
                w.writerow([r.name, a] + [f"{m[k]:.4f}" for k in
                                          ("O_a", "O_b", "O_c", "I_a", "I_b",
                                           "I_c")] +
                           [f"{1e3 * r.nose(r.cyc[-1]):.4f}",
                            f"{1e-3 * r.fmax[0]:.2f}",
                            f"{1e-3 * r.fmax[-1]:.2f}",
                            int(r.passes[-1]), int(r.rejected[-1]),
                            r.wall, r.rc])
    print(path)


def main():
    global PRESETS, SUFFIX
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("dir", nargs="?",
                    default=os.path.join(here, "build", "reproduction"))
    ap.add_argument("--imgdir", default=os.path.join(here, "docs", "img"))
    ap.add_argument("--mdout", default=None)
    ap.add_argument("--presets", default=",".join(PRESETS),
                    help="the presets drawn and tabled, one column each "
                    "(default %(default)s); another list names the images "
                    "reproduction_*_<presets>.png")
    a = ap.parse_args()
    presets = a.presets.split(",")
    if presets != PRESETS:
        SUFFIX = "_" + "_".join(presets)
    PRESETS = presets
    md = a.mdout or os.path.join(a.dir, "tables")
    os.makedirs(md, exist_ok=True)
    os.makedirs(a.imgdir, exist_ok=True)
    runs = load_runs(a.dir)
    shas = {r.row.get("binary_sha1") for r in runs.values()} - {None, ""}
    tols = {r.tol for r in runs.values() if not r.row.get("extra")}
    if len(shas) > 1 or len(tols) > 1:
        print(f"warning: the runs come from different programs (sha1 {shas}, "
              f"default jump tolerance {tols}): rerun run.sh")
    base = {p: runs[f"{p}_base"] for p in PRESETS if f"{p}_base" in runs}
    if not base:
        sys.exit("no base run finished yet")
    fig10(base, a.imgdir)
    fig11(base, a.imgdir)
    fig_parts(base, a.imgdir)
    fig_nose(base, a.imgdir)
    fig_sens(runs, a.imgdir)
    for name, text in (("statements.md", table_statements(base)),
                       ("shift.md", table_shift(base)),
                       ("table5.md", table5(base)),
                       ("sensitivity.md", table_sens(runs)),
                       ("runs.md", table_runs(runs))):
        p = os.path.join(md, name)
        with open(p, "w") as fh:
            fh.write(text)
        print(p)
    write_csv(runs, os.path.join(md, "metrics.csv"))


if __name__ == "__main__":
    main()
