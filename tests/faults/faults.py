#!/usr/bin/python3
"""Fault test of the crossdyn program: full disk, read-only disk, SIGKILL and
restart, SIGINT/SIGTERM, solver failure, non-finite values in outputs
(tests/faults/README.md).

usage: /usr/bin/python3 tests/faults/faults.py CROSSDYN SOURCE_DIR
           [--seed N] [--kills N] [--only NAME[,NAME...]] [--keep]

groups (for --only): enospc, readonly, kill, signals, solver, restart,
rerun, nonfinite (nonfinite scans the files of the groups that ran).
Every check prints PASS, FAIL or SKIP; the last line is
'N passed, N failed, N skipped'; the exit status is 1 if any check failed.
The mount checks need root (mount -t tmpfs); without it they SKIP.
"""
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

TIMEOUT = 120.0


class Report:
    def __init__(self):
        self.passed = self.failed = self.skipped = 0
        self.failures = []

    def check(self, name, ok, detail=""):
        if ok:
            self.passed += 1
            print("PASS %s%s" % (name, (": " + detail) if detail else ""))
        else:
            self.failed += 1
            self.failures.append((name, detail))
            print("FAIL %s: %s" % (name, detail))
        sys.stdout.flush()
        return ok

    def skip(self, name, why):
        self.skipped += 1
        print("SKIP %s: %s" % (name, why))
        sys.stdout.flush()


class Ctx:
    def __init__(self, binary, src, work, rep):
        self.binary = binary
        self.src = src
        self.work = work
        self.rep = rep
        self.case = os.path.join(src, "cases", "validation-longterm-short.ini")
        self.good_files = []      # successful outputs, scanned for NaN/inf
        self.refs = {}

    def dir(self, name):
        d = os.path.join(self.work, name)
        os.makedirs(d, exist_ok=True)
        return d

    def run(self, args, cwd, timeout=TIMEOUT):
        return common.run([self.binary] + args, cwd, timeout)


# The cases. LIFE: the short long-term case, one pass per cycle, 2500 cycles
# and 40 snapshots: about 5 s. JUMPED: the short case as it is (3000 cycles,
# cycle jumping, 12 snapshots, 0.3 s). PASS_SHORT: one pass of the short case
# (0.1 s). PASS_SLOW: one pass of the default case at dx = 2 mm (3 s).
LIFE_CYCLES = 2500


def life_args(ctx):
    return ["run", ctx.case, "--quiet", "--set", "longterm.cycle_jump=off",
            "--set", "longterm.cycles=%d" % LIFE_CYCLES,
            "--set", "longterm.snapshots=40"]


def jumped_args(ctx):
    return ["run", ctx.case, "--quiet"]


def pass_short_args(ctx):
    return ["run", ctx.case, "--quiet", "--set", "longterm.cycles=0"]


PASS_SLOW = ["run", "--quiet", "--set", "track.dx=2 mm"]


def reference(ctx, key, args):
    """An uninterrupted run (once): (path, wall seconds) or (None, why)."""
    if key in ctx.refs:
        return ctx.refs[key]
    d = ctx.dir("ref")
    path = os.path.join(d, key + ".h5")
    t0 = time.monotonic()
    rc, out, err, to = ctx.run(args + ["-o", path], d)
    wall = time.monotonic() - t0
    if rc != 0 or not os.path.exists(path):
        res = (None, "reference run %s failed: rc %s, %s" % (
            key, "timeout" if to else rc, common.tail(err)))
    else:
        ctx.good_files.append(path)
        res = (path, wall)
    ctx.refs[key] = res
    return res


def first_error(err):
    e = common.error_lines(err)
    return e[0] if e else common.tail(err, 3) or "(empty stderr)"


def describe(rc, err, to=False):
    return "exit %s, stderr: %s" % ("timeout" if to else rc,
                                    common.tail(err, 3) or "(empty)")


# --- mounts ------------------------------------------------------------------

def mount_tmpfs(d, opts):
    os.makedirs(d, exist_ok=True)
    p = subprocess.run(["mount", "-t", "tmpfs", "-o", opts, "tmpfs", d],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    if p.returncode != 0:
        return p.stdout.decode("utf-8", "replace").strip() or (
            "mount exited %d" % p.returncode)
    return None


def remount(d, opts):
    p = subprocess.run(["mount", "-o", "remount," + opts, d],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    return None if p.returncode == 0 else p.stdout.decode().strip()


def umount(d):
    subprocess.run(["umount", d], stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)


def check_io_failure(ctx, name, rc, err, to, path, reason_words):
    """exit 4, no crash, the message names the path and the reason."""
    rep = ctx.rep
    msg = "\n".join(common.error_lines(err))
    problems = []
    if to:
        problems.append("timed out")
    elif common.crashed(rc):
        problems.append("crashed (exit %s)" % rc)
    elif rc != 4:
        problems.append("exit %s, expected 4" % rc)
    if len(common.error_lines(err)) != 1:
        problems.append("%d 'crossdyn: error:' lines" %
                        len(common.error_lines(err)))
    if path not in msg:
        problems.append("message does not name %s" % path)
    if not any(w.lower() in msg.lower() for w in reason_words):
        problems.append("message lacks %s" % " or ".join(
            repr(w) for w in reason_words))
    return problems


# --- ENOSPC ------------------------------------------------------------------

def test_enospc(ctx):
    rep = ctx.rep
    if os.geteuid() != 0:
        rep.skip("enospc", "not root: cannot mount a tmpfs")
        return
    base = ctx.dir("enospc")
    # (a) a single pass that does not fit: at the first flush (32k) and near
    # the end of the file (the file is about 100 kB)
    for size in ("32k", "80k"):
        name = "enospc: single pass on a %s tmpfs" % size
        d = os.path.join(base, "pass" + size)
        why = mount_tmpfs(d, "size=" + size)
        if why:
            rep.skip(name, "mount not permitted: " + why)
            return
        try:
            out = os.path.join(d, "out.h5")
            rc, so, err, to = ctx.run(pass_short_args(ctx) + ["-o", out], base)
            problems = check_io_failure(ctx, name, rc, err, to, out,
                                        ["No space left on device"])
            for p in (out, out + ".partial"):
                if os.path.exists(p):
                    problems.append("%s left behind" % os.path.basename(p))
            rep.check(name, not problems, "; ".join(problems) + " (" +
                      describe(rc, err, to) + ")" if problems else "")
        finally:
            umount(d)

    # (a'') a full disk that holds an older out.h5: the failed run leaves it
    # as it was and removes its .partial
    ref_pass, why = reference(ctx, "pass-short", pass_short_args(ctx))
    if ref_pass is not None:
        kb = int(1.3 * os.path.getsize(ref_pass) / 1024) + 4
        name = "enospc: single pass on a %dk tmpfs holding an older OUT.h5 " \
               "leaves it unchanged" % kb
        d = os.path.join(base, "older")
        why = mount_tmpfs(d, "size=%dk" % kb)
        if why:
            rep.skip(name, "mount not permitted: " + why)
        else:
            try:
                out = os.path.join(d, "out.h5")
                shutil.copy2(ref_pass, out)
                before = common.file_state(out)
                rc, so, err, to = ctx.run(pass_short_args(ctx) + [
                    "--set", "vehicle.speed=90 km/h", "-o", out], base)
                problems = check_io_failure(ctx, name, rc, err, to, out,
                                            ["No space left on device"])
                if common.file_state(out) != before:
                    problems.append("older out.h5 changed")
                if os.path.exists(out + ".partial"):
                    problems.append("out.h5.partial left behind")
                rep.check(name, not problems, "; ".join(problems) + " (" +
                          describe(rc, err, to) + ")" if problems else "")
            finally:
                umount(d)

    # (a') a disk with room for the file: a single pass on a tmpfs 2.5 times
    # the size of its file must succeed (a free-space guard must not refuse
    # a write that fits)
    ref_pass, why = reference(ctx, "pass-short", pass_short_args(ctx))
    if ref_pass is not None:
        kb = int(2.5 * os.path.getsize(ref_pass) / 1024) + 4
        name = "enospc: single pass on a %dk tmpfs (2.5 x its file) " \
               "succeeds" % kb
        d = os.path.join(base, "room")
        why = mount_tmpfs(d, "size=%dk" % kb)
        if why:
            rep.skip(name, "mount not permitted: " + why)
        else:
            try:
                out = os.path.join(d, "out.h5")
                rc, so, err, to = ctx.run(pass_short_args(ctx) + ["-o", out],
                                          base)
                rep.check(name, rc == 0 and os.path.exists(out),
                          describe(rc, err, to))
            finally:
                umount(d)

    # (b) a long-term run that fills the disk mid-run (after at least one
    # snapshot), then restarted after the tmpfs is enlarged. The file is
    # about 450 kB; the size that fails mid-run depends on how the program
    # guards its writes, so sizes are tried in turn.
    ref, wall = reference(ctx, "jumped", jumped_args(ctx))
    name = "enospc: long-term run fills the disk"
    if ref is None:
        rep.check(name, False, wall)
        return
    d = os.path.join(base, "life")
    out = os.path.join(d, "out.h5")
    part = out + ".partial"
    args = jumped_args(ctx) + ["-o", out]
    tried = []
    chosen = None
    for kb in (256, 320, 400, 480, 560, 640, 720):
        why = mount_tmpfs(d, "size=%dk" % kb)
        if why:
            rep.skip(name, "mount not permitted: " + why)
            return
        rc, so, err, to = ctx.run(args, base)
        tried.append("%dk: exit %s%s" % (kb, "timeout" if to else rc,
                                         ", partial" if os.path.exists(part)
                                         else ""))
        if rc != 0 and os.path.exists(part) and _has_snapshot(part):
            chosen = (kb, rc, err, to)
            break          # stays mounted for the restart below
        umount(d)
        if rc == 0:
            break
    if chosen is None:
        rep.check(name, False, "no tmpfs size made the run fail after a "
                  "snapshot with OUT.h5.partial left: %s" % "; ".join(tried))
        return
    try:
        kb, rc, err, to = chosen
        print("     enospc: sizes tried: %s" % "; ".join(tried))
        name += " (%dk tmpfs)" % kb
        problems = check_io_failure(ctx, name, rc, err, to, out,
                                    ["No space left on device"])
        if os.path.exists(out):
            problems.append("out.h5 exists after the failure")
        rep.check(name, not problems, "; ".join(problems) + " (" +
                  describe(rc, err, to) + ")" if problems else "")
        name = "enospc: OUT.h5.partial holds whole snapshots"
        problems = []
        if not os.path.exists(part):
            problems.append("no out.h5.partial")
        else:
            try:
                n, rows = common.snapshot_rows(part)
                bad = {k: v for k, v in rows.items() if v != n}
                if n < 1:
                    problems.append("no snapshot in the partial file")
                if bad:
                    problems.append("row counts differ from /longterm/cycle "
                                    "(%d): %s" % (n, bad))
            except Exception as e:
                problems.append("not readable with h5py: %s" % (e,))
        rep.check(name, not problems, "; ".join(problems))
        name = "enospc: --restart after enlarging the disk equals an " \
               "uninterrupted run"
        why = remount(d, "size=8m")
        if why:
            rep.check(name, False, "remount failed: " + why)
            return
        rc, so, err, to = ctx.run(args + ["--restart", out], base)
        problems = []
        if rc != 0:
            problems.append(describe(rc, err, to))
        elif not os.path.exists(out):
            problems.append("no out.h5 after the restart")
        else:
            if os.path.exists(part):
                problems.append("out.h5.partial left after success")
            diffs = common.compare_longterm(out, ref)
            if diffs:
                problems.append("differs from the uninterrupted run: " +
                                "; ".join(diffs[:6]))
            keep = os.path.join(ctx.dir("good"), "enospc-restarted.h5")
            shutil.copy2(out, keep)
            ctx.good_files.append(keep)
        rep.check(name, not problems, "; ".join(problems))
    finally:
        umount(d)


# --- read-only ---------------------------------------------------------------

def test_readonly(ctx):
    rep = ctx.rep
    base = ctx.dir("readonly")
    name = "read-only: -o ro/out.h5 on a read-only tmpfs"
    if os.geteuid() != 0:
        rep.skip(name, "not root: cannot mount a tmpfs")
    else:
        d = os.path.join(base, "ro")
        why = mount_tmpfs(d, "ro,size=1m")
        if why:
            rep.skip(name, "mount not permitted: " + why)
        else:
            try:
                predict = ["predict", ctx.case, "--quiet", "--limit",
                           "nose_settlement=1 mm", "--set",
                           "predict.cycles=1000"]
                for label, args in (("single pass", pass_short_args(ctx)),
                                    ("long-term", jumped_args(ctx)),
                                    ("predict", predict)):
                    rc, so, err, to = ctx.run(args + ["-o", "ro/out.h5"], base)
                    problems = check_io_failure(
                        ctx, name, rc, err, to, "ro/out.h5",
                        ["Read-only file system"])
                    if os.listdir(d):
                        problems.append("files appeared: %s" % os.listdir(d))
                    rep.check("%s (%s)" % (name, label), not problems,
                              "; ".join(problems) + " (" +
                              describe(rc, err, to) + ")" if problems else "")
            finally:
                umount(d)
    # a directory that does not exist (no mount needed)
    name = "I/O: -o nodir/out.h5 (no such directory)"
    rc, so, err, to = ctx.run(pass_short_args(ctx) + ["-o", "nodir/out.h5"],
                              base)
    problems = check_io_failure(ctx, name, rc, err, to, "nodir/out.h5",
                                ["No such file or directory"])
    rep.check(name, not problems, "; ".join(problems) + " (" +
              describe(rc, err, to) + ")" if problems else "")


# --- SIGKILL and restart -----------------------------------------------------

def popen(ctx, args, cwd):
    return subprocess.Popen([ctx.binary] + args, cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def test_kill(ctx, seed, n_kills):
    """SIGKILL at n_kills random moments, each followed by --restart (itself
    killed at the next moment), until a run completes after the last kill.
    A lifecycle that completes while kills are left is compared and started
    afresh, so that all n_kills kills land whatever the machine's speed."""
    rep = ctx.rep
    ref, wall = reference(ctx, "life", life_args(ctx))
    name = "SIGKILL: %d kills and restarts equal an uninterrupted run" % n_kills
    if ref is None:
        rep.check(name, False, wall)
        return
    rng = random.Random(seed)
    print("     SIGKILL: seed %d, uninterrupted run %.2f s" % (seed, wall))
    d = ctx.dir("kill")
    evidence = ctx.dir("kill-evidence")
    out = os.path.join(d, "out.h5")
    part = out + ".partial"
    args = life_args(ctx) + ["-o", "out.h5"]
    kills = 0
    attempts = 0
    completed = 0
    problems = []          # of the comparisons with the reference
    partial_problems = []  # after the kills
    early_restart = []     # restart of a partial without a snapshot
    log = []
    fastest = wall         # the quickest complete run seen: bounds the delays
    t_attempt = None
    while attempts < 4 * n_kills + 10:
        attempts += 1
        restart = os.path.exists(out) or os.path.exists(part)
        if restart and os.path.exists(part):
            # keep the file this restart starts from, for the report
            shutil.copy2(part, os.path.join(evidence, "before-%02d.h5"
                                            % attempts))
        argv = args + (["--restart", "out.h5"] if restart else [])
        # kill somewhere in what is left of the run: the quickest complete
        # run scaled by the cycles still to go (one pass per cycle)
        left = 1.0 - _last_cycle(part if os.path.exists(part) else out) \
            / LIFE_CYCLES
        delay = rng.uniform(0.02, max(0.05, 0.9 * left * fastest)) \
            if kills < n_kills else None
        t0 = time.monotonic()
        p = popen(ctx, argv, d)
        try:
            so, err = p.communicate(timeout=delay if delay else TIMEOUT)
            finished = True
        except subprocess.TimeoutExpired:
            finished = False
        if not finished and delay is not None:
            p.send_signal(signal.SIGKILL)
            p.communicate()
            kills += 1
            state = ("partial" if os.path.exists(part) else "-") + "/" + (
                "out" if os.path.exists(out) else "-")
            log.append("%s%.2fs:killed(%s)" % ("R" if restart else "F",
                                               delay, state))
            what = "restart" if restart else "first run"
            if os.path.exists(out) and not completed:
                partial_problems.append(
                    "out.h5 exists after kill %d at %.2f s of a %s" % (
                        kills, delay, what))
            if os.path.exists(part):
                try:
                    n, rows = common.snapshot_rows(part)
                    bad = {k: v for k, v in rows.items() if v != n}
                    if bad:
                        partial_problems.append(
                            "kill %d: partial rows %s vs cycle %d" % (
                                kills, bad, n))
                    if not _has_input_case(part):
                        partial_problems.append(
                            "kill %d at %.2f s of a %s: out.h5.partial has "
                            "/longterm but no readable /input/case" % (
                                kills, delay, what))
                except KeyError:
                    pass   # killed before the first snapshot: no /longterm
                except Exception as e:
                    partial_problems.append(
                        "kill %d at %.2f s of a %s: out.h5.partial not "
                        "readable: %s" % (kills, delay, what, str(e)[:120]))
            continue
        if not finished:
            p.kill()
            p.communicate()
            problems.append("a run did not finish in %g s" % TIMEOUT)
            break
        err = err.decode("utf-8", "replace")
        log.append("%s:exit %d" % ("R" if restart else "F", p.returncode))
        if p.returncode == 0:
            if not restart:
                fastest = min(fastest, time.monotonic() - t0)
            completed += 1
            if not os.path.exists(out):
                problems.append("no out.h5 after exit 0")
            else:
                if os.path.exists(part):
                    problems.append("out.h5.partial left after success")
                diffs = common.compare_longterm(out, ref)
                if diffs:
                    problems.append(
                        "lifecycle %d differs from the uninterrupted run: %s"
                        % (completed, "; ".join(diffs[:6])))
                keep = os.path.join(ctx.dir("good"),
                                    "killed-restarted-%d.h5" % completed)
                shutil.copy2(out, keep)
                ctx.good_files.append(keep)
            if kills >= n_kills:
                break
            os.remove(out)     # kills left: another lifecycle
            log.append("|")
            continue
        if restart and not _has_snapshot(part if os.path.exists(part)
                                         else out):
            # the run was killed before its first snapshot: the contract does
            # not say what --restart does then; record it, start afresh
            early_restart.append("restart of a file without a snapshot: "
                                 "exit %d, %s" % (p.returncode,
                                                  first_error(err)))
            for f in (out, part):
                if os.path.exists(f):
                    os.remove(f)
            continue
        kept = os.path.join(evidence, "before-%02d.h5" % attempts)
        problems.append("attempt %d, crossdyn %s: %s%s" % (
            attempts, " ".join(argv[-2:]) if restart else "run",
            describe(p.returncode, err),
            " (the file it restarted from: %s, kept with --keep)" % kept
            if os.path.exists(kept) else ""))
        break
    print("     SIGKILL: %s" % " ".join(log))
    if kills < n_kills:
        problems.append("only %d of %d kills landed" % (kills, n_kills))
    if not completed:
        problems.append("no lifecycle completed")
    rep.check(name + " (seed %d)" % seed, not problems, "; ".join(problems))
    rep.check("SIGKILL: after each kill, OUT.h5.partial readable with whole "
              "snapshots and no OUT.h5", not partial_problems,
              "; ".join(partial_problems[:5]))
    rep.check("SIGKILL: --restart after a kill before the first snapshot",
              not early_restart, "; ".join(early_restart[:3]))


def _has_input_case(path):
    try:
        import h5py
        with h5py.File(path, "r") as f:
            f["input/case"].asstr()[()]
            return True
    except Exception:
        return False


def _last_cycle(path):
    """The last snapshot cycle of a file (0 when none or unreadable)."""
    try:
        import h5py
        with h5py.File(path, "r") as f:
            c = f["longterm/cycle"]
            return float(c[-1]) if c.shape[0] else 0.0
    except Exception:
        return 0.0


def _has_snapshot(path):
    try:
        n, rows = common.snapshot_rows(path)
        return n > 0
    except Exception:
        return False


# --- SIGINT / SIGTERM --------------------------------------------------------

def signal_run(ctx, args, cwd, sig, at):
    """Start, send sig after `at` s; (rc, stderr, finished_before_signal)."""
    p = popen(ctx, args, cwd)
    try:
        so, err = p.communicate(timeout=at)
        return p.returncode, err.decode("utf-8", "replace"), True
    except subprocess.TimeoutExpired:
        pass
    p.send_signal(sig)
    try:
        so, err = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        so, err = p.communicate()
        return None, err.decode("utf-8", "replace") + "\n(no exit 60 s " \
            "after the signal; killed)", False
    return p.returncode, err.decode("utf-8", "replace"), False


def test_signals(ctx):
    rep = ctx.rep
    sigs = ((signal.SIGINT, "SIGINT", 130), (signal.SIGTERM, "SIGTERM", 143))
    # a single pass (3 s), signalled after 1 s, with an older out.h5
    older, why = reference(ctx, "pass-short", pass_short_args(ctx))
    for sig, sname, code in sigs:
        name = "%s: single pass exits %d, nothing left, older OUT.h5 " \
               "unchanged" % (sname, code)
        if older is None:
            rep.check(name, False, why)
            continue
        d = ctx.dir("signal-pass-" + sname)
        out = os.path.join(d, "out.h5")
        shutil.copy2(older, out)
        before = common.file_state(out)
        rc, err, early = signal_run(ctx, PASS_SLOW + ["-o", "out.h5"], d,
                                    sig, 1.0)
        problems = []
        if early:
            problems.append("the pass finished before the signal (exit %s)"
                            % rc)
        elif rc != code:
            problems.append("exit %s, expected %d" % (
                rc if rc is None or rc >= 0 else "killed by signal %d" % -rc,
                code))
        if not early and "interrupt" not in err.lower():
            problems.append("no message saying it was interrupted")
        if common.file_state(out) != before:
            problems.append("older out.h5 changed")
        if os.path.exists(out + ".partial"):
            problems.append("out.h5.partial left")
        rep.check(name, not problems, "; ".join(problems) +
                  (" (stderr: %s)" % common.tail(err, 2) if problems else ""))

    # SIGKILL of a single pass cannot be cleaned up after, but the older
    # out.h5 must stay as it was (the run writes out.h5.partial only)
    name = "SIGKILL: single pass leaves an older OUT.h5 unchanged"
    if older is None:
        rep.check(name, False, why)
    else:
        d = ctx.dir("signal-pass-SIGKILL")
        out = os.path.join(d, "out.h5")
        shutil.copy2(older, out)
        before = common.file_state(out)
        rc, err, early = signal_run(ctx, PASS_SLOW + ["-o", "out.h5"], d,
                                    signal.SIGKILL, 1.0)
        problems = []
        if early:
            problems.append("the pass finished before the signal (exit %s)"
                            % rc)
        if common.file_state(out) != before:
            problems.append("older out.h5 changed")
        # a new run afterwards succeeds despite the stale .partial
        rc2, so, err2, to = ctx.run(pass_short_args(ctx) + ["-o", "out.h5"],
                                    d)
        if rc2 != 0:
            problems.append("the next run with the stale out.h5.partial: " +
                            describe(rc2, err2, to))
        elif os.path.exists(out + ".partial"):
            problems.append("out.h5.partial left after the next run")
        rep.check(name, not problems, "; ".join(problems))

    # a lifecycle (5 s), signalled after 40 %, restarted
    ref, wall = reference(ctx, "life", life_args(ctx))
    for sig, sname, code in sigs:
        name = "%s: lifecycle exits %d, OUT.h5.partial restartable to the " \
               "uninterrupted result" % (sname, code)
        if ref is None:
            rep.check(name, False, wall)
            continue
        d = ctx.dir("signal-life-" + sname)
        out = os.path.join(d, "out.h5")
        part = out + ".partial"
        with_older = sig == signal.SIGINT
        if with_older:
            shutil.copy2(older, out)
        before = common.file_state(out)
        args = life_args(ctx) + ["-o", "out.h5"]
        rc, err, early = signal_run(ctx, args, d, sig, 0.4 * wall)
        problems = []
        if early:
            problems.append("finished before the signal (exit %s)" % rc)
        elif rc != code:
            problems.append("exit %s, expected %d" % (
                rc if rc is None or rc >= 0 else "killed by signal %d" % -rc,
                code))
        if not early and "interrupt" not in err.lower():
            problems.append("no message saying it was interrupted")
        if common.file_state(out) != before:
            problems.append("older out.h5 changed" if with_older
                            else "out.h5 created")
        if not os.path.exists(part):
            problems.append("no out.h5.partial")
        else:
            try:
                n, rows = common.snapshot_rows(part)
                bad = {k: v for k, v in rows.items() if v != n}
                if bad:
                    problems.append("partial rows %s vs cycle %d" % (bad, n))
            except Exception as e:
                problems.append("out.h5.partial not readable: %s" % (e,))
        if os.path.exists(part):
            # a restart with a different case must refuse and touch nothing
            st_part, st_out = common.file_state(part), common.file_state(out)
            rc3, so3, err3, to3 = ctx.run(
                args + ["--set", "vehicle.speed=160 km/h",
                        "--restart", "out.h5"], d)
            if rc3 != 2:
                problems.append("a restart with a different speed: %s, "
                                "expected exit 2" % describe(rc3, err3, to3))
            if common.file_state(part) != st_part or \
                    common.file_state(out) != st_out:
                problems.append("a refused restart (different speed) "
                                "changed out.h5.partial or out.h5")
        rc2, so, err2, to = ctx.run(args + ["--restart", "out.h5"], d)
        if rc2 != 0:
            problems.append("restart: " + describe(rc2, err2, to))
        elif not os.path.exists(out):
            problems.append("no out.h5 after the restart")
        else:
            if os.path.exists(part):
                problems.append("out.h5.partial left after the restart")
            diffs = common.compare_longterm(out, ref)
            if diffs:
                problems.append("differs from the uninterrupted run: " +
                                "; ".join(diffs[:6]))
            keep = os.path.join(ctx.dir("good"), "signal-%s.h5" % sname)
            shutil.copy2(out, keep)
            ctx.good_files.append(keep)
        rep.check(name, not problems, "; ".join(problems) +
                  (" (stderr: %s)" % common.tail(err, 2) if problems else ""))


# --- solver failure ----------------------------------------------------------

SOLVER_FAILURES = [
    # IDA with an extremely stiff Hertz spring: the integrator fails a few
    # microseconds into the pass (found by experiment)
    ("ida, hertz_stiffness = 1e14 N/m",
     ["--set", "solver.method=ida", "--set", "solver.contact=hertz",
      "--set", "vehicle.hertz_stiffness=1e14 N/m"]),
    ("ida, hertz_stiffness = 1e30 N/m",
     ["--set", "solver.method=ida", "--set", "solver.contact=hertz",
      "--set", "vehicle.hertz_stiffness=1e30 N/m"]),
    ("cvode, hertz_stiffness = 1e30 N/m",
     ["--set", "solver.method=cvode", "--set", "solver.contact=hertz",
      "--set", "vehicle.hertz_stiffness=1e30 N/m"]),
]

T_RE = re.compile(r"\bt = [-+]?[0-9.]+(e[-+]?[0-9]+)? s\b", re.I)
X_RE = re.compile(r"\bx = [-+]?[0-9.]+(e[-+]?[0-9]+)? m\b", re.I)


def test_solver(ctx):
    rep = ctx.rep
    older, why = reference(ctx, "pass-short", pass_short_args(ctx))
    for label, sets in SOLVER_FAILURES:
        for kind, base_args in (("single pass", pass_short_args(ctx)),
                                ("lifecycle", jumped_args(ctx))):
            name = "solver failure (%s, %s): exit 3 with t and x, nothing " \
                   "left, older OUT.h5 unchanged" % (label, kind)
            if older is None:
                rep.check(name, False, why)
                continue
            d = ctx.dir("solver-%d" % len(os.listdir(ctx.work)))
            out = os.path.join(d, "out.h5")
            shutil.copy2(older, out)
            before = common.file_state(out)
            rc, so, err, to = ctx.run(base_args + sets + ["-o", "out.h5"], d,
                                      60)
            msg = "\n".join(common.error_lines(err))
            problems = []
            if to:
                problems.append("timed out")
            elif common.crashed(rc):
                problems.append("crashed (exit %s)" % rc)
            elif rc != 3:
                problems.append("exit %s, expected 3" % rc)
            if len(common.error_lines(err)) != 1:
                problems.append("%d 'crossdyn: error:' lines" %
                                len(common.error_lines(err)))
            if not T_RE.search(msg):
                problems.append("message lacks 't = ... s'")
            if not X_RE.search(msg):
                problems.append("message lacks 'x = ... m'")
            if common.file_state(out) != before:
                problems.append("older out.h5 changed")
            if kind == "single pass" and os.path.exists(out + ".partial"):
                problems.append("out.h5.partial left")
            rep.check(name, not problems, "; ".join(problems) + " (" +
                      describe(rc, err, to) + ")" if problems else "")


# --- restart of a complete run; extension ------------------------------------

def test_restart(ctx):
    rep = ctx.rep
    d = ctx.dir("restart")
    out = os.path.join(d, "done.h5")
    args = jumped_args(ctx) + ["-o", "done.h5"]
    rc, so, err, to = ctx.run(args, d)
    name = "restart of a run already at its cycles: exit 0, says so, " \
           "changes nothing"
    if rc != 0:
        rep.check(name, False, "the first run: " + describe(rc, err, to))
        return
    ctx.good_files.append(out)
    before = common.file_state(out)
    time.sleep(0.02)
    rc, so, err, to = ctx.run([a for a in args if a != "--quiet"] +
                              ["--restart", "done.h5"], d)
    problems = []
    if rc != 0:
        problems.append(describe(rc, err, to))
    text = (so + err).lower()
    if not any(w in text for w in ("already", "complete", "nothing to do")):
        problems.append("does not say it is already complete (stdout: %s)"
                        % common.tail(so, 2))
    if common.file_state(out) != before:
        problems.append("done.h5 changed")
    if os.path.exists(out + ".partial"):
        problems.append("done.h5.partial created")
    rep.check(name, not problems, "; ".join(problems))

    name = "restart with a larger longterm.cycles extends the run"
    ext = os.path.join(d, "ext.h5")
    a1 = ["run", ctx.case, "--quiet", "--set", "longterm.cycles=1500",
          "-o", "ext.h5"]
    rc, so, err, to = ctx.run(a1, d)
    problems = []
    if rc != 0:
        problems.append("the first run: " + describe(rc, err, to))
    else:
        a2 = ["run", ctx.case, "--quiet", "--set", "longterm.cycles=3000",
              "-o", "ext.h5", "--restart", "ext.h5"]
        rc, so, err, to = ctx.run(a2, d)
        if rc != 0:
            problems.append(describe(rc, err, to))
        else:
            try:
                import h5py
                with h5py.File(ext, "r") as f:
                    last = float(f["longterm/cycle"][-1])
                if last != 3000:
                    problems.append("last cycle %g, expected 3000" % last)
                ctx.good_files.append(ext)
            except Exception as e:
                problems.append("cannot read ext.h5: %s" % (e,))
    rep.check(name, not problems, "; ".join(problems))


# --- case / rerun ------------------------------------------------------------

def test_rerun(ctx):
    rep = ctx.rep
    # a case with a geometry table next to it, run from its own directory,
    # rerun from another one
    cdir = ctx.dir("rerun-case")
    with open(ctx.case) as f:
        text = f.read()
    text = text.replace("dip_depth     = 3 mm",
                        "dip_depth     = 3 mm\ntable         = table.txt")
    with open(os.path.join(cdir, "c.ini"), "w") as f:
        f.write(text)
    with open(os.path.join(cdir, "table.txt"), "w") as f:
        f.write("# units: m mm\n" + "".join(
            "%g %g\n" % (x, 0.5 if 7 <= x <= 9 else 0.0)
            for x in range(0, 25)))
    other = ctx.dir("rerun-elsewhere")
    for label, sets in (("single pass", ["--set", "longterm.cycles=0"]),
                        ("lifecycle", [])):
        name = "case / rerun (%s): 'crossdyn case' prints the INI, rerun " \
               "from another directory is bit-identical" % label
        orig = os.path.join(cdir, "orig-%s.h5" % label.split()[0])
        rc, so, err, to = ctx.run(["run", "c.ini", "--quiet", "-o", orig] +
                                  sets, cdir)
        problems = []
        if rc != 0:
            rep.check(name, False, "the run: " + describe(rc, err, to))
            continue
        ctx.good_files.append(orig)
        rc, so, err, to = ctx.run(["case", orig], other)
        if rc != 0:
            problems.append("crossdyn case: " + describe(rc, err, to))
        elif "[track]" not in so or "dx" not in so:
            problems.append("crossdyn case printed no INI: %s" %
                            common.tail(so, 2))
        else:
            ini = os.path.join(other, "printed-%s.ini" % label.split()[0])
            with open(ini, "w") as f:
                f.write(so)
            rc, so2, err, to = ctx.run(["check", ini], other)
            if rc != 0:
                problems.append("the printed INI does not check: " +
                                describe(rc, err, to))
        new = os.path.join(other, "new-%s.h5" % label.split()[0])
        rc, so, err, to = ctx.run(["rerun", orig, "-o", new, "--quiet"],
                                  other)
        if rc != 0:
            problems.append("crossdyn rerun: " + describe(rc, err, to))
        elif not os.path.exists(new):
            problems.append("rerun wrote no file")
        else:
            ctx.good_files.append(new)
            diffs = common.compare_datasets_bitwise(
                orig, new, skip_prefixes=("input/case",))
            if diffs:
                problems.append("datasets differ: " + "; ".join(diffs[:6]))
        rep.check(name, not problems, "; ".join(problems))


# --- non-finite values -------------------------------------------------------

def test_nonfinite(ctx):
    rep = ctx.rep
    seen = set()
    for path in ctx.good_files:
        if path in seen or not os.path.exists(path):
            continue
        seen.add(path)
        name = "no NaN/inf in %s" % os.path.relpath(path, ctx.work)
        try:
            bad = common.h5_nonfinite(path)
        except Exception as e:
            bad = ["cannot read: %s" % (e,)]
        rep.check(name, not bad, "; ".join(bad[:6]))


GROUPS = ["enospc", "readonly", "kill", "signals", "solver", "restart",
          "rerun", "nonfinite"]


def main():
    argv = sys.argv[1:]
    opts = {}
    pos = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ("--seed", "--kills", "--only"):
            opts[a] = argv[i + 1]
            i += 2
            continue
        if a.startswith("--"):
            opts[a] = True
        else:
            pos.append(a)
        i += 1
    if len(pos) < 2:
        print(__doc__)
        return 2
    binary, src = os.path.abspath(pos[0]), os.path.abspath(pos[1])
    seed = int(opts.get("--seed", os.environ.get("XD_FAULT_SEED",
                                                 int(time.time()) % 100000)))
    n_kills = int(opts.get("--kills", 10))
    only = opts.get("--only")
    groups = only.split(",") if only else GROUPS
    work = tempfile.mkdtemp(prefix="xd-faults-")
    rep = Report()
    ctx = Ctx(binary, src, work, rep)
    print("faults: crossdyn %s, work dir %s, seed %d" % (binary, work, seed))
    try:
        for g in GROUPS:
            if g not in groups:
                continue
            t0 = time.monotonic()
            try:
                if g == "enospc":
                    test_enospc(ctx)
                elif g == "readonly":
                    test_readonly(ctx)
                elif g == "kill":
                    test_kill(ctx, seed, n_kills)
                elif g == "signals":
                    test_signals(ctx)
                elif g == "solver":
                    test_solver(ctx)
                elif g == "restart":
                    test_restart(ctx)
                elif g == "rerun":
                    test_rerun(ctx)
                elif g == "nonfinite":
                    test_nonfinite(ctx)
            except Exception as e:
                import traceback
                traceback.print_exc()
                rep.check("%s (test error)" % g, False, repr(e))
            print("     (%s: %.1f s)" % (g, time.monotonic() - t0))
    finally:
        if "--keep" not in opts:
            shutil.rmtree(work, ignore_errors=True)
        else:
            print("kept %s" % work)
    if rep.failures:
        print("\nfailing checks:")
        for n, d in rep.failures:
            print("  - %s: %s" % (n, d))
    print("%d passed, %d failed, %d skipped" % (rep.passed, rep.failed,
                                                rep.skipped))
    return 1 if rep.failed else 0


if __name__ == "__main__":
    sys.exit(main())
