/** @file
 * @brief crossdyn: error codes and the error context every fallible function fills. */
#ifndef CROSSDYN_ERROR_H
#define CROSSDYN_ERROR_H

#include "crossdyn/export.h"

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Return codes. XD_OK is 0; failures are negative. */
enum {
  XD_OK = 0,          /**< success */
  XD_ERR_INPUT = -1,  /**< bad input: case file, key, unit, value, geometry table */
  XD_ERR_IO = -2,     /**< a file could not be read or written */
  XD_ERR_NOMEM = -3,  /**< an allocation failed */
  XD_ERR_SOLVER = -4, /**< a solver failed (factorisation, integrator) */
  XD_ERR_LIB = -5,    /**< a third-party library reported an error */
  XD_ERR_INTERRUPTED = -6 /**< stopped on request (a signal's stop flag) */
};

/** Size of xd_error's message buffer (longer messages are cut). */
#define XD_ERROR_MSG_MAX 1024

/** The error context: the first failure's code and a human sentence. */
typedef struct xd_error {
  int code;                   /**< XD_OK or an XD_ERR_* code */
  char msg[XD_ERROR_MSG_MAX]; /**< one line naming what failed and why */
} xd_error;

/** Clear an error context (code XD_OK, empty message).
 * @param err the context (not NULL) */
XD_API void xd_error_clear(xd_error *err);

/** Record a failure: sets code and a printf-formatted message (one line:
 * control characters become blanks).
 * @param err the context; may be NULL (then only the code is returned)
 * @param code the XD_ERR_* code
 * @param fmt printf format of the message, followed by its arguments
 * @return code */
XD_API int xd_error_set(xd_error *err, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/** Add where a failure happened to its message, outermost first: "ctx:
 * <message so far>" (the innermost cause stays at the end; a message that
 * no longer fits loses the middle, marked "..."). A no-op when err holds no
 * failure or is NULL.
 * @param err the context holding a failure (or NULL)
 * @param fmt printf format of the context, followed by its arguments
 * @return err's code (XD_OK for NULL) */
XD_API int xd_error_context(xd_error *err, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/** Propagate a failure: evaluate expr, return its code when it is not XD_OK. */
#define XD_TRY(expr)                                                           \
  do {                                                                         \
    int xd_try_rc_ = (expr);                                                   \
    if (xd_try_rc_ != XD_OK) return xd_try_rc_;                                \
  } while (0)

/** XD_TRY with a context: on failure the message gets "ctx: " in front. */
#define XD_TRY_CTX(err, expr, ...)                                             \
  do {                                                                         \
    int xd_try_rc_ = (expr);                                                   \
    if (xd_try_rc_ != XD_OK) {                                                 \
      xd_error_context((err), __VA_ARGS__);                                    \
      return xd_try_rc_;                                                       \
    }                                                                          \
  } while (0)

/** Allocate n zeroed elements of size sz (calloc).
 * @param n number of elements
 * @param sz size of one element (bytes)
 * @param err set to XD_ERR_NOMEM on failure
 * @return the memory (free() it), or NULL on failure */
XD_API void *xd_calloc(size_t n, size_t sz, xd_error *err);

#ifdef __cplusplus
}
#endif
#endif
