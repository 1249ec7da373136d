/* crossdyn io/case: the key table. Every key a case file may hold, its unit,
 * default, range, target field, meaning and origin in the paper. */
#include <stddef.h>
#include <string.h>

#include "crossdyn/settlement.h"
#include "crossdyn/solver.h"
#include "io/case_impl.h"

_Static_assert(sizeof(xd_boundary) == sizeof(int), "enums are stored as int");
_Static_assert(sizeof(xd_method) == sizeof(int), "enums are stored as int");
_Static_assert(sizeof(xd_contact) == sizeof(int), "enums are stored as int");
_Static_assert(sizeof(xd_initial_state) == sizeof(int),
               "enums are stored as int");
_Static_assert(sizeof(xd_linear_solver) == sizeof(int),
               "enums are stored as int");

/* Word lists: the index is the enum value (params.h). */
static const char *const boundary_words[] = {"simply-supported", "clamped",
                                             NULL};
/* the solvers' names come from their registry (src/solver/registry.c) */
#define method_words xd_solver_words
static const char *const contact_words[] = {"rigid", "hertz", NULL};
static const char *const initial_words[] = {"static", "rest", NULL};
static const char *const linsol_words[] = {"band", "klu", NULL};
static const char *const arkode_words[] = {"esdirk3", "esdirk4", "sdirk4",
                                           NULL};
static const char *const path_words[] = {"off", "on", "rail", "gap", NULL};
static const char *const bed_words[] = {"bilateral", "tensionless", NULL};
static const char *const void_words[] = {"cosine", "rectangular", NULL};
static const char *const jump_words[] = {"off", "adaptive", "settled",
                                         "geometric", NULL};

const char *const xd_case_sections[] = {
    "track",    "vehicle", "geometry",   "solver", "output", "settlement",
    "longterm", "sensor",  "trajectory", "record", "campaign", NULL};

#define OFF(member) offsetof(xd_params, member)
#define SZ(member) sizeof(((xd_params *)0)->member)

/* Shorthands: Q = quantity, T = text (a string or a file name, the
 * buffer's size from the member), E = one of words; field order as in
 * xd_key. */
#define Q(sec, key, unit, def, range, lo, member, meaning, ref)               \
  {sec, key, XD_KIND_QUANTITY, unit, def, 0, range, lo, 0.0, OFF(member), 0,   \
   NULL, meaning, ref}
#define T(sec, key, kind, member, meaning, ref)                               \
  {sec, key, XD_KIND_##kind, "", "", 0, XD_RANGE_ANY, 0.0, 0.0, OFF(member),    \
   SZ(member), NULL, meaning, ref}
#define E(sec, key, words, def, member, meaning, ref)                         \
  {sec, key, XD_KIND_ENUM, "", def, 0, XD_RANGE_ANY, 0.0, 0.0, OFF(member), 0, \
   words, meaning, ref}

const xd_key xd_case_keys[] = {
    /* [track] */
    Q("track", "length", "m", NULL, XD_RANGE_POSITIVE, 0.0, track.length,
      "beam length L; the beam runs from x = 0 to x = L",
      "model-notes S2 (not in the paper)"),
    Q("track", "dx", "m", NULL, XD_RANGE_POSITIVE, 0.0, track.dx,
      "grid spacing; must divide length into whole cells",
      "eq. (3)-(4)"),
    Q("track", "bending_stiffness", "N*m^2", NULL, XD_RANGE_POSITIVE, 0.0,
      track.bending_stiffness, "rail bending stiffness EI_T",
      "eq. (1), Table 1"),
    Q("track", "mass_per_length", "kg/m", NULL, XD_RANGE_POSITIVE, 0.0,
      track.mass_per_length, "track mass per length m_T",
      "eq. (1), Table 1"),
    Q("track", "bed_stiffness", "N/m^2", NULL, XD_RANGE_POSITIVE, 0.0,
      track.bed_stiffness, "bed (support) stiffness per length k_T",
      "eq. (1), Table 1; model-notes K6"),
    Q("track", "bed_viscosity", "N*s/m^2", NULL, XD_RANGE_NONNEG, 0.0,
      track.bed_viscosity, "bed viscosity per length eta_T (0 = undamped)",
      "eq. (1), Table 1"),
    E("track", "boundary", boundary_words, "simply-supported", track.boundary,
      "beam end condition (ghost nodes)", "model-notes S2"),
    {"track", "dx_max", XD_KIND_QUANTITY, "m", "auto", 1, XD_RANGE_POSITIVE,
     0.0, 0.0, OFF(track.dx_max), 0, NULL,
     "coarsest spacing of a graded mesh, reached outside fine_zone (auto = "
     "dx: the uniform grid)",
     "docs/model.md, graded mesh (M1)"},
    T("track", "fine_zone", STRING, track.fine_zone,
      "the interval X0, X1 held at dx on a graded mesh, e.g. 2 m, 32 m; it "
      "must hold the crossing's nose (empty = the whole track)",
      "docs/model.md, graded mesh (M1)"),
    {"track", "grading", XD_KIND_REAL, "", "1.05", 0, XD_RANGE_CLOSED, 1.0,
     1.5, OFF(track.grading), 0, NULL,
     "largest ratio of neighbouring cell lengths where the mesh grades, "
     "in (1, 1.5]",
     "docs/model.md, graded mesh (M2)"},
    E("track", "bed", bed_words, "bilateral", track.bed,
      "bilateral: the bed pushes and pulls (the paper's); tensionless: it "
      "pushes only, k max(0, w - g) with damping in contact, the rail "
      "hanging under hanging_mass over a gap g",
      "model-notes B1-B4"),
    {"track", "hanging_mass", XD_KIND_QUANTITY, "kg/m", "auto", 1,
     XD_RANGE_NONNEG, 0.0, 0.0, OFF(track.hanging_mass), 0, NULL,
     "mass per length whose weight a tensionless bed carries: the rail and "
     "its sleepers (auto = mass_per_length)",
     "model-notes B2"},
    Q("track", "bed_smoothing", "m", "1 um", XD_RANGE_POSITIVE, 0.0,
      track.bed_smoothing,
      "width of the tensionless bed's regularised contact (ida, cvode, "
      "arkode): exact outside |w - g| < bed_smoothing",
      "model-notes B3"),
    Q("track", "void_start", "m", "0 m", XD_RANGE_NONNEG, 0.0,
      track.void_start, "start of a prescribed void under the rail",
      "model-notes B5"),
    Q("track", "void_end", "m", "0 m", XD_RANGE_NONNEG, 0.0, track.void_end,
      "end of the prescribed void", "model-notes B5"),
    Q("track", "void_depth", "m", "0 m", XD_RANGE_NONNEG, 0.0,
      track.void_depth,
      "depth of the prescribed void, the gap g between the rail's rest "
      "position and the bed (0 = none; needs bed = tensionless)",
      "model-notes B5"),
    E("track", "void_shape", void_words, "cosine", track.void_shape,
      "cosine: g = depth (1 - cos 2 pi s)/2 over the void (C1); "
      "rectangular: the full depth at the nodes inside",
      "model-notes B5"),
    T("track", "gap_table", PATH, track.gap_table,
      "measured gap under the rail, a file (x, g >= 0) read as the "
      "[geometry] table is, linear between its points and added to the "
      "prescribed void, relative to the case file; empty = none (needs bed "
      "= tensionless)",
      "model-notes B6"),
    /* [vehicle] */
    Q("vehicle", "wheel_load", "N", NULL, XD_RANGE_POSITIVE, 0.0,
      vehicle.wheel_load, "static wheel force F_0", "Table 1; model-notes S3"),
    Q("vehicle", "unsprung_mass", "kg", NULL, XD_RANGE_NONNEG, 0.0,
      vehicle.unsprung_mass, "unsprung (wheel) mass m_U (0 = massless load)",
      "Table 1; eq. (15), model-notes S4"),
    Q("vehicle", "speed", "m/s", NULL, XD_RANGE_POSITIVE, 0.0, vehicle.speed,
      "constant vehicle speed v (warning at or above the critical speed)",
      "eq. (6); not given in the paper"),
    Q("vehicle", "x_start", "m", NULL, XD_RANGE_ANY, 0.0, vehicle.x_start,
      "contact point at t = 0, in [0, length]", "eq. (6)"),
    Q("vehicle", "x_end", "m", NULL, XD_RANGE_ANY, 0.0, vehicle.x_end,
      "contact point at the end of the pass, in (x_start, length]",
      "eq. (6)"),
    Q("vehicle", "suspension_frequency", "Hz", "1.5 Hz", XD_RANGE_NONNEG, 0.0,
      vehicle.suspension_frequency,
      "natural frequency f_S of the sprung mass F_0/g - m_U "
      "(0 = constant load)",
      "model-notes S3"),
    {"vehicle", "suspension_damping_ratio", XD_KIND_REAL, "", "0.1", 0,
     XD_RANGE_NONNEG, 0.0, 0.0, OFF(vehicle.suspension_damping_ratio), 0, NULL,
     "suspension damping ratio zeta_S", "model-notes S3"},
    Q("vehicle", "gravity", "m/s^2", "9.81 m/s^2", XD_RANGE_POSITIVE, 0.0,
      vehicle.gravity, "gravitational acceleration g (sprung mass F_0/g - m_U)",
      "model-notes S3"),
    Q("vehicle", "hertz_stiffness", "N/m", "0 N/m", XD_RANGE_NONNEG, 0.0,
      vehicle.hertz_stiffness,
      "hertz contact: linearised contact stiffness at F_0, 1.5 C_H^(2/3) "
      "F_0^(1/3) (0 = from wheel_radius)",
      "issue #3; validation-anchors 5"),
    Q("vehicle", "wheel_radius", "m", "0.46 m", XD_RANGE_POSITIVE, 0.0,
      vehicle.wheel_radius,
      "hertz contact: wheel radius R for C_H = G^(-3/2), G = 3.86e-8 "
      "R^(-0.115) m/N^(2/3)",
      "Jenkins et al. (1974)"),
    /* [geometry] */
    Q("geometry", "nose_position", "m", NULL, XD_RANGE_ANY, 0.0,
      geometry.nose_position, "crossing nose position x_ED (centre of the dip)",
      "eq. (31), model-notes G1"),
    Q("geometry", "dip_depth", "m", "0 m", XD_RANGE_ANY, 0.0,
      geometry.dip_depth, "design dip depth zhat_ED (> 0 a dip, 0 = none)",
      "eq. (31), Table 2, model-notes G1"),
    Q("geometry", "dip_length", "m", "2 m", XD_RANGE_POSITIVE, 0.0,
      geometry.dip_length, "design dip length lambda_ED",
      "eq. (31), Table 2, model-notes G1"),
    Q("geometry", "nose_smoothing_length", "m", "0 m", XD_RANGE_NONNEG, 0.0,
      geometry.nose_smoothing_length,
      "rounds the kink of the dip at the nose over this length (0 = the "
      "paper's sharp kink)",
      "eq. (31), model-notes G1 and pitfalls"),
    Q("geometry", "wear_length", "m", "0.5 m", XD_RANGE_POSITIVE, 0.0,
      geometry.wear_length, "total width lambda_EW of the wear bump",
      "eq. (32), Table 2, model-notes G2"),
    Q("geometry", "wear_offset", "m", "0.1 m", XD_RANGE_ANY, 0.0,
      geometry.wear_offset, "offset dx_EW of the wear centre from the nose",
      "eq. (32), Table 2, model-notes G2"),
    Q("geometry", "wear_rate", "m", "1e-6 mm", XD_RANGE_NONNEG, 0.0,
      geometry.wear_rate,
      "wear depth per load cycle f_EW (give e.g. `1e-6 mm`)",
      "eq. (33), Table 2, model-notes G3"),
    {"geometry", "wear_cycles", XD_KIND_COUNT, "", "0", 0, XD_RANGE_NONNEG,
     0.0, 0.0, OFF(geometry.wear_cycles), 0, NULL,
     "load cycles n for the wear depth zhat_EW = f_EW n",
     "eq. (33), model-notes G3"},
    T("geometry", "table", PATH, geometry.table,
      "measured geometry file (x, z_E), relative to the case file; "
      "empty = none",
      "model-notes G4"),
    /* [solver] */
    E("solver", "method", method_words, "newmark-paper", solver.method,
      "time integration, a row of the solver registry: the paper's "
      "fixed-step scheme, the IDA reference, or the CVODE and ARKODE "
      "cross-checks (hertz contact only)",
      "eq. (25)-(28), model-notes S7; docs/model.md, adding a solver"),
    {"solver", "dt", XD_KIND_QUANTITY, "s", "auto", 1, XD_RANGE_POSITIVE, 0.0,
     0.0, OFF(solver.dt), 0, NULL,
     "time step of fixed-step schemes; auto = dx/v (one node per step)",
     "eq. (25)-(28); not given in the paper"},
    {"solver", "rtol", XD_KIND_REAL, "", "1e-6", 0, XD_RANGE_POSITIVE, 0.0,
     0.0, OFF(solver.rtol), 0, NULL, "relative tolerance (adaptive solvers)",
     "-"},
    Q("solver", "atol", "m", "1e-9 m", XD_RANGE_POSITIVE, 0.0, solver.atol,
      "absolute tolerance on displacements (adaptive solvers)", "-"),
    Q("solver", "atol_velocity", "m/s", "1e-4 m/s", XD_RANGE_POSITIVE, 0.0,
      solver.atol_velocity,
      "absolute tolerance on velocities (adaptive solvers)", "-"),
    {"solver", "max_order", XD_KIND_INT, "", "2", 0, XD_RANGE_CLOSED, 1.0, 5.0,
     OFF(solver.max_order), 0, NULL,
     "maximum BDF order of IDA (2: A-stable on the beam's grid modes)",
     "docs/model.md"},
    {"solver", "output_interval", XD_KIND_QUANTITY, "s", "auto", 1,
     XD_RANGE_POSITIVE, 0.0, 0.0, OFF(solver.output_interval), 0, NULL,
     "sampling interval of the /pass series and probes for adaptive "
     "solvers (the envelopes are exact between samples); auto = dx/v "
     "(every node crossing)",
     "docs/output.md"},
    E("solver", "contact", contact_words, "rigid", solver.contact,
      "wheel-rail contact: rigid (the paper's) or a Hertz spring with loss of "
      "contact (ida, cvode)",
      "model-notes S4, S5"),
    E("solver", "initial_state", initial_words, "static", solver.initial_state,
      "start from the static deflection at x_start, or from rest (29)",
      "eq. (29), model-notes S7"),
    E("solver", "linear_solver", linsol_words, "band", solver.linear_solver,
      "linear solver of ida and cvode: band (the beam's bordered band LU "
      "with a Schur complement for the vehicle) or klu (sparse LU); the "
      "same solutions to rounding",
      "docs/model.md"),
    E("solver", "arkode_method", arkode_words, "esdirk3",
      solver.arkode_method,
      "DIRK method of arkode: esdirk3 (4 stages, order 3), esdirk4 (6 "
      "stages, order 4), sdirk4 (5 stages, order 4), all L-stable",
      "docs/model.md, ARKODE"),
    /* [output] */
    T("output", "file", STRING, output.file,
      "HDF5 output file, relative to the current directory; empty = "
      "`<case name>.h5` (-o overrides)",
      "docs/output.md"),
    {"output", "every", XD_KIND_INT, "", "1", 0, XD_RANGE_AT_LEAST, 1.0, 0.0,
     OFF(output.every), 0, NULL, "record every n-th time step in /pass",
     "docs/output.md"},
    T("output", "probes", STRING, output.probes,
      "positions x of time-history probes of z, z_t and the support load "
      "(/pass/probes), comma-separated quantities, e.g. 15 m, 17 m; empty = "
      "none",
      "docs/output.md, probes"),
    Q("output", "field_interval", "s", "0 s", XD_RANGE_NONNEG, 0.0,
      output.field_interval,
      "interval of the snapshots of z and the support load over x "
      "(/pass/fields); 0 = none",
      "docs/output.md, fields"),
    /* [settlement] (issue #4; docs/settlement.md) */
    Q("settlement", "ballast_stiffness", "N/m^2", "0.048 kN/mm^2",
      XD_RANGE_POSITIVE, 0.0, settlement.ballast_stiffness,
      "ballast stiffness k_B0 of the new track; the new underlay has k_T = "
      "k_B0/3 (paper-consistent 0.048, paper-literal 0.012 kN/mm^2)",
      "eq. (37), (50), Table 3, model-notes K6"),
    Q("settlement", "settlement_limit", "m", "15 mm", XD_RANGE_POSITIVE, 0.0,
      settlement.settlement_limit,
      "limit settlement s_T0 at which the ballast resilience is exhausted",
      "eq. (37), Table 3, model-notes K2"),
    Q("settlement", "curvature_limit", "1/m", "2e-6 1/mm", XD_RANGE_POSITIVE,
      0.0, settlement.curvature_limit,
      "limit curvature kappa_0 of the settlement line (void: k_T = 0); the "
      "paper prints '2e-6 mm'",
      "eq. (36), (49), Table 3, model-notes K3-K5"),
    Q("settlement", "plastic_constant", "m^2/N", "0.16 mm^2/N",
      XD_RANGE_POSITIVE, 0.0, settlement.plastic_constant,
      "plastic constant c_P1: s_T1 = c_P1 max(q_0) over the load history",
      "eq. (41), (45), Table 4, model-notes L2"),
    {"settlement", "viscoplastic_constant", XD_KIND_REAL, "", "-3e-6", 0,
     XD_RANGE_CLOSED, -1.0, 0.0, OFF(settlement.viscoplastic_constant), 0,
     NULL,
     "viscoplastic constant c_P2 per load cycle (plain number, no unit): "
     "s_T2 = s_T1 (1 - exp(c_P2 c))/3",
     "eq. (42), (46), Table 4, model-notes L3"},
    Q("settlement", "curvature_length", "m", "4 m", XD_RANGE_POSITIVE, 0.0,
      settlement.curvature_length,
      "half-width ell_kappa of the weighted parabola fit that gives the "
      "curvature; the coupling loop is unstable below about 3 m with "
      "Table 3 (model-notes' 0.6 m sleeper spacing diverges: "
      "docs/longterm.md, loop stability)",
      "model-notes K7; docs/longterm.md; docs/settlement.md"),
    {"settlement", "window_margin", XD_KIND_REAL, "", "1", 0, XD_RANGE_NONNEG,
     0.0, 0.0, OFF(settlement.window_margin), 0, NULL,
     "evaluated window = [x_start + m/beta, x_end - m/beta], beta = "
     "(k_B0/(12 EI))^(1/4); outside it k_T is held at the edge value",
     "model-notes K8; docs/settlement.md"},
    Q("settlement", "axle_load", "kg", "22.5 t", XD_RANGE_POSITIVE, 0.0,
      settlement.axle_load,
      "axle load as a mass: one load cycle carries this tonnage",
      "model-notes L6"),
    E("settlement", "settlement_in_geometry", path_words, "off",
      settlement.settlement_in_geometry,
      "off: settlement changes the stiffness only (the paper's reading); "
      "on: the settlement line is also the wheel's path (short-wave "
      "unstable); rail: the rail's static line over the settled bed is, "
      "the beam bridging settlement shorter than its influence length; "
      "gap: the settlement opens a gap under the rail of a tensionless "
      "bed (the rail hangs over it)",
      "model-notes L7; docs/settlement.md"),
    /* [settlement] law and the laws' own keys (issue #11) */
    E("settlement", "law", xd_settlement_law_words, "paper", settlement.law,
      "settlement law: paper (eq. (41)-(47)), sato, shenton, li-selig, "
      "varandas, or paper-gradual (the paper's with s_T1 growing over "
      "plastic_cycles); each reads only its own keys",
      "docs/settlement.md, settlement laws"),
    {"settlement", "plastic_cycles", XD_KIND_COUNT, "", "4744", 0,
     XD_RANGE_POSITIVE, 0.0, 0.0, OFF(settlement.plastic_cycles), 0, NULL,
     "paper-gradual: N_1 of s_T1 = c_P1 H (1 - exp(-N/N_1)); 4744 puts 2/3 "
     "of the settlement at 2e6 cycles within the first 1e4 at a fixed load",
     "issue #11; the paper's section 4 (2/3 within 1e4 axles)"},
    Q("settlement", "sleeper_spacing", "m", "0.6 m", XD_RANGE_POSITIVE, 0.0,
      settlement.sleeper_spacing,
      "shenton, varandas, li-selig: sleeper spacing a; the sleeper load is "
      "Q = a q_0 (q_0 the support-load envelope, eq. (44))",
      "docs/settlement.md; model-notes K7 (0.6 m)"),
    Q("settlement", "sleeper_width", "m", "0.3 m", XD_RANGE_POSITIVE, 0.0,
      settlement.sleeper_width,
      "li-selig: sleeper bottom width B (2:1 stress spread over B x L)",
      "docs/settlement.md"),
    Q("settlement", "sleeper_length", "m", "1.3 m", XD_RANGE_POSITIVE, 0.0,
      settlement.sleeper_length,
      "li-selig: bearing length L of the sleeper per rail seat (half a "
      "2.6 m sleeper)",
      "docs/settlement.md"),
    Q("settlement", "sato_reference_load", "N/m", "30 kN/m", XD_RANGE_POSITIVE,
      0.0, settlement.sato_reference_load,
      "sato: support load q_ref at which gamma and beta hold; s scales as "
      "q/q_ref",
      "docs/settlement.md (crossdyn's load scaling)"),
    Q("settlement", "sato_gamma", "m", "5 mm", XD_RANGE_NONNEG, 0.0,
      settlement.sato_gamma,
      "sato: initial settlement gamma of s = gamma (1 - exp(-alpha N)) + "
      "beta N at q_ref",
      "Sato (1995); ROSE's example set"),
    {"settlement", "sato_alpha", XD_KIND_REAL, "", "1e-4", 0,
     XD_RANGE_POSITIVE, 0.0, 0.0, OFF(settlement.sato_alpha), 0, NULL,
     "sato: rate alpha of the initial settlement, per load cycle",
     "Sato (1995); ROSE's example set"},
    Q("settlement", "sato_beta", "m", "1e-5 mm", XD_RANGE_NONNEG, 0.0,
      settlement.sato_beta,
      "sato: linear settlement beta per load cycle at q_ref (give e.g. "
      "`1e-5 mm`)",
      "Sato (1995); ROSE's example set"),
    Q("settlement", "shenton_reference_load", "N", "20 kN", XD_RANGE_POSITIVE,
      0.0, settlement.shenton_reference_load,
      "shenton: sleeper load Q_ref at which K1 and K2 hold; s scales as "
      "(Q/Q_ref)^5",
      "Shenton (1985); docs/settlement.md"),
    Q("settlement", "shenton_k1", "m", "1 mm", XD_RANGE_NONNEG, 0.0,
      settlement.shenton_k1,
      "shenton: K1 of s = (Q/Q_ref)^5 (K1 N^0.2 + K2 N) (not published for "
      "this track: set to give about 20 mm at 2e6 cycles at Q_ref)",
      "Shenton (1985); docs/settlement.md"),
    Q("settlement", "shenton_k2", "m", "1e-6 mm", XD_RANGE_NONNEG, 0.0,
      settlement.shenton_k2,
      "shenton: K2 per load cycle, the linear term (give e.g. `1e-6 mm`)",
      "Shenton (1985); docs/settlement.md"),
    {"settlement", "li_selig_a", XD_KIND_REAL, "", "1.1", 0, XD_RANGE_POSITIVE,
     0.0, 0.0, OFF(settlement.li_selig_a), 0, NULL,
     "li-selig: a of eps_p (%) = a (sigma_d/sigma_s)^m N^b (CL, lean clay)",
     "Li & Selig (1996), Table 2"},
    {"settlement", "li_selig_b", XD_KIND_REAL, "", "0.16", 0,
     XD_RANGE_POSITIVE, 0.0, 0.0, OFF(settlement.li_selig_b), 0, NULL,
     "li-selig: exponent b of N (CL)", "Li & Selig (1996), Table 2"},
    {"settlement", "li_selig_m", XD_KIND_REAL, "", "2.0", 0, XD_RANGE_POSITIVE,
     0.0, 0.0, OFF(settlement.li_selig_m), 0, NULL,
     "li-selig: exponent m of sigma_d/sigma_s (CL)",
     "Li & Selig (1996), Table 2"},
    Q("settlement", "li_selig_strength", "Pa", "100 kPa", XD_RANGE_POSITIVE,
      0.0, settlement.li_selig_strength,
      "li-selig: static (unconfined compressive) strength sigma_s of the "
      "subgrade soil",
      "Li & Selig (1996); docs/settlement.md (an assumed value)"),
    Q("settlement", "li_selig_depth", "m", "0.75 m", XD_RANGE_NONNEG, 0.0,
      settlement.li_selig_depth,
      "li-selig: depth z of the subgrade layer's middle below the sleeper "
      "bottom; sigma_d = a q_0 / ((B + z)(L + z))",
      "docs/settlement.md (2:1 load spread)"),
    Q("settlement", "li_selig_thickness", "m", "0.5 m", XD_RANGE_POSITIVE, 0.0,
      settlement.li_selig_thickness,
      "li-selig: thickness h of the subgrade layer; s = h eps_p / 100",
      "docs/settlement.md"),
    {"settlement", "varandas_alpha", XD_KIND_REAL, "", "0.6", 0,
     XD_RANGE_NONNEG, 0.0, 0.0, OFF(settlement.varandas_alpha), 0, NULL,
     "varandas: load exponent alpha", "Varandas et al. (2014); ROSE"},
    {"settlement", "varandas_beta", XD_KIND_REAL, "", "0.82", 0,
     XD_RANGE_NONNEG, 0.0, 0.0, OFF(settlement.varandas_beta), 0, NULL,
     "varandas: cycle exponent beta", "Varandas et al. (2014); ROSE"},
    Q("settlement", "varandas_gamma", "m", "10 mm", XD_RANGE_POSITIVE, 0.0,
      settlement.varandas_gamma,
      "varandas: settlement gamma of the reference test (F_0, N_0)",
      "Varandas et al. (2014); ROSE"),
    {"settlement", "varandas_reference_cycles", XD_KIND_COUNT, "", "1e6", 0,
     XD_RANGE_AT_LEAST, 1.0, 0.0, OFF(settlement.varandas_reference_cycles), 0,
     NULL, "varandas: cycles N_0 of the reference test",
     "Varandas et al. (2014); ROSE"},
    Q("settlement", "varandas_reference_load", "N", "50 kN", XD_RANGE_POSITIVE,
      0.0, settlement.varandas_reference_load,
      "varandas: sleeper load F_0 of the reference test",
      "Varandas et al. (2014); ROSE"),
    /* [longterm] (issue #4) */
    {"longterm", "cycles", XD_KIND_COUNT, "", "0", 0, XD_RANGE_NONNEG, 0.0,
     0.0, OFF(longterm.cycles), 0, NULL,
     "load cycles (axle passages) to simulate; 0 = one pass, no settlement "
     "loop (the paper's lifecycle: 2e6)",
     "eq. (42)-(50), model-notes L5, L6"},
    E("longterm", "cycle_jump", jump_words, "settled", longterm.cycle_jump,
      "off: one pass per cycle; adaptive: extrapolate the settlement over "
      "many cycles within tolerance; settled: adaptive with one plain pass "
      "after each accepted jump (fewer passes at tight tolerances); "
      "geometric: settled jumps of the fixed schedule dN = jump_ratio N, "
      "none rejected (a state smooth in the parameters: calibration)",
      "validation-anchors 6"),
    {"longterm", "tolerance", XD_KIND_REAL, "", "1e-2", 0, XD_RANGE_POSITIVE,
     0.0, 0.0, OFF(longterm.tolerance), 0, NULL,
     "cycle jump: largest settlement error c_P1 (4/3) |miss of the "
     "extrapolated load history| at the check pass, relative to s_T0, per "
     "jump (the paper case's lifecycle: 173 passes, 3.6e-3 of the largest "
     "settlement from a tight run; tolerance 1e-3 with max_change 0.01: 435 "
     "passes, 7e-4)",
     "docs/longterm.md, validation-anchors 6"},
    {"longterm", "max_change", XD_KIND_REAL, "", "0.02", 0, XD_RANGE_POSITIVE,
     0.0, 0.0, OFF(longterm.max_change), 0, NULL,
     "cycle jump: largest predicted change of the settlement (per s_T0) and "
     "of the stiffness (per k_B0) over one jump",
     "docs/longterm.md"},
    {"longterm", "jump_ratio", XD_KIND_REAL, "", "0.02", 0, XD_RANGE_POSITIVE,
     0.0, 0.0, OFF(longterm.jump_ratio), 0, NULL,
     "cycle_jump = geometric: each jump's dN / N (the first jump when N >= "
     "1/jump_ratio; plain passes before)",
     "docs/longterm.md"},
    T("longterm", "snapshot_cycles", STRING, longterm.snapshot_cycles,
      "extra snapshot cycles, comma-separated (e.g. 3e3,1e4,1e5,1e6,2e6)",
      "docs/longterm.md; the paper's Fig. 10, 11"),
    {"longterm", "snapshots", XD_KIND_INT, "", "40", 0, XD_RANGE_AT_LEAST, 1.0,
     0.0, OFF(longterm.snapshots), 0, NULL,
     "number of snapshot cycles, log-spaced from 1 to cycles",
     "docs/settlement.md"},
    /* [sensor] (issue #9; docs/measurements.md) */
    Q("sensor", "sample_rate", "Hz", "20 kHz", XD_RANGE_POSITIVE, 0.0,
      sensor.sample_rate, "sample rate of the virtual axle-box sensor",
      "docs/measurements.md"),
    Q("sensor", "noise", "m/s^2", "0 m/s^2", XD_RANGE_NONNEG, 0.0,
      sensor.noise, "white noise added to the acceleration, rms",
      "docs/measurements.md"),
    Q("sensor", "bias", "m/s^2", "0 m/s^2", XD_RANGE_ANY, 0.0, sensor.bias,
      "constant offset of the acceleration", "docs/measurements.md"),
    {"sensor", "scale_error", XD_KIND_REAL, "", "0", 0, XD_RANGE_CLOSED, -0.5,
     0.5, OFF(sensor.scale_error), 0, NULL,
     "relative gain error of the sensor: a_rec = (1 + e) a",
     "docs/measurements.md"},
    Q("sensor", "anti_alias", "Hz", "0 Hz", XD_RANGE_NONNEG, 0.0,
      sensor.anti_alias,
      "cut-off of the sensor's low-pass (0 = none; below sample_rate/2)",
      "docs/measurements.md"),
    {"sensor", "speed_error", XD_KIND_REAL, "", "0", 0, XD_RANGE_CLOSED, -0.2,
     0.2, OFF(sensor.speed_error), 0, NULL,
     "relative error of the odometer: the position channel advances at "
     "(1 + e) times the true speed",
     "docs/measurements.md"},
    {"sensor", "seed", XD_KIND_INT, "", "1", 0, XD_RANGE_AT_LEAST, 0.0, 0.0,
     OFF(sensor.seed), 0, NULL, "seed of the noise", "docs/measurements.md"},
    {"sensor", "x_start", XD_KIND_QUANTITY, "m", "auto", 1, XD_RANGE_ANY, 0.0,
     0.0, OFF(sensor.x_start), 0, NULL,
     "start of the measuring run (auto = [vehicle] x_start); a run longer "
     "than the vehicle's also makes the lifecycle record the wheel's path "
     "over it at each snapshot",
     "docs/measurements.md"},
    {"sensor", "runs", XD_KIND_INT, "", "1", 0, XD_RANGE_CLOSED, 1.0, 1000.0,
     OFF(sensor.runs), 0, NULL,
     "independent runs of the measuring wheel over the state, one record "
     "each (noise seeds seed, seed + 1, ...; -o holds one %d, the run "
     "number, when runs > 1): a campaign averages the runs of a tonnage",
     "docs/measurements.md"},
    {"sensor", "x_end", XD_KIND_QUANTITY, "m", "auto", 1, XD_RANGE_ANY, 0.0,
     0.0, OFF(sensor.x_end), 0, NULL,
     "end of the measuring run (auto = [vehicle] x_end)",
     "docs/measurements.md"},
    /* [trajectory] (issue #9) */
    Q("trajectory", "lambda_min", "m", "0.2 m", XD_RANGE_POSITIVE, 0.0,
      trajectory.lambda_min,
      "shortest wavelength of the band: f_hi = v / lambda_min",
      "docs/measurements.md"),
    Q("trajectory", "lambda_max", "m", "3 m", XD_RANGE_POSITIVE, 0.0,
      trajectory.lambda_max,
      "longest wavelength of the band: f_lo = v / lambda_max",
      "docs/measurements.md"),
    T("trajectory", "band", STRING, trajectory.band,
      "a named band instead of lambda_min and lambda_max: short (0.2-3 m, "
      "the crossing's dip and wear), D1 (3-25 m) or D2 (25-70 m) of EN "
      "13848-1, or settlement (3-40 m: D1 and the settlement wave's long "
      "tails, docs/measurements.md) (empty = the two keys)",
      "docs/measurements.md"),
    {"trajectory", "order", XD_KIND_INT, "", "4", 0, XD_RANGE_CLOSED, 1.0,
     8.0, OFF(trajectory.order), 0, NULL,
     "Butterworth order of each band-pass stage (applied forward and "
     "backward)",
     "docs/measurements.md"},
    {"trajectory", "taper", XD_KIND_REAL, "", "0.05", 0, XD_RANGE_CLOSED, 0.0,
     0.5, OFF(trajectory.taper), 0, NULL,
     "Tukey taper: the fraction of the record tapered at each end",
     "docs/measurements.md"},
    Q("trajectory", "dx", "m", "10 mm", XD_RANGE_POSITIVE, 0.0,
      trajectory.dx, "spacing of the trajectory's x grid",
      "docs/measurements.md"),
    /* [record] (issue #9): a record's attributes from the command line */
    T("record", "crossing", STRING, record.crossing,
      "name of the crossing (CSV import; overrides the file's)",
      "docs/measurements.md"),
    {"record", "tonnage", XD_KIND_QUANTITY, "kg", "auto", 1, XD_RANGE_NONNEG,
     0.0, 0.0, OFF(record.tonnage), 0, NULL,
     "traffic carried by the crossing when recorded, e.g. `12.4 Mt` (auto = "
     "the file's)",
     "docs/measurements.md"},
    T("record", "date", STRING, record.date,
      "date of the record, ISO 8601 (overrides the file's)",
      "docs/measurements.md"),
    {"record", "nose_position", XD_KIND_QUANTITY, "m", "auto", 1,
     XD_RANGE_ANY, 0.0, 0.0, OFF(record.nose_position), 0, NULL,
     "position of the crossing nose in the record's x (auto = the file's, "
     "if any)",
     "docs/measurements.md"},
    /* [campaign] (issue #9): trajectories over a crossing's lifecycle */
    Q("campaign", "reference_start", "m", "6 m", XD_RANGE_ANY, 0.0,
      campaign.reference_start,
      "start of the levelling zone, from the nose (each trajectory less its "
      "mean over the zone)",
      "docs/campaign.md"),
    Q("campaign", "reference_end", "m", "9 m", XD_RANGE_ANY, 0.0,
      campaign.reference_end, "end of the levelling zone, from the nose",
      "docs/campaign.md"),
    Q("campaign", "search_half_width", "m", "3 m", XD_RANGE_POSITIVE, 0.0,
      campaign.search_half_width,
      "the trough is the largest growth within this distance of the nose",
      "docs/campaign.md"),
    {"campaign", "wave_fraction", XD_KIND_REAL, "", "0.1", 0, XD_RANGE_CLOSED,
     0.01, 0.99, OFF(campaign.wave_fraction), 0, NULL,
     "the settlement wave is where the growth exceeds this fraction of its "
     "depth at the trough",
     "docs/campaign.md"},
};

const size_t xd_case_num_keys = sizeof xd_case_keys / sizeof xd_case_keys[0];

const xd_key *xd_case_find_key(const char *section, const char *key) {
  for (size_t i = 0; i < xd_case_num_keys; ++i)
    if (strcmp(xd_case_keys[i].section, section) == 0 &&
        strcmp(xd_case_keys[i].key, key) == 0)
      return &xd_case_keys[i];
  return NULL;
}

int xd_case_known_section(const char *section) {
  for (size_t i = 0; xd_case_sections[i]; ++i)
    if (strcmp(xd_case_sections[i], section) == 0) return 1;
  return 0;
}
