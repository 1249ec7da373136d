/* crossdyn: the table of solvers (include/crossdyn/solver.h). One row per
 * solver; the row's index is the value of `[solver] method`. */
#include <stdio.h>
#include <string.h>

#include "solver/solvers_impl.h"

/* The rows: name, capabilities, run function, summary. Adding a solver is
 * one line here (and its source file). */
#define XD_SOLVER_ROWS(ROW)                                                   \
  ROW("newmark-paper",                                                         \
      XD_SOLVER_RIGID | XD_SOLVER_FIXED_STEP | XD_SOLVER_TENSIONLESS |         \
          XD_SOLVER_EXACT_BED,                                                 \
      xd_newmark_run,                                                          \
      "the paper's trapezoidal Newmark scheme, wheel snapped to the nearest "  \
      "node (S5-S7)")                                                          \
  ROW("ida",                                                                   \
      XD_SOLVER_RIGID | XD_SOLVER_HERTZ | XD_SOLVER_ADAPTIVE | XD_SOLVER_DENSE | \
          XD_SOLVER_GRADED | XD_SOLVER_TENSIONLESS,                            \
      xd_ida_run,                                                              \
      "the reference: IDA (BDF) with KLU, moving contact between nodes, "      \
      "rigid or Hertz contact")                                                \
  ROW("cvode",                                                                 \
      XD_SOLVER_HERTZ | XD_SOLVER_ADAPTIVE | XD_SOLVER_DENSE |                 \
          XD_SOLVER_WHEEL_MASS | XD_SOLVER_GRADED | XD_SOLVER_TENSIONLESS,     \
      xd_cvode_run,                                                            \
      "the cross-check: CVODE (BDF) on the same system as an ODE, Hertz "     \
      "contact")                                                               \
  ROW("arkode",                                                                \
      XD_SOLVER_HERTZ | XD_SOLVER_ADAPTIVE | XD_SOLVER_DENSE |                 \
          XD_SOLVER_WHEEL_MASS | XD_SOLVER_GRADED | XD_SOLVER_TENSIONLESS,     \
      xd_arkode_run,                                                           \
      "ARKODE's ARKStep, an L-stable ESDIRK (solver.arkode_method) on the "   \
      "same ODE, Hertz contact")

#define XD_NAME(name, caps, run, summary) name,
#define XD_TYPE(name, caps, run, summary) {name, caps, run, summary},

const char *const xd_solver_words[] = {XD_SOLVER_ROWS(XD_NAME) NULL};
static const xd_solver_type types[] = {XD_SOLVER_ROWS(XD_TYPE)};
enum { N_TYPES = sizeof types / sizeof types[0] };

_Static_assert(XD_METHOD_NEWMARK_PAPER == 0 && XD_METHOD_IDA == 1 &&
                   XD_METHOD_CVODE == 2,
               "the named methods are the registry's first rows");

size_t xd_solver_count(void) { return N_TYPES; }

const xd_solver_type *xd_solver_at(size_t index) {
  return index < N_TYPES ? &types[index] : NULL;
}

const xd_solver_type *xd_solver_find(const char *name) {
  for (size_t i = 0; name && i < N_TYPES; ++i)
    if (strcmp(types[i].name, name) == 0) return &types[i];
  return NULL;
}

const xd_solver_type *xd_solver_of(const xd_params *params) {
  int m = (int)params->solver.method;
  return m >= 0 ? xd_solver_at((size_t)m) : NULL;
}

/* Names of the solvers that have every capability of `need`, "a, b". */
static void names_with(unsigned need, char *buf, size_t n) {
  buf[0] = '\0';
  for (size_t i = 0; i < N_TYPES; ++i) {
    if ((types[i].caps & need) != need) continue;
    size_t len = strlen(buf);
    snprintf(buf + len, n - len, "%s%s", len ? ", " : "", types[i].name);
  }
}

int xd_solver_check(const xd_solver_type *type, const xd_params *p,
                    xd_error *err) {
  if (!type)
    return xd_error_set(err, XD_ERR_INPUT,
                        "[solver] method = %d: no such solver (%zu are "
                        "registered)",
                        (int)p->solver.method, (size_t)N_TYPES);
  char others[256];
  const int hertz = p->solver.contact == XD_CONTACT_HERTZ;
  const unsigned need = hertz ? XD_SOLVER_HERTZ : XD_SOLVER_RIGID;
  if (!(type->caps & need)) {
    names_with(need, others, sizeof others);
    return xd_error_set(err, XD_ERR_INPUT,
                        "[solver] method = '%s' has no %s contact ([solver] "
                        "contact = '%s'); expected contact = '%s' or a method "
                        "with it (%s)",
                        type->name, hertz ? "hertz" : "rigid",
                        hertz ? "hertz" : "rigid", hertz ? "rigid" : "hertz",
                        others);
  }
  if ((type->caps & XD_SOLVER_WHEEL_MASS) &&
      !(p->vehicle.unsprung_mass > 0.0))
    return xd_error_set(err, XD_ERR_INPUT,
                        "[solver] method = '%s' needs [vehicle] "
                        "unsprung_mass > 0 (an ODE with the wheel's mass on "
                        "its diagonal); use 'ida' for a massless wheel",
                        type->name);
  if (!(type->caps & XD_SOLVER_GRADED) && !xd_track_mesh_is_uniform(&p->track)) {
    names_with(XD_SOLVER_GRADED, others, sizeof others);
    return xd_error_set(err, XD_ERR_INPUT,
                        "[solver] method = '%s' runs on a uniform grid only "
                        "(its wheel is snapped to the nodes at dt = dx/v); "
                        "[track] dx_max = %.6g m > dx = %.6g m grades the "
                        "mesh: expected dx_max = dx, or a method with graded "
                        "meshes (%s)",
                        type->name, p->track.dx_max, p->track.dx, others);
  }
  if (!(type->caps & XD_SOLVER_TENSIONLESS) &&
      p->track.bed == XD_BED_TENSIONLESS) {
    names_with(XD_SOLVER_TENSIONLESS, others, sizeof others);
    return xd_error_set(err, XD_ERR_INPUT,
                        "[solver] method = '%s' runs on a bilateral bed only; "
                        "[track] bed = tensionless: expected a method with "
                        "the tensionless bed (%s)",
                        type->name, others);
  }
  return XD_OK;
}
