#!/usr/bin/python3
"""Every documented command runs (issue #28 item 1).

Extracts the fenced shell blocks (```sh, ```bash, ```console) of README.md
and of every docs/*.md and runs them with bash, file by file in this order:
README.md, then docs/*.md sorted by name; within a file, its blocks in the
order they appear. Each file gets its own scratch directory, seeded with a
copy of the tracked tree (`git ls-files`), a fresh HOME inside it, and
`build/` holding links to the entries of the build tree (so `build/crossdyn`
and `build/bench/...` work as in a checkout, and what a block writes under
build/ stays in the scratch directory). The blocks of a file run in one bash
session, so a block may set up files, variables or a `cd` for the next.

A block runs command by command (a command is a line with its continuation
lines, or a compound such as a for loop: lines are joined until `bash -n`
accepts them; comment lines are not commands). The test fails on the first
command that exits non-zero, naming the file, the line and the command, and
also when a command
  - changes, removes or replaces a tracked file of the scratch copy (SHA-256
    of every tracked file before and after each command), or
  - changes or replaces a file an earlier command made (size, mtime, inode),
    unless its block names the file in an `overwrites` marker.
`crossdyn` is not on PATH from a build tree: PATH starts with a directory
whose `crossdyn` fails and says so, so a bare `crossdyn` in a block fails.

Markers: an HTML comment on the lines right before the fence,
    <!-- doc-test: ITEM[; ITEM]... -->
with ITEM one of
    slow                       run only by the slow test (--slow)
    skip (REASON)              never run here; the reason is required
    overwrites PATH... (WHY)   the block may change these files (or the files
                               under these directories) of earlier commands
In the fast run slow blocks are left out, so a block that needs a slow
block's files is slow too. The test prints how many blocks and commands it
ran, ran slow, left for the slow run and skipped (with the reasons).

usage: test_doc_commands.py CROSSDYN SOURCE_DIR WORKDIR [--slow] [FILE.md...]
(CROSSDYN: the built program; its directory is the build tree. FILE.md:
only these files, relative to SOURCE_DIR; default README.md and docs/*.md.)"""
import glob
import hashlib
import os
import re
import select
import shutil
import subprocess
import sys
import time

FENCE_LANGS = ("sh", "bash", "console")
MARKER_RE = re.compile(r"^\s*<!--\s*doc-test:\s*(.*?)\s*-->\s*$")
TIMEOUT_FAST = 600.0   # s per command
TIMEOUT_SLOW = 5400.0
TAIL = 40              # lines of a failing command's output to show


class DocFailure(Exception):
    pass


def fail(msg):
    print("FAIL:", msg, flush=True)
    sys.exit(1)


# ---------------------------------------------------------------- extraction

def parse_marker(text, where):
    """The items of a doc-test marker: {'slow': bool, 'skip': reason or None,
    'overwrites': [paths]}."""
    out = {"slow": False, "skip": None, "overwrites": []}
    items, depth, cur = [], 0, ""
    for ch in text:   # split at ';' outside parentheses (a reason may hold one)
        depth += (ch == "(") - (ch == ")")
        if ch == ";" and depth == 0:
            items.append(cur)
            cur = ""
        else:
            cur += ch
    items.append(cur)
    for item in (s.strip() for s in items):
        if not item:
            continue
        word, _, rest = item.partition(" ")
        rest = rest.strip()
        if word == "slow" and not rest:
            out["slow"] = True
        elif word == "skip":
            m = re.fullmatch(r"\((.+)\)", rest)
            if not m or not m.group(1).strip():
                raise DocFailure(f"{where}: 'skip' needs a reason: skip (REASON)")
            out["skip"] = m.group(1).strip()
        elif word == "overwrites":
            m = re.fullmatch(r"([^()]+?)\s*\((.+)\)", rest)
            if not m:
                raise DocFailure(f"{where}: 'overwrites' needs paths and a reason: "
                                 "overwrites PATH... (WHY)")
            out["overwrites"] += [os.path.normpath(p) for p in m.group(1).split()]
        else:
            raise DocFailure(f"{where}: unknown doc-test marker item {item!r}")
    return out


def blocks_of(path, rel):
    """The shell blocks of a Markdown file: dicts with line (1-based, of the
    first line inside the fence), lang, lines, marker."""
    with open(path) as f:
        lines = f.read().split("\n")
    out = []
    i = 0
    while i < len(lines):
        m = re.match(r"^(\s*)(```+|~~~+)\s*([\w+-]*)", lines[i])
        if not m:
            i += 1
            continue
        fence, lang = m.group(2), m.group(3).lower()
        j = i + 1
        while j < len(lines) and not lines[j].strip().startswith(fence):
            j += 1
        if j == len(lines):
            raise DocFailure(f"{rel}:{i + 1}: unterminated code fence")
        if lang in FENCE_LANGS:
            marker = {"slow": False, "skip": None, "overwrites": []}
            k = i - 1
            while k >= 0 and lines[k].strip().startswith("<!--"):
                mm = MARKER_RE.match(lines[k])
                if mm:
                    marker = parse_marker(mm.group(1), f"{rel}:{k + 1}")
                k -= 1
            out.append({"line": i + 2, "lang": lang, "lines": lines[i + 1:j],
                        "marker": marker})
        i = j + 1
    return out


def syntax_complete(text):
    r = subprocess.run(["bash", "-n"], input=text, text=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return r.returncode == 0


def commands_of(block, rel):
    """(line, text) for each command of a block."""
    src = block["lines"]
    if block["lang"] == "console":
        # only the prompt lines (and their continuations) are commands
        keep, cont = [], False
        for ln in src:
            if ln.startswith("$ "):
                keep.append(ln[2:])
                cont = ln.rstrip().endswith("\\")
            elif cont:
                keep.append(ln)
                cont = ln.rstrip().endswith("\\")
            else:
                keep.append("")
                cont = False
        src = keep
    cmds = []
    i = 0
    while i < len(src):
        s = src[i].strip()
        if not s or s.startswith("#"):
            i += 1
            continue
        j = i
        while True:
            text = "\n".join(src[i:j + 1])
            if not src[j].rstrip().endswith("\\") and syntax_complete(text + "\n"):
                break
            j += 1
            if j == len(src):
                raise DocFailure(f"{rel}:{block['line'] + i}: the command does not "
                                 f"end within its block: {src[i].strip()}")
        cmds.append((block["line"] + i, text))
        i = j + 1
    return cmds


# ---------------------------------------------------------------- the scratch tree

def tracked_files(src):
    r = subprocess.run(["git", "-C", src, "ls-files", "-z"], capture_output=True)
    if r.returncode != 0:
        fail(f"git ls-files in {src}: {r.stderr.decode().strip()}")
    return [p for p in r.stdout.decode().split("\0") if p]


def seed(src, scratch, tracked, build):
    if os.path.exists(scratch):
        shutil.rmtree(scratch)
    os.makedirs(scratch)
    for p in tracked:
        s = os.path.join(src, p)
        if not os.path.lexists(s):   # deleted in the work tree
            continue
        d = os.path.join(scratch, p)
        os.makedirs(os.path.dirname(d), exist_ok=True)
        shutil.copy2(s, d, follow_symlinks=False)
    b = os.path.join(scratch, "build")
    os.makedirs(b, exist_ok=True)
    for e in os.listdir(build):
        os.symlink(os.path.join(build, e), os.path.join(b, e))
    os.makedirs(os.path.join(scratch, "home"))


def hash_tracked(scratch, tracked):
    h = {}
    for p in tracked:
        f = os.path.join(scratch, p)
        try:
            with open(f, "rb") as fh:
                h[p] = hashlib.sha256(fh.read()).hexdigest()
        except FileNotFoundError:
            h[p] = None
        except IsADirectoryError:
            h[p] = "dir"
    return h


def stat_tree(scratch, tracked_set):
    """Untracked regular files (and symlinks) of the scratch tree, not those
    behind the build links: path -> (size, mtime_ns, inode)."""
    out = {}
    for root, dirs, files in os.walk(scratch):
        dirs[:] = [d for d in dirs if not os.path.islink(os.path.join(root, d))]
        for n in files:
            f = os.path.join(root, n)
            rel = os.path.relpath(f, scratch)
            if rel in tracked_set:
                continue
            st = os.lstat(f)
            out[rel] = (st.st_size, st.st_mtime_ns, st.st_ino)
    return out


def allowed(path, overwrites):
    return any(path == o or path.startswith(o.rstrip("/") + "/") for o in overwrites)


# ---------------------------------------------------------------- the bash session

class Session:
    def __init__(self, scratch, env, logdir):
        self.logdir = logdir
        self.n = 0
        self.p = subprocess.Popen(["bash", "--norc", "--noprofile"], cwd=scratch, env=env,
                                  stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True, bufsize=1,
                                  start_new_session=True)
        self.p.stdin.write("set -o pipefail\n")

    def run(self, text, timeout):
        self.n += 1
        script = os.path.join(self.logdir, f"cmd{self.n:03d}.sh")
        log = os.path.join(self.logdir, f"cmd{self.n:03d}.log")
        with open(script, "w") as f:
            f.write(text + "\n")
        self.p.stdin.write(f"source {script} </dev/null >{log} 2>&1; "
                           f"printf '__DOCTEST_RC %d\\n' $?\n")
        self.p.stdin.flush()
        t_end = time.monotonic() + timeout
        while True:
            left = t_end - time.monotonic()
            if left <= 0:
                self.close()
                return None, log
            r, _, _ = select.select([self.p.stdout], [], [], left)
            if not r:
                continue
            line = self.p.stdout.readline()
            if not line:
                return "the shell exited (a command ran `exit`?)", log
            if line.startswith("__DOCTEST_RC "):
                return int(line.split()[1]), log

    def close(self):
        if self.p.poll() is None:
            try:
                self.p.stdin.close()
            except OSError:
                pass
            try:
                self.p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(self.p.pid, 9)
                self.p.wait()


def tail(log):
    try:
        with open(log, errors="replace") as f:
            lines = f.read().splitlines()
    except FileNotFoundError:
        return ""
    return "\n".join("    | " + ln for ln in lines[-TAIL:])


# ---------------------------------------------------------------- main

def run_file(rel, src, work, build, cli_dir, tracked, slow, counts):
    blocks = blocks_of(os.path.join(src, rel), rel)
    todo = []
    for b in blocks:
        m = b["marker"]
        if m["skip"] is not None:
            counts["skipped"] += 1
            counts["skips"].append(f"{rel}:{b['line']}: {m['skip']}")
            continue
        if m["slow"] and not slow:
            counts["left"] += 1
            continue
        todo.append(b)
    if not todo:
        return
    name = re.sub(r"[^\w.-]", "_", rel)
    scratch = os.path.join(work, name, "tree")
    logdir = os.path.join(work, name, "logs")
    if os.path.exists(logdir):
        shutil.rmtree(logdir)
    os.makedirs(logdir)
    seed(src, scratch, tracked, build)
    shim = os.path.join(work, "shim")
    env = dict(os.environ)
    env["HOME"] = os.path.join(scratch, "home")
    env["PATH"] = shim + os.pathsep + env.get("PATH", "/usr/bin:/bin")
    env["MPLBACKEND"] = "Agg"
    env.pop("CROSSDYN_POSTPROCESS", None)
    tracked_set = set(tracked)
    hashes = hash_tracked(scratch, tracked)
    made = stat_tree(scratch, tracked_set)   # nothing yet but what seeding made
    sess = Session(scratch, env, logdir)
    try:
        for b in todo:
            m = b["marker"]
            for line, text in commands_of(b, rel):
                first = text.strip().splitlines()[0]
                shown = first + (" ..." if "\n" in text.strip() else "")
                print(f"  {rel}:{line}: {shown}", flush=True)
                t0 = time.monotonic()
                rc, log = sess.run(text, TIMEOUT_SLOW if m["slow"] else TIMEOUT_FAST)
                dt = time.monotonic() - t0
                where = f"{rel}:{line}: `{shown}`"
                if rc is None:
                    fail(f"{where}: no end after {dt:.0f} s (timeout)\n{tail(log)}")
                if isinstance(rc, str):
                    fail(f"{where}: {rc}\n{tail(log)}")
                if rc != 0:
                    fail(f"{where}: exit status {rc}\n{tail(log)}")
                h2 = hash_tracked(scratch, tracked)
                changed = [p for p in tracked if h2[p] != hashes[p]
                           and not allowed(p, m["overwrites"])]
                if changed:
                    fail(f"{where}: writes into tracked file(s) {', '.join(changed[:5])}")
                hashes = h2
                now = stat_tree(scratch, tracked_set)
                over = [p for p, st in made.items() if p in now and now[p] != st
                        and not allowed(p, m["overwrites"])]
                if over:
                    fail(f"{where}: overwrites {', '.join(sorted(over)[:5])}, made by "
                         "an earlier command (say so with an 'overwrites' marker, or "
                         "write elsewhere)")
                made = now
                print(f"    ok ({dt:.1f} s)", flush=True)
                counts["commands"] += 1
                counts["seconds"] += dt
            counts["slow" if m["slow"] else "ran"] += 1
    finally:
        sess.close()
    shutil.rmtree(scratch)   # passed: the logs stay, the tree goes


def main():
    args = sys.argv[1:]
    slow = "--slow" in args
    args = [a for a in args if a != "--slow"]
    if len(args) < 3:
        fail(__doc__.rsplit("usage: ", 1)[1])
    cli, src, work = (os.path.abspath(a) for a in args[:3])
    files = args[3:] or (["README.md"] + sorted(
        os.path.relpath(p, src) for p in glob.glob(os.path.join(src, "docs", "*.md"))))
    build = os.path.dirname(cli)
    if not os.access(cli, os.X_OK):
        fail(f"{cli}: not an executable")
    os.makedirs(work, exist_ok=True)
    shim = os.path.join(work, "shim")
    os.makedirs(shim, exist_ok=True)
    with open(os.path.join(shim, "crossdyn"), "w") as f:
        f.write("#!/bin/sh\necho 'crossdyn is not on PATH from a build tree: "
                "the docs write build/crossdyn' >&2\nexit 127\n")
    os.chmod(os.path.join(shim, "crossdyn"), 0o755)
    tracked = tracked_files(src)
    counts = {"ran": 0, "slow": 0, "left": 0, "skipped": 0, "skips": [],
              "commands": 0, "seconds": 0.0}
    print(f"doc commands ({'slow run: all blocks' if slow else 'fast run: slow blocks left out'})",
          flush=True)
    try:
        for rel in files:
            run_file(rel, src, work, build, os.path.dirname(cli), tracked, slow, counts)
    except DocFailure as e:
        fail(str(e))
    for s in counts["skips"]:
        print("  skipped", s)
    print(f"doc commands: ran {counts['ran']} blocks, ran {counts['slow']} slow blocks "
          f"({counts['commands']} commands, {counts['seconds']:.0f} s), left "
          f"{counts['left']} slow blocks for the slow run, skipped {counts['skipped']} blocks")
    print("PASS")


if __name__ == "__main__":
    main()
