#!/usr/bin/env python3
"""libcrossdyn.so exports its public API and nothing else (issue #14 item 4).

usage: test_exports.py LIBCROSSDYN.so SOURCE_DIR

`nm -D --defined-only` of the library must list exactly the names declared
XD_API in include/crossdyn/*.h: no private function of src/ (they are
hidden, -fvisibility=hidden), and no public declaration left without XD_API
or without a definition."""
import glob
import os
import re
import subprocess
import sys

lib, src = sys.argv[1], sys.argv[2]
out = subprocess.run(["nm", "-D", "--defined-only", lib], check=True,
                     capture_output=True, text=True).stdout
exported = {line.split()[-1] for line in out.splitlines() if line.strip()}
# ELF bookkeeping symbols that every shared library defines
exported -= {"_init", "_fini", "__bss_start", "_edata", "_end"}

decl = re.compile(r"^\s*(?:extern\s+)?(XD_API\s+)?[A-Za-z_][^;(){}]*?"
                  r"[\s*](xd_[a-z0-9_]+)\s*[(\[;]", re.M)
declared, unmarked = set(), set()
for h in sorted(glob.glob(os.path.join(src, "include", "crossdyn", "*.h"))):
    text = re.sub(r"/\*.*?\*/", " ", open(h).read(), flags=re.S)
    text = re.sub(r"^#.*?(?<!\\)$", " ", text, flags=re.M | re.S)
    text = re.sub(r"typedef[^;]*;", " ", text)
    text = re.sub(r"\bstruct\s+xd_\w+\s*;", " ", text)  # forward declarations
    for m in decl.finditer(text):
        (declared if m.group(1) else unmarked).add(m.group(2))

# declared in sweep.h but defined in crossdyn_mpi (a static library of its
# own, so that libcrossdyn does not link MPI; docs/sweeps.md)
in_mpi_lib = {n for n in declared if re.match(r"xd_sweep_(run_)?mpi", n)}
declared -= in_mpi_lib

bad = False
for name in sorted(exported - declared):
    print(f"exported but not a public XD_API declaration: {name}")
    bad = True
for name in sorted(declared - exported):
    print(f"declared XD_API but not exported (no definition?): {name}")
    bad = True
for name in sorted(unmarked - exported):
    print(f"public declaration without XD_API: {name}")
    bad = True
print(f"{len(exported)} exported symbols, {len(declared)} XD_API declarations")
sys.exit(1 if bad else 0)
