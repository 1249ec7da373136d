#!/usr/bin/python3
"""Every label the repository cites is defined in docs/model-notes.md, the
map there names functions and tests that exist, and no file names a path of
the build machine.

Usage: test_labels.py [REPO] [--lint]

REPO defaults to the repository that holds this file. Exit 0 when every
check passes, 1 with one line per failure (FILE:LINE: what), 2 on bad usage.
--lint lists the citations that use a non-uniform form (a heuristic, to
review before editing) and always exits 0.

1. Citations (src/, include/, tests/, validation/, docs/, bench/, cases/,
   postprocess/, scripts/, README.md and the fuzz targets fuzz/*.c, fuzz/*.h;
   text files only: .c .h .py .md .ini .sh .txt .cmake and CMakeLists.txt;
   fuzz/corpus and fuzz/findings are data and are not read). Four kinds are
   recognised, as docs/model-notes.md ("How to cite") prescribes:
   - model items S1-S7, M1-M6, G1-G4, K1-K8, L1-L7 (letter S, M, G, K or L and a
     number; ranges such as K1-K8 are expanded):
     * anywhere after "model-notes" or "model-notes'"
       (`"eq. (31), model-notes G1"` in a C string counts), and
     * as bare tokens in comments and prose: C/C++ comments in .c and .h;
       comments and triple-quoted strings in .py; comments in .sh, .cmake,
       CMakeLists.txt and .ini (lines starting with ';' or '#'); every line
       of .md and .txt. Code outside comments is not read for bare tokens,
       so variable names such as a stiffness diagonal named after K are
       not citations.
   - paper equations: "eq. (n)" with the lists and ranges that follow it
     ("eq. (37), (50)", "eq. (44)-(50)"), anywhere, case-insensitive.
   - validation anchors: "anchor n", "anchors n-m", "validation-anchors n",
     "validation-anchors.md section n", anywhere.
   A citation fails unless docs/model-notes.md defines it: an item by a
   heading "### K7. ...", an anchor by a heading "### Anchor 1. ...", an
   equation by a row "| (45) | ..." of its equation index.

2. The map (docs/model-notes.md, section "Map: ..."): every row's label is
   defined; in the function and test columns every "`name`, ... (path)"
   group names an existing file that contains each name as a word. A
   column that starts with "none" is a gap, printed as a note, not a
   failure. Every item and anchor defined must have a row.

3. Paths (every file under REPO except .git, build directories (named build
   or build-*, or holding a CMakeCache.txt), __pycache__ and the top-level
   results/ of local runs; binary files, those with a NUL byte, are
   skipped: HDF5 outputs and PNGs record where they were made by design;
   this file is skipped because it spells the patterns). A line fails when
   - it names an absolute path under this machine's workspace or home
     directories (ABS_PATH below) after a character that cannot belong
     to a relative path (so a relative "docs/<dir>/x" does not match);
   - it cites the shared notes outside the repository (SHARED below);
   - it names a file under "/tmp/": allowed only for the directory itself
     ("/tmp", "/tmp/" followed by a space, a quote or the end of the
     line), a mkstemp/mkdtemp template (the name holds "XXXXXX"), or a line
     marked as an example (it contains "example" or "e.g."). Any other
     "/tmp/NAME" is a file of this machine: use mktemp, TMPDIR or the
     build directory.
   Paths such as /usr/bin/python3 or an install prefix under /opt are
   system locations, not this machine's, and are allowed.
"""
import io
import os
import re
import sys
import tokenize

ITEMS = "SGKLMB"
NOTES = os.path.join("docs", "model-notes.md")

CITE_ROOTS = ["src", "include", "tests", "validation", "docs", "bench",
              "cases", "postprocess", "scripts"]
CITE_FILES = ["README.md"]
TEXT_EXT = (".c", ".h", ".py", ".md", ".ini", ".sh", ".txt", ".cmake")

LABEL = re.compile(r"\b([SGKLMB])([0-9]+)\b(?:\s*-\s*([SGKLMB])?([0-9]+)\b)?")
AFTER_NOTES = re.compile(
    r"model-notes'?\s+((?:[SGKLMB][0-9]+(?:\s*-\s*[SGKLMB]?[0-9]+)?"
    r"(?:\s*(?:,|and)\s*(?=[SGKLMB][0-9]))?)+)")
EQ = re.compile(r"\beqs?\.\s*\(([0-9]+)\)((?:\s*(?:-|,|and|/)\s*\([0-9]+\))*)",
                re.I)
EQ_MORE = re.compile(r"(-|,|and|/)\s*\(([0-9]+)\)")
ANCHOR = re.compile(
    r"(?:\bvalidation-anchors(?:\.md)?(?:,?\s+sections?)?|\b[Aa]nchors?)"
    r"\s+([0-9]+)(?:\s*-\s*([0-9]+))?")

ABS_PATH = re.compile(r"(?<![\w.~-])/(?:work|home|root)/")
SHARED = re.compile(r"\.\./shared\b")
TMP = re.compile(r"(?<![\w.~-])/tmp/([^\s'\"`)\]>]*)")
EXAMPLE = re.compile(r"\bexample\b|\be\.g\.", re.I)


# ---- docs/model-notes.md ----------------------------------------------------

def read_notes(repo):
    """The items, anchors and equations defined, and the map's rows."""
    path = os.path.join(repo, NOTES)
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    items, anchors, eqs, rows = set(), set(), set(), []
    section = ""
    for i, line in enumerate(lines, 1):
        m = re.match(r"^(#{2,4})\s+(.*)", line)
        if m:
            head = m.group(2)
            if len(m.group(1)) == 2:
                section = head
            h = re.match(r"([SGKLMB][0-9]+)\.\s", head)
            if h:
                items.add(h.group(1))
            h = re.match(r"Anchor ([0-9]+)\.\s", head)
            if h:
                anchors.add(int(h.group(1)))
            continue
        if section.startswith("Equation index"):
            r = re.match(r"^\|\s*\(([0-9]+)\)\s*\|", line)
            if r:
                eqs.add(int(r.group(1)))
        elif section.startswith("Map"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if line.startswith("|") and len(cells) == 4 and \
                    not set(cells[0]) <= set("-: ") and cells[0] != "label":
                rows.append((i, cells))
    return items, anchors, eqs, rows


# ---- the text a file cites in ------------------------------------------------

def c_comments(text):
    """Per line (1-based), the text inside C and C++ comments."""
    out = {}
    i, n, line = 0, len(text), 1
    state = None  # None, "block", "line", '"', "'"
    while i < n:
        ch = text[i]
        nxt = text[i + 1] if i + 1 < n else ""
        if ch == "\n":
            line += 1
            if state == "line":
                state = None
            i += 1
            continue
        if state is None:
            if ch == "/" and nxt == "*":
                state, i = "block", i + 2
                continue
            if ch == "/" and nxt == "/":
                state, i = "line", i + 2
                continue
            if ch in "\"'":
                state = ch
            i += 1
        elif state in ("block", "line"):
            if state == "block" and ch == "*" and nxt == "/":
                state, i = None, i + 2
                out[line] = out.get(line, "") + " "
                continue
            out[line] = out.get(line, "") + ch
            i += 1
        else:  # inside a string or character literal
            if ch == "\\":
                i += 2
                continue
            if ch == state:
                state = None
            i += 1
    return out


def py_prose(text):
    """Per line, the comments and triple-quoted strings of a Python file."""
    out = {}
    try:
        toks = list(tokenize.generate_tokens(io.StringIO(text).readline))
    except (tokenize.TokenError, SyntaxError, IndentationError):
        return hash_comments(text)
    for t in toks:
        if t.type == tokenize.COMMENT or (
                t.type == tokenize.STRING and
                re.match(r"^[rbuRBU]*('''|\"\"\")", t.string)):
            for k, part in enumerate(t.string.split("\n")):
                ln = t.start[0] + k
                out[ln] = out.get(ln, "") + " " + part
    return out


def hash_comments(text):
    """Per line, the text from a '#' that starts a comment (at the start of
    the line or after white space: not the '#' of a shell ${#var})."""
    out = {}
    for i, line in enumerate(text.split("\n"), 1):
        m = re.search(r"(?:^|\s)#", line)
        if m:
            out[i] = line[m.end() - 1:]
    return out


def ini_comments(text):
    out = {}
    for i, line in enumerate(text.split("\n"), 1):
        if line.lstrip().startswith((";", "#")):
            out[i] = line
    return out


def prose(rel, text):
    if rel.endswith((".c", ".h")):
        return c_comments(text)
    if rel.endswith(".py"):
        return py_prose(text)
    if rel.endswith((".sh", ".cmake")) or os.path.basename(rel) == \
            "CMakeLists.txt":
        return hash_comments(text)
    if rel.endswith(".ini"):
        return ini_comments(text)
    return {i: line for i, line in enumerate(text.split("\n"), 1)}


def cite_files(repo):
    rels = list(CITE_FILES)
    for root in CITE_ROOTS:
        for d, dirs, files in os.walk(os.path.join(repo, root)):
            dirs[:] = sorted(x for x in dirs if x != "__pycache__")
            for f in sorted(files):
                rels.append(os.path.relpath(os.path.join(d, f), repo))
    fuzz = os.path.join(repo, "fuzz")
    if os.path.isdir(fuzz):
        rels += ["fuzz/" + f for f in sorted(os.listdir(fuzz))
                 if f.endswith((".c", ".h"))]
    return [r for r in rels
            if (r.endswith(TEXT_EXT) or os.path.basename(r) ==
                "CMakeLists.txt") and os.path.isfile(os.path.join(repo, r))]


def expand(first, last):
    """The numbers first..last of a range (just first when last is None)."""
    if last is None:
        return [first]
    if last < first or last - first > 60:
        return None
    return list(range(first, last + 1))


def label_range(m):
    """Labels of a LABEL match: K7, or K3-K5 expanded."""
    a, n = m.group(1), int(m.group(2))
    if m.group(4) is None:
        return [a + str(n)]
    b = m.group(3) or a
    if b != a:
        return [a + str(n), b + m.group(4)]
    nums = expand(n, int(m.group(4)))
    return [a + str(k) for k in nums] if nums else None


def citations(rel, text):
    """Yield (line, kind, label, where) for every citation in the file."""
    pro = prose(rel, text)
    for ln, line in enumerate(text.split("\n"), 1):
        for m in AFTER_NOTES.finditer(line):
            for lm in LABEL.finditer(m.group(1)):
                labs = label_range(lm)
                if labs is None:
                    yield ln, "range", lm.group(0), None
                    continue
                for lab in labs:
                    yield ln, "item", lab, None
        for m in EQ.finditer(line):
            nums = [int(m.group(1))]
            for sep, num in EQ_MORE.findall(m.group(2)):
                num = int(num)
                r = expand(nums[-1], num) if sep == "-" else None
                if sep == "-" and r is None:
                    yield ln, "range", m.group(0), None
                nums += r[1:] if r else [num]
            for num in nums:
                yield ln, "eq", num, None
        for m in ANCHOR.finditer(line):
            r = expand(int(m.group(1)),
                       int(m.group(2)) if m.group(2) else None)
            if r is None:
                yield ln, "range", m.group(0), None
                continue
            for num in r:
                yield ln, "anchor", num, None
        if ln in pro:
            for lm in LABEL.finditer(pro[ln]):
                labs = label_range(lm)
                if labs is None:
                    yield ln, "range", lm.group(0), None
                    continue
                for lab in labs:
                    yield ln, "item", lab, None


def check_citations(repo, items, anchors, eqs):
    fails, count = [], 0
    for rel in cite_files(repo):
        with open(os.path.join(repo, rel), "rb") as f:
            data = f.read()
        if b"\0" in data:
            continue
        text = data.decode("utf-8", errors="replace")
        seen = set()
        for ln, kind, lab, _ in citations(rel, text):
            count += 1
            key = (ln, kind, lab)
            if key in seen:
                continue
            seen.add(key)
            if kind == "item" and lab not in items:
                fails.append("%s:%d: %s is cited but not defined in %s "
                             "(a heading '### %s. ...')"
                             % (rel, ln, lab, NOTES, lab))
            elif kind == "eq" and lab not in eqs:
                fails.append("%s:%d: eq. (%d) is cited but not in the "
                             "equation index of %s" % (rel, ln, lab, NOTES))
            elif kind == "anchor" and lab not in anchors:
                fails.append("%s:%d: anchor %d is cited but not defined in "
                             "%s (a heading '### Anchor %d. ...')"
                             % (rel, ln, lab, NOTES, lab))
            elif kind == "range":
                fails.append("%s:%d: '%s' is not a valid range of labels"
                             % (rel, ln, lab))
    return fails, count


# ---- the map ---------------------------------------------------------------------

GROUP = re.compile(r"((?:`[^`]+`\s*,?\s*)*)\(([A-Za-z0-9_./-]+)\)")


def check_cell(repo, ln, label, col, cell, fails, gaps, cache):
    if cell.lower().startswith("none"):
        gaps.append("%s:%d: %s: %s column: %s" % (NOTES, ln, label, col, cell))
        return
    groups = [g for g in GROUP.finditer(cell) if "/" in g.group(2)]
    if not groups:
        fails.append("%s:%d: %s: the %s column names no (file)"
                     % (NOTES, ln, label, col))
        return
    for g in groups:
        rel = g.group(2)
        path = os.path.join(repo, rel)
        if not os.path.isfile(path):
            fails.append("%s:%d: %s: %s does not exist" % (NOTES, ln, label,
                                                           rel))
            continue
        if rel not in cache:
            with open(path, encoding="utf-8", errors="replace") as f:
                cache[rel] = f.read()
        for name in re.findall(r"`([^`]+)`", g.group(1)):
            if not re.search(r"\b%s\b" % re.escape(name), cache[rel]):
                fails.append("%s:%d: %s: `%s` is not in %s"
                             % (NOTES, ln, label, name, rel))


def check_map(repo, items, anchors, rows):
    fails, gaps, cache, have = [], [], {}, set()
    for ln, cells in rows:
        label = cells[0]
        m = re.match(r"^(?:([SGKLMB][0-9]+)|anchor ([0-9]+))$", label)
        if not m:
            fails.append("%s:%d: map row '%s': expected an item or 'anchor n'"
                         % (NOTES, ln, label))
            continue
        key = m.group(1) or int(m.group(2))
        if (m.group(1) and key not in items) or (m.group(2) and
                                                  key not in anchors):
            fails.append("%s:%d: map row %s is not defined above"
                         % (NOTES, ln, label))
        have.add(key)
        check_cell(repo, ln, label, "function", cells[2], fails, gaps, cache)
        check_cell(repo, ln, label, "test", cells[3], fails, gaps, cache)
    for key in sorted(items, key=lambda s: (ITEMS.index(s[0]), int(s[1:]))):
        if key not in have:
            fails.append("%s: %s has no row in the map" % (NOTES, key))
    for key in sorted(anchors):
        if key not in have:
            fails.append("%s: anchor %d has no row in the map" % (NOTES, key))
    return fails, gaps


# ---- paths -------------------------------------------------------------------

def is_build_dir(d, name, top):
    if name in (".git", "__pycache__"):
        return True
    if name == "build" or name.startswith("build-"):
        return True
    if top and name == "results":
        return True
    return os.path.isfile(os.path.join(d, name, "CMakeCache.txt"))


def check_paths(repo):
    fails, self_path = [], os.path.realpath(__file__)
    for d, dirs, files in os.walk(repo):
        top = os.path.realpath(d) == os.path.realpath(repo)
        dirs[:] = sorted(x for x in dirs if not is_build_dir(d, x, top))
        for f in sorted(files):
            path = os.path.join(d, f)
            if os.path.realpath(path) == self_path or os.path.islink(path):
                continue
            if top and f == ".git":  # a git worktree's pointer to its gitdir
                continue
            try:
                with open(path, "rb") as fh:
                    data = fh.read()
            except OSError as e:
                fails.append("%s: cannot read: %s" % (path, e))
                continue
            if b"\0" in data:
                continue
            rel = os.path.relpath(path, repo)
            text = data.decode("utf-8", errors="replace")
            for ln, line in enumerate(text.split("\n"), 1):
                if ABS_PATH.search(line):
                    fails.append("%s:%d: an absolute path of this machine: "
                                 "%s" % (rel, ln, line.strip()[:120]))
                if SHARED.search(line):
                    fails.append("%s:%d: cites the shared notes (outside the "
                                 "repository; cite docs/model-notes.md): %s"
                                 % (rel, ln, line.strip()[:120]))
                for m in TMP.finditer(line):
                    name = m.group(1)
                    if not name or "XXXXXX" in name or EXAMPLE.search(line):
                        continue
                    fails.append("%s:%d: a file under /tmp of this machine "
                                 "(use mktemp or TMPDIR, or mark an example "
                                 "with 'e.g.'): %s" % (rel, ln,
                                                      line.strip()[:120]))
    return fails


# ---- lint: non-uniform forms -------------------------------------------------

LINT = [
    (re.compile(r"\beq(?:\.\s*|\s+)[0-9]+\b(?:\s*-\s*[0-9]+)?"),
     "eq n without ()"),
    (re.compile(r"\beq\s+\("), "eq without the dot"),
    (re.compile(r"\bEq\.\s*\("), "Eq. capitalised"),
    (re.compile(r"\bequations?\s+\(?[0-9]+"), "equation n"),
]
BARE_EQ = re.compile(
    r"(?<![\w.'])\(([0-9]{1,2})(?:\)|,\s*[SGKLMB][0-9]|\s+with\b)")


def lint_hits(where):
    """The non-uniform forms in one line of text."""
    hits = []
    for rx, what in LINT:
        hits += ["%s: %s" % (what, m.group(0)) for m in rx.finditer(where)]
    for m in BARE_EQ.finditer(EQ.sub(" ", where)):
        if 1 <= int(m.group(1)) <= 50:
            hits.append("bare (n): %s" % m.group(0))
    return hits


def lint(repo):
    """A heuristic list (review it before editing): equation numbers not in
    the form eq. (n). In .c, .h and .py the whole line is read and each hit
    is marked [comment] or [code/string]; elsewhere comments and prose."""
    out = []
    me = os.path.relpath(os.path.realpath(__file__), os.path.realpath(repo))
    for rel in cite_files(repo):
        if rel in (NOTES, me):
            continue
        with open(os.path.join(repo, rel), "rb") as f:
            data = f.read()
        if b"\0" in data:
            continue
        text = data.decode("utf-8", errors="replace")
        pro = prose(rel, text)
        code = rel.endswith((".c", ".h", ".py"))
        for ln, line in enumerate(text.split("\n"), 1):
            if not code:
                out += ["%s:%d: %s" % (rel, ln, h)
                        for h in lint_hits(pro.get(ln, ""))]
                continue
            # the whole line: the key table of case_keys.c cites in strings
            in_comment = lint_hits(pro.get(ln, ""))
            for h in lint_hits(line):
                tag = "comment" if h in in_comment else "code/string"
                if h in in_comment:
                    in_comment.remove(h)
                out.append("%s:%d: [%s] %s" % (rel, ln, tag, h))
    return out


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    opts = [a for a in argv[1:] if a.startswith("--")]
    if len(args) > 1 or any(o != "--lint" for o in opts):
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    repo = args[0] if args else os.path.dirname(
        os.path.dirname(os.path.abspath(__file__)))
    if "--lint" in opts:
        for line in lint(repo):
            print(line)
        return 0
    items, anchors, eqs, rows = read_notes(repo)
    fails = []
    if not items or not eqs or not anchors or not rows:
        fails.append("%s: found %d items, %d anchors, %d equations, %d map "
                     "rows; expected all four kinds" % (NOTES, len(items),
                                                        len(anchors),
                                                        len(eqs), len(rows)))
    f1, n_cites = check_citations(repo, items, anchors, eqs)
    f2, gaps = check_map(repo, items, anchors, rows)
    f3 = check_paths(repo)
    fails += f1 + f2 + f3
    print("test_labels: %d items, %d anchors, %d equations defined; %d "
          "citations read; %d map rows" % (len(items), len(anchors), len(eqs),
                                           n_cites, len(rows)))
    for g in gaps:
        print("note: gap: " + g)
    for f in fails:
        print("FAIL: " + f)
    if fails:
        print("test_labels: %d failure(s)" % len(fails))
        return 1
    print("test_labels: OK")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
