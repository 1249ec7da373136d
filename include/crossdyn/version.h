/** @file
 * @brief crossdyn: version and build provenance. */
#ifndef CROSSDYN_VERSION_H
#define CROSSDYN_VERSION_H

#include "crossdyn/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @return the library's version, "0.1.0" */
XD_API const char *xd_version(void);
/** @return the commit the library was built from */
XD_API const char *xd_git_commit(void);

#ifdef __cplusplus
}
#endif
#endif
