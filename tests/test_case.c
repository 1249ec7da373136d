/* Tests of io/case: the default case against Table 1 (values written by
 * hand), overrides, one table of every bad-input class with its expected
 * message, and docs/cases.md against the key table. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/case_impl.h"
#include "xd_test_util.h"

/* A valid case, in pieces so that rows can swap one section. */
#define TRACK                                                                  \
  "[track]\nlength = 30 m\ndx = 10 mm\nbending_stiffness = 2.44e10 kN*mm^2\n"  \
  "mass_per_length = 480 kg/m\nbed_stiffness = 0.016 kN/mm^2\n"                \
  "bed_viscosity = 1.67e-4 kN*s/mm^2\n"
#define VEHICLE                                                                \
  "[vehicle]\nwheel_load = 100 kN\nunsprung_mass = 2000 kg\n"                  \
  "speed = 100 km/h\nx_start = 5 m\nx_end = 25 m\n"
#define GEOMETRY "[geometry]\nnose_position = 10 m\n"
#define VALID TRACK VEHICLE GEOMETRY

static xd_case *load_text(const char *text) {
  xd_case *c = NULL;
  xd_error err;
  xd_error_clear(&err);
  if (xd_case_load_string("t", text, ".", &c, &err) != XD_OK)
    fail_msg("load failed: %s", err.msg);
  return c;
}

static void resolve_ok(const xd_case *c, xd_params *p) {
  xd_error err;
  xd_error_clear(&err);
  if (xd_case_resolve(c, p, NULL, &err) != XD_OK)
    fail_msg("resolve failed: %s", err.msg);
}

/* The embedded default is the paper's Table 1 (model-notes: Table 1 in SI)
 * solved as the reference: ida, Hertz, `rail`, the 240 m graded track, the
 * measuring run and the settlement band (cases/reference.ini). */
static void test_default_is_table1(void **state) {
  (void)state;
  xd_case *c = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_case_load_default(&c, &err), XD_OK);
  xd_params p;
  resolve_ok(c, &p);
  assert_string_equal(p.name, "reference");
  assert_string_equal(xd_case_source(c), "<embedded default>");
  XD_ASSERT_REL(p.vehicle.wheel_load, XD_T1_F0, 1e-12);
  XD_ASSERT_REL(p.vehicle.unsprung_mass, XD_T1_MU, 1e-12);
  XD_ASSERT_REL(p.track.mass_per_length, XD_T1_M, 1e-12);
  XD_ASSERT_REL(p.track.bending_stiffness, XD_T1_EI, 1e-12);
  XD_ASSERT_REL(p.track.bed_stiffness, XD_T1_K, 1e-12);
  XD_ASSERT_REL(p.track.bed_viscosity, XD_T1_ETA, 1e-12);
  /* Table 2: 3 mm, 2 m, 0.5 m, 0.1 m, 1e-6 mm per cycle */
  XD_ASSERT_REL(p.geometry.dip_depth, 3e-3, 1e-12);
  XD_ASSERT_REL(p.geometry.dip_length, 2.0, 1e-12);
  XD_ASSERT_REL(p.geometry.wear_length, 0.5, 1e-12);
  XD_ASSERT_REL(p.geometry.wear_offset, 0.1, 1e-12);
  XD_ASSERT_REL(p.geometry.wear_rate, 1e-9, 1e-12);
  /* documented choices: 100 km/h, dt = dx/v */
  XD_ASSERT_REL(p.vehicle.speed, 1e5 / 3600.0, 1e-12);
  XD_ASSERT_REL(p.solver.dt, 0.01 / (1e5 / 3600.0), 1e-12);
  assert_int_equal(p.track.boundary, XD_BOUNDARY_SIMPLY_SUPPORTED);
  assert_int_equal(p.solver.method, XD_METHOD_IDA);
  assert_int_equal(p.solver.contact, XD_CONTACT_HERTZ);
  assert_int_equal(p.settlement.settlement_in_geometry,
                   XD_SETTLEMENT_GEOMETRY_RAIL);
  assert_int_equal(p.solver.initial_state, XD_INIT_STATIC);
  XD_ASSERT_REL(p.track.length, 240.0, 1e-12);
  XD_ASSERT_REL(p.track.dx_max, 0.2, 1e-12);
  XD_ASSERT_REL(p.geometry.nose_position, 120.0, 1e-12);
  XD_ASSERT_REL(p.sensor.x_end - p.sensor.x_start, 222.0, 1e-12);
  XD_ASSERT_REL(p.trajectory.lambda_max, 40.0, 1e-12);
  assert_string_equal(p.output.file, "reference.h5");
  xd_case_destroy(&c);
  assert_null(c);
}

/* Defaults of the optional keys, as documented. */
static void test_defaults(void **state) {
  (void)state;
  xd_case *c = load_text(VALID);
  xd_params p;
  resolve_ok(c, &p);
  XD_ASSERT_REL(p.vehicle.suspension_frequency, 1.5, 1e-12);
  XD_ASSERT_REL(p.vehicle.suspension_damping_ratio, 0.1, 1e-12);
  XD_ASSERT_REL(p.vehicle.gravity, 9.81, 1e-12);
  XD_ASSERT_CLOSE(p.geometry.dip_depth, 0.0, 0.0);
  XD_ASSERT_CLOSE(p.geometry.wear_cycles, 0.0, 0.0);
  XD_ASSERT_REL(p.solver.rtol, 1e-6, 1e-12);
  XD_ASSERT_REL(p.solver.atol, 1e-9, 1e-12);
  assert_int_equal(p.output.every, 1);
  assert_string_equal(p.output.file, "t.h5");
  assert_string_equal(p.geometry.table, "");
  xd_case_destroy(&c);
}

static void test_overrides(void **state) {
  (void)state;
  xd_case *c = load_text(VALID);
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_case_set(c, "vehicle.speed=120 km/h", &err), XD_OK);
  assert_int_equal(xd_case_set(c, " solver.method = newmark-paper ", &err),
                   XD_OK); /* adds a key absent from the text */
  assert_int_equal(xd_case_set(c, "track.boundary=clamped", &err), XD_OK);
  xd_params p;
  resolve_ok(c, &p);
  XD_ASSERT_REL(p.vehicle.speed, 120.0 / 3.6, 1e-12);
  XD_ASSERT_REL(p.solver.dt, 0.01 / (120.0 / 3.6), 1e-12);
  assert_int_equal(p.track.boundary, XD_BOUNDARY_CLAMPED);
  const char *text = xd_case_text(c);
  assert_memory_equal(text, VALID, strlen(VALID)); /* verbatim first */
  assert_non_null(strstr(text, "; --set vehicle.speed=120 km/h\n"));
  assert_non_null(strstr(text, "; --set track.boundary=clamped\n"));
  /* the text with its overrides parses again to the same parameters */
  xd_case *again = load_text(text);
  xd_params q;
  resolve_ok(again, &q);
  XD_ASSERT_REL(q.vehicle.speed, 1e5 / 3600.0, 1e-12); /* comments only */
  xd_case_destroy(&again);
  xd_case_destroy(&c);
}

static void test_file_name_and_table_path(void **state) {
  (void)state;
  const char *path = XD_TEST_TMPDIR "/my-case.ini";
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(VALID "table = meas/z.txt\n", f);
  fclose(f);
  xd_case *c = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_case_load_file(path, &c, &err), XD_OK);
  xd_params p;
  resolve_ok(c, &p);
  assert_string_equal(p.name, "my-case");
  assert_string_equal(p.output.file, "my-case.h5");
  assert_string_equal(p.geometry.table, XD_TEST_TMPDIR "/meas/z.txt");
  assert_string_equal(xd_case_source(c), path);
  xd_case_destroy(&c);
}

/* Closed form v_cr = (4 k EI / m^2)^(1/4), and the warning at or above it. */
static void test_critical_speed_warning(void **state) {
  (void)state;
  xd_track_params t = {.length = 30.0, .dx = 0.01,
                       .bending_stiffness = XD_T1_EI,
                       .mass_per_length = XD_T1_M, .bed_stiffness = XD_T1_K,
                       .bed_viscosity = XD_T1_ETA,
                       .boundary = XD_BOUNDARY_SIMPLY_SUPPORTED};
  XD_ASSERT_REL(xd_critical_speed(&t),
                xd_critical_speed_cf(XD_T1_K, XD_T1_EI, XD_T1_M), 1e-14);
  xd_case *c = load_text(VALID);
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_case_set(c, "vehicle.speed=300 m/s", &err), XD_OK);
  char *buf = NULL;
  size_t len = 0;
  FILE *warn = open_memstream(&buf, &len);
  assert_non_null(warn);
  xd_params p;
  assert_int_equal(xd_case_resolve(c, &p, warn, &err), XD_OK);
  fclose(warn);
  assert_non_null(strstr(buf, "critical speed"));
  assert_non_null(strstr(buf, "[vehicle] speed"));
  free(buf);
  xd_case_destroy(&c);
}

typedef struct {
  const char *label;
  const char *text; /* NULL: the file below */
  const char *file;
  const char *set;  /* optional override */
  const char *want[3];
} bad_row;

#define NOFILE XD_TEST_TMPDIR "/no-such-dir/missing.ini"

static const bad_row bad_rows[] = {
    {"unreadable file", NULL, NOFILE, NULL, {"missing.ini", "cannot read", 0}},
    {"INI syntax", TRACK "length 30 m\n", NULL, NULL,
     {"t:8:", "INI syntax error", 0}},
    {"unknown section", VALID "[trak]\ndx = 1 mm\n", NULL, NULL,
     {"[trak]", "did you mean '[track]'?", "dx"}},
    {"unknown key", TRACK "[vehicle]\nsped = 100 km/h\n" GEOMETRY, NULL, NULL,
     {"[vehicle]", "'sped'", "did you mean 'speed'?"}},
    {"key outside a section", "speed = 1 m/s\n" VALID, NULL, NULL,
     {"speed", "outside any section", "t:1:"}},
    {"duplicate key", VALID "[track]\ndx = 5 mm\n", NULL, NULL,
     {"[track]", "duplicate key 'dx'", "t:17:"}},
    {"continuation line", TRACK "  speed = 3 m/s\n" VEHICLE GEOMETRY, NULL,
     NULL, {"[track]", "continuation", "bed_viscosity"}},
    {"missing required", TRACK VEHICLE "[geometry]\ndip_depth = 3 mm\n", NULL,
     NULL, {"[geometry]", "missing required key 'nose_position'", 0}},
    {"no unit", VALID, NULL, "vehicle.speed=100",
     {"[vehicle] speed", "has no unit", "--set"}},
    {"wrong dimension", VALID, NULL, "track.bed_stiffness=16 kN/mm",
     {"[track] bed_stiffness", "has dimension of N/m, expected N/m^2",
      "force per length per length"}},
    {"bad number", VALID, NULL, "vehicle.wheel_load=lots kN",
     {"[vehicle] wheel_load", "not a number", 0}},
    {"bad unit", VALID, NULL, "vehicle.speed=100 kmh",
     {"[vehicle] speed", "cannot parse the unit 'kmh'", 0}},
    {"mass <= 0", VALID, NULL, "track.mass_per_length=0 kg/m",
     {"[track] mass_per_length", "expected a value > 0", 0}},
    {"EI <= 0", VALID, NULL, "track.bending_stiffness=-1 N*m^2",
     {"[track] bending_stiffness", "expected a value > 0", 0}},
    {"k <= 0", VALID, NULL, "track.bed_stiffness=0 N/m^2",
     {"[track] bed_stiffness", "expected a value > 0", 0}},
    {"dx <= 0", VALID, NULL, "track.dx=0 m",
     {"[track] dx", "expected a value > 0", 0}},
    {"speed <= 0", VALID, NULL, "vehicle.speed=-10 km/h",
     {"[vehicle] speed", "expected a value > 0", 0}},
    {"length <= 0", VALID, NULL, "track.length=0 m",
     {"[track] length", "expected a value > 0", 0}},
    {"m_U < 0", VALID, NULL, "vehicle.unsprung_mass=-1 kg",
     {"[vehicle] unsprung_mass", "expected a value >= 0", 0}},
    {"eta < 0", VALID, NULL, "track.bed_viscosity=-1 N*s/m^2",
     {"[track] bed_viscosity", "expected a value >= 0", 0}},
    {"dx does not divide", VALID, NULL, "track.dx=7 mm",
     {"[track] dx", "whole cells", 0}},
    {"x_start outside", VALID, NULL, "vehicle.x_start=-1 m",
     {"[vehicle] x_start", "outside the beam", 0}},
    {"x_end outside", VALID, NULL, "vehicle.x_end=31 m",
     {"[vehicle] x_end", "outside the beam", 0}},
    {"x_end <= x_start", VALID, NULL, "vehicle.x_end=5 m",
     {"[vehicle] x_end", "x_end > x_start", 0}},
    {"bad enum", VALID, NULL, "track.boundary=free",
     {"[track] boundary", "'simply-supported', 'clamped'", "'free'"}},
    {"no sprung mass", VALID, NULL, "vehicle.unsprung_mass=10.2 t",
     {"[vehicle] unsprung_mass", "sprung mass", "suspension_frequency"}},
    {"max_order 6", VALID, NULL, "solver.max_order=6",
     {"[solver] max_order", "6", 0}},
    {"method cvode", VALID "[solver]\nmethod = cvode\n", NULL, NULL,
     {"[solver] method", "has no rigid contact", "t:17:"}},
    {"hertz with newmark", VALID, NULL, "solver.contact=hertz",
     {"[solver] contact", "(ida, cvode, arkode)", 0}},
    {"every < 1", VALID, NULL, "output.every=0",
     {"[output] every", "expected a value >= 1", 0}},
    {"--set unknown key", VALID, NULL, "vehicle.sped=100 km/h",
     {"--set", "[vehicle]", "did you mean 'speed'?"}},
    {"--set unknown section", VALID, NULL, "vehicel.speed=1 m/s",
     {"--set", "[vehicel]", "did you mean '[vehicle]'?"}},
    {"--set no '='", VALID, NULL, "vehicle.speed",
     {"--set", "vehicle.speed", "section.key=value"}},
    /* the limits of docs/cases.md */
    {"SI overflow to inf", VALID, NULL, "track.bed_stiffness=1e300 kN/mm^2",
     {"[track] bed_stiffness", "is inf N/m^2 in SI", "1e+30"}},
    {"magnitude too large", VALID, NULL, "vehicle.wheel_load=1e300 kN",
     {"[vehicle] wheel_load", "magnitude within", 0}},
    {"magnitude too small", VALID, NULL, "geometry.dip_length=1e-300 m",
     {"[geometry] dip_length", "magnitude within", 0}},
    {"hexadecimal", VALID, NULL, "track.dx=0x28 m",
     {"[track] dx", "hexadecimal", 0}},
    {"nan", VALID, NULL, "track.dx=nan m", {"[track] dx", "not a number", 0}},
    {"too many cells", VALID, NULL, "track.dx=1e-7 m",
     {"[track] dx", "3e+08 cells", "at most 4000000"}},
    {"too few cells", VALID, NULL, "track.dx=10 m",
     {"[track] dx", ">= 4", 0}},
    {"too many steps", VALID, NULL, "solver.dt=1e-12 s",
     {"[solver] dt", "time steps", "between 1 and"}},
    {"no step", VALID, NULL, "solver.dt=1 s",
     {"[solver] dt", "0.72 time steps", "between 1"}},
    {"too many samples", VALID "[solver]\nmethod = ida\n", NULL,
     "solver.output_interval=1e-12 s",
     {"[solver] output_interval", "output samples", 0}},
    {"fractional cycles", VALID, NULL, "longterm.cycles=1.5",
     {"[longterm] cycles", "whole number", 0}},
    {"too many cycles", VALID, NULL, "longterm.cycles=2e9",
     {"[longterm] cycles", "at most 1000000000", 0}},
    {"too many snapshots", VALID, NULL, "longterm.snapshots=20000",
     {"[longterm] snapshots", "at most 10000", 0}},
    {"bad snapshot list", VALID, NULL, "longterm.snapshot_cycles=10,,20",
     {"[longterm] snapshot_cycles", "separated by commas", 0}},
    {"inf snapshot", VALID, NULL, "longterm.snapshot_cycles=inf",
     {"[longterm] snapshot_cycles", "whole decimal", 0}},
    {"comment in a --set value", VALID, NULL, "output.file=a.h5 ;b",
     {"--set", "[output]", "comment"}},
    /* the graded mesh (issue #22) */
    {"dx_max < dx", VALID, NULL, "track.dx_max=5 mm",
     {"[track] dx_max", "at least dx", 0}},
    {"grading 1", VALID, NULL, "track.grading=1",
     {"[track] grading", "(1, 1.5]", 0}},
    {"grading 1.6", VALID, NULL, "track.grading=1.6",
     {"[track] grading", "1.5", 0}},
    {"fine zone outside the track", TRACK "fine_zone = 4 m, 40 m\n" VEHICLE
     GEOMETRY, NULL, NULL,
     {"[track] fine_zone", "within the track [0, 30] m", "t:8:"}},
    {"fine zone without the nose", TRACK "fine_zone = 12 m, 20 m\n" VEHICLE
     GEOMETRY, NULL, NULL,
     {"[track] fine_zone", "does not hold the crossing's nose", 0}},
    {"fine zone not two lengths", VALID, NULL, "track.fine_zone=4 m",
     {"[track] fine_zone", "is not two lengths", 0}},
    {"band and lambda_max", VALID "[trajectory]\nband = D1\nlambda_max = 30 m\n",
     NULL, NULL, {"[trajectory] band = 'D1'", "lambda_max", "both given"}},
    {"unknown band", VALID, NULL, "trajectory.band=D3",
     {"[trajectory] band = 'D3'", "'D1', 'D2' or 'settlement'", 0}},
    {"graded mesh with newmark-paper", TRACK
     "dx_max = 50 mm\nfine_zone = 4 m, 20 m\n" VEHICLE GEOMETRY, NULL, NULL,
     {"[track] dx_max", "newmark-paper", "uniform grid"}},
};

/* [trajectory] band: the named bands set the two wavelengths (EN 13848-1's
 * D1 3-25 m and D2 25-70 m, written here by hand). */
static void test_named_bands(void **state) {
  (void)state;
  const char *names[4] = {"short", "D1", "D2", "settlement"};
  const double lo[4] = {0.2, 3.0, 25.0, 3.0}, hi[4] = {3.0, 25.0, 70.0, 40.0};
  for (int b = 0; b < 4; ++b) {
    xd_case *c = load_text(VALID);
    char set[64];
    snprintf(set, sizeof set, "trajectory.band=%s", names[b]);
    xd_error err;
    xd_error_clear(&err);
    assert_int_equal(xd_case_set(c, set, &err), XD_OK);
    xd_params p;
    resolve_ok(c, &p);
    XD_ASSERT_REL(p.trajectory.lambda_min, lo[b], 1e-15);
    XD_ASSERT_REL(p.trajectory.lambda_max, hi[b], 1e-15);
    /* the resolved text a result file keeps loads to the same band */
    char *text = NULL;
    assert_int_equal(xd_case_resolved_text(c, &p, &text, &err), XD_OK);
    xd_case *c2 = load_text(text);
    xd_params p2;
    resolve_ok(c2, &p2);
    assert_true(p2.trajectory.lambda_min == lo[b] &&
                p2.trajectory.lambda_max == hi[b]);
    free(text);
    xd_case_destroy(&c2);
    xd_case_destroy(&c);
  }
}

static void test_bad_input_table(void **state) {
  (void)state;
  for (size_t i = 0; i < sizeof bad_rows / sizeof bad_rows[0]; ++i) {
    const bad_row *r = &bad_rows[i];
    xd_error err;
    xd_error_clear(&err);
    xd_case *c = NULL;
    xd_params p;
    int rc = r->text ? xd_case_load_string("t", r->text, ".", &c, &err)
                     : xd_case_load_file(r->file, &c, &err);
    if (rc == XD_OK && r->set) rc = xd_case_set(c, r->set, &err);
    if (rc == XD_OK) rc = xd_case_resolve(c, &p, NULL, &err);
    xd_case_destroy(&c);
    if (rc != XD_ERR_INPUT)
      fail_msg("row '%s': expected XD_ERR_INPUT, got %d (%s)", r->label, rc,
               err.msg);
    assert_int_equal(err.code, XD_ERR_INPUT);
    for (int w = 0; w < 3 && r->want[w]; ++w)
      if (!strstr(err.msg, r->want[w]))
        fail_msg("row '%s': message lacks '%s':\n  %s", r->label, r->want[w],
                 err.msg);
    if (strchr(err.msg, '\n'))
      fail_msg("row '%s': message is not one line: %s", r->label, err.msg);
  }
}

static char *read_all(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = calloc((size_t)n + 1, 1);
  if (s && fread(s, 1, (size_t)n, f) != (size_t)n) s[0] = '\0';
  fclose(f);
  return s;
}

/* docs/cases.md holds `crossdyn keys` verbatim: no key goes undocumented and
 * no meaning goes stale. */
/* The resolved text is a case that resolves to the same parameters (every
 * key compared by xd_params_diff, which must itself see a change). */
static void test_resolved_text_round_trip(void **state) {
  (void)state;
  xd_case *c = load_text(VALID "[solver]\nmethod = ida\n");
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_case_set(c, "vehicle.speed=160 km/h", &err), XD_OK);
  assert_int_equal(xd_case_set(c, "longterm.snapshot_cycles=3, 10", &err),
                   XD_OK);
  xd_params a, b;
  resolve_ok(c, &a);
  char *text = NULL;
  assert_int_equal(xd_case_resolved_text(c, &a, &text, &err), XD_OK);
  assert_non_null(strstr(text, "speed = 160 km/h\n"));
  assert_null(strstr(text, "; --set")); /* overrides are real keys */
  xd_case *r = load_text(text);
  resolve_ok(r, &b);
  char diff[1024];
  assert_int_equal(xd_params_diff(&a, &b, NULL, diff, sizeof diff), 0);
  b.vehicle.speed *= 1.0 + 1e-9;
  b.solver.method = XD_METHOD_CVODE;
  assert_int_equal(xd_params_diff(&a, &b, NULL, diff, sizeof diff), 2);
  assert_non_null(strstr(diff, "[vehicle] speed: 44.44444444 m/s vs"));
  assert_non_null(strstr(diff, "[solver] method: ida vs cvode"));
  const char *skip[] = {"vehicle.speed", NULL};
  assert_int_equal(xd_params_diff(&a, &b, skip, diff, sizeof diff), 1);
  free(text);
  xd_case_destroy(&r);
  xd_case_destroy(&c);
}

static void test_docs_cover_every_key(void **state) {
  (void)state;
  char *doc = read_all(XD_SOURCE_DIR "/docs/cases.md");
  assert_non_null(doc);
  char name[128];
  for (size_t i = 0; i < xd_case_num_keys; ++i) {
    snprintf(name, sizeof name, "`%s.%s`", xd_case_keys[i].section,
             xd_case_keys[i].key);
    if (!strstr(doc, name)) fail_msg("docs/cases.md does not list %s", name);
  }
  char *md = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&md, &len);
  assert_non_null(f);
  xd_case_keys_markdown(f);
  fclose(f);
  if (!strstr(doc, md))
    fail_msg("docs/cases.md is stale: regenerate the reference with "
             "`crossdyn keys`");
  free(md);
  free(doc);
}

static void count_visit(void *ctx, const char *section, const char *key,
                        int is_number, double value, const char *text,
                        const char *units) {
  size_t *n = ctx;
  const xd_key *k = &xd_case_keys[*n];
  assert_string_equal(section, k->section); /* table order */
  assert_string_equal(key, k->key);
  assert_string_equal(units, k->unit);
  if (strcmp(key, "speed") == 0) {
    assert_true(is_number);
    XD_ASSERT_REL(value, 1e5 / 3600.0, 1e-12);
  }
  if (strcmp(key, "boundary") == 0) {
    assert_false(is_number);
    assert_string_equal(text, "simply-supported");
  }
  ++*n;
}

static void test_visit_every_key(void **state) {
  (void)state;
  xd_case *c = load_text(VALID);
  xd_params p;
  resolve_ok(c, &p);
  size_t n = 0;
  xd_params_visit(&p, count_visit, &n);
  assert_int_equal(n, xd_case_num_keys);
  xd_case_destroy(&c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_default_is_table1),
      cmocka_unit_test(test_defaults),
      cmocka_unit_test(test_overrides),
      cmocka_unit_test(test_file_name_and_table_path),
      cmocka_unit_test(test_critical_speed_warning),
      cmocka_unit_test(test_bad_input_table),
      cmocka_unit_test(test_named_bands),
      cmocka_unit_test(test_resolved_text_round_trip),
      cmocka_unit_test(test_docs_cover_every_key),
      cmocka_unit_test(test_visit_every_key),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
