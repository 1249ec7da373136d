/** @file
 * @brief crossdyn: the resolved parameters of a case, all in SI units.
 *
 * A case file (INI with units, see docs/cases.md) is parsed and checked by
 * io/case (case.h: xd_case_resolve); the result is the plain struct
 * xd_params, one member struct per section of the case file. Everything
 * downstream (beam, geometry, vehicle, solvers, output) reads only this
 * struct. Every member is in SI units; docs/cases.md lists each key with
 * its default and limits. */
#ifndef CROSSDYN_PARAMS_H
#define CROSSDYN_PARAMS_H

#ifdef __cplusplus
extern "C" {
#endif

/** Size of the path buffers (file names) in the parameter structs. */
#define XD_PATH_MAX 4096
/** Size of the short string buffers (names, lists) in the structs. */
#define XD_NAME_MAX 256

/** @name Limits
 * Limits that every resolved case meets (docs/cases.md, "Limits"): grids
 * and step counts stay representable and the memory estimate is checked
 * before anything is allocated.
 * @{ */
#define XD_MAX_MAGNITUDE 1e30  /**< |SI value| of any quantity (or 0) ... */
#define XD_MIN_MAGNITUDE 1e-30 /**< ... at least this when not 0 */
#define XD_MAX_CELLS 4000000.0 /**< cells of the beam grid */
#define XD_MAX_STEPS 1e9       /**< time steps (or output samples) of a pass */
#define XD_MAX_CYCLES 1e9      /**< load cycles of a lifecycle (22500 Mt) */
#define XD_MAX_SNAPSHOTS 10000 /**< snapshot cycles of a lifecycle */
#define XD_MAX_PROBES 32       /**< [output] probes of a pass */
/** @} */

/** `[track] boundary`: the beam's end conditions. */
typedef enum {
  XD_BOUNDARY_SIMPLY_SUPPORTED = 0, /**< z = 0, z_xx = 0 at both ends */
  XD_BOUNDARY_CLAMPED = 1           /**< z = 0, z_x = 0 at both ends */
} xd_boundary;

/** `[solver] method`: the index of a row of the solver registry
 * (solver.h: xd_solver_at, xd_solver_words, xd_solver_of). The first three
 * rows have a name here; `arkode` (row 3: ARKODE's L-stable ESDIRK, the
 * second cross-check, implemented) and any later solver are rows without
 * one: find them by name (xd_solver_find, or the index of the word in
 * xd_solver_words). */
typedef enum {
  XD_METHOD_NEWMARK_PAPER = 0, /**< `newmark-paper`: the paper's fixed-step
                                    scheme, S5-S7 */
  XD_METHOD_IDA = 1,           /**< `ida`: IDA with the band or KLU linear
                                    solver, the reference (src/solver/ida) */
  XD_METHOD_CVODE = 2          /**< `cvode`: CVODE's BDF, a cross-check of
                                    the reference (src/solver/cvode) */
} xd_method;

/** `[solver] contact`: the wheel-rail contact model. */
typedef enum {
  XD_CONTACT_RIGID = 0, /**< wheel follows rail + geometry error */
  XD_CONTACT_HERTZ = 1  /**< Hertzian spring with loss of contact (ida,
                             cvode, arkode: solver.h capabilities) */
} xd_contact;

/** `[solver] initial_state`: the state at t = 0. */
typedef enum {
  XD_INIT_STATIC = 0, /**< static deflection under the wheel at x_start */
  XD_INIT_REST = 1    /**< z = z_t = z_tt = 0, eq. (29) */
} xd_initial_state;

/** `[solver] linear_solver`: the Newton matrix's solver (ida, cvode). */
typedef enum {
  XD_LINEAR_SOLVER_BAND = 0, /**< the beam's bordered band LU (ida, cvode) */
  XD_LINEAR_SOLVER_KLU = 1   /**< SuiteSparse KLU on the CSC matrix */
} xd_linear_solver;

/** `[track]`: the rail as an Euler-Bernoulli beam on a viscoelastic bed. */
typedef struct {
  double length;            /**< beam length L (m) */
  double dx;                /**< grid spacing (m), eq. (4); on a graded
                                 mesh the finest, held in the fine zone */
  double bending_stiffness; /**< EI_T (N m^2) */
  double mass_per_length;   /**< m_T (kg/m) */
  double bed_stiffness;     /**< k_T (N/m^2) */
  double bed_viscosity;     /**< eta_T (N s/m^2) */
  xd_boundary boundary;     /**< end conditions */
  double dx_max;            /**< coarsest spacing of a graded mesh (m); dx
                                 or 0: the uniform grid (M1) */
  char fine_zone[XD_NAME_MAX]; /**< `X0, X1` as written ("" = the whole
                                    track) */
  double fine_start, fine_end; /**< the fine zone resolved (m); the whole
                                    track when fine_zone is "" */
  double grading;           /**< largest ratio of neighbouring spacings
                                 (M2), in (1, 1.5] */
  /** `[track] bed`: xd_bed (bilateral or tensionless, B1-B4) */
  int bed;
  double hanging_mass;  /**< mass per length whose weight the tensionless
                             bed carries (kg/m; auto = mass_per_length), B2 */
  double bed_smoothing; /**< width of the tensionless bed's regularised
                             contact (m), B3 */
  double void_start, void_end; /**< a prescribed void under the rail (m) */
  double void_depth;    /**< its depth (m; 0 = none), B5 */
  int void_shape;       /**< xd_void_shape */
  char gap_table[XD_PATH_MAX]; /**< measured gap (x, g) file, added to the
                                    void; "" = none, B6 */
  double hanging_load;  /**< resolved: hanging_mass times [vehicle] gravity
                             (N/m), the weight the tensionless bed carries */
} xd_track_params;

/** `[track] bed`: the support's law (docs/model.md, "Tensionless bed"). */
typedef enum {
  XD_BED_BILATERAL = 0,  /**< k z + eta z_t, pushes and pulls (eq. (1)) */
  XD_BED_TENSIONLESS = 1 /**< k max(0, w - g) + eta z_t in contact only: a
                              bed that carries no tension, the rail hanging
                              over a gap g (B1-B4) */
} xd_bed;

/** `[track] void_shape`: how a prescribed void's depth runs. */
typedef enum {
  XD_VOID_COSINE = 0,     /**< depth (1 - cos 2 pi s) / 2 over the void, C1 */
  XD_VOID_RECTANGULAR = 1 /**< the full depth at nodes strictly inside */
} xd_void_shape;

/** `[vehicle]`: the wheel, its sprung mass and the pass. */
typedef struct {
  double wheel_load;               /**< static wheel force F_0 (N) */
  double unsprung_mass;            /**< m_U (kg), >= 0 */
  double speed;                    /**< v (m/s) */
  double x_start;                  /**< contact point at t = 0 (m from the
                                        beam's start) */
  double x_end;                    /**< contact point at the end of the
                                        pass (m) */
  double suspension_frequency;     /**< f_S (Hz); 0 = constant load F_0 */
  double suspension_damping_ratio; /**< zeta_S (-) */
  double gravity;                  /**< g (m/s^2) */
  double hertz_stiffness; /**< linearised Hertz stiffness at F_0 (N/m),
                             k_H = 1.5 C_H^(2/3) F_0^(1/3); 0 = from
                             wheel_radius */
  double wheel_radius;    /**< R (m), for C_H = G^(-3/2), G = 3.86e-8
                             R^(-0.115) m/N^(2/3) (Jenkins et al. 1974) */
} xd_vehicle_params;

/** `[geometry]`: the crossing's dip, wear bump and measured profile. */
typedef struct {
  double nose_position; /**< x_ED (m) */
  double dip_depth;     /**< zhat_ED (m), G1 */
  double dip_length;    /**< lambda_ED (m), G1 */
  double wear_length;   /**< lambda_EW (m), G2 */
  double wear_offset;   /**< dx_EW (m), G2 */
  double wear_rate;     /**< f_EW (m per load cycle), G3 */
  double wear_cycles;   /**< n, load cycles for the wear depth (-), G3 */
  double nose_smoothing_length; /**< rounds the kink of G1 over this length
                                   (m), C2; 0 = the paper's sharp kink */
  char table[XD_PATH_MAX]; /**< measured geometry (x, z_E) file; "" = none,
                                G4 */
} xd_geometry_params;

/** `[solver]`: the integrator of one pass. */
typedef struct {
  xd_method method; /**< the solver's row in the registry (solver.h) */
  double dt;   /**< time step (s) for fixed-step schemes; resolved (dx/v
                    default) */
  double rtol; /**< relative tolerance (adaptive solvers) */
  double atol; /**< absolute tolerance of displacements (m) */
  double atol_velocity; /**< absolute tolerance of velocities (m/s) */
  long max_order;       /**< maximum BDF order (1..5; default 2, A-stable) */
  double output_interval; /**< sampling of /pass (s); 0 = dx/v (node
                             crossings) */
  xd_contact contact;             /**< rigid or Hertz contact */
  xd_initial_state initial_state; /**< static deflection or rest */
  xd_linear_solver linear_solver; /**< Newton matrix of ida and cvode */
  int arkode_method; /**< DIRK table of arkode: 0 esdirk3, 1 esdirk4,
                          2 sdirk4 */
} xd_solver_params;

/** `[output]`: what a pass writes besides its series and envelopes. */
typedef struct {
  char file[XD_PATH_MAX]; /**< HDF5 output file (may be overridden by -o) */
  long every;             /**< record every n-th time step in /pass (>= 1) */
  char probes[XD_NAME_MAX]; /**< probe positions as given ("15 m, 17 m") */
  double field_interval;  /**< field snapshots of the pass (s); 0 = none */
  size_t n_probes;        /**< resolved from `probes`: their number */
  double probe_x[XD_MAX_PROBES]; /**< resolved from `probes`: positions (m) */
} xd_output_params;

/* [settlement] and [longterm] (issue #4): defined below this line by the
 * settlement module's owner; keep the struct members appended at the end
 * of xd_params. */

/** `[settlement] settlement_in_geometry`: whether the settlement enters
 * the wheel's path (L7). */
typedef enum {
  XD_SETTLEMENT_GEOMETRY_OFF = 0, /**< settlement changes the stiffness only */
  XD_SETTLEMENT_GEOMETRY_ON = 1,  /**< ... and the settlement line is the
                                       wheel's path, L7 */
  XD_SETTLEMENT_GEOMETRY_RAIL = 2, /**< ... and the rail's line over the
                                       settled bed is the wheel's path (the
                                       beam bridges short-wave settlement,
                                       xd_beam_rest_line), L7 */
  XD_SETTLEMENT_GEOMETRY_GAP = 3  /**< ... and the settlement opens a gap
                                       under the rail of a tensionless bed
                                       (the rail hangs over it), L7, B5 */
} xd_settlement_geometry;

/** `[longterm] cycle_jump`: how the lifecycle advances over load cycles. */
typedef enum {
  XD_CYCLE_JUMP_OFF = 0,      /**< one pass per load cycle (brute force) */
  XD_CYCLE_JUMP_ADAPTIVE = 1, /**< extrapolate over cycles, tolerance-driven */
  XD_CYCLE_JUMP_SETTLED = 2,  /**< the same, with one plain pass after every
                                   accepted jump; the rate spans settled
                                   passes */
  XD_CYCLE_JUMP_GEOMETRIC = 3 /**< settled jumps of a fixed schedule, dN =
                                   floor(jump_ratio N), none rejected: the
                                   state a smooth function of the
                                   parameters (calibration) */
} xd_cycle_jump;

/** `[settlement]`: the long-term underlay model, eq. (34)-(50),
 * model-notes K1-K8, L1-L7 (docs/settlement.md). */
typedef struct {
  double ballast_stiffness;     /**< k_B0 (N/m^2), eq. (37), Table 3 */
  double settlement_limit;      /**< s_T0 (m), eq. (37), Table 3 */
  double curvature_limit;       /**< kappa_0 = s''_T0 (1/m), eq. (36), K4 */
  double plastic_constant;      /**< c_P1 (m^2/N), eq. (41), Table 4 */
  double viscoplastic_constant; /**< c_P2 (per load cycle, < 0), eq. (42) */
  double curvature_length;      /**< ell_kappa (m): half-width of the
                                   curvature fit, K7 */
  double window_margin;         /**< evaluated window = wheel run shrunk by
                                   this many influence lengths 1/beta at
                                   each end, K8 (-) */
  double axle_load;             /**< mass per load cycle (kg), L6 */
  xd_settlement_geometry settlement_in_geometry; /**< L7 */
  /** The settlement law (docs/settlement.md, "Settlement laws"): the
   * index of its row in xd_settlement_laws, an xd_settlement_law_id. Each
   * law reads only its own keys below. */
  int law;
  double plastic_cycles;   /**< paper-gradual: N_1, s_T1 grows as
                              1 - exp(-N/N_1) (-) */
  double sleeper_spacing;  /**< a: sleeper load Q = a q_0 (m) */
  double sleeper_width;    /**< B: sleeper bottom width (m), li-selig */
  double sleeper_length;   /**< L: bearing length per rail seat (m), li-selig */
  double sato_reference_load; /**< q_ref: support load of gamma, beta (N/m) */
  double sato_gamma;       /**< initial settlement gamma at q_ref (m) */
  double sato_alpha;       /**< rate of the initial settlement (per cycle) */
  double sato_beta;        /**< linear settlement at q_ref (m per cycle) */
  double shenton_reference_load; /**< Q_ref: sleeper load of K1, K2 (N) */
  double shenton_k1;       /**< K1 at Q_ref (m), the N^0.2 term */
  double shenton_k2;       /**< K2 at Q_ref (m per cycle), the linear term */
  double li_selig_a;       /**< a: plastic strain (%) at sigma_d = sigma_s,
                                N = 1 */
  double li_selig_b;       /**< b: exponent of N (-) */
  double li_selig_m;       /**< m: exponent of sigma_d/sigma_s (-) */
  double li_selig_strength;  /**< sigma_s: static soil strength (Pa) */
  double li_selig_depth;     /**< z: depth of the layer's middle below the
                                sleeper bottom (m) */
  double li_selig_thickness; /**< layer thickness (m) */
  double varandas_alpha;   /**< load exponent (-) */
  double varandas_beta;    /**< cycle exponent (-) */
  double varandas_gamma;   /**< settlement of the reference test (m) */
  double varandas_reference_cycles; /**< N_0 of the reference test (-) */
  double varandas_reference_load;   /**< F_0 of the reference test (N) */
} xd_settlement_params;

/** `[settlement] law`: the rows of xd_settlement_laws (settlement.h). */
typedef enum {
  XD_SETTLEMENT_LAW_PAPER = 0,   /**< eq. (41)-(47), L2-L4 (the default) */
  XD_SETTLEMENT_LAW_SATO = 1,    /**< Sato (1995) */
  XD_SETTLEMENT_LAW_SHENTON = 2, /**< Shenton (1985) */
  XD_SETTLEMENT_LAW_LI_SELIG = 3, /**< Li & Selig (1996) */
  XD_SETTLEMENT_LAW_VARANDAS = 4, /**< Varandas et al. (2014) */
  XD_SETTLEMENT_LAW_PAPER_GRADUAL = 5 /**< the paper's, s_T1 over N_1 cycles */
} xd_settlement_law_id;

/** `[longterm]`: the cycle loop (docs/longterm.md). */
typedef struct {
  double cycles;          /**< load cycles (axle passages) to simulate (-) */
  xd_cycle_jump cycle_jump; /**< brute force or cycle jumps */
  double tolerance;       /**< cycle-jump tolerance (relative, -) */
  long snapshots;         /**< log-spaced snapshot cycles in 1..cycles */
  char snapshot_cycles[XD_NAME_MAX]; /**< extra snapshot cycles, "3e3,1e4" */
  double max_change;      /**< cycle jump: largest predicted change of s per
                             jump (relative to s_T0) and of k_T (relative
                             to k_B0) (-) */
  double jump_ratio;      /**< cycle_jump = geometric: dN / N (-) */
} xd_longterm_params;

/** `[sensor]`: the virtual axle-box sensor (`crossdyn sensor`,
 * docs/measurements.md). */
typedef struct {
  double sample_rate; /**< Hz */
  double noise;       /**< white noise, rms (m/s^2) */
  double bias;        /**< constant offset (m/s^2) */
  double scale_error; /**< relative gain error (-) */
  double anti_alias;  /**< low-pass cut-off (Hz); 0 = none */
  double speed_error; /**< relative error of the odometer (-): the position
                         channel runs at (1 + e) times the true speed */
  long seed;          /**< of the noise */
  double x_start;     /**< the measuring run's start (m); the resolved case
                         holds the vehicle's x_start when not given */
  double x_end;       /**< the measuring run's end (m); as x_start */
  long runs;          /**< records of independent runs over one pass (seeds
                         seed, seed + 1, ...) */
} xd_sensor_params;

/** `[trajectory]`: axle-box acceleration -> wheel trajectory (`crossdyn
 * trajectory`, docs/measurements.md). */
typedef struct {
  double lambda_min; /**< shortest wavelength kept (m): f_hi = v / lambda_min */
  double lambda_max; /**< longest wavelength kept (m): f_lo = v / lambda_max */
  long order;        /**< Butterworth order of each band-pass stage */
  double taper;      /**< Tukey taper: fraction of the record at each end */
  double dx;         /**< output grid spacing along x (m) */
  char band[XD_NAME_MAX]; /**< `short`, `D1` or `D2` (sets lambda_min and
                               lambda_max), or "" (those keys) */
} xd_trajectory_params;

/** `[record]`: attributes of a record given on the command line (CSV
 * import, or to override a file's). Strings empty / numbers NAN = not
 * given. */
typedef struct {
  char crossing[XD_NAME_MAX]; /**< the crossing's name */
  double tonnage;       /**< tonnage carried when recorded (kg) */
  char date[64];        /**< date of the record (free text, e.g. ISO 8601) */
  double nose_position; /**< the crossing nose's position in the record (m) */
} xd_record_params;

/** `[campaign]`: trajectories of one crossing at growing tonnage
 * (`crossdyn campaign`, docs/campaign.md). Positions relative to the
 * nose. */
typedef struct {
  double reference_start;   /**< m: levelling zone [start, end] from the nose */
  double reference_end;     /**< m */
  double search_half_width; /**< m: the trough is sought within +- this */
  double wave_fraction;     /**< the wave: where d > this fraction of its
                                 depth */
} xd_campaign_params;

/** A resolved case: one member per section of the case file, SI units. */
typedef struct {
  char name[XD_NAME_MAX]; /**< case name (file stem) */
  xd_track_params track;           /**< `[track]` */
  xd_vehicle_params vehicle;       /**< `[vehicle]` */
  xd_geometry_params geometry;     /**< `[geometry]` */
  xd_solver_params solver;         /**< `[solver]` */
  xd_output_params output;         /**< `[output]` */
  xd_settlement_params settlement; /**< `[settlement]` */
  xd_longterm_params longterm;     /**< `[longterm]` */
  xd_sensor_params sensor;         /**< `[sensor]` */
  xd_trajectory_params trajectory; /**< `[trajectory]` */
  xd_record_params record;         /**< `[record]` */
  xd_campaign_params campaign;     /**< `[campaign]` */
} xd_params;

#ifdef __cplusplus
}
#endif
#endif
