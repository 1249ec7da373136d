#!/usr/bin/python3
"""Validation study: the settlement laws on the paper-consistent lifecycle
(issue #11 item 4; docs/settlement.md, "Settlement laws").

Runs `crossdyn run --set longterm.cycles=2e6 --set settlement.law=LAW` for
every law at its default keys (the paper's case, 45 Mt at 22.5 t), reads
the settlement at the crossing nose against tonnage and the paper's
Table 5 readings (docs/reproduction.md defines O_a-O_c, I_a-I_c), the
share of the lifecycle settlement reached within the first 1e4 axles (the
paper's measured "2/3"), and writes a report with a figure.

Checks (exit 1 on a miss), against the closed forms written here again
from the published equations (not read from crossdyn):
  * every run completes with finite settlement;
  * paper, paper-gradual: at every node and snapshot s = law(H, N) with H
    the recorded load history (relative 1e-12);
  * the closed-form laws on plain track (the node 7 m before the nose):
    s lies between the closed forms at the smallest and the largest
    support load recorded there over the snapshots (the equivalent-cycle
    advance is monotone in the load), with 1 % slack for the passes
    between snapshots.

Usage: settlement_laws.py CROSSDYN SOURCE_DIR OUTPUT_DIR. About 4 minutes
on 2 cores (six lifecycles).
"""
import math
import os
import subprocess
import sys
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "..", "tests", "faults"))
import common  # noqa: E402  (the paper case: these studies are of it)


CROSSDYN, SRC, OUT = (os.path.abspath(a) for a in sys.argv[1:4])
LAWS = ["paper", "paper-gradual", "sato", "shenton", "li-selig", "varandas"]
TABLE5 = {"O": (4.5, 4.6), "I": (5.5, 7.8)}  # theory, measured
# Shenton's fifth power of the load runs away in the coupled loop at its
# defaults (a trough's flank takes up to 85 kN/m, (a q/Q_ref)^5 ~ 100):
# the controller cannot jump and the run would take 2e6 passes. It runs
# 400 cycles; its lifecycle readings are n/a.
CYCLES = {"shenton": 400}
os.makedirs(OUT, exist_ok=True)

CALIBRATE = {
    "paper": "c_P1 (plastic, immediate) and c_P2 (viscoplastic time "
             "constant); Table 4 gives both. Cannot produce a settlement "
             "that grows over the first 1e4 axles: s_T1 is complete after "
             "one pass.",
    "paper-gradual": "c_P1, c_P2 and N_1 (default 4744: 2/3 of the "
                     "closed-form lifecycle within 1e4 cycles at a fixed "
                     "load). N_1 from the measured time course of the "
                     "first 1e4 axles (Fig. 12).",
    "sato": "gamma (initial compaction), alpha (its rate) and beta (the "
            "linear rate) at the reference load q_ref, and the load "
            "dependence (crossdyn scales linearly with q/q_ref; Sato "
            "gives the form at one load). Three parameters from a "
            "settlement-tonnage record of the crossing: gamma, alpha from "
            "the first 1e4-1e5 axles, beta from the overall intensity.",
    "shenton": "K1, K2 at the reference sleeper load Q_ref (the defaults "
               "are not published values; they give about 20 mm at 2e6 "
               "cycles at Q_ref). The fifth power of the load makes the "
               "nose's higher load dominate: K1 must be fitted to the "
               "crossing, not to plain track.",
    "li-selig": "a, b, m of the subgrade soil class (Li & Selig's Table: "
                "CL by default), its static strength sigma_s (assumed "
                "100 kPa) and the layer's depth and thickness. It models "
                "the subgrade only: the ballast's own settlement, which the "
                "paper's measurements contain, is missing.",
    "varandas": "gamma of the reference test (F_0 = 50 kN, N_0 = 1e6) for "
                "this ballast; alpha and beta are the published fit. "
                "gamma scales the whole curve: one reading (e.g. the "
                "settlement at 10 Mt) calibrates it.",
}


def run(law):
    path = os.path.join(OUT, "%s.h5" % law)
    cycles = CYCLES.get(law, 2e6)
    args = [CROSSDYN, "run", "--quiet", "--set", "longterm.cycles=%g" % cycles,
            "--set", "settlement.law=" + law, "--set",
            "longterm.snapshot_cycles=3e3,1e4,1e5,1e6", "-o", path]
    t0 = time.time()
    p = subprocess.run(args[:1] + common.with_paper(args[1:]),
                       capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("%s: exit %d: %s" % (" ".join(args), p.returncode, p.stderr))
    return path, time.time() - t0


def par(f, key):
    return float(f["/input/parameters/settlement/" + key][()])


# --- closed forms, from the published equations ---------------------------
def harmonic(beta, N):
    n = np.arange(1, int(N) + 1, dtype=float)
    return float(np.sum(n ** -beta))


def closed_form(f, law, q, N):
    """s(N) at a fixed support load q (N/m)."""
    if q <= 0:
        return 0.0
    a = par(f, "sleeper_spacing")
    if law == "sato":
        return q / par(f, "sato_reference_load") * (
            par(f, "sato_gamma") * (1 - math.exp(-par(f, "sato_alpha") * N))
            + par(f, "sato_beta") * N)
    if law == "shenton":
        return (a * q / par(f, "shenton_reference_load")) ** 5 * (
            par(f, "shenton_k1") * N ** 0.2 + par(f, "shenton_k2") * N)
    if law == "li-selig":
        z = par(f, "li_selig_depth")
        sd = a * q / ((par(f, "sleeper_width") + z)
                      * (par(f, "sleeper_length") + z))
        return (par(f, "li_selig_thickness") * par(f, "li_selig_a")
                * (sd / par(f, "li_selig_strength")) ** par(f, "li_selig_m")
                * N ** par(f, "li_selig_b") / 100.0)
    if law == "varandas":
        al, be = par(f, "varandas_alpha"), par(f, "varandas_beta")
        # whole cycles: the snapshots are at whole cycles
        return (par(f, "varandas_gamma")
                * (a * q / par(f, "varandas_reference_load")) ** (al + 1)
                * harmonic(be, N) / harmonic(be, par(f, "varandas_reference_cycles")))
    raise ValueError(law)


def history_law(f, law, H, N):
    """eq. (41)-(47) (paper) or the gradual variant, H an array"""
    c1, c2 = par(f, "plastic_constant"), par(f, "viscoplastic_constant")
    f2 = -math.expm1(c2 * N) / 3.0
    f1 = 1.0 if law == "paper" else -math.expm1(-N / par(f, "plastic_cycles"))
    return c1 * H * f1 + c1 * H * f2


# --- readings ---------------------------------------------------------------
class Run:
    def __init__(self, law, path, wall):
        self.law, self.path, self.wall = law, path, wall
        with h5py.File(path, "r") as f:
            self.x = f["mesh/x"][:]
            self.nose = float(f["/input/parameters/geometry/nose_position"][()])
            self.axle = par(f, "axle_load")
            self.cyc = f["longterm/cycle"][:]
            self.s = f["longterm/settlement"][:]
            self.H = f["longterm/load_history_max"][:]
            self.q = f["longterm/support_load_max"][:]
            self.passes = int(f["longterm/passes"][-1])
            self.attr = f["longterm"].attrs.get("settlement_law", b"")
        self.p = int(np.argmin(np.abs(self.x - self.nose)))
        far = (self.x - self.nose >= -8) & (self.x - self.nose <= -6)
        self.far = far
        self.pf = int(np.argmin(np.abs(self.x - self.nose + 7.0)))

    def at(self, series, n):
        """linear in log n between snapshots; n = 0 is 0"""
        return float(np.interp(math.log(n), np.log(self.cyc), series))

    def nose_s(self, n):
        return self.at(self.s[:, self.p], n)

    def inh(self, n):
        d = self.s[:, self.p] - self.s[:, self.far].mean(axis=1)
        return self.at(d, n)

    def n_of_mt(self, mt):
        return mt * 1e9 / self.axle

    def metrics(self):
        n_end = self.cyc[-1]
        mt_end = n_end * self.axle / 1e9
        n1 = self.n_of_mt(1.0)
        s_end, s_1 = self.nose_s(n_end), self.nose_s(1)
        return {
            "nose_2e6": 1e3 * s_end,
            "O_a": 1e3 * (s_end - s_1) / mt_end * 10,
            "O_b": 1e3 * (s_end - self.nose_s(n1)) / (mt_end - 1.0) * 10,
            "O_c": 1e3 * s_end / mt_end * 10,
            "I_a": 1e3 * self.nose_s(n1),
            "I_b": 1e3 * self.inh(n1),
            "I_c": 1e3 * (self.nose_s(n1) - s_1),
            "share_1e4": self.nose_s(1e4) / s_end,
            "share_1": s_1 / s_end,
        }


def check(r, fails):
    if not np.all(np.isfinite(r.s)):
        fails.append("%s: non-finite settlement" % r.law)
        return "non-finite"
    with h5py.File(r.path, "r") as f:
        if r.law in ("paper", "paper-gradual"):
            worst = 0.0
            for k, N in enumerate(r.cyc):
                want = history_law(f, r.law, r.H[k], N)
                ok = want > 0
                rel = np.abs(r.s[k][ok] - want[ok]) / want[ok]
                worst = max(worst, float(rel.max()))
            if worst > 1e-12:
                fails.append("%s: s differs from the law of H by %.3g"
                             % (r.law, worst))
            return "s = law(H, N) at every node and snapshot: largest " \
                   "relative difference %.2e (bound 1e-12)" % worst
        qf = r.q[:, r.pf]
        lo, hi, worst = qf.min(), qf.max(), 0.0
        for k, N in enumerate(r.cyc):
            a, b = closed_form(f, r.law, lo, N), closed_form(f, r.law, hi, N)
            s = r.s[k, r.pf]
            out = max(0.0, a * 0.99 - s, s - b * 1.01)
            worst = max(worst, out / b)
        if worst > 0:
            fails.append("%s: plain-track settlement outside the closed-form "
                         "bracket by %.3g" % (r.law, worst))
        sN = r.s[-1, r.pf]
        return ("plain track (x_nose - 7 m): s(2e6) = %.3f mm within "
                "[%.3f, %.3f] mm, the closed forms at the recorded load "
                "range %.1f-%.1f kN/m" %
                (1e3 * sN, 1e3 * closed_form(f, r.law, lo, r.cyc[-1]),
                 1e3 * closed_form(f, r.law, hi, r.cyc[-1]), lo / 1e3,
                 hi / 1e3))


def main():
    runs, fails, notes = [], [], {}
    for law in LAWS:
        path, wall = run(law)
        r = Run(law, path, wall)
        notes[law] = check(r, fails)
        runs.append(r)
        print("%-14s %4d passes %6.1f s  nose %.2f mm" %
              (law, r.passes, wall, 1e3 * r.s[-1, r.p]), flush=True)
    png = os.path.join(OUT, "settlement_laws.png")
    subprocess.run(["/usr/bin/python3",
                    os.path.join(SRC, "postprocess", "plot_settlement_laws.py"),
                    png] + ["%s=%s" % (r.law, r.path) for r in runs],
                   check=True, capture_output=True)
    write_report(runs, notes, fails)
    if fails:
        print("\n".join(fails))
        sys.exit(1)


def write_report(runs, notes, fails):
    L = ["# Settlement laws on the paper-consistent lifecycle",
         "",
         "Generated by `validation/settlement_laws.py` (issue #11 item 4):",
         "`crossdyn run --set longterm.cycles=2e6 --set settlement.law=LAW`",
         "for every law at its default keys (docs/settlement.md gives each",
         "law's equation, parameters and sources), 45 Mt at 22.5 t per axle,",
         "newmark-paper, dx = 10 mm, the default cycle-jump controller.",
         "Readings as in docs/reproduction.md: O_a-O_c overall intensity",
         "(mm per 10 Mt), I_a-I_c initial intensity (mm per 1 Mt), at the",
         "node nearest the nose; share = s_nose(n)/s_nose(2e6).",
         "",
         "![nose settlement against Mt](settlement_laws.png)",
         "",
         "| law | passes | wall (s) | s_nose(2e6) mm | O_a | O_b | O_c | "
         "I_a | I_b | I_c | share at n = 1 | share at 1e4 |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        m = r.metrics()
        if r.cyc[-1] < 2e6:
            L.append("| %s | %d | %.0f | %.2f at %d cycles | n/a | n/a | n/a | "
                     "n/a | n/a | n/a | %.3f | n/a |" %
                     (r.law, r.passes, r.wall, 1e3 * r.s[-1, r.p],
                      int(r.cyc[-1]), r.nose_s(1) / r.s[-1, r.p]))
            continue
        L.append("| %s | %d | %.0f | %.2f | %.2f | %.2f | %.2f | %.2f | "
                 "%.2f | %.2f | %.3f | %.3f |" %
                 (r.law, r.passes, r.wall, m["nose_2e6"], m["O_a"], m["O_b"],
                  m["O_c"], m["I_a"], m["I_b"], m["I_c"], m["share_1"],
                  m["share_1e4"]))
    L += ["| **Table 5** (theory / measured) | | | | 4.5 / 4.6 | | | "
          "5.5 / 7.8 | | | | 2/3 (measured) |",
          "",
          "## Checks against the closed forms",
          ""]
    for r in runs:
        L.append("- %s: %s" % (r.law, notes[r.law]))
    L += ["", "Result: %s." % ("all checks passed" if not fails
                                 else "FAILED: " + "; ".join(fails)),
          "", "## What each law needs to be calibrated", ""]
    for r in runs:
        L.append("- **%s**: %s" % (r.law, CALIBRATE[r.law]))
    L.append("")
    with open(os.path.join(OUT, "report.md"), "w") as fh:
        fh.write("\n".join(L))
    print(os.path.join(OUT, "report.md"))


if __name__ == "__main__":
    main()
