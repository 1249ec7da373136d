/* crossdyn (private): the run functions of the registered solvers
 * (src/solver/registry.c). Each is one file's entry point. */
#ifndef CROSSDYN_SOLVERS_IMPL_H
#define CROSSDYN_SOLVERS_IMPL_H

#include "crossdyn/solver.h"

/* The paper's fixed-step scheme, S5-S7 (src/solver/newmark). */
int xd_newmark_run(const xd_params *params, const xd_beam *beam,
                   const xd_geometry *geom, xd_sink *sink, xd_error *err);
/* The reference: IDA, moving contact DOF (src/solver/ida). */
int xd_ida_run(const xd_params *params, const xd_beam *beam,
               const xd_geometry *geom, xd_sink *sink, xd_error *err);
/* The CVODE cross-check for Hertz contact (src/solver/cvode). */
int xd_cvode_run(const xd_params *params, const xd_beam *beam,
                 const xd_geometry *geom, xd_sink *sink, xd_error *err);

/* A DIRK integrator of the same ODE, ARKODE's ARKStep (src/solver/arkode). */
int xd_arkode_run(const xd_params *params, const xd_beam *beam,
                  const xd_geometry *geom, xd_sink *sink, xd_error *err);

#endif
