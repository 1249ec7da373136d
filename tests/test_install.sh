#!/usr/bin/env bash
# The install as a user gets it (issue #14 item 4): `cmake --install` into a
# fresh prefix, then from there only:
#   - bin/crossdyn starts (RUNPATH relative to itself), runs a case of
#     share/crossdyn/cases, and uses share/crossdyn/postprocess (a stub
#     script proves the installed copy is the one run, not the source tree's)
#   - the installed plot scripts import the installed crossdyn package
#     (share/crossdyn/python) and draw a figure
#   - the prefix moved elsewhere still works (nothing absolute)
#   - a downstream CMake project: find_package(crossdyn), crossdyn::crossdyn
#   - a downstream pkg-config build: cc ... $(pkg-config --cflags --libs)
#   - the man page (help2man) and the bash completion
# usage: test_install.sh BUILD_DIR SOURCE_DIR CMAKE
set -euo pipefail
build=$1 src=$2 cmake=$3
tmp=$(mktemp -d "${TMPDIR:-/tmp}/xd-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "test_install: FAIL: $*" >&2; exit 1; }

"$cmake" --install "$build" --prefix "$tmp/p" >/dev/null
mv "$tmp/p" "$tmp/moved"           # relocatable: nothing names the prefix
pfx=$tmp/moved
exe=$pfx/bin/crossdyn
[ -x "$exe" ] || fail "no bin/crossdyn"
runpath=$(readelf -d "$exe" | sed -n 's/.*(RUNPATH).*\[\(.*\)\]/\1/p')
case "$runpath" in \$ORIGIN/*) ;; *) fail "RUNPATH '$runpath' is not relative to \$ORIGIN" ;; esac
"$exe" --version | grep -q '^crossdyn ' || fail "crossdyn --version"

libdir=$(dirname "$(find "$pfx" -name 'libcrossdyn.so' | head -1)")
[ -n "$libdir" ] || fail "no libcrossdyn.so"
[ -f "$libdir/pkgconfig/crossdyn.pc" ] || fail "no crossdyn.pc beside the library"
[ -f "$libdir/cmake/crossdyn/crossdynConfig.cmake" ] || fail "no crossdynConfig.cmake"
share=$pfx/share/crossdyn
[ -f "$share/cases/paper-consistent.ini" ] || fail "no installed cases"
[ -f "$share/postprocess/plot_pass.py" ] || fail "no installed postprocess scripts"

cd "$tmp"
"$exe" run "$share/cases/straight.ini" --output="$tmp/a.h5" --quiet
[ -f a.h5 ] || fail "crossdyn run --output= wrote no file"
# the installed plot_compare.py, replaced by a stub that leaves its mark
printf 'import sys\nopen(sys.argv[3], "w").write("installed script")\n' \
  >"$share/postprocess/plot_compare.py"
env -u CROSSDYN_POSTPROCESS "$exe" compare a.h5 a.h5 -o cmp.h5 >/dev/null
grep -q "installed script" cmp.png 2>/dev/null \
  || fail "compare did not run the installed postprocess/plot_compare.py"

# the installed figure scripts use the installed crossdyn package
# (share/crossdyn/python), not the source tree's or a pip-installed one
pkg=$(env -u PYTHONPATH /usr/bin/python3 -c 'import sys; sys.path.insert(0, sys.argv[1])
import xdplot, crossdyn; print(crossdyn.__file__)' "$share/postprocess")
[ "$pkg" = "$share/python/crossdyn/__init__.py" ] \
  || fail "the installed scripts import crossdyn from '$pkg'"
env -u PYTHONPATH /usr/bin/python3 "$share/postprocess/plot_pass.py" a.h5 \
  --outdir figs --format svg >/dev/null || fail "installed plot_pass.py"
[ -s figs/a_contact_force.svg ] || fail "installed plot_pass.py wrote no SVG"

# downstream CMake project
"$cmake" -S "$src/tests/install/cmake" -B "$tmp/ds-cmake" \
  -DCMAKE_PREFIX_PATH="$pfx" >/dev/null
"$cmake" --build "$tmp/ds-cmake" >/dev/null
"$tmp/ds-cmake/downstream" | grep -q 'nodes' || fail "downstream (CMake)"

# downstream pkg-config build
export PKG_CONFIG_PATH=$libdir/pkgconfig
cc -std=c11 -Wall -Wextra -Werror "$src/tests/install/downstream.c" \
   $(pkg-config --cflags --libs crossdyn) -lm \
   -Wl,-rpath,"$(pkg-config --variable=libdir crossdyn)" -o ds-pc
./ds-pc | grep -q 'nodes' || fail "downstream (pkg-config)"

# the man page and the bash completion
man1=$pfx/share/man/man1/crossdyn.1
[ -f "$man1" ] || fail "no share/man/man1/crossdyn.1"
grep -q '^\.SH COMMANDS' "$man1" || fail "the man page has no COMMANDS section"
comp=$pfx/share/bash-completion/completions/crossdyn
[ -f "$comp" ] || fail "no bash completion"
got=$(PATH=$pfx/bin:$PATH bash -c '
  source "$1"
  COMP_WORDS=(crossdyn ru); COMP_CWORD=1; _crossdyn; echo "${COMPREPLY[*]}"
  COMP_WORDS=(crossdyn run --set track.bed_v); COMP_CWORD=3; _crossdyn; echo "${COMPREPLY[*]}"
  COMP_WORDS=(crossdyn run --set track.boundary=c); COMP_CWORD=3; _crossdyn; echo "${COMPREPLY[*]}"
  COMP_WORDS=(crossdyn run --ou); COMP_CWORD=2; _crossdyn; echo "${COMPREPLY[*]}"' _ "$comp")
[ "$got" = "$(printf 'run\ntrack.bed_viscosity=\ntrack.boundary=clamped\n--output')" ] \
  || fail "bash completion gave: $got"
echo "test_install: ok ($pfx)"
