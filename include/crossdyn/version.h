/* crossdyn: version and build provenance. */
#ifndef CROSSDYN_VERSION_H
#define CROSSDYN_VERSION_H

#ifdef __cplusplus
extern "C" {
#endif

const char *xd_version(void);    /* "0.1.0" */
const char *xd_git_commit(void); /* commit the library was built from */

#ifdef __cplusplus
}
#endif
#endif
