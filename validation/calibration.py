#!/usr/bin/python3
"""Validation study of crossdyn calibrate and crossdyn predict (issue #13,
docs/calibration.md; ctest validation_calibration, label slow).

usage: /usr/bin/python3 validation/calibration.py CROSSDYN OUTDIR
       [--parts A,A1,W,B,C,D,N] [--seeds-d 1-5] [--noise-seeds 1-200]
       [--jobs N]

A synthetic crossing: the 45 m beam of docs/calibration.md (nose at 25 m,
wheel run 5-40 m, dx 40 mm, newmark-paper, settlement in the geometry,
the fixed jump schedule longterm.cycle_jump = geometric, as calibrate's
runs use by default), the truth plastic_constant 0.12 mm^2/N and
viscoplastic_constant -5e-6 (not the defaults 0.16 and -3e-6). Measured
campaigns: `crossdyn sensor` / `trajectory` / `campaign` of the truth's
lifecycle at the campaign cycles (reference zone -11 to -8 m from the
nose). Every fit starts from the defaults and puts the model through the
same chain (calibrate.model=sensor).

  A  recovery without noise: both keys within 1 % of the truth;
  B  sensor noise 0.5 m/s^2, five seeds, campaigns every 5e4 cycles to
     5e5 (the measured chain only): the truth within two standard errors
     (s^2 from the residual) in at least four of five fits; and the noise
     level of one campaign's nose value, noisy minus noise-free;
  W  the paper's campaign design over the whole life (issue #23 item 6):
     the baseline after the first axle and 0.15, 1, 5, 15 and 27.2 Mt (22.5
     t axles), both keys from the defaults: without noise within 3 % of the
     truth; with sensor noise 0.5 m/s^2 (seed 1) the truth within two
     standard errors;
  A1 one key where the lifecycle is well determined (campaigns up to 1e5
     cycles, viscoplastic_constant fixed at the truth): plastic_constant
     within 1 % of the truth from 0.16 mm^2/N;
  C  identifiability: campaigns early in the life (c_P2 N <= 0.25), where
     the growth is c_P1 |c_P2| N / 3 to first order: the pair is reported
     as not separable (|correlation| > 0.98, the words "cannot be told
     apart");
  D  prediction: fits to the first 3, 4 and 5 of campaigns (PRED) with
     sensor noise PRED_NOISE on each of D's seeds (--seeds-d, default 1;
     the study is 1-5) and calibrate.sigma = that noise's level in one
     campaign's nose value, measured on 40 other seeds (3 campaigns leave
     no degree of freedom for s^2); that noise has mean 0 at every
     campaign (the chain is linear in it); then `predict` with 20 samples
     at a nose-settlement limit that the truth reaches after the last
     campaign: the truth's tonnage at the limit inside the band (a
     prediction interval of probability 19/21) in at least 4 of 5 seeds at
     each number of campaigns, and the median band narrowing as campaigns
     are added. --jobs N runs the seeds side by side.
  N  the chain's noise at the nose on many seeds (--noise-seeds, 1-200;
     about 3 minutes of one core): noisy minus noise-free levelled nose value at D's
     campaigns, its mean 0 within 4 standard errors at each (every step
     of the chain is linear in the noise).

Writes OUTDIR/report.md (every figure below comes from this run) and
OUTDIR/predict_*.png; prints one line per check; exits 1 if any failed.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "..", "tests", "faults"))
import common  # noqa: E402  (the paper case: these studies are of it)


GEOM = ["--set", "track.length=45m", "--set", "vehicle.x_end=40m",
        "--set", "geometry.nose_position=25m", "--set", "track.dx=40mm",
        "--set", "settlement.settlement_in_geometry=rail",
        "--set", "longterm.cycle_jump=geometric"]
REF = ["--set", "campaign.reference_start=-11m",
       "--set", "campaign.reference_end=-8m"]
TRUTH = {"settlement.plastic_constant": (0.12e-6, "0.12 mm^2/N"),
         "settlement.viscoplastic_constant": (-5e-6, "-5e-6")}
KEYS = "settlement.plastic_constant,settlement.viscoplastic_constant"
CAMPAIGNS = [5000, 50000, 100000, 200000, 300000, 500000]
EARLY = [2000, 10000, 20000, 35000, 50000]
REGULAR = [5000, 25000, 50000, 75000, 100000]
# B: the campaigns of A and five more between them (10 residuals, 8 degrees
# of freedom for s^2)
NOISY = [5000, 50000, 100000, 150000, 200000, 250000, 300000, 350000,
         400000, 450000, 500000]
# D: the first 3, 4 and 5 of these, with noise (seed 1) of PRED_NOISE m/s^2:
# at B's 0.5 m/s^2 the crossing of a nose-settlement limit is not determined
# (the bands were unbounded for 3, 4 and 5 campaigns, docs/calibration.md).
# The third campaign at 4e5 cycles, |c_P2| N = 2 at the truth, where the
# growth has bent over ("What the data must hold"): with the first design
# (5e3, 1e5, 2e5) two keys from three campaigns were not separable, and
# the fit did not converge (docs/calibration.md, "When the fit does not
# converge")
PRED = [5000, 200000, 400000, 600000, 800000]
PRED_NOISE = 0.05
FILL = 9.969209968386869e36
FAILED = []
REPORT = []
CHECKS = []


def check(name, ok, detail=""):
    line = "%s  %s%s" % ("ok  " if ok else "FAIL", name,
                         "" if ok or not detail else ": " + str(detail))
    print(line)
    sys.stdout.flush()
    CHECKS.append("- " + line)
    if not ok:
        FAILED.append(name)


def unfill(v, missing=np.nan):
    """An attribute's value, its _FillValue as missing."""
    return missing if abs(v) >= 0.5 * FILL else v


def must(argv, cwd, mpi=None):
    t0 = time.time()
    cmd = (mpi + argv) if mpi else argv
    p = subprocess.run(cmd[:1] + common.with_paper(cmd[1:]), cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        print("FAIL  %s: exit %d\n%s%s" % (" ".join(cmd), p.returncode,
                                           p.stdout, p.stderr))
        sys.exit(1)
    return p.stdout, time.time() - t0


def truth_sets():
    s = []
    for k, (_, text) in TRUTH.items():
        s += ["--set", "%s=%s" % (k, text)]
    return s


def measured(cx, work, cycles, noise=0.0, seed=1):
    """The truth's lifecycle (made once per schedule) and its campaign
    through the measured chain; returns CAMP.h5."""
    os.makedirs(work, exist_ok=True)
    snaps = ",".join(str(c) for c in cycles)
    life = "life.h5"
    if not os.path.exists(os.path.join(work, life)):
        must([cx, "run"] + GEOM + truth_sets() +
             ["--set", "longterm.cycles=%d" % cycles[-1],
              "--set", "longterm.snapshots=1",
              "--set", "longterm.snapshot_cycles=" + snaps,
              "-o", life, "-q"], work)
    tag = "n%g_s%d" % (noise, seed)
    trajs = []
    for c in cycles:
        rec, tr = "rec_%s_%d.h5" % (tag, c), "traj_%s_%07d.h5" % (tag, c)
        sets = ["--set", "sensor.noise=%g m/s^2" % noise,
                "--set", "sensor.seed=%d" % (seed * 1000 + cycles.index(c))]
        must([cx, "sensor", life, "--cycle", str(c), "-o", rec, "-q"] + sets,
             work)
        must([cx, "trajectory", rec, "-o", tr, "-q"], work)
        trajs.append(tr)
    camp = "camp_%s.h5" % tag
    must([cx, "campaign"] + trajs + ["-o", camp, "-q"] + REF, work)
    return camp


def nose_values(work, camp):
    """Each campaign's levelled trajectory at the nose (m)."""
    with h5py.File(os.path.join(work, camp), "r") as f:
        xr = f["/campaign/x_from_nose"][()]
        return f["/campaign/z"][()][:, int(np.argmin(np.abs(xr)))]


def fit_argv(cx, camp, name, extra=()):
    """calibrate's command line: both keys from the defaults, the model
    through the measured chain."""
    return [cx, "calibrate", "default", camp] + GEOM + [
        "--fit", KEYS, "--set", "calibrate.model=sensor", "-o", name] + \
        list(extra)


def fit(cx, work, camp, name, mpi=None, extra=()):
    out, wall = must(fit_argv(cx, camp, name, extra), work, mpi)
    r = fit_result(work, name)
    r.update({"wall": wall, "out": out})
    return r


def fit_result(work, name):
    with h5py.File(os.path.join(work, name), "r") as f:
        g = f["/fit"]
        v = g["value"][()]
        se = g["standard_error"][()]
        se = np.where(np.abs(se) >= 0.5 * FILL, np.nan, se)
        corr = g["correlation"][()]
        words = g.attrs["identifiability"]
        words = words.decode() if isinstance(words, bytes) else str(words)
        nruns = len(os.listdir(os.path.join(work, name + ".work")))
    return {"value": v, "se": se, "corr": corr, "words": words,
            "sweeps": nruns}


def part_a(cx, out):
    work = os.path.join(out, "main")
    camp = measured(cx, work, CAMPAIGNS)
    r = fit(cx, work, camp, "fit_a.h5")
    truth = [TRUTH[k][0] for k in KEYS.split(",")]
    err = [r["value"][j] / truth[j] - 1 for j in range(2)]
    REPORT.append("\n## A. Recovery without noise\n\ncampaigns at %s cycles; "
                  "fitted %s = %.6g mm^2/N (%+.3f %%), %s = %.6g (%+.3f %%); "
                  "%.0f s wall\n\n```\n%s```\n" % (
                      CAMPAIGNS, "plastic_constant", r["value"][0] * 1e6,
                      100 * err[0], "viscoplastic_constant", r["value"][1],
                      100 * err[1], r["wall"], r["out"]))
    check("A: plastic_constant %.6g mm^2/N within 1 %% of 0.12 (%+.2f %%)"
          % (r["value"][0] * 1e6, 100 * err[0]), abs(err[0]) < 0.01)
    check("A: viscoplastic_constant %.6g within 1 %% of -5e-6 (%+.2f %%)"
          % (r["value"][1], 100 * err[1]), abs(err[1]) < 0.01)
    return work, camp


# W: the paper's campaign design, spread over the whole life (issue #23
# item 6): the new track after its first axle (the baseline) and 0.15, 1,
# 5, 15 and 27.2 Mt at 22.5 t per axle
WHOLE_LIFE = [1, 6667, 44444, 222222, 666667, 1208889]


def part_w(cx, out):
    """Both keys from the defaults with campaigns over the whole life:
    without noise each within 3 % of the truth (issue #23 item 6); with the
    main job's sensor noise 0.5 m/s^2 (seed 1, one run per campaign) the
    data do not fix viscoplastic_constant to 3 % (its standard error is
    about a third of it), so there the check is that the truth lies within
    two of the fit's standard errors."""
    work = os.path.join(out, "whole_life")
    truth = [TRUTH[k][0] for k in KEYS.split(",")]
    rows = []
    for noise in (0.0, 0.5):
        camp = measured(cx, work, WHOLE_LIFE, noise=noise, seed=1)
        r = fit(cx, work, camp, "fit_w_n%g.h5" % noise)
        err = [r["value"][j] / truth[j] - 1 for j in range(2)]
        rows.append((noise, r, err))
        for j, (k, unit, scale) in enumerate(
                (("plastic_constant", " mm^2/N", 1e6),
                 ("viscoplastic_constant", "", 1.0))):
            if noise == 0.0:
                check("W: no noise: %s %.6g%s within 3 %% of the truth "
                      "(%+.3f %%)" % (k, r["value"][j] * scale, unit,
                                      100 * err[j]), abs(err[j]) < 0.03)
            else:  # the fit's own uncertainty must cover its error
                se = r["se"][j]
                check("W: noise %g m/s^2: %s %.6g%s, the truth within two "
                      "standard errors (%+.2f %%, standard error %.2g %%)"
                      % (noise, k, r["value"][j] * scale, unit,
                         100 * err[j], 100 * se / abs(truth[j])),
                      np.isfinite(se) and
                      abs(r["value"][j] - truth[j]) <= 2 * se)
    REPORT.append("\n## W. The whole life (issue #23 item 6)\n\ncampaigns at "
                  "%s cycles (the baseline after the first axle, then 0.15, 1, "
                  "5, 15 and 27.2 Mt at 22.5 t), both keys from the defaults: "
                  "without noise within 3 %% of the truth; with noise the "
                  "truth within two standard errors\n\n| sensor noise (m/s^2) | "
                  "plastic_constant (mm^2/N) | error | viscoplastic_constant | "
                  "error | wall (s) |\n|---|---|---|---|---|---|\n%s\n"
                  % (WHOLE_LIFE, "\n".join(
                      "| %g | %.6g +- %.2g | %+.2f %% | %.6g +- %.2g | %+.2f %% "
                      "| %.0f |" % (n, r["value"][0] * 1e6, r["se"][0] * 1e6,
                                    100 * e[0], r["value"][1], r["se"][1],
                                    100 * e[1], r["wall"])
                      for n, r, e in rows)))


def part_a1(cx, out):
    work = os.path.join(out, "regular")
    camp = measured(cx, work, REGULAR)
    t0 = time.time()
    out_, _ = must([cx, "calibrate", "default", camp] + GEOM +
                   ["--fit", "settlement.plastic_constant",
                    "--set", "settlement.viscoplastic_constant=-5e-6",
                    "--set", "calibrate.model=sensor", "-o", "fit_a1.h5"],
                   work)
    with h5py.File(os.path.join(work, "fit_a1.h5"), "r") as f:
        v = f["/fit/value"][0]
        se = f["/fit/standard_error"][0]
    err = v / 0.12e-6 - 1
    REPORT.append("\n## A1. One key, campaigns at %s cycles\n\nfitted "
                  "plastic_constant = %.6g +- %.2g mm^2/N (%+.3f %%), %.0f s "
                  "wall\n\n```\n%s```\n" % (REGULAR, v * 1e6, se * 1e6,
                                              100 * err, time.time() - t0,
                                              out_))
    check("A1: plastic_constant %.6g mm^2/N within 1 %% of 0.12 (%+.2f %%)"
          % (v * 1e6, 100 * err), abs(err) < 0.01)


def part_b(cx, out):
    work = os.path.join(out, "noisy")
    truth = np.array([TRUTH[k][0] for k in KEYS.split(",")])
    clean = nose_values(work, measured(cx, work, NOISY))
    inside = 0
    rows, noise = [], []
    for seed in range(1, 6):
        camp = measured(cx, work, NOISY, noise=0.5, seed=seed)
        noise += list(nose_values(work, camp) - clean)
        r = fit(cx, work, camp, "fit_b%d.h5" % seed)
        z = np.abs(r["value"] - truth) / r["se"]
        ok = bool(np.all(z <= 2.0))
        inside += ok
        rows.append("| %d | %.5g +- %.2g | %.4g +- %.2g | %.2f, %.2f | %s |" % (
            seed, r["value"][0] * 1e6, r["se"][0] * 1e6, r["value"][1],
            r["se"][1], z[0], z[1], "yes" if ok else "no"))
        print("  B seed %d: %s" % (seed, rows[-1]))
        sys.stdout.flush()
    sigma = float(np.sqrt(np.mean(np.square(noise))))
    REPORT.append("\n## B. Sensor noise 0.5 m/s^2, five seeds (campaigns at "
                  "%s cycles)\n\nThe noise of one campaign's levelled "
                  "trajectory at the nose (noisy minus noise-free, %d "
                  "campaigns): %.3g um rms.\n\n| seed | "
                  "plastic_constant [mm^2/N] | viscoplastic_constant | "
                  "|error| / SE | within 2 SE |\n|---|---|---|---|---|\n" % (
                      NOISY, len(noise), sigma * 1e6) +
                  "\n".join(rows) + "\n")
    check("B: the truth within two standard errors in %d of 5 fits (>= 4)"
          % inside, inside >= 4)


def part_c(cx, out):
    work = os.path.join(out, "early")
    camp = measured(cx, work, EARLY)
    # a fit along a valley it cannot resolve may stop short of a minimum:
    # then calibrate exits 3, writes nothing and says why in its message
    argv_c = fit_argv(cx, camp, "fit_c.h5")
    p = subprocess.run(argv_c[:1] + common.with_paper(argv_c[1:]), cwd=work,
                       capture_output=True, text=True)
    if p.returncode == 0:
        r = fit_result(work, "fit_c.h5")
        c, words, how = r["corr"][0][1], r["words"], "exit 0, FIT.h5's verdict"
    else:
        m = re.search(r"\(correlation ([-+0-9.e]+)\)", p.stderr)
        c = float(m.group(1)) if m and p.returncode == 3 else 0.0
        words = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""
        how = "exit %d, the message" % p.returncode
    r = {"words": words}
    REPORT.append("\n## C. Identifiability (campaigns at %s cycles)\n\n"
                  "correlation %s (%s), verdict: \"%s\"\n" % (EARLY, c, how,
                                                            r["words"]))
    check("C: early campaigns: |correlation| %.4f > 0.98 and said in words"
          % abs(c), abs(c) > 0.98 and "cannot be told apart" in r["words"],
          r["words"])


def crossing(c, y, limit):
    for i in range(len(c)):
        if y[i] >= limit:
            if i == 0:
                return c[0]
            f = (limit - y[i - 1]) / (y[i] - y[i - 1])
            return float(np.exp(np.log(c[i - 1]) + f * (np.log(c[i]) -
                                                        np.log(c[i - 1]))))
    return np.nan


# the noise level of one campaign's nose value is taken from seeds
# disjoint from D's (SIGMA_SEEDS x 5 campaigns)
SIGMA_SEEDS = range(101, 141)


def d_noise(cx, work, pool, seeds=SIGMA_SEEDS):
    """The chain's noise at the nose over seeds: the errors (noisy minus
    noise-free levelled nose value), one row per seed."""
    clean = nose_values(work, measured(cx, work, PRED))
    camps = pool.map(lambda s: measured(cx, work, PRED, noise=PRED_NOISE,
                                        seed=s), seeds)
    return clean, np.array([nose_values(work, c) - clean for c in camps])


def noise_check(part, errs):
    """The mean and standard error per campaign of the chain's errors, and
    the check that the mean is 0 (the chain is linear in the noise:
    detrend, filters, integration, spline, levelling, difference)."""
    mean = errs.mean(0)
    sem = errs.std(0, ddof=1) / np.sqrt(len(errs))
    check("%s: the chain's noise at the nose has mean 0 at every campaign "
          "(|mean| / SE %s <= 4, %d seeds)" % (
              part, ", ".join("%.2f" % v for v in np.abs(mean) / sem),
              len(errs)),
          bool(np.all(np.abs(mean) <= 4 * sem)))
    return mean, sem


def d_seed(cx, out, src, work, seed, sigma, clean, limit, c_true, axle,
           figures):
    """One seed of D: its campaigns, the fits to the first 3, 4 and 5 and
    their predictions (and their figures); a dict of the rows and the
    results."""
    camp = measured(cx, work, PRED, noise=PRED_NOISE, seed=seed)
    first = (nose_values(work, camp) - clean)[0]
    res = {"seed": seed, "first": first, "rows": [], "inside": {},
           "width": {}}
    for k in (3, 4, 5):
        sub = os.path.join(out, "d%d" % k if seed == 1 else
                           "d%d_s%d" % (k, seed))
        os.makedirs(sub, exist_ok=True)
        trajs = []
        for c in PRED[:k]:
            t = "traj_n%g_s%d_%07d.h5" % (PRED_NOISE, seed, c)
            shutil.copy(os.path.join(work, t), os.path.join(sub, t))
            trajs.append(t)
        must([cx, "campaign"] + trajs + ["-o", "camp.h5", "-q"] + REF, sub)
        r = fit(cx, sub, "camp.h5", "fit.h5",
                extra=["--set", "calibrate.sigma=%.6g m" % sigma])
        must([cx, "predict", "fit.h5", "--limit",
              "nose_settlement=%.9g mm" % (limit * 1e3),
              "--set", "predict.cycles=2000000", "-o", "pred.h5", "-q"], sub)
        with h5py.File(os.path.join(sub, "pred.h5"), "r") as f:
            g = f["/predict"]
            at = unfill(float(g.attrs["cycles_at_limit"]))
            lo = unfill(float(g.attrs["band_cycles_5"]), np.inf)
            hi_t = unfill(float(g.attrs["band_cycles_95"]), np.inf)
            res["coverage"] = float(g.attrs["band_coverage"])
        inside = lo <= c_true <= hi_t
        res["inside"][k], res["width"][k] = inside, hi_t - lo

        def mt(c):
            return "%.4g" % (c * axle / 1e9) if np.isfinite(c) else \
                "not reached by 2e6 cycles"
        res["rows"].append("| %d | %d | %.5g, %.4g | %s | %s - %s | %s | %s |"
                           % (seed, k, r["value"][0] * 1e6, r["value"][1],
                              mt(at), mt(lo), mt(hi_t),
                              mt(hi_t - lo) if np.isfinite(hi_t - lo)
                              else "-", "yes" if inside else "no"))
        print("  D seed %d: %s" % (seed, res["rows"][-1]))
        sys.stdout.flush()
        if figures:
            png = os.path.join(out, "predict_%d.png" % k)
            must(["/usr/bin/python3", os.path.join(src, "postprocess",
                                                    "plot_predict.py"),
                  os.path.join(sub, "pred.h5"), "-o", png], sub)
    return res


def part_n(cx, out, seeds, jobs=1):
    """N: the chain's noise at the nose on many seeds (D's campaigns and
    noise; the trajectories are removed after reading)."""
    work = os.path.join(out, "noise")
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        _, errs = d_noise(cx, work, pool, seeds)
    mean, sem = noise_check("N", errs)
    REPORT.append("\n## N. The chain's noise at the nose (seeds %d-%d)\n\n"
                  "Noisy minus noise-free levelled nose value at D's "
                  "campaigns %s, sensor noise %g m/s^2:\n\n| campaign | "
                  "mean [um] | standard error [um] | rms [um] |\n|---|---|"
                  "---|---|\n" % (seeds[0], seeds[-1], PRED, PRED_NOISE) +
                  "\n".join("| %d | %+.4f | %.4f | %.4f |" % (
                      c, 1e6 * mean[i], 1e6 * sem[i],
                      1e6 * np.sqrt(np.mean(np.square(errs[:, i]))))
                      for i, c in enumerate(PRED)) + "\n")
    shutil.rmtree(work, ignore_errors=True)


def part_d(cx, out, src, seeds, jobs=1):
    work = os.path.join(out, "pred")
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        clean, errs = d_noise(cx, work, pool)
    sigma = float(np.sqrt(np.mean(np.square(errs))))
    mean, sem = noise_check("D", errs)
    # the truth's nose settlement to 2e6 cycles, and a limit it reaches
    # after the last campaign
    must([cx, "predict", "default"] + GEOM + truth_sets() +
         ["--limit", "nose_settlement=1 m",
          "--set", "predict.cycles=2000000", "-o", "pred_truth.h5",
          "-q"], work)
    with h5py.File(os.path.join(work, "pred_truth.h5"), "r") as f:
        cy = f["/predict/cycle"][()]
        s = f["/predict/nose_settlement"][0]
        axle = float(f["/predict"].attrs["axle_load"])
    s_last = np.interp(np.log(PRED[-1]), np.log(cy), s)
    limit = s_last + 0.5 * (s[-1] - s_last)
    c_true = crossing(cy, s, limit)
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        runs = list(pool.map(lambda sd: d_seed(
            cx, out, src, work, sd, sigma, clean, limit, c_true, axle,
            sd == seeds[0]), seeds))
    cover = runs[0]["coverage"]
    need = len(seeds) - len(seeds) // 5
    REPORT.append(
        "\n## D. Prediction (seeds %s)\n\nCampaigns with sensor noise %g "
        "m/s^2 at %s cycles, the first 3, 4 and 5 of them. The chain's noise "
        "at the nose (noisy minus noise-free levelled nose value, seeds "
        "%d-%d, %d values): mean per campaign %s um (standard error %.3g "
        "um), rms %.3g um = calibrate.sigma. The first campaign's error on "
        "D's seeds: %s um, in every residual. Limit nose_settlement = %.4f "
        "mm, reached by the truth at %.4g cycles (%.4g Mt). The band is a "
        "prediction interval of probability %.3f (20 samples: their "
        "smallest and largest); the truth inside it in at least %d of %d "
        "seeds at each number of campaigns.\n\n| seed | campaigns | fitted "
        "plastic_constant, viscoplastic_constant | predicted [Mt] | band "
        "[Mt] | width [Mt] | truth inside |\n|---|---|---|---|---|---|---|"
        % (",".join(str(x) for x in seeds), PRED_NOISE, PRED,
           SIGMA_SEEDS[0], SIGMA_SEEDS[-1], errs.size,
           ", ".join("%+.3f" % (1e6 * v) for v in mean), 1e6 * sem.max(),
           1e6 * sigma, ", ".join("%+.3f" % (1e6 * r["first"]) for r in runs),
           limit * 1e3, c_true, c_true * axle / 1e9, cover, need,
           len(seeds)))
    for r in runs:
        REPORT.extend(r["rows"])
    med = []
    for k in (3, 4, 5):
        n_in = sum(r["inside"][k] for r in runs)
        check("D: %d campaigns: the truth's %.4g cycles inside the band in "
              "%d of %d seeds (>= %d)" % (k, c_true, n_in, len(seeds), need),
              n_in >= need)
        med.append(float(np.median([r["width"][k] for r in runs])))
    check("D: the band narrows as campaigns are added (median widths %s "
          "cycles)" % ", ".join("%.3g" % w for w in med),
          med[0] > med[1] > med[2])


def seed_list(text):
    seeds = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        seeds += list(range(int(a), int(b or a) + 1))
    return seeds


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("crossdyn")
    ap.add_argument("outdir")
    ap.add_argument("--parts", default="A,A1,W,B,C,D,N")
    ap.add_argument("--seeds-d", default="1",
                    help="part D's noise seeds, e.g. 1-5 or 1,3 (1)")
    ap.add_argument("--noise-seeds", default="1-200",
                    help="part N's seeds (1-200)")
    ap.add_argument("--jobs", type=int, default=1,
                    help="part D's seeds (and noise seeds) run side by "
                    "side (1)")
    a = ap.parse_args()
    cx = os.path.abspath(a.crossdyn)
    out = os.path.abspath(a.outdir)
    src = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    os.makedirs(out, exist_ok=True)
    REPORT.append("# Validation: calibration and prediction\n\nCommand: "
                  "`/usr/bin/python3 validation/calibration.py CROSSDYN "
                  "OUTDIR --parts %s --seeds-d %s --noise-seeds %s`; machine "
                  "and load as the run's.\n" % (a.parts, a.seeds_d,
                                                 a.noise_seeds))
    t0 = time.time()
    parts = a.parts.split(",")
    if "A" in parts:
        part_a(cx, out)
    if "W" in parts:
        part_w(cx, out)
    if "A1" in parts:
        part_a1(cx, out)
    if "B" in parts:
        part_b(cx, out)
    if "C" in parts:
        part_c(cx, out)
    if "D" in parts:
        part_d(cx, out, src, seed_list(a.seeds_d), a.jobs)
    if "N" in parts:
        part_n(cx, out, seed_list(a.noise_seeds), a.jobs)
    REPORT.append("\n## Checks\n\n" + "\n".join(CHECKS) + "\n")
    REPORT.append("\nTotal wall time %.0f s.\n" % (time.time() - t0))
    with open(os.path.join(out, "report.md"), "w") as fh:
        fh.write("\n".join(REPORT) + "\n")
    if FAILED:
        print("%d check(s) failed" % len(FAILED))
        sys.exit(1)


if __name__ == "__main__":
    main()
