"""Shared helpers of the fault tests (tests/faults/*.py).

Run with Debian's /usr/bin/python3 (h5py, numpy).
"""
import hashlib
import os
import re
import subprocess
import sys

ERROR_PREFIX = "crossdyn: error: "
WARNING_PREFIX = "crossdyn: warning:"


# The paper's scheme on its 40 m track: the base of the chains and the
# [trajectory] and [campaign] sections of the commands of these tests, which
# were written before the embedded default became cases/reference.ini (a
# 240 m graded track whose campaign band needs 222 m records).
PAPER = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), "cases", "paper-consistent.ini")


def with_paper(args):
    """args with the paper case: as the case of a `run` that names none,
    its short band for trajectory (the paper case has no [trajectory]), its
    [campaign] as campaign's --case, in place of calibrate's and predict's
    `default`."""
    a = list(args)
    if a and a[0] == "run" and not any(x.endswith(".ini") for x in a[1:2]):
        a = ["run", PAPER] + a[1:]
    elif a and a[0] == "trajectory" and "--case" not in a and \
            not any(x.startswith("trajectory.") for x in a):
        a = a + ["--set", "trajectory.band=short"]
    elif a and a[0] == "campaign" and "--case" not in a:
        a = a + ["--case", PAPER]
    elif a and a[0] in ("calibrate", "predict") and len(a) > 1 and \
            a[1] == "default":
        a = [a[0], PAPER] + a[2:]
    return a


def short_case_text(src):
    with open(os.path.join(src, "cases", "validation-longterm-short.ini")) as f:
        return f.read()


def run(cmd, cwd, timeout=60, env=None):
    """Run cmd; returns (rc, stdout, stderr, timed_out)."""
    try:
        p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, timeout=timeout, env=env)
        return (p.returncode, p.stdout.decode("utf-8", "replace"),
                p.stderr.decode("utf-8", "replace"), False)
    except subprocess.TimeoutExpired as e:
        out = (e.stdout or b"").decode("utf-8", "replace")
        err = (e.stderr or b"").decode("utf-8", "replace")
        return (None, out, err, True)


def file_state(path):
    """(size, mtime_ns, sha256) of a file, or None when missing."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return None
    if not os.path.isfile(path):
        return ("not a file", st.st_mtime_ns)
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return (st.st_size, st.st_mtime_ns, h.hexdigest())


def dir_state(d):
    """{name: file_state} of every entry of directory d (recursively)."""
    out = {}
    for root, dirs, files in os.walk(d):
        for n in dirs + files:
            p = os.path.join(root, n)
            out[os.path.relpath(p, d)] = (file_state(p) if os.path.isfile(p)
                                          else "dir")
    return out


def error_lines(stderr):
    return [l for l in stderr.splitlines() if l.startswith(ERROR_PREFIX)]


def stray_crossdyn_lines(stderr):
    """Lines starting 'crossdyn:' that are neither the error nor a warning."""
    return [l for l in stderr.splitlines()
            if l.startswith("crossdyn:") and not l.startswith(ERROR_PREFIX)
            and not l.startswith(WARNING_PREFIX)]


def crashed(rc):
    """A crash: killed by a signal we did not send, or a shell-style code."""
    return rc is not None and (rc < 0 or rc in (134, 136, 139))


def h5_nonfinite(path):
    """List of 'dataset: n non-finite' strings for a file (h5py), honouring a
    dataset's _FillValue attribute (values equal to it are skipped)."""
    import h5py
    import numpy as np
    bad = []

    def visit(name, obj):
        if not isinstance(obj, h5py.Dataset):
            return
        if obj.dtype.kind not in "fc" and not (
                obj.dtype.names and any(obj.dtype[n].kind in "fc"
                                        for n in obj.dtype.names)):
            return
        a = obj[()]
        if obj.dtype.names:
            cols = [np.asarray(a[n]) for n in obj.dtype.names
                    if obj.dtype[n].kind in "fc"]
        else:
            cols = [np.asarray(a)]
        fill = obj.attrs.get("_FillValue", None)
        for c in cols:
            c = np.asarray(c, dtype=np.complex128 if c.dtype.kind == "c"
                           else np.float64).ravel()
            m = ~np.isfinite(c)
            if fill is not None:
                fv = np.asarray(fill).ravel()
                if fv.size:
                    fv = fv[0]
                    if np.isnan(fv):
                        m &= ~np.isnan(c)
                    else:
                        m &= ~(c == fv)
            n = int(np.count_nonzero(m))
            if n:
                bad.append("%s: %d non-finite of %d" % (name, n, c.size))

    with h5py.File(path, "r") as f:
        f.visititems(visit)
        # attributes too: a non-finite attribute is a non-finite output
        def visit_attrs(name, obj):
            for k, v in obj.attrs.items():
                if k == "_FillValue":
                    continue
                try:
                    arr = np.asarray(v, dtype=np.float64)
                except (TypeError, ValueError):
                    continue
                if arr.size and not np.all(np.isfinite(arr)):
                    bad.append("%s attribute %s: non-finite" % (name or "/", k))
        visit_attrs("", f)
        f.visititems(visit_attrs)
    return bad


def longterm_arrays(path):
    """{name: numpy array} of every dataset under /longterm."""
    import h5py
    import numpy as np
    out = {}
    with h5py.File(path, "r") as f:
        g = f["longterm"]

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                out[name] = np.asarray(obj[()])
        g.visititems(visit)
    return out


def _array_diff(name, x, y):
    """None when x and y are identical (NaN where the other has NaN counts as
    equal), else a description with the max abs difference."""
    import numpy as np
    x, y = np.asarray(x), np.asarray(y)
    if x.shape != y.shape:
        return "%s: shape %s vs %s" % (name, x.shape, y.shape)
    if x.dtype.kind in "fc" or y.dtype.kind in "fc":
        xf, yf = x.astype(float), y.astype(float)
        if np.array_equal(xf, yf, equal_nan=True):
            return None
        nan_x, nan_y = np.isnan(xf), np.isnan(yf)
        both = ~nan_x & ~nan_y
        d = float(np.max(np.abs(xf[both] - yf[both]))) if both.any() else 0.0
        extra = ""
        if (nan_x != nan_y).any():
            extra = ", NaN at %d different positions" % int(
                np.count_nonzero(nan_x != nan_y))
        return "%s: max abs difference %g%s" % (name, d, extra)
    if x.dtype.kind in "iub" and y.dtype.kind in "iub":
        if np.array_equal(x, y):
            return None
        d = np.max(np.abs(x.astype(float) - y.astype(float))) if x.size else 0
        return "%s: max abs difference %g" % (name, d)
    if not np.array_equal(x, y):
        return "%s differs" % name
    return None


def compare_longterm(a_path, b_path, skip=()):
    """List of differences between the /longterm datasets of two files
    (empty = identical: same names, shapes and max abs difference 0)."""
    a = longterm_arrays(a_path)
    b = longterm_arrays(b_path)
    diffs = []
    for n in sorted(set(a) | set(b)):
        if n in skip:
            continue
        if n not in a or n not in b:
            diffs.append("%s only in %s" % (n, a_path if n in a else b_path))
            continue
        x, y = a[n], b[n]
        if x.dtype.names or y.dtype.names:
            if x.dtype.names != y.dtype.names:
                diffs.append("%s: fields %s vs %s" % (n, x.dtype.names,
                                                       y.dtype.names))
                continue
            for f in x.dtype.names:
                r = _array_diff("%s.%s" % (n, f), x[f], y[f])
                if r:
                    diffs.append(r)
            continue
        r = _array_diff(n, x, y)
        if r:
            diffs.append(r)
    return diffs


def all_datasets(path, skip_prefixes=()):
    """{name: numpy array} of every dataset of a file."""
    import h5py
    import numpy as np
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and not any(
                    name.startswith(p) for p in skip_prefixes):
                out[name] = np.asarray(obj[()])
        f.visititems(visit)
    return out


def compare_datasets_bitwise(a_path, b_path, skip_prefixes=()):
    """Differences between all datasets of two files, byte for byte."""
    a = all_datasets(a_path, skip_prefixes)
    b = all_datasets(b_path, skip_prefixes)
    diffs = []
    for n in sorted(set(a) | set(b)):
        if n not in a or n not in b:
            diffs.append("%s only in %s" % (n, a_path if n in a else b_path))
        elif a[n].shape != b[n].shape or a[n].dtype != b[n].dtype:
            diffs.append("%s: %s %s vs %s %s" % (n, a[n].shape, a[n].dtype,
                                                b[n].shape, b[n].dtype))
        elif a[n].dtype.kind == "O":
            if not all(x == y for x, y in zip(a[n].ravel(), b[n].ravel())):
                diffs.append("%s differs" % n)
        elif a[n].tobytes() != b[n].tobytes():
            r = _array_diff(n, a[n], b[n]) if not a[n].dtype.names else None
            diffs.append(r or "%s differs (bits)" % n)
    return diffs


def snapshot_rows(path):
    """(row count of /longterm/cycle, {dataset: first-dimension length}) of
    every /longterm dataset that has the cycle as first dimension."""
    import h5py
    with h5py.File(path, "r") as f:
        g = f["longterm"]
        n = g["cycle"].shape[0]
        rows = {}
        for k, v in g.items():
            # x is the hard link to /mesh/x; the jump log is a group
            if isinstance(v, h5py.Dataset) and v.ndim >= 1 and k != "x":
                rows[k] = v.shape[0]
        return n, rows


def tail(s, n=6):
    lines = s.strip().splitlines()
    return " | ".join(lines[-n:])
