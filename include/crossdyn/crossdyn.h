/** @file
 * @brief crossdyn: reference solutions for the dynamic loading and the ballast
 * settlement under a railway common crossing. One header per concept. */
#ifndef CROSSDYN_CROSSDYN_H
#define CROSSDYN_CROSSDYN_H

#include "crossdyn/beam.h"
#include "crossdyn/campaign.h"
#include "crossdyn/calibrate.h"
#include "crossdyn/compare.h"
#include "crossdyn/case.h"
#include "crossdyn/error.h"
#include "crossdyn/geometry.h"
#include "crossdyn/longterm.h"
#include "crossdyn/measure.h"
#include "crossdyn/output.h"
#include "crossdyn/contact.h"
#include "crossdyn/params.h"
#include "crossdyn/pass.h"
#include "crossdyn/settlement.h"
#include "crossdyn/solver.h"
#include "crossdyn/trajectory.h"
#include "crossdyn/trajectory_io.h"
#include "crossdyn/validity.h"
#include "crossdyn/vehicle.h"
#include "crossdyn/version.h"

#endif
