#!/usr/bin/python3
"""Mutation test of crossdyn's HDF5 readers (tests/faults/README.md).

usage: /usr/bin/python3 tests/faults/mutate.py CROSSDYN SOURCE_DIR
           [--count N] [--seed S] [--keep] [--only READER]

Good input files are made once (a lifecycle, a single pass, a sensor
record, its trajectory, a second trajectory, a sweep case); each mutant is
a copy of one of them changed in one way, drawn (seeded) from:
  truncation (at 10 % .. 99 % of the file), byte flips (1 or 16 bytes at
  random offsets), and h5py edits of one numeric dataset or attribute:
  its dtype (int32, a string), its rank (n x 1, a scalar), its size (one
  row fewer, one value, none), a NaN or inf in it, or the object deleted;
and is given to the command that reads it:
  run --restart (lifecycle), sensor (lifecycle, single pass), case and
  rerun (single pass), trajectory (record), campaign (two trajectories),
  compare (single pass), and a sweep adopting a damaged case file.
Every mutant must give
  - no crash (no signal, no 134/136/139) and no timeout (60 s);
  - exit 0 or 2 (a damaged input is bad input, never 4 or 1); exit 2 with
    exactly one 'crossdyn: error:' line;
  - for exit 0: every file the command wrote reads back whole with h5py
    and holds no NaN or inf (values equal to a dataset's _FillValue
    excepted); a sweep that adopts a case file needs it to be the
    original (a damaged one runs again, docs/sweeps.md).
Prints one line per mutant, then 'N passed, N failed'; exits 1 if any
failed.
"""
import os
import random
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

import h5py  # noqa: E402
import numpy as np  # noqa: E402

TIMEOUT = 60.0
SHORT = ["--set", "longterm.cycles=200"]


def sh(binary, d, argv):
    rc, out, err, to = common.run([binary] + common.with_paper(argv), d,
                                  TIMEOUT)
    if rc != 0:
        raise RuntimeError("setup %s failed (rc %s): %s"
                           % (" ".join(argv), rc, common.tail(err)))


def make_inputs(binary, src, d):
    with open(os.path.join(d, "case.ini"), "w") as f:
        f.write(common.short_case_text(src))
    sh(binary, d, ["run", "case.ini", "-o", "life.h5", "-q"] + SHORT)
    sh(binary, d, ["run", "case.ini", "-o", "pass.h5", "-q", "--set",
                   "longterm.cycles=0"])
    sh(binary, d, ["sensor", "pass.h5", "-o", "rec.h5", "-q"])
    sh(binary, d, ["trajectory", "rec.h5", "-o", "traj1.h5", "-q"])
    sh(binary, d, ["sensor", "pass.h5", "-o", "rec2.h5", "-q", "--set",
                   "sensor.seed=7", "--set", "record.tonnage=1 Mt"])
    sh(binary, d, ["trajectory", "rec2.h5", "-o", "traj2.h5", "-q"])
    with open(os.path.join(d, "s.ini"), "w") as f:
        f.write("[sweep]\nbase = case.ini\n[set]\nlongterm.cycles = 0\n"
                "[axes]\nvehicle.speed = 100 km/h\n")
    sh(binary, d, ["sweep", "s.ini", "-o", "sw", "-q"])
    for n in os.listdir(d):
        if n.endswith(".xmf"):
            os.remove(os.path.join(d, n))


# --- the readers: (name, input file, argv, outputs written on success) ---

READERS = [
    ("restart", "life.h5",
     ["run", "case.ini", "-o", "life.h5", "-q", "--set",
      "longterm.cycles=400", "--restart", "life.h5"], ["life.h5"]),
    ("sensor-life", "life.h5", ["sensor", "life.h5", "-o", "o.h5", "-q"],
     ["o.h5"]),
    ("sensor-pass", "pass.h5", ["sensor", "pass.h5", "-o", "o.h5", "-q"],
     ["o.h5"]),
    ("rerun", "pass.h5", ["rerun", "pass.h5", "-o", "o.h5", "-q"], ["o.h5"]),
    ("compare", "pass.h5",
     ["compare", "ref.h5", "pass.h5", "-o", "o.h5", "--no-plot", "-q"],
     ["o.h5"]),
    ("trajectory", "rec.h5", ["trajectory", "rec.h5", "-o", "o.h5", "-q"],
     ["o.h5"]),
    ("campaign", "traj2.h5",
     ["campaign", "traj1.h5", "traj2.h5", "-o", "o.h5", "-q"], ["o.h5"]),
    # (sw/index.h5 is not checked here: its metrics' NaN without a
    # _FillValue for single passes is issue #24 item 4, done elsewhere)
    ("sweep", "sw/case-0000.h5", ["sweep", "s.ini", "-o", "sw", "-q"],
     ["sw/case-0000.h5"]),
]


# --- the mutations -------------------------------------------------------

def numeric_objects(path):
    """Paths of numeric datasets and (object path, name) of numeric
    attributes in the file."""
    ds, attrs = [], []

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and obj.dtype.kind in "fiu" \
                and obj.size:
            ds.append(name)
        for k, v in obj.attrs.items():
            a = np.asarray(v)
            if a.dtype.kind in "fiu" and k not in ("CLASS", "REFERENCE_LIST",
                                                   "DIMENSION_LIST"):
                attrs.append((name, k))

    with h5py.File(path, "r") as f:
        f.visititems(visit)
        for k, v in f.attrs.items():
            if np.asarray(v).dtype.kind in "fiu":
                attrs.append(("/", k))
    return sorted(ds), sorted(attrs)


def replace(f, name, data):
    """Replace dataset name by data (its attributes are lost)."""
    del f[name]
    f[name] = data


def mutate(path, rng, kind):
    """Apply mutation `kind` to the file at path; returns a description."""
    size = os.path.getsize(path)
    if kind == "truncate":
        frac = rng.choice([0.1, 0.5, 0.9, 0.99])
        with open(path, "r+b") as f:
            f.truncate(int(size * frac))
        return "truncated to %d %%" % int(100 * frac)
    if kind in ("flip1", "flip16"):
        n = 1 if kind == "flip1" else 16
        offs = sorted(rng.randrange(size) for _ in range(n))
        with open(path, "r+b") as f:
            for o in offs:
                f.seek(o)
                b = f.read(1)
                f.seek(o)
                f.write(bytes([b[0] ^ 0xFF]))
        return "%d byte(s) flipped at %s" % (n, offs[:4])
    ds, attrs = numeric_objects(path)
    with h5py.File(path, "r+") as f:
        if kind == "attr":
            obj, k = rng.choice(attrs)
            op = rng.choice(["nan", "delete", "string"])
            target = f[obj]
            if op == "nan":
                target.attrs[k] = np.nan
            elif op == "delete":
                del target.attrs[k]
            else:
                target.attrs[k] = "junk"
            return "attribute %s of %s: %s" % (k, obj, op)
        name = rng.choice(ds)
        d = f[name]
        a = d[()]
        if kind == "nan":
            if d.dtype.kind != "f":
                replace(f, name, np.full(np.shape(a), np.nan))
                return "%s: NaN everywhere (as float)" % name
            a = np.array(a, dtype=float)
            v = rng.choice([np.nan, np.inf, -np.inf])
            a.flat[rng.randrange(a.size)] = v
            d[...] = a
            return "%s: one %s" % (name, v)
        if kind == "dtype":
            if rng.random() < 0.5:
                replace(f, name, np.asarray(a).astype(np.int32))
                return "%s: as int32" % name
            replace(f, name, np.bytes_("junk"))
            return "%s: a string" % name
        if kind == "rank":
            if np.ndim(a) and rng.random() < 0.5:
                replace(f, name, np.reshape(a, np.shape(a) + (1,)))
                return "%s: rank +1" % name
            replace(f, name, np.asarray(a).ravel()[0])
            return "%s: a scalar" % name
        if kind == "size":
            flat = np.asarray(a)
            if flat.ndim == 0:
                replace(f, name, np.zeros(0))
                return "%s: empty" % name
            op = rng.choice(["short", "one", "none"])
            part = {"short": flat[:-1], "one": flat[:1], "none": flat[:0]}[op]
            replace(f, name, part)
            return "%s: %s" % (name, op)
        if kind == "delete":
            if rng.random() < 0.3 and "/" in name:
                g = name.rsplit("/", 1)[0]
                del f[g]
                return "group %s deleted" % g
            del f[name]
            return "%s deleted" % name
    raise ValueError(kind)


KINDS = ["truncate", "flip1", "flip16", "nan", "dtype", "rank", "size",
         "delete", "attr"]


def check_outputs(d, outputs, originals):
    """Problems of the files a successful run wrote."""
    bad = []
    for o in outputs:
        p = os.path.join(d, o)
        if not os.path.exists(p):
            continue
        try:
            with h5py.File(p, "r") as f:
                f.visititems(lambda n, x: x[()] if isinstance(x, h5py.Dataset)
                             else None)
            bad += ["%s %s" % (o, s) for s in common.h5_nonfinite(p)]
        except Exception as e:  # unreadable data
            bad.append("%s unreadable: %s" % (o, e))
    return bad


def run_mutant(binary, inputs, reader, kind, rng, keep):
    name, victim, argv, outputs = reader
    d = tempfile.mkdtemp(prefix="xd-mut-")
    try:
        for n in os.listdir(inputs):
            s = os.path.join(inputs, n)
            (shutil.copytree if os.path.isdir(s) else shutil.copy2)(
                s, os.path.join(d, n))
        shutil.copy2(os.path.join(d, "pass.h5"), os.path.join(d, "ref.h5"))
        what = mutate(os.path.join(d, victim), rng, kind)
        mutated = common.file_state(os.path.join(d, victim))
        rc, out, err, to = common.run([binary] + common.with_paper(argv), d,
                                      TIMEOUT)
        problems = []
        if to:
            problems.append("timed out")
        elif common.crashed(rc):
            problems.append("crashed (rc %s)" % rc)
        elif rc not in (0, 2):
            problems.append("exit %s, expected 0 or 2" % rc)
        errs = common.error_lines(err)
        if rc == 2 and len(errs) != 1:
            problems.append("%d error lines" % len(errs))
        if rc == 0:
            problems += check_outputs(d, outputs, None)
            if name == "sweep" and "runs again" not in out + err and \
                    common.file_state(os.path.join(d, victim)) == mutated:
                # adopted as it was: only right if the file was unharmed
                problems += ["adopted: %s" % s for s in
                             check_outputs(d, [victim], None)]
        got = "rc %s: %s" % (rc, (errs[0] if errs else common.tail(err, 1)))
        return what, problems, got
    finally:
        if keep:
            print("     kept %s" % d)
        else:
            shutil.rmtree(d, ignore_errors=True)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) < 2:
        print(__doc__)
        return 2

    def opt(k, default):
        return sys.argv[sys.argv.index(k) + 1] if k in sys.argv else default
    count = int(opt("--count", "40"))
    seed = int(opt("--seed", "24"))
    only = opt("--only", None)
    keep = "--keep" in sys.argv
    binary, src = os.path.abspath(args[0]), os.path.abspath(args[1])
    for a in (opt("--count", None), opt("--seed", None), only):
        if a in args:
            args.remove(a)
    readers = [r for r in READERS if not only or only in r[0]]
    inputs = tempfile.mkdtemp(prefix="xd-mut-inputs-")
    rng = random.Random(seed)
    print("seed %d, %d mutants over %d readers" % (seed, count, len(readers)))
    failed, passed = [], 0
    try:
        make_inputs(binary, src, inputs)
        for i in range(count):
            reader = readers[i % len(readers)]
            # each reader meets every kind over len(KINDS) rounds
            kind = KINDS[(i // len(readers) + 2 * (i % len(readers)))
                         % len(KINDS)]
            what, problems, got = run_mutant(binary, inputs, reader, kind,
                                             rng, keep)
            label = "%s <- %s" % (reader[0], what)
            if problems:
                failed.append((label, got, problems))
                print("FAIL %s\n     got: %s\n     problems: %s"
                      % (label, got, "; ".join(problems)))
            else:
                passed += 1
                print("PASS %s (%s)" % (label, got[:100]))
            sys.stdout.flush()
    finally:
        shutil.rmtree(inputs, ignore_errors=True)
    if failed:
        print("\nfailing mutants:")
        for label, got, problems in failed:
            print("  - %s: %s (%s)" % (label, got, "; ".join(problems)))
    print("%d passed, %d failed" % (passed, len(failed)))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
