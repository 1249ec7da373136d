#!/usr/bin/env python3
"""Whether two crossdyn output files hold the same results, bit for bit.

    scripts/same_results.py A.h5 B.h5 [--rtol R] [--exclude PREFIX]...

Compares every dataset outside /input (the inputs, and the provenance that
names the build, the host and the times): the same set of datasets, each
with the same shape and dtype and the same bytes (NaN equal to NaN in the
same place). Attributes are compared too, except the provenance ones
(times, host, version, git, paths: PROVENANCE below). Wall-clock datasets
(WALL below) hold the time a run took, never equal between runs: they are
skipped. With --rtol R a float dataset may instead differ by at most R
relative to the largest magnitude of the dataset (the report says so); the
default is bit-identity.

Exit status 0 when the files agree, 1 on any difference (each printed),
2 on bad usage. Used for the speed changes of issue #26: a change that is
only about speed must leave this at 0 on the passes it touches
(docs/performance.md, "One pass").
"""
import argparse
import sys

import h5py
import numpy as np

# attributes that name the run, not its results
PROVENANCE = {
    "created", "date", "time", "host", "hostname", "user", "version",
    "git", "git_commit", "git_describe", "git_dirty", "build", "build_type",
    "compiler", "command", "command_line", "cwd", "input_file", "output_file",
    "start_time", "end_time", "wall_time", "sundials_version",
    "hdf5_version", "crossdyn_version", "library_versions", "pid",
    "restart_file", "case_file", "case_path", "created_utc", "history",
    "source",
}
# datasets holding a measured run time (never equal between two runs)
WALL = {"wall_time", "wall_seconds", "solve_wall_time", "pass_wall_time"}


def collect(f):
    out = {}

    def visit(name, obj):
        if name == "input" or name.startswith("input/"):
            return
        out[name] = obj

    f.visititems(visit)
    return out


def bits_equal(a, b):
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind in "OSU":
        return bool(np.all(a == b))
    if a.dtype.kind != "f":
        return a.tobytes() == b.tobytes()
    a = np.ascontiguousarray(a)
    b = np.ascontiguousarray(b)
    # NaNs may carry different payloads: equal when both NaN
    na, nb = np.isnan(a), np.isnan(b)
    if not np.array_equal(na, nb):
        return False
    return a[~na].tobytes() == b[~nb].tobytes()


def deref(f, v):
    """An attribute value with its object references as the paths they
    name (the dimension scales' DIMENSION_LIST, REFERENCE_LIST)."""
    if isinstance(v, h5py.Reference):
        return f[v].name if v else None
    if isinstance(v, np.void) or (isinstance(v, np.ndarray) and
                                  v.dtype.names):
        return [deref(f, x) for x in (v.tolist() if isinstance(v, np.void)
                                      else v)]
    if isinstance(v, (np.ndarray, list, tuple)) and (
            not isinstance(v, np.ndarray) or v.dtype.kind == "O"):
        return [deref(f, x) for x in v]
    if isinstance(v, tuple):
        return [deref(f, x) for x in v]
    return v


def attrs_differ(name, oa, ob, report):
    ka = {k for k in oa.attrs if k not in PROVENANCE}
    kb = {k for k in ob.attrs if k not in PROVENANCE}
    bad = 0
    for k in sorted(ka ^ kb):
        report(f"{name or '/'}: attribute {k} only in one file")
        bad += 1
    for k in sorted(ka & kb):
        va, vb = oa.attrs[k], ob.attrs[k]
        if k in ("DIMENSION_LIST", "REFERENCE_LIST"):
            va, vb = deref(oa.file, va), deref(ob.file, vb)
            if repr(va) != repr(vb):
                report(f"{name or '/'}: attribute {k}: {va!r} != {vb!r}")
                bad += 1
            continue
        va, vb = np.asarray(va), np.asarray(vb)
        if not bits_equal(va, vb):
            report(f"{name or '/'}: attribute {k}: {va!r} != {vb!r}")
            bad += 1
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--rtol", type=float, default=0.0)
    ap.add_argument("--exclude", action="append", default=[],
                    help="skip datasets whose path starts with this")
    args = ap.parse_args()
    bad = 0
    worst = 0.0

    def report(msg):
        print(msg)

    with h5py.File(args.a, "r") as fa, h5py.File(args.b, "r") as fb:
        da, db = collect(fa), collect(fb)
        names = sorted(set(da) | set(db))
        n_sets = 0
        for name in names:
            if any(name.startswith(e.lstrip("/")) for e in args.exclude):
                continue
            if name not in da or name not in db:
                report(f"/{name}: only in {'A' if name in da else 'B'}")
                bad += 1
                continue
            oa, ob = da[name], db[name]
            bad += attrs_differ("/" + name, oa, ob, report)
            if isinstance(oa, h5py.Group) != isinstance(ob, h5py.Group):
                report(f"/{name}: a group in one file, a dataset in the other")
                bad += 1
                continue
            if isinstance(oa, h5py.Group):
                continue
            if name.split("/")[-1] in WALL:
                continue
            n_sets += 1
            va, vb = oa[()], ob[()]
            va, vb = np.asarray(va), np.asarray(vb)
            if bits_equal(va, vb):
                continue
            if (args.rtol > 0.0 and va.dtype.kind == "f" and
                    va.shape == vb.shape):
                scale = np.nanmax(np.abs(va)) if va.size else 0.0
                diff = np.nanmax(np.abs(va - vb)) if va.size else 0.0
                rel = diff / scale if scale > 0 else diff
                worst = max(worst, rel)
                if rel <= args.rtol:
                    continue
                report(f"/{name}: differs, {rel:.3g} relative")
            else:
                report(f"/{name}: differs ({va.shape} {va.dtype} vs "
                       f"{vb.shape} {vb.dtype})")
            bad += 1
        bad += attrs_differ("", fa, fb, report)
    how = "bit-identical" if args.rtol == 0.0 else \
        f"within {args.rtol:g} relative (worst {worst:.3g})"
    if bad:
        print(f"{bad} difference(s) between {args.a} and {args.b}")
        return 1
    print(f"{n_sets} datasets outside /input {how}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
