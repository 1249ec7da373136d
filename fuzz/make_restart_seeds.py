#!/usr/bin/python3
"""Write the seed corpus of fuzz_restart (fuzz/corpus/fuzz_restart/).

The bytes follow write_file() in fuzz/fuzz_restart.c, in order: a header
(nodes, rows, jumps), /mesh/x, the /longterm group byte, 10 fields,
8 scalars, the /longterm/jumps group byte, 7 jump datasets, the /input group
byte, /input/case, case_file, geometry_table, its sha256, the root
attributes case_name and history, and the cycle asked of
xd_output_read_snapshot (0: the last). A dataset is a shape byte (< 128: as
crossdyn writes it) and a values byte (< 160: plausible values); a string is
one kind byte (< 128: as crossdyn writes it). Input that runs out reads as
zero bytes, so the empty input is a complete, well-formed file. Run it again
after changing that layout: python3 fuzz/make_restart_seeds.py
"""
import os

GOOD = [0, 0]
SH = dict(absent=128, rank=129, rows=130, cols=131, fixed=132, int=133,
          string=134, group=135)
ST = dict(absent=128, fuzz=129, empty=130, long=131, fixed=132, array=133,
          int=134, group=135)


def seed(name, header, mesh=GOOD, lt=(0,), fields=None, scalars=None,
         jg=(0,), jumps=None, inp=(0,), case=(0,), case_file=(0,),
         table=(0,), sha=(0,), case_name=(0,), history=(0,)):
    fields = fields or [GOOD] * 10
    scalars = scalars or [GOOD] * 8
    jumps = jumps or [GOOD] * 7
    b = bytes(header) + bytes(mesh) + bytes(lt)
    for f in fields + scalars:
        b += bytes(f)
    b += bytes(jg)
    for j in jumps:
        b += bytes(j)
    for part in (inp, case, case_file, table, sha, case_name, history):
        b += bytes(part)
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                        "corpus", "fuzz_restart")
    os.makedirs(here, exist_ok=True)
    with open(os.path.join(here, name), "wb") as f:
        f.write(b.rstrip(b"\0"))  # trailing zeros are implied


def text(s):
    s = s.encode()
    return [len(s)] + list(s)


seed("empty", [])
seed("valid-6-nodes-3-rows-2-jumps", [5, 2, 2])
f = [GOOD] * 10
f[0] = [SH["rows"], 3, 0]
seed("settlement-rows-differ", [3, 1, 0], fields=f)
s = [GOOD] * 8
s[7] = [SH["int"], 0]
seed("cycle-as-int", [3, 2, 1], scalars=s)
seed("no-jumps-group", [4, 1, 0], jg=[230])
seed("no-input-group", [2, 0, 0], inp=[230])
seed("case-text-from-input", [2, 0, 0],
     case=[ST["fuzz"]] + text("[track]\nlength = 1 m\ndx = 0.5 m\n"))
seed("table-hash-wrong", [1, 1, 1], sha=[ST["fuzz"]] + text("0" * 64))
seed("case-fixed-length", [1, 0, 0], case=[ST["fixed"]])
seed("history-long", [2, 1, 1], history=[ST["long"]])
