#!/usr/bin/python3
"""Table-driven bad-input test of the crossdyn program (tests/faults/README.md).

usage: /usr/bin/python3 tests/faults/bad_inputs.py CROSSDYN SOURCE_DIR
           [--keep] [--only SUBSTRING] [--list]

One row per input class. Each row runs in a fresh temporary directory that
holds `case.ini` (cases/validation-longterm-short.ini, modified per row) and
whatever else the row needs, and asserts:
  - exit code 2 (a timeout of 60 s is a failure);
  - exactly one stderr line starting 'crossdyn: error: ' and no other
    'crossdyn:' line except warnings;
  - that line contains every expected word of the row (case-insensitive; a
    tuple lists alternatives, any one will do);
  - nothing written: the directory holds exactly the files it held before,
    each byte-identical with the same mtime (this covers out.h5,
    out.h5.partial, the case file, the geometry table, a restart file and an
    older good out.h5 where the row has one), plus any extra path the row
    names (e.g. /tmp.partial).
Prints one line per row, then 'N passed, N failed'; exits 1 if any failed.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

TIMEOUT = 60.0


# --- editing the base case text -------------------------------------------

def _sections(text):
    """List of (section or None, [lines]) in order."""
    out = [(None, [])]
    for line in text.splitlines(True):
        m = re.match(r"\[([^\]]+)\]\s*$", line)
        if m:
            out.append((m.group(1), [line]))
        else:
            out[-1][1].append(line)
    return out


def _join(secs):
    return "".join("".join(lines) for _, lines in secs)


def kv(section, key, value):
    """Set key = value in [section] (replacing the line, else appending)."""
    def f(text):
        secs = _sections(text)
        for name, lines in secs:
            if name == section:
                for i, l in enumerate(lines):
                    if re.match(r"\s*%s\s*=" % re.escape(key), l):
                        lines[i] = "%s = %s\n" % (key, value)
                        return _join(secs)
                # append after the last non-blank line of the section
                j = len(lines)
                while j > 1 and not lines[j - 1].strip():
                    j -= 1
                lines.insert(j, "%s = %s\n" % (key, value))
                return _join(secs)
        t = _join(secs)
        if not t.endswith("\n"):
            t += "\n"
        return t + "\n[%s]\n%s = %s\n" % (section, key, value)
    return f


def delk(section, key):
    def f(text):
        secs = _sections(text)
        for name, lines in secs:
            if name == section:
                lines[:] = [l for l in lines
                            if not re.match(r"\s*%s\s*=" % re.escape(key), l)]
        return _join(secs)
    return f


def after(section, key, raw):
    """Insert the raw line (no newline added) after key's line in [section]."""
    def f(text):
        secs = _sections(text)
        for name, lines in secs:
            if name == section:
                for i, l in enumerate(lines):
                    if re.match(r"\s*%s\s*=" % re.escape(key), l):
                        lines.insert(i + 1, raw)
                        return _join(secs)
        raise KeyError((section, key))
    return f


def top(raw):
    return lambda text: raw + text


def append(raw):
    return lambda text: text + ("" if text.endswith("\n") else "\n") + raw


def chain(*fs):
    def f(text):
        for g in fs:
            text = g(text)
        return text
    return f


def table(lines, units="# units: m mm\n"):
    return units + "".join(l + "\n" for l in lines)


GOOD_TABLE = ["%g 0" % x for x in range(0, 25)]
WITH_TABLE = kv("geometry", "table", "table.txt")


# --- the rows ----------------------------------------------------------------

class Row:
    def __init__(self, name, sets=(), case=None, args=None, expect=(),
                 files=None, old_out=False, absent=(), setup=None,
                 line_of=None, no_case=False):
        self.name = name
        self.sets = list(sets)
        self.case = case            # function text -> text, or None (base)
        self.args = args            # full argument list (after the binary)
        self.expect = list(expect)  # str or tuple of alternatives
        self.files = files or {}    # name -> str or bytes
        self.old_out = old_out      # an older good out.h5 in the directory
        self.absent = list(absent)  # absolute paths that must not exist after
        self.setup = setup          # function(dir, binary) before the run
        self.line_of = line_of      # marker whose line number {line} expands
        self.no_case = no_case      # no case.ini in the directory

    def argv(self):
        if self.args is not None:
            a = list(self.args)
        else:
            a = ["run", "case.ini", "-o", "out.h5"]
        for s in self.sets:
            a += ["--set", s]
        return common.with_paper(a) if a[:1] != ["run"] else a


def S(name, set_, expect, **kw):
    """A --set row: expects '--set' and the words given."""
    return Row(name, sets=[set_], expect=["--set"] + list(expect), **kw)


def F(name, case, expect, **kw):
    """A case-file row: expects the file name 'case.ini' and the words."""
    return Row(name, case=case, expect=["case.ini"] + list(expect), **kw)


LINE = ("case.ini:{line}", "line {line}")


def restart_setup(extra_sets=()):
    def f(d, binary):
        rc, out, err, to = common.run(
            [binary, "run", "case.ini", "-o", "life.h5", "--quiet",
             "--set", "longterm.cycles=200"] +
            sum((["--set", s] for s in extra_sets), []), d, TIMEOUT)
        if rc != 0:
            raise RuntimeError("setup run failed (rc %s): %s"
                               % (rc, common.tail(err)))
    return f


def damaged_restart(ds, value, row=2, partial=False):
    """life.h5 (200 cycles) with /longterm/<ds>[row] set to value, or (value
    None) bytes of its chunk `row` overwritten so that it does not decode;
    partial: renamed life.h5.partial (a stopped run's file)."""
    def f(d, binary):
        restart_setup()(d, binary)
        import h5py
        path = os.path.join(d, "life.h5")
        with h5py.File(path, "r+") as h:
            x = h["longterm/" + ds]
            if value is None:
                off = x.id.get_chunk_info(row).byte_offset
            else:
                a = x[...]
                if a.ndim == 2:
                    a[row, a.shape[1] // 2] = value
                else:
                    a[row] = value
                x[...] = a
        if value is None:
            with open(path, "r+b") as fh:
                fh.seek(off + 16)
                fh.write(b"\xde\xad\xbe\xef" * 4)
        if partial:
            os.rename(path, path + ".partial")
    return f


ROWS = [
    # sections and keys
    F("unknown section (file)", append("[trak]\ndx = 50 mm\n"), ["trak"]),
    S("unknown section (--set)", "trak.dx=50 mm", ["trak"]),
    F("unknown key with did-you-mean (file)",
      after("track", "dx", "lenght = 24 m\n"),
      ["[track]", "lenght", "did you mean", "length"]),
    S("unknown key with did-you-mean (--set)", "vehicle.sped=100 km/h",
      ["[vehicle]", "sped", "did you mean", "speed"]),
    F("key outside any section", top("length = 24 m\n"), ["length", LINE],
      line_of="length = 24 m"),
    F("duplicate key", after("track", "dx", "dx = 25 mm\n"),
      ["[track]", "dx"]),
    F("duplicate key in a repeated section",
      append("[track]\ndx = 25 mm\n"), ["[track]", "dx"]),
    F("INI syntax error (line without '=')",
      after("track", "dx", "this line has no equals sign\n"), [LINE],
      line_of="this line has no equals sign", old_out=True),
    F("INI syntax error (unterminated section header)",
      append("[solver\nmethod = ida\n"), [LINE], line_of="[solver"),
    F("indented continuation line", after("track", "dx", "    60 mm\n"),
      ["[track]", "dx"]),
    F("over-long line (key line)",
      after("vehicle", "speed", "x_start = 2 m ;" + "x" * 300 + "\n"),
      [LINE], line_of="x_start = 2 m ;"),
    F("over-long line (comment)",
      top("; " + "c" * 400 + "\n"), [LINE], line_of="; ccc"),
    F("NUL byte in the case",
      after("track", "dx", "bed_viscosity = 1.67e-4\0 kN*s/mm^2\n"), []),
    Row("missing case file", args=["run", "nothere.ini", "-o", "out.h5"],
        expect=["nothere.ini"]),
    Row("case path is a directory", args=["run", "adir", "-o", "out.h5"],
        expect=["adir"], setup=lambda d, b: os.mkdir(os.path.join(d, "adir"))),
    F("missing required key (track.dx)", delk("track", "dx"),
      ["[track]", "dx"]),
    F("missing required key (geometry.nose_position)",
      delk("geometry", "nose_position"), ["[geometry]", "nose_position"]),
    S("empty value via --set", "track.dx=", ["[track]", "dx"]),
    S("blank value via --set", "vehicle.speed=   ", ["[vehicle]", "speed"]),
    F("empty value in the file", kv("track", "dx", ""), ["[track]", "dx"]),
    S("--set without '='", "track.dx", ["track.dx"]),
    S("--set without '.'", "dx=50 mm", ["dx"]),
    S("--set with an empty section", ".dx=50 mm", ["dx"]),
    Row("--set without its argument", args=["run", "case.ini", "-o",
                                             "out.h5", "--set"],
        expect=["--set"]),
    Row("unknown option", args=["run", "case.ini", "-o", "out.h5",
                                "--frobnicate"], expect=["--frobnicate"]),
    Row("unknown command", args=["frobnicate", "case.ini"],
        expect=["frobnicate"]),
    Row("two case files", args=["run", "case.ini", "case2.ini", "-o",
                                "out.h5"], expect=["case2.ini"],
        files={"case2.ini": None}),
    Row("-o without its argument", args=["run", "case.ini", "-o"],
        expect=["-o"]),

    S("section in capitals (--set)", "Track.dx=50 mm", ["Track"]),
    F("section in capitals (file)",
      lambda t: t.replace("[track]", "[Track]"), ["Track"]),
    F("empty case file", lambda t: "", [("[track]", "[vehicle]",
                                         "[geometry]")]),
    Row("an HDF5 file given as the case",
        args=["run", "out.h5", "-o", "new.h5"], expect=["out.h5"],
        old_out=True),
    Row("empty -o", args=["run", "case.ini", "-o", ""], expect=["-o"]),
    F("comment glued to the value (no blank before ';')",
      kv("track", "dx", "50 mm;comment"), ["[track]", "dx"]),
    F("non-UTF-8 byte in a value",
      lambda t: t.encode().replace(b"dx                = 50 mm",
                                   b"dx                = 50 mm\xff"),
      ["[track]", "dx"]),

    # units
    S("unit of the wrong dimension (--set)", "track.dx=5 kN",
      ["[track]", "dx"]),
    F("unit of the wrong dimension (file)",
      kv("track", "bed_stiffness", "0.016 kN/mm"),
      ["[track]", "bed_stiffness"], old_out=True),
    S("unit that does not parse", "track.dx=50 furlongs/fortnight^",
      ["[track]", "dx"]),
    S("unit that does not parse (foo)", "vehicle.speed=100 foo",
      ["[vehicle]", "speed"]),
    S("number without a unit", "track.dx=50", ["[track]", "dx"]),
    F("number without a unit (file)", kv("vehicle", "wheel_load", "100000"),
      ["[vehicle]", "wheel_load"]),
    S("unit where none is allowed (rtol)", "solver.rtol=1e-6 m",
      ["[solver]", "rtol"]),
    S("unit where none is allowed (every)", "output.every=1 s",
      ["[output]", "every"]),
    S("unit where none is allowed (wear_cycles)",
      "geometry.wear_cycles=10 cycle", ["[geometry]", "wear_cycles"]),
    S("cycle unit (mm/cycle)", "geometry.wear_rate=1e-6 mm/cycle",
      ["[geometry]", "wear_rate"]),
    S("angle unit (m/rad)", "geometry.dip_depth=3 mm/rad",
      ["[geometry]", "dip_depth"]),
    S("angle unit (deg)", "vehicle.speed=100 km/h/deg",
      ["[vehicle]", "speed"]),
    S("fractional exponent m^1.5", "track.dx=100 mm^1.5", ["[track]", "dx"]),
    S("fractional exponent (bending_stiffness)",
      "track.bending_stiffness=2.44e10 kN*mm^2.0001",
      ["[track]", "bending_stiffness"]),
    S("hex float 0x28 m", "track.dx=0x28 m", ["[track]", "dx"]),
    S("hex float that would be valid (0x18 m)", "track.length=0x18 m",
      ["[track]", "length"]),
    S("hex float that would be valid (0x2p0 m)", "vehicle.x_start=0x2p0 m",
      ["[vehicle]", "x_start"]),
    S("nan m", "track.dx=nan m", ["[track]", "dx"]),
    S("NaN m (capitals)", "vehicle.x_end=NaN m", ["[vehicle]", "x_end"]),
    S("inf m", "track.length=inf m", ["[track]", "length"]),
    S("-inf m", "geometry.dip_depth=-inf m", ["[geometry]", "dip_depth"]),
    S("infinity km/h", "vehicle.speed=infinity km/h", ["[vehicle]", "speed"]),
    F("nan in the file", kv("vehicle", "wheel_load", "nan kN"),
      ["[vehicle]", "wheel_load"], old_out=True),
    S("nan as a plain number", "solver.rtol=nan", ["[solver]", "rtol"]),
    S("inf as a plain number", "vehicle.suspension_damping_ratio=inf",
      ["[vehicle]", "suspension_damping_ratio"]),

    # values that overflow (or underflow) SI
    S("overflow bed_stiffness 1e300 kN/mm^2",
      "track.bed_stiffness=1e300 kN/mm^2", ["[track]", "bed_stiffness"]),
    S("overflow wheel_load 1e300 kN", "vehicle.wheel_load=1e300 kN",
      ["[vehicle]", "wheel_load"]),
    S("overflow speed 1e300 km/h", "vehicle.speed=1e300 km/h",
      ["[vehicle]", "speed"]),
    S("overflow mass_per_length 1e300 kg/mm",
      "track.mass_per_length=1e300 kg/mm", ["[track]", "mass_per_length"]),
    S("underflow dip_length 1e-300 m", "geometry.dip_length=1e-300 m",
      ["[geometry]", "dip_length"]),
    S("overflow 1e400 (strtod range)", "track.bending_stiffness=1e400 N*m^2",
      ["[track]", "bending_stiffness"]),
    S("1e300 with units (bed_viscosity)",
      "track.bed_viscosity=1e300 kN*s/mm^2", ["[track]", "bed_viscosity"]),
    S("1e300 (dip_depth)", "geometry.dip_depth=1e300 m",
      ["[geometry]", "dip_depth"], old_out=True),

    S("1e300 (axle_load)", "settlement.axle_load=1e300 t",
      ["[settlement]", "axle_load"]),
    S("1e300 (gravity)", "vehicle.gravity=1e300 m/s^2",
      ["[vehicle]", "gravity"]),
    S("1e300 (atol)", "solver.atol=1e300 m", ["[solver]", "atol"]),
    S("1e300 (wear_cycles)", "geometry.wear_cycles=1e300",
      ["[geometry]", "wear_cycles"]),
    S("1e300 (snapshots)", "longterm.snapshots=1e300",
      ["[longterm]", "snapshots"]),
    S("integer beyond 64 bits (every)", "output.every=99999999999999999999",
      ["[output]", "every"]),

    # signs and ranges
    S("negative speed", "vehicle.speed=-100 km/h", ["[vehicle]", "speed"]),
    S("negative dx", "track.dx=-50 mm", ["[track]", "dx"]),
    S("zero speed", "vehicle.speed=0 km/h", ["[vehicle]", "speed"]),
    S("zero mass_per_length", "track.mass_per_length=0 kg/m",
      ["[track]", "mass_per_length"]),
    S("negative unsprung_mass", "vehicle.unsprung_mass=-1 kg",
      ["[vehicle]", "unsprung_mass"]),
    S("negative bed_viscosity", "track.bed_viscosity=-1 N*s/m^2",
      ["[track]", "bed_viscosity"]),
    S("zero rtol", "solver.rtol=0", ["[solver]", "rtol"]),
    S("negative atol", "solver.atol=-1e-9 m", ["[solver]", "atol"]),
    S("negative suspension_frequency", "vehicle.suspension_frequency=-1 Hz",
      ["[vehicle]", "suspension_frequency"]),
    S("viscoplastic_constant out of [-1, 0]",
      "settlement.viscoplastic_constant=0.5",
      ["[settlement]", "viscoplastic_constant"]),
    S("unknown settlement law", "settlement.law=hooke",
      ["[settlement]", "law"]),
    S("negative sato_alpha", "settlement.sato_alpha=-1e-4",
      ["[settlement]", "sato_alpha"]),
    S("zero plastic_cycles", "settlement.plastic_cycles=0",
      ["[settlement]", "plastic_cycles"]),
    S("varandas_reference_cycles below 1",
      "settlement.varandas_reference_cycles=0.5",
      ["[settlement]", "varandas_reference_cycles"]),
    S("negative li_selig_strength", "settlement.li_selig_strength=-1 kPa",
      ["[settlement]", "li_selig_strength"]),
    S("max_order 9", "solver.max_order=9", ["[solver]", "max_order"]),
    S("max_order 0", "solver.max_order=0", ["[solver]", "max_order"]),
    S("output.every 0", "output.every=0", ["[output]", "every"]),
    S("output.every -1", "output.every=-1", ["[output]", "every"]),
    S("output.every huge", "output.every=1e30", ["[output]", "every"]),
    S("not an integer (every 1.5)", "output.every=1.5", ["[output]", "every"]),
    S("not an integer (max_order two)", "solver.max_order=two",
      ["[solver]", "max_order"]),
    S("not a count (wear_cycles abc)", "geometry.wear_cycles=abc",
      ["[geometry]", "wear_cycles"]),
    S("not an integer (snapshots 2.5)", "longterm.snapshots=2.5",
      ["[longterm]", "snapshots"]),
    S("trailing junk after a number", "solver.rtol=1e-6x",
      ["[solver]", "rtol"]),

    # words
    S("unknown enum word (method rk4)", "solver.method=rk4",
      ["[solver]", "method", "rk4"]),
    S("unknown enum word (boundary free)", "track.boundary=free",
      ["[track]", "boundary"]),
    S("unknown enum word (contact soft)", "solver.contact=soft",
      ["[solver]", "contact"]),
    S("unknown enum word (cycle_jump maybe)", "longterm.cycle_jump=maybe",
      ["[longterm]", "cycle_jump"]),

    # grid and steps
    S("dx not dividing length", "track.dx=7 mm", ["[track]", "dx"],
      old_out=True),
    S("one cell only", "track.dx=24 m", ["[track]", "dx"]),
    S("too many cells (dx 1e-9 m)", "track.dx=1e-9 m", ["[track]", "dx"]),
    Row("too many cells (length 1e300 m)",
        sets=["track.length=1e300 m"], expect=["--set", "[track]", "length"]),
    Row("too many cells (length 1e6 m with dx 50 mm)",
        sets=["track.length=1e6 m"],
        expect=[("--set", "case.ini"), "[track]"]),
    S("too many steps (dt 1e-300 s)", "solver.dt=1e-300 s",
      ["[solver]", "dt"], old_out=True),
    S("fewer than one step (dt 1e300 s)", "solver.dt=1e300 s",
      ["[solver]", "dt"]),
    S("fewer than one step (dt 10 s)", "solver.dt=10 s", ["[solver]", "dt"]),
    S("output_interval 1e-300 s (ida)", "solver.output_interval=1e-300 s",
      ["[solver]", "output_interval"]),

    # probes and fields (issue #10)
    S("probe outside the beam", "output.probes=15 m, 1e3 m",
      ["[output]", "probes", "1e3 m", "outside"]),
    S("probe without a unit", "output.probes=15", ["[output]", "probes", "'15'"]),
    S("probe not a length", "output.probes=15 s", ["[output]", "probes", "15 s"]),
    S("probe list with an empty item", "output.probes=15 m,,16 m",
      ["[output]", "probes"]),
    S("probe list ends in a comma", "output.probes=15 m,", ["[output]", "probes"]),
    S("more than 32 probes", "output.probes=" + ",".join(["1m"] * 33),
      ["[output]", "probes", "32"]),
    S("field_interval negative", "output.field_interval=-1 ms",
      ["[output]", "field_interval"]),
    S("field_interval without a unit", "output.field_interval=1",
      ["[output]", "field_interval"]),
    Row("field snapshots beyond memory",
        sets=["output.field_interval=1e-12 s", "longterm.cycles=0"],
        expect=["[output]", "field_interval", "GiB"]),
    Row("probes in a lifecycle", sets=["output.probes=15 m", "longterm.cycles=10"],
        expect=["[output]", "probes", "lifecycle"]),

    # positions and cross-key checks
    S("x_start outside the beam", "vehicle.x_start=-1 m",
      ["[vehicle]", "x_start"]),
    S("x_end outside the beam", "vehicle.x_end=30 m", ["[vehicle]", "x_end"]),
    Row("x_start/x_end reversed",
        sets=["vehicle.x_start=20 m", "vehicle.x_end=10 m"],
        expect=["--set", "[vehicle]", ("x_start", "x_end")]),
    F("x_start/x_end reversed (file)",
      chain(kv("vehicle", "x_start", "20 m"), kv("vehicle", "x_end", "10 m")),
      ["[vehicle]", ("x_start", "x_end")]),
    S("no sprung mass left (unsprung_mass too large)",
      "vehicle.unsprung_mass=20000 kg", ["[vehicle]", "unsprung_mass"]),
    S("cvode with rigid contact", "solver.method=cvode",
      ["[solver]", ("contact", "method")]),
    S("newmark-paper with hertz", "solver.contact=hertz",
      ["[solver]", ("contact", "method")]),

    # long-term keys
    S("longterm.cycles=1e300", "longterm.cycles=1e300",
      ["[longterm]", "cycles"], old_out=True),
    S("longterm.cycles=-1", "longterm.cycles=-1", ["[longterm]", "cycles"]),
    S("longterm.cycles=nan", "longterm.cycles=nan", ["[longterm]", "cycles"]),
    S("longterm.cycles=1.5", "longterm.cycles=1.5", ["[longterm]", "cycles"]),
    S("snapshot_cycles=abc", "longterm.snapshot_cycles=abc",
      ["[longterm]", "snapshot_cycles"]),
    S("snapshot_cycles=-5", "longterm.snapshot_cycles=-5",
      ["[longterm]", "snapshot_cycles"]),
    S("snapshot_cycles=1e300", "longterm.snapshot_cycles=1e300",
      ["[longterm]", "snapshot_cycles"], old_out=True),
    S("snapshot_cycles=10,,20", "longterm.snapshot_cycles=10,,20",
      ["[longterm]", "snapshot_cycles"]),
    S("snapshot_cycles=0x10", "longterm.snapshot_cycles=0x10",
      ["[longterm]", "snapshot_cycles"]),
    S("snapshot_cycles=nan", "longterm.snapshot_cycles=nan",
      ["[longterm]", "snapshot_cycles"]),
    S("longterm.snapshots=0", "longterm.snapshots=0",
      ["[longterm]", "snapshots"]),
    S("longterm.tolerance=0", "longterm.tolerance=0",
      ["[longterm]", "tolerance"]),

    # the geometry table
    F("geometry table: missing file", kv("geometry", "table", "nothere.txt"),
      ["[geometry]", "table", "nothere.txt"]),
    F("geometry table: fewer than 4 points", WITH_TABLE,
      ["[geometry]", "table", "table.txt"],
      files={"table.txt": table(["0 0", "10 0", "24 0"])}),
    F("geometry table: non-increasing x", WITH_TABLE,
      ["[geometry]", "table", "table.txt"],
      files={"table.txt": table(GOOD_TABLE[:5] + ["3 0"] + GOOD_TABLE[5:])}),
    F("geometry table: nan", WITH_TABLE, ["[geometry]", "table", "table.txt"],
      files={"table.txt": table(GOOD_TABLE[:5] + ["4.5 nan"] +
                                GOOD_TABLE[5:])}, old_out=True),
    F("geometry table: inf", WITH_TABLE, ["[geometry]", "table", "table.txt"],
      files={"table.txt": table(GOOD_TABLE[:5] + ["4.5 inf"] +
                                GOOD_TABLE[5:])}),
    F("geometry table: 1e300", WITH_TABLE,
      ["[geometry]", "table", "table.txt"],
      files={"table.txt": table(GOOD_TABLE[:5] + ["4.5 1e300"] +
                                GOOD_TABLE[5:])}, old_out=True),
    F("geometry table: 1e300 in x", WITH_TABLE,
      ["[geometry]", "table", "table.txt"],
      files={"table.txt": table(GOOD_TABLE + ["1e300 0"])}),
    F("geometry table: non-number", WITH_TABLE,
      ["[geometry]", "table", "table.txt"],
      files={"table.txt": table(GOOD_TABLE[:5] + ["4.5 abc"] +
                                GOOD_TABLE[5:])}),
    F("geometry table: hex number", WITH_TABLE,
      ["[geometry]", "table", "table.txt"],
      files={"table.txt": table(GOOD_TABLE[:5] + ["4.5 0x1"] +
                                GOOD_TABLE[5:])}),
    F("geometry table: bad units header", WITH_TABLE,
      ["[geometry]", "table", "table.txt"],
      files={"table.txt": table(GOOD_TABLE, units="# units: s mm\n")}),
    F("geometry table: unknown unit in the header", WITH_TABLE,
      ["[geometry]", "table", "table.txt"],
      files={"table.txt": table(GOOD_TABLE, units="# units: m furlongz\n")}),
    F("geometry table: NUL byte", WITH_TABLE,
      ["[geometry]", "table", "table.txt"],
      files={"table.txt": table(GOOD_TABLE[:5] + ["4.5\0 0"] +
                                GOOD_TABLE[5:])}),
    F("geometry table: a directory", kv("geometry", "table", "tdir"),
      ["[geometry]", "table", "tdir"],
      setup=lambda d, b: os.mkdir(os.path.join(d, "tdir"))),

    # output paths
    Row("output path is the case file (-o case.ini)",
        args=["run", "case.ini", "-o", "case.ini"], expect=["case.ini"]),
    Row("output path is the case file (./case.ini)",
        args=["run", "case.ini", "-o", "./case.ini"], expect=["case.ini"]),
    Row("output path is the case file (absolute path)",
        args=["run", "case.ini", "-o", "{dir}/case.ini"], expect=["case.ini"]),
    Row("output path is the case file (via ../)",
        args=["run", "case.ini", "-o", "../{base}/case.ini"],
        expect=["case.ini"]),
    F("output path is the case file (output.file)",
      kv("output", "file", "case.ini"), ["[output]", "file"],
      args=["run", "case.ini"]),
    Row("output path is a directory (-o /tmp)",
        args=["run", "case.ini", "-o", "/tmp"], expect=["/tmp"],
        absent=["/tmp.partial"]),
    Row("output path is a directory (-o sub)",
        args=["run", "case.ini", "-o", "sub"], expect=["sub"],
        setup=lambda d, b: os.mkdir(os.path.join(d, "sub")), old_out=True),
    Row("output path is the geometry table (-o table.txt)",
        case=WITH_TABLE, args=["run", "case.ini", "-o", "table.txt"],
        expect=["table.txt"], files={"table.txt": table(GOOD_TABLE)}),
    Row("static: output path is the case file",
        args=["static", "case.ini", "-o", "case.ini"], expect=["case.ini"]),

    # --restart
    Row("--restart of a missing file",
        args=["run", "case.ini", "-o", "gone.h5", "--restart", "gone.h5"],
        expect=["gone.h5"]),
    Row("--restart of a non-HDF5 file",
        args=["run", "case.ini", "-o", "junk.h5", "--restart", "junk.h5"],
        expect=["junk.h5"],
        files={"junk.h5": "this is not an HDF5 file\n" * 40}),
    Row("--restart of an empty file",
        args=["run", "case.ini", "-o", "empty.h5", "--restart", "empty.h5"],
        expect=["empty.h5"], files={"empty.h5": ""}),
    Row("--restart of a different case (speed 160 vs 100 km/h)",
        args=["run", "case.ini", "-o", "life.h5", "--set",
              "longterm.cycles=200", "--set", "vehicle.speed=160 km/h",
              "--restart", "life.h5"],
        expect=["life.h5", "speed", ("160", "44.44"), ("100", "27.77")],
        setup=restart_setup()),
    Row("--restart of a different case (two keys: speed and dip_depth)",
        args=["run", "case.ini", "-o", "life.h5", "--set",
              "longterm.cycles=200", "--set", "vehicle.speed=160 km/h",
              "--set", "geometry.dip_depth=2 mm", "--restart", "life.h5"],
        expect=["life.h5", "speed", ("160", "44.44"), ("100", "27.77"),
                "dip_depth", ("2 mm", "0.002"), ("3 mm", "0.003")],
        setup=restart_setup()),
    Row("--restart of a different case (smaller cycles)",
        args=["run", "case.ini", "-o", "life.h5", "--set",
              "longterm.cycles=100", "--restart", "life.h5"],
        expect=["life.h5", "cycles", "100", "200"],
        setup=restart_setup()),

    # --restart of a damaged file (issue #24, item 3): refused naming the
    # file and the dataset, nothing copied
    Row("--restart of a single-pass file",
        args=["run", "case.ini", "-o", "pass.h5", "--set",
              "longterm.cycles=200", "--restart", "pass.h5"],
        expect=["pass.h5", "/longterm", "single pass"],
        setup=lambda d, b: common.run(
            [b, "run", "case.ini", "-o", "pass.h5", "--quiet", "--set",
             "longterm.cycles=0"], d, TIMEOUT)),
] + [
    Row("--restart of a file with %s in %s" % (what, ds),
        args=["run", "case.ini", "-o", "life.h5", "--set",
              "longterm.cycles=400", "--restart", "life.h5"],
        expect=["life.h5", "/longterm/" + ds], setup=damaged_restart(ds, v))
    for ds in ("settlement", "stiffness", "cycle", "load_history_max",
               "wheel_trajectory")
    for what, v in (("NaN", float("nan")), ("inf", float("inf")))
] + [
    Row("--restart of a file with cycle 1e300",
        args=["run", "case.ini", "-o", "life.h5", "--set",
              "longterm.cycles=400", "--restart", "life.h5"],
        expect=["life.h5", "/longterm/cycle", "1e+300"],
        setup=damaged_restart("cycle", 1e300, row=-1)),
    Row("--restart of a file with an undecodable chunk",
        args=["run", "case.ini", "-o", "life.h5", "--set",
              "longterm.cycles=400", "--restart", "life.h5"],
        expect=["life.h5", "/longterm/settlement", "decode"],
        setup=damaged_restart("settlement", None)),
    Row("--restart of a .partial with NaN in its settlement",
        args=["run", "case.ini", "-o", "life.h5", "--set",
              "longterm.cycles=400", "--restart", "life.h5"],
        expect=["life.h5.partial", "/longterm/settlement"],
        setup=damaged_restart("settlement", float("nan"), partial=True)),

    # case, rerun, converge
    Row("case: missing file", args=["case", "nothere.h5"],
        expect=["nothere.h5"]),
    Row("case: not an HDF5 file", args=["case", "junk.h5"],
        expect=["junk.h5"], files={"junk.h5": "not HDF5\n" * 50}),
    Row("case: an HDF5 file that is not a crossdyn output",
        args=["case", "other.h5"], expect=["other.h5"],
        setup=lambda d, b: _plain_h5(os.path.join(d, "other.h5"))),
    Row("rerun: missing file", args=["rerun", "nothere.h5", "-o", "new.h5"],
        expect=["nothere.h5"]),
    Row("rerun: not an HDF5 file", args=["rerun", "junk.h5", "-o", "new.h5"],
        expect=["junk.h5"], files={"junk.h5": "not HDF5\n" * 50}),
    Row("rerun: output path is the input file",
        args=["rerun", "out.h5", "-o", "out.h5"], expect=["out.h5"],
        old_out=True),
    Row("rerun: output path is a directory",
        args=["rerun", "out.h5", "-o", "sub"], expect=["sub"], old_out=True,
        setup=lambda d, b: os.mkdir(os.path.join(d, "sub"))),
    Row("rerun: bad --set", args=["rerun", "out.h5", "-o", "new.h5", "--set",
                                  "track.dx=7 mm"],
        expect=["--set"], old_out=True),
    Row("converge: --dx not a number",
        args=["converge", "case.ini", "--dx", "abc", "-o", "conv",
              "--no-plot", "--quiet"], expect=[("--dx", "[track]"), "dx"]),
    Row("converge: --dx with fewer than 3 values",
        args=["converge", "case.ini", "--dx", "0.05,0.025", "-o", "conv",
              "--no-plot", "--quiet"], expect=[("--dx", "[track]"), "dx"]),
    Row("converge: --dx with a hex value",
        args=["converge", "case.ini", "--dx", "0x28 mm,20 mm,10 mm", "-o",
              "conv", "--no-plot", "--quiet"], expect=[("--dx", "[track]"), "dx"]),
    Row("converge: --dx with a wrong unit: the value's index in context",
        args=["converge", "case.ini", "--dx", "40 mm,20 mm,10 kg", "-o",
              "conv", "--no-plot", "--quiet"],
        expect=["--dx value 3 of 3", "'10 kg'", "[track]", "dx", "kg"]),
    Row("converge: --dx with nan",
        args=["converge", "case.ini", "--dx", "0.05,nan,0.0125", "-o",
              "conv", "--no-plot", "--quiet"], expect=[("--dx", "[track]"), "dx"]),

    # other commands, the embedded default case
    Row("check: dx not dividing length",
        args=["check", "case.ini", "--set", "track.dx=7 mm"],
        expect=["--set", "[track]", "dx"]),
    F("check: geometry table missing", WITH_TABLE,
      ["[geometry]", "table", "table.txt"], args=["check", "case.ini"]),
    F("check: geometry table with nan", WITH_TABLE,
      ["[geometry]", "table", "table.txt"], args=["check", "case.ini"],
      files={"table.txt": table(GOOD_TABLE[:5] + ["4.5 nan"] +
                                GOOD_TABLE[5:])}),
    F("check: geometry table not increasing", WITH_TABLE,
      ["[geometry]", "table", "table.txt"], args=["check", "case.ini"],
      files={"table.txt": table(GOOD_TABLE[:5] + ["3 0"] + GOOD_TABLE[5:])}),
    Row("static: dx not dividing length (older out.h5)",
        args=["static", "case.ini", "-o", "out.h5", "--set", "track.dx=7 mm"],
        expect=["--set", "[track]", "dx"], old_out=True),
    Row("embedded default: unknown key",
        args=["run", "-o", "out.h5", "--set", "track.lenght=40 m"],
        expect=["--set", "[track]", "lenght", "length"], no_case=True),
    Row("embedded default: hex float",
        args=["run", "-o", "out.h5", "--set", "vehicle.x_start=0x5 m"],
        expect=["--set", "[vehicle]", "x_start"], no_case=True,
        old_out=True),
    # --- the measurement commands (docs/measurements.md) ---
    Row("trajectory: CSV time not increasing",
        args=["trajectory", "rec.csv", "-o", "out.h5"],
        files={"rec.csv": "t [s], acceleration [m/s^2], position [m]\n"
                          "0, 1, 1\n0.001, 1, 2\n0.001, 1, 3\n"},
        expect=["rec.csv", "/record/t", "row 2"]),
    Row("trajectory: CSV unit of the wrong dimension",
        args=["trajectory", "rec.csv", "-o", "out.h5"],
        files={"rec.csv": "t [s], acceleration [m/s], position [m]\n0, 1, 1\n"},
        expect=["rec.csv", "acceleration [m/s]", "dimension"]),
    Row("trajectory: CSV with a NaN",
        args=["trajectory", "rec.csv", "-o", "out.h5"],
        files={"rec.csv": "t [s], acceleration [m/s^2], position [m]\n"
                          "0, 1, 1\n0.001, nan, 2\n"},
        expect=["rec.csv", "line 3", "column 2"]),
    Row("trajectory: neither position nor speed",
        args=["trajectory", "rec.csv", "-o", "out.h5"],
        files={"rec.csv": "t [s], acceleration [m/s^2]\n0, 1\n0.001, 1\n"},
        expect=["rec.csv", "position"]),
    Row("trajectory: too short for the band",
        args=["trajectory", "rec.csv", "-o", "out.h5"],
        files={"rec.csv": "t [s], acceleration [m/s^2], speed [m/s]\n" +
                          "".join("%g, 0, 27.8\n" % (5e-5 * k) for k in range(2000))},
        expect=["rec.csv", "[trajectory]", "lambda_max"]),
    Row("trajectory: a key outside [trajectory] and [record]",
        args=["trajectory", "rec.csv", "-o", "out.h5", "--set", "track.dx=1 mm"],
        files={"rec.csv": "t [s], acceleration [m/s^2], position [m]\n0, 1, 1\n"},
        expect=["--set", "track.dx", "[trajectory]"]),
    Row("sensor: not a simulation file",
        args=["sensor", "case.ini", "-o", "out.h5"],
        expect=["case.ini"]),
    Row("sensor: --cycle of a single pass",
        args=["sensor", "sim.h5", "-o", "out.h5", "--cycle", "100"],
        setup=lambda d, b: common.run([b, "run", "case.ini", "-o", "sim.h5",
                                       "--quiet", "--set", "longterm.cycles=0"],
                                      d, TIMEOUT),
        expect=["--cycle", "sim.h5", "single pass"]),
    Row("campaign: one trajectory only",
        args=["campaign", "t1.h5", "-o", "out.h5"],
        files={"t1.h5": b"not hdf5"},
        expect=[("t1.h5", "at least 2", "two")]),
    # --- compare (docs/compare.md): REF ref.h5 made by the setup ---
    Row("compare: CSV header cell without a unit",
        args=["compare", "ref.h5", "o.csv", "-o", "out.h5"],
        setup=lambda d, b: _ref_run(d, b),
        files={"o.csv": "t [s], contact_force\n0, 1\n0.1, 2\n"},
        expect=["o.csv", "line 1", "contact_force"]),
    Row("compare: CSV unit of the wrong dimension",
        args=["compare", "ref.h5", "o.csv", "-o", "out.h5"],
        setup=lambda d, b: _ref_run(d, b),
        files={"o.csv": "t [s], contact_force [kN/m]\n0, 1\n0.1, 2\n"},
        expect=["o.csv", "contact_force [kN/m]", "dimension"]),
    Row("compare: CSV unknown column",
        args=["compare", "ref.h5", "o.csv", "-o", "out.h5"],
        setup=lambda d, b: _ref_run(d, b),
        files={"o.csv": "t [s], contact_forse [kN]\n0, 1\n0.1, 2\n"},
        expect=["o.csv", "contact_forse"]),
    Row("compare: CSV non-numeric cell",
        args=["compare", "ref.h5", "o.csv", "-o", "out.h5"],
        setup=lambda d, b: _ref_run(d, b),
        files={"o.csv": "t [s], contact_force [kN]\n0, 1\n0.1, 2\n0.2, abc\n"},
        expect=["o.csv", "line 4", "data row 3", "contact_force [kN]", "abc"]),
    Row("compare: CSV time not increasing",
        args=["compare", "ref.h5", "o.csv", "-o", "out.h5"],
        setup=lambda d, b: _ref_run(d, b),
        files={"o.csv": "t [s], contact_force [kN]\n0, 1\n0.1, 2\n0.1, 3\n"},
        expect=["o.csv", "line 4", "t [s]", "increase"]),
    Row("compare: probe column without a position unit",
        args=["compare", "ref.h5", "o.csv", "-o", "out.h5"],
        setup=lambda d, b: _ref_run(d, b),
        files={"o.csv": "t [s], z@15 [mm]\n0, 1\n0.1, 2\n"},
        expect=["o.csv", "z@15 [mm]", "position"]),
    Row("compare: missing OTHER",
        args=["compare", "ref.h5", "nothere.csv", "-o", "out.h5"],
        setup=lambda d, b: _ref_run(d, b),
        expect=["nothere.csv", "no such file"]),
    Row("compare: REF not HDF5",
        args=["compare", "o.csv", "o.csv", "-o", "out.h5"],
        files={"o.csv": "t [s], contact_force [kN]\n0, 1\n0.1, 2\n"},
        expect=["o.csv", "HDF5"]),
    Row("compare: REF without /pass",
        args=["compare", "other.h5", "other.h5", "-o", "out.h5"],
        setup=lambda d, b: _plain_h5(os.path.join(d, "other.h5")),
        expect=["other.h5", "/pass"]),
    Row("compare: hexadecimal tolerance",
        args=["compare", "ref.h5", "ref.h5", "-o", "out.h5",
              "--tolerance", "contact_force.max=0x1"],
        setup=lambda d, b: _ref_run(d, b),
        expect=["--tolerance", "contact_force.max", "0x1"]),
    Row("compare: tolerance inf names its norm (.lag)",
        args=["compare", "ref.h5", "ref.h5", "-o", "out.h5",
              "--tolerance", "contact_force.lag=inf"],
        setup=lambda d, b: _ref_run(d, b),
        expect=["--tolerance", "contact_force.lag", "inf"]),
    Row("compare: tolerance nan names its norm (.l2_rel)",
        args=["compare", "ref.h5", "ref.h5", "-o", "out.h5",
              "--tolerance", "contact_force.l2_rel=nan"],
        setup=lambda d, b: _ref_run(d, b),
        expect=["--tolerance", "contact_force.l2_rel", "nan"]),
    Row("sensor: hexadecimal --cycle",
        args=["sensor", "life.h5", "-o", "out.h5", "--cycle", "0x10"],
        setup=restart_setup(), expect=["--cycle", "0x10"]),
    Row("compare: unknown tolerance key",
        args=["compare", "ref.h5", "ref.h5", "-o", "out.h5",
              "--tolerance", "contact_force.rms=1"],
        setup=lambda d, b: _ref_run(d, b),
        expect=["--tolerance", "rms"]),

]


# --- the measurement chain, made once: a lifecycle, its records at three
# campaigns, their trajectories and the campaign (about 5 s) ---

GEOM = ["--set", "track.length=40m", "--set", "vehicle.x_start=2m",
        "--set", "vehicle.x_end=38m", "--set", "geometry.nose_position=20m",
        "--set", "track.dx=50mm",
        "--set", "settlement.settlement_in_geometry=rail"]
_CHAIN = {}


def _chain_dir(binary):
    if "dir" in _CHAIN:
        return _CHAIN["dir"]
    d = tempfile.mkdtemp(prefix="xd-bad-chain-")
    steps = [["run"] + GEOM + ["--set", "longterm.cycles=30000",
                               "--set", "longterm.snapshots=1",
                               "--set", "longterm.cycle_jump=geometric",
                               "--set",
                               "longterm.snapshot_cycles=5000,15000,30000",
                               "-o", "life.h5", "-q"]]
    for c in (5000, 15000, 30000):
        steps += [["sensor", "life.h5", "--cycle", str(c), "-o",
                   "rec%d.h5" % c, "-q"],
                  ["trajectory", "rec%d.h5" % c, "-o", "traj%d.h5" % c, "-q"]]
    steps.append(["campaign", "traj5000.h5", "traj15000.h5", "traj30000.h5",
                  "-o", "camp.h5", "-q", "--set",
                  "campaign.reference_start=-9m", "--set",
                  "campaign.reference_end=-6m"])
    for a in steps:
        rc, out, err, to = common.run([binary] + common.with_paper(a), d,
                                      TIMEOUT)
        if rc != 0:
            raise RuntimeError("chain setup %s failed (rc %s): %s"
                               % (a[0], rc, common.tail(err)))
    for n in os.listdir(d):
        if n.endswith(".xmf"):
            os.remove(os.path.join(d, n))
    _CHAIN["dir"] = d
    return d


def chain_files(*names):
    """Copy the chain's files (life.h5, rec5000.h5, traj5000.h5, camp.h5
    with its trajectories, ...) into the row's directory."""
    def f(d, binary):
        src = _chain_dir(binary)
        for n in names:
            shutil.copy2(os.path.join(src, n), os.path.join(d, n))
    return f


CAMP = ("camp.h5", "traj5000.h5", "traj15000.h5", "traj30000.h5")


def _ref_run(d, binary):
    """A single pass ref.h5 for the compare rows."""
    rc, out, err, to = common.run([binary, "run", "case.ini", "-o", "ref.h5",
                                   "--quiet", "--set", "longterm.cycles=0"],
                                  d, TIMEOUT)
    if rc != 0:
        raise RuntimeError("setup run failed (rc %s): %s"
                           % (rc, common.tail(err)))


def _plain_h5(path):
    import h5py
    with h5py.File(path, "w") as f:
        f["data"] = [1.0, 2.0]


# --- running -----------------------------------------------------------------

def make_good_out(binary, src, d):
    """A good single-pass out.h5 for the 'older out.h5' rows."""
    with open(os.path.join(d, "case.ini"), "w") as f:
        f.write(common.short_case_text(src))
    rc, out, err, to = common.run(
        [binary, "run", "case.ini", "-o", "good.h5", "--quiet",
         "--set", "longterm.cycles=0"], d, TIMEOUT)
    if rc != 0 or not os.path.exists(os.path.join(d, "good.h5")):
        return None, "the good base run failed: rc %s, %s" % (
            rc, common.tail(err))
    return os.path.join(d, "good.h5"), None


def check_row(row, binary, src, good_out, base_text):
    d = tempfile.mkdtemp(prefix="xd-bad-")
    problems = []
    got = ""
    try:
        text = base_text
        if row.case is not None:
            text = row.case(text)
        if not row.no_case:
            if isinstance(text, bytes):
                with open(os.path.join(d, "case.ini"), "wb") as f:
                    f.write(text)
            else:
                with open(os.path.join(d, "case.ini"), "w",
                          newline="") as f:
                    f.write(text)
        for name, content in row.files.items():
            if content is None:
                content = base_text
            mode = "wb" if isinstance(content, bytes) else "w"
            with open(os.path.join(d, name), mode) as f:
                f.write(content)
        if row.old_out:
            shutil.copy2(good_out, os.path.join(d, "out.h5"))
        if row.setup:
            row.setup(d, binary)
        before = common.dir_state(d)
        absent_before = {p: os.path.exists(p) for p in row.absent}
        argv = [binary] + [a.replace("{dir}", d).replace(
            "{base}", os.path.basename(d)) for a in row.argv()]
        rc, out, err, timed_out = common.run(argv, d, TIMEOUT)
        errs = common.error_lines(err)
        got = "rc %s; stderr: %s" % ("timeout" if timed_out else rc,
                                     common.tail(err, 4) or "(empty)")
        if timed_out:
            problems.append("timed out after %g s" % TIMEOUT)
        elif rc != 2:
            problems.append("exit code %s, expected 2" % rc)
        if len(errs) != 1:
            problems.append("%d 'crossdyn: error:' lines, expected 1"
                            % len(errs))
        stray = common.stray_crossdyn_lines(err)
        if stray:
            problems.append("other crossdyn: lines: %s" % stray[:2])
        msg = errs[0] if errs else ""
        line_no = None
        if row.line_of is not None:
            for i, l in enumerate(text.splitlines(), 1):
                if row.line_of in l:
                    line_no = i
                    break
        missing = []
        for e in row.expect:
            alts = e if isinstance(e, tuple) else (e,)
            alts = [a.format(line=line_no) for a in alts]
            if not any(a.lower() in msg.lower() for a in alts):
                missing.append(" or ".join(repr(a) for a in alts))
        if errs and missing:
            problems.append("message lacks %s" % ", ".join(missing))
        after_state = common.dir_state(d)
        for name in sorted(set(before) | set(after_state)):
            if name not in before:
                problems.append("new file %s" % name)
            elif name not in after_state:
                problems.append("removed %s" % name)
            elif before[name] != after_state[name]:
                problems.append("changed %s" % name)
        for p in row.absent:
            if os.path.exists(p) and not absent_before[p]:
                problems.append("created %s" % p)
                try:
                    os.remove(p)
                except OSError:
                    pass
    except Exception as e:  # a broken row is a failure, not a crash
        problems.append("test error: %r" % (e,))
    finally:
        if "--keep" not in sys.argv:
            shutil.rmtree(d, ignore_errors=True)
    return problems, got, " ".join(_q(a) for a in row.argv())


def _q(a):
    return a if re.match(r"^[\w./:=,+-]+$", a) else "'%s'" % a

# --- crossdyn sweep (docs/sweeps.md): the sweep file s.ini on case.ini ---

def SW(name, body, expect, args=None, **kw):
    """A sweep-file row: expects the file name 's.ini' and the words."""
    return Row(name, args=args or ["sweep", "s.ini", "-o", "out"],
               files=dict({"s.ini": "[sweep]\nbase = case.ini\n" + body},
                          **kw.pop("files", {})),
               expect=["s.ini"] + list(expect), **kw)


def _sweep_run(d, binary):
    """A finished one-case sweep in d/out (speed 100 km/h)."""
    with open(os.path.join(d, "s0.ini"), "w") as f:
        f.write("[sweep]\nbase = case.ini\n[set]\nlongterm.cycles = 0\n"
                "[axes]\nvehicle.speed = 100 km/h\n")
    rc, out, err = common.run([binary, "sweep", "s0.ini", "-o", "out",
                               "--quiet"], d, TIMEOUT)[:3]
    if rc != 0:
        raise RuntimeError("setup sweep failed (rc %s): %s"
                           % (rc, common.tail(err)))


ROWS += [
    SW("sweep: unknown section", "[axis]\nvehicle.speed = 80 km/h\n",
       ["axis", "section"]),
    SW("sweep: unknown [sweep] key", "bas = case.ini\n", ["[sweep]", "bas"]),
    Row("sweep: no base", args=["sweep", "s.ini", "-o", "out"],
        files={"s.ini": "[sweep]\ncombine = zip\n"},
        expect=["s.ini", "[sweep]", "base"]),
    SW("sweep: base case file missing", "", ["[sweep]", "base", "nothere.ini"],
       files={"s.ini": "[sweep]\nbase = nothere.ini\n"}),
    SW("sweep: combine neither product nor zip", "combine = cross\n",
       ["[sweep]", "combine", "cross"]),
    SW("sweep: [set] unknown key", "[set]\nvehicle.sped = 100 km/h\n",
       ["[set]", "sped", "did you mean"]),
    SW("sweep: [axes] unknown key", "[axes]\nvehicle.sped = 80 km/h\n",
       ["[axes]", "vehicle.sped", "did you mean"]),
    SW("sweep: range without its count",
       "[axes]\nvehicle.speed = linear(80 km/h, 160 km/h)\n",
       ["[axes]", "vehicle.speed", "count"]),
    SW("sweep: range ends in two units",
       "[axes]\nvehicle.speed = linear(80 km/h, 44 m/s, 3)\n",
       ["[axes]", "vehicle.speed", "unit"]),
    SW("sweep: log range through 0",
       "[axes]\ntrack.bed_stiffness = log(0 kN/mm^2, 0.02 kN/mm^2, 3)\n",
       ["[axes]", "track.bed_stiffness", "> 0"]),
    SW("sweep: lhs without samples",
       "[axes]\nvehicle.speed = lhs(80 km/h, 160 km/h)\n",
       ["[sweep]", "samples"]),
    SW("sweep: zip of axes of two lengths",
       "combine = zip\n[axes]\nvehicle.speed = 80 km/h, 90 km/h\n"
       "track.dx = 50 mm\n", ["zip", "track.dx"]),
    SW("sweep: 'with' an axis not given before",
       "[axes]\nvehicle.speed = with track.dx: 80 km/h\n",
       ["[axes]", "vehicle.speed", "with"]),
    SW("sweep: a key in [set] and [axes]",
       "[set]\nvehicle.speed = 80 km/h\n[axes]\nvehicle.speed = 90 km/h\n",
       ["[axes]", "vehicle.speed", "twice"]),
    SW("sweep: an invalid combination names the case and the key",
       "[axes]\nvehicle.speed = 100 km/h, -5 km/h\n",
       ["case 1", "[vehicle]", "speed"]),
    SW("sweep: --list of an invalid combination",
       "[axes]\ntrack.dx = 50 mm, 70 mm\n", ["case 1", "[track]", "dx"],
       args=["sweep", "s.ini", "--list"]),
    SW("sweep: hexadecimal axis value",
       "[axes]\nvehicle.speed = 0x50 km/h, 100 km/h\n",
       ["vehicle.speed", "hexadecimal"], args=["sweep", "s.ini", "--list"]),
    SW("sweep: hexadecimal range end",
       "[axes]\nvehicle.speed = linear(0x50 km/h, 100 km/h, 3)\n",
       ["[axes]", "vehicle.speed"], args=["sweep", "s.ini", "--list"]),
    SW("sweep: hexadecimal range count",
       "[axes]\nvehicle.speed = linear(80 km/h, 100 km/h, 0x3)\n",
       ["[axes]", "vehicle.speed", "count"]),
    SW("sweep: duplicate [sweep] key (combine)",
       "combine = zip\ncombine = product\n[axes]\nvehicle.speed = 80 km/h\n",
       ["[sweep]", "combine", "twice"]),
    SW("sweep: duplicate [sweep] key in a repeated section (base)",
       "[axes]\nvehicle.speed = 80 km/h\n[sweep]\nbase = case.ini\n",
       ["[sweep]", "base", "twice"]),
    Row("sweep: missing sweep file", args=["sweep", "nothere.ini", "-o", "out"],
        expect=["nothere.ini"]),
    Row("sweep: -o is a file", args=["sweep", "s.ini", "-o", "junk"],
        files={"s.ini": "[sweep]\nbase = case.ini\n[axes]\n"
                        "vehicle.speed = 80 km/h\n", "junk": "a file\n"},
        expect=["-o junk", "not a directory"]),
    SW("sweep: --case beyond the cases", "[axes]\nvehicle.speed = 80 km/h\n",
       ["--case", "7"], args=["sweep", "s.ini", "-o", "out", "--case", "7"]),
    SW("sweep: a directory of another sweep",
       "[set]\nlongterm.cycles = 0\n[axes]\nvehicle.speed = 120 km/h\n",
       ["case 0", "[vehicle] speed", "out"], setup=_sweep_run),
]


ROWS += [
    # calibrate, predict and the measurement commands (issue #24, item 6)
    Row("predict: --limit beyond the documented range (1e31 m)",
        args=["predict", "case.ini", "--limit", "nose_settlement=1e31 m",
              "-o", "PRED.h5"],
        expect=["--limit", "nose_settlement", "1 m"]),
    Row("predict: bad input leaves no PRED.h5.work",
        args=["predict", "case.ini", "--limit", "nose_settlement=1 mm",
              "-o", "PRED.h5", "--set", "predict.cycles=1e300"],
        expect=["predict.cycles"]),
    Row("predict: -o a directory names it",
        args=["predict", "case.ini", "--limit", "nose_settlement=1 mm",
              "-o", "sub"], expect=["-o sub", "directory"],
        setup=lambda d, b: os.mkdir(os.path.join(d, "sub"))),
    Row("calibrate: --fit with a trailing comma",
        args=["calibrate", "default", "camp.h5"] + GEOM +
             ["--fit", "settlement.plastic_constant,", "-o", "fit.h5"],
        setup=chain_files(*CAMP), expect=["--fit", "settlement.plastic_constant,",
                                    "empty"]),
    Row("calibrate: --fit with two commas in a row",
        args=["calibrate", "default", "camp.h5"] + GEOM +
             ["--fit", "settlement.plastic_constant,,track.bed_stiffness",
              "-o", "fit.h5"],
        setup=chain_files(*CAMP), expect=["--fit", "empty"]),
    Row("calibrate: --fit longterm.cycles",
        args=["calibrate", "default", "camp.h5"] + GEOM +
             ["--fit", "longterm.cycles", "-o", "fit.h5"],
        setup=chain_files(*CAMP), expect=["--fit", "longterm.cycles", "[longterm]"]),
    Row("calibrate: -o the campaign file",
        args=["calibrate", "default", "camp.h5"] + GEOM +
             ["--fit", "settlement.plastic_constant", "-o", "camp.h5"],
        setup=chain_files(*CAMP), expect=["-o camp.h5", "campaign file"]),
    Row("calibrate: -o a directory names it",
        args=["calibrate", "default", "camp.h5"] + GEOM +
             ["--fit", "settlement.plastic_constant", "-o", "sub"],
        setup=lambda d, b: (chain_files(*CAMP)(d, b),
                            os.mkdir(os.path.join(d, "sub"))),
        expect=["-o sub", "directory"]),
    Row("sensor: -o a directory names it",
        args=["sensor", "life.h5", "-o", "sub"],
        setup=lambda d, b: (chain_files("life.h5")(d, b),
                            os.mkdir(os.path.join(d, "sub"))),
        expect=["-o sub", "directory"]),
    Row("trajectory: -o a directory names it",
        args=["trajectory", "rec5000.h5", "-o", "sub"],
        setup=lambda d, b: (chain_files("rec5000.h5")(d, b),
                            os.mkdir(os.path.join(d, "sub"))),
        expect=["-o sub", "directory"]),
    Row("campaign: -o a directory names it",
        args=["campaign", "traj5000.h5", "traj15000.h5", "-o", "sub"],
        setup=lambda d, b: (chain_files("traj5000.h5", "traj15000.h5")(d, b),
                            os.mkdir(os.path.join(d, "sub"))),
        expect=["-o sub", "directory"]),
    Row("trajectory: record.nose_position outside the record",
        args=["trajectory", "rec5000.h5", "-o", "out.h5", "--set",
              "record.nose_position=1e3 m"],
        setup=chain_files("rec5000.h5"),
        expect=["rec5000.h5", "nose_position", "outside"]),
    Row("trajectory: dx 100 m blames dx",
        args=["trajectory", "rec5000.h5", "-o", "out.h5", "--set",
              "trajectory.dx=100 m"],
        setup=chain_files("rec5000.h5"), expect=["[trajectory] dx"]),
    Row("trajectory: dx 1e-9 m beyond memory",
        args=["trajectory", "rec5000.h5", "-o", "out.h5", "--set",
              "trajectory.dx=1e-9 m"],
        setup=chain_files("rec5000.h5"), expect=["[trajectory] dx", "GiB"]),
    Row("sensor: sample_rate 1e12 Hz beyond memory",
        args=["sensor", "life.h5", "-o", "out.h5", "--set",
              "sensor.sample_rate=1e12 Hz"],
        setup=chain_files("life.h5"), expect=["[sensor] sample_rate", "GiB"]),
    Row("compare: --window outside the data",
        args=["compare", "ref.h5", "ref.h5", "-o", "out.h5",
              "--window", "100,200"],
        setup=lambda d, b: _ref_run(d, b), expect=["--window", "outside"]),
    Row("x_start set beyond x_end blames x_start",
        args=["check", "case.ini", "--set", "vehicle.x_start=23 m"],
        expect=["--set", "[vehicle] x_start"]),
    Row("campaign: -o an input trajectory",
        args=["campaign", "traj5000.h5", "traj15000.h5", "-o",
              "traj15000.h5"],
        setup=chain_files("traj5000.h5", "traj15000.h5"),
        expect=["-o traj15000.h5", "input trajectory"]),
]


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if "--list" in sys.argv:
        for r in ROWS:
            print(r.name)
        return 0
    if len(args) < 2:
        print(__doc__)
        return 2
    binary = os.path.abspath(args[0])
    src = os.path.abspath(args[1])
    only = None
    if "--only" in sys.argv:
        only = sys.argv[sys.argv.index("--only") + 1]
    base_text = common.short_case_text(src)
    work = tempfile.mkdtemp(prefix="xd-bad-base-")
    try:
        good_out, why = make_good_out(binary, src, work)
        if good_out is None:
            print("FAIL precondition: %s" % why)
            print("0 passed, 1 failed")
            return 1
        # the base case itself must be good input, and so must the good
        # geometry table: otherwise a row could pass for the wrong reason
        with open(os.path.join(work, "table.txt"), "w") as f:
            f.write(table(GOOD_TABLE))
        with open(os.path.join(work, "tcase.ini"), "w") as f:
            f.write(WITH_TABLE(base_text))
        rc, _, err, _ = common.run([binary, "check", "tcase.ini"], work,
                                   TIMEOUT)
        if rc != 0:
            print("FAIL precondition: the base case with the good table "
                  "does not check: rc %s, %s" % (rc, common.tail(err)))
            print("0 passed, 1 failed")
            return 1
        passed, failed = 0, []
        for row in ROWS:
            if only and only.lower() not in row.name.lower():
                continue
            problems, got, cmd = check_row(row, binary, src, good_out,
                                           base_text)
            if problems:
                failed.append((row.name, cmd, got, problems))
                print("FAIL %s\n     command: crossdyn %s\n     got: %s\n"
                      "     problems: %s" % (row.name, cmd, got,
                                             "; ".join(problems)))
            else:
                passed += 1
                print("PASS %s" % row.name)
            sys.stdout.flush()
        if failed:
            print("\nfailing rows:")
            for name, cmd, got, problems in failed:
                print("  - %s: crossdyn %s -> %s (%s)" % (
                    name, cmd, got, "; ".join(problems)))
        print("%d passed, %d failed" % (passed, len(failed)))
        return 1 if failed else 0
    finally:
        shutil.rmtree(work, ignore_errors=True)
        if "dir" in _CHAIN:
            shutil.rmtree(_CHAIN["dir"], ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
