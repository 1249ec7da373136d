#!/usr/bin/python3
"""The documented Python install, run verbatim (issue #28).

Reads the install lines from docs/python.md (the fenced block after the
marker INSTALL_MARKER), checks that README.md carries the same lines,
and runs them one by one with bash in a fresh temporary HOME (so
~/.venvs/crossdyn is a new venv with the system site packages, as
documented), from the top of a copy of the source tree's python/ folder
(so pip's in-tree build does not write into the checkout). Then, from a
directory outside both trees, the venv's python imports crossdyn (it must
come from the venv's site-packages) and opens a pass file made by the
built CLI with crossdyn.open. Any failing step fails the test; without
python3-venv (ensurepip) it fails with a message naming the package.

usage: test_python_install.py SOURCE_DIR CROSSDYN WORKDIR"""
import importlib.util
import os
import shutil
import subprocess
import sys

INSTALL_MARKER = "<!-- install lines: run verbatim by tests/test_python_install.py -->"


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def install_lines(doc):
    with open(doc) as f:
        text = f.read()
    if INSTALL_MARKER not in text:
        fail(f"{doc}: no marker {INSTALL_MARKER!r}")
    rest = text.split(INSTALL_MARKER, 1)[1].lstrip("\n")
    if not rest.startswith("```"):
        fail(f"{doc}: the marker is not followed by a fenced block")
    body = rest.split("\n", 1)[1].split("```", 1)[0]
    lines = [ln for ln in body.splitlines()
             if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        fail(f"{doc}: empty install block")
    return lines


def main():
    if len(sys.argv) != 4:
        fail(__doc__.rsplit("usage: ", 1)[1])
    src, cli, work = (os.path.abspath(a) for a in sys.argv[1:])
    if importlib.util.find_spec("ensurepip") is None:
        fail("python3-venv is not installed (no ensurepip for /usr/bin/python3): "
             "apt-get install python3-venv, or bash scripts/install-deps.sh")

    lines = install_lines(os.path.join(src, "docs", "python.md"))
    with open(os.path.join(src, "README.md")) as f:
        readme = f.read().splitlines()
    for ln in lines:
        if ln not in readme:
            fail(f"README.md lacks the documented install line: {ln}")
        if "--break-system-packages" in ln:
            fail(f"the documented line breaks the system packages: {ln}")

    shutil.rmtree(work, ignore_errors=True)
    home = os.path.join(work, "home")
    tree = os.path.join(work, "tree")
    outside = os.path.join(work, "outside")
    for d in (home, tree, outside):
        os.makedirs(d)
    shutil.copytree(os.path.join(src, "python"), os.path.join(tree, "python"),
                    ignore=shutil.ignore_patterns("build", "*.egg-info",
                                                  "__pycache__"))
    env = {k: v for k, v in os.environ.items()
           if not (k.startswith("PIP_") or k.startswith("PYTHON")
                   or k == "VIRTUAL_ENV")}
    env["HOME"] = home

    for ln in lines:
        print("$", ln, flush=True)
        r = subprocess.run(["bash", "-euo", "pipefail", "-c", ln], cwd=tree,
                           env=env)
        if r.returncode != 0:
            fail(f"documented line exited {r.returncode}: {ln}")

    venv = os.path.join(home, ".venvs", "crossdyn")
    py = os.path.join(venv, "bin", "python")
    if not os.access(py, os.X_OK):
        fail(f"the documented lines made no venv python at {py}")
    r = subprocess.run([py, "-m", "pip", "list"], env=env, cwd=outside,
                       capture_output=True, text=True)
    print(r.stdout)

    h5 = os.path.join(work, "x.h5")
    r = subprocess.run([cli, "run", os.path.join(src, "cases",
                                                 "paper-consistent.ini"),
                        "-o", h5, "--quiet"], cwd=work)
    if r.returncode != 0 or not os.path.isfile(h5):
        fail(f"crossdyn run exited {r.returncode}")

    check = f"""
import os, sys
import crossdyn
where = os.path.realpath(crossdyn.__file__)
site = os.path.realpath({os.path.join(venv, "lib")!r})
assert where.startswith(site + os.sep), "crossdyn imported from " + where
ds = crossdyn.open({h5!r})
assert "x" in ds.coords and len(ds.data_vars) > 0, ds
assert ds.attrs.get("file_attrs"), "no file_attrs"
print("crossdyn", crossdyn.__version__, "from", where)
print(ds)
"""
    r = subprocess.run([py, "-c", check], cwd=outside, env=env)
    if r.returncode != 0:
        fail(f"import crossdyn / crossdyn.open in the venv exited {r.returncode}")
    print("OK")


if __name__ == "__main__":
    main()
