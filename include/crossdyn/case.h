/** @file
 * @brief crossdyn: case files (INI with units) -> xd_params in SI.
 *
 * A case is read from a file or from a string (the embedded default), may be
 * changed by overrides "section.key=value", and is then resolved: every key is
 * checked for known name, unit dimension and range, converted to SI, and
 * defaults are filled in. Any failure returns XD_ERR_INPUT with a message that
 * names the file, the section and the key, the value given and what was
 * expected. Keys and their meaning: docs/cases.md. */
#ifndef CROSSDYN_CASE_H
#define CROSSDYN_CASE_H

#include "crossdyn/export.h"

#include <stdio.h>

#include "crossdyn/error.h"
#include "crossdyn/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A case as read: its text, its overrides and where it came from, not
 * yet resolved (xd_case_resolve). Opaque. */
typedef struct xd_case xd_case;

/** Read and parse (syntax only) a case file.
 * @param path the case file
 * @param out the new case (xd_case_destroy)
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT (unreadable or bad syntax, naming the
 *         file and line); XD_ERR_NOMEM */
XD_API int xd_case_load_file(const char *path, xd_case **out, xd_error *err);

/** Parse a case from text.
 * @param name used in messages and as the case name
 * @param text the case (INI)
 * @param base_dir resolves relative file names (geometry.table)
 * @param out the new case (xd_case_destroy)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_case_load_string(const char *name, const char *text,
                               const char *base_dir, xd_case **out,
                               xd_error *err);

/** The built-in default case (cases/paper-consistent.ini, embedded).
 * @param out the new case (xd_case_destroy)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_case_load_default(xd_case **out, xd_error *err);

/** Free a case and set *c to NULL (NULL and *c NULL allowed).
 * @param c the handle (*c is freed) */
XD_API void xd_case_destroy(xd_case **c);

/** Override one key.
 * @param c the case
 * @param assignment "section.key=value"
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT for an unknown key or a malformed
 *         assignment (values are checked by xd_case_resolve) */
XD_API int xd_case_set(xd_case *c, const char *assignment, xd_error *err);

/** Check everything and convert to SI.
 * @param c the case
 * @param out the resolved parameters
 * @param warn where warnings go (for instance a speed at or above the
 *        critical speed); may be NULL
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT naming the file, the section and the key,
 *         the value given and what was expected */
XD_API int xd_case_resolve(const xd_case *c, xd_params *out, FILE *warn,
                           xd_error *err);

/** The case text verbatim; after any override, a "; overrides" comment line
 * and one comment line "; --set section.key=value" per override (so the text
 * still parses, to the case without them).
 * @param c the case
 * @return the text, owned by the case */
XD_API const char *xd_case_text(const xd_case *c);

/** Where the case came from.
 * @param c the case
 * @return the file path, or "<embedded default>" (owned by the case) */
XD_API const char *xd_case_source(const xd_case *c);
/** Name the origin used in messages.
 * @param c the case
 * @param source e.g. "out.h5:/input/case" (copied) */
XD_API void xd_case_set_source(xd_case *c, const char *source);
/** The case text as read, without override comments.
 * @param c the case
 * @return the text, owned by the case */
XD_API const char *xd_case_verbatim(const xd_case *c);
/** The value of a key as given (file or --set).
 * @param c the case
 * @param section e.g. "track"
 * @param key e.g. "dx"
 * @return the value's text (owned by the case), or NULL when not given */
XD_API const char *xd_case_value(const xd_case *c, const char *section,
                                 const char *key);
/** The resolved case as INI: every key of the key table in table order with
 * its value as given or its default (required keys not given are left
 * out); file names (geometry.table) as resolved in p (absolute) when p is
 * given. It loads to the same parameters.
 * @param c the case
 * @param p its resolved parameters, or NULL
 * @param out the text (free() it)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_case_resolved_text(const xd_case *c, const xd_params *p,
                                 char **out, xd_error *err);
/** Compare two resolved parameter sets key by key, except the keys listed
 * in skip ("section.key", NULL-terminated). Writes one line per difference
 * "section.key: A vs B" into buf.
 * @param a one parameter set
 * @param b the other
 * @param skip keys not compared, NULL-terminated (or NULL)
 * @param buf the lines (NUL-terminated; cut at n bytes)
 * @param n size of buf
 * @return the number of differences */
XD_API size_t xd_params_diff(const xd_params *a, const xd_params *b,
                             const char *const *skip, char *buf, size_t n);

/** Print the resolved parameters in SI, one "section.key = value unit" a
 * line.
 * @param f the stream
 * @param p the parameters */
XD_API void xd_params_print(FILE *f, const xd_params *p);

/** Visit every resolved parameter (for output): section, key, value as SI
 * number (is_number != 0) or text, SI unit string ("" for dimensionless). */
typedef void (*xd_param_visitor)(void *ctx, const char *section,
                                 const char *key, int is_number, double value,
                                 const char *text, const char *units);
/** Call fn(ctx, ...) for every resolved parameter of p in key-table order.
 * @param p the parameters
 * @param fn the visitor
 * @param ctx passed to fn */
XD_API void xd_params_visit(const xd_params *p, xd_param_visitor fn, void *ctx);

/** Print docs/cases.md-style Markdown for every known key.
 * @param f the stream */
XD_API void xd_case_keys_markdown(FILE *f);

/** The memory a run of p is estimated to need (checked by
 * xd_case_resolve against 3/4 of the physical memory).
 * @param p the parameters
 * @return bytes */
XD_API double xd_params_memory_estimate(const xd_params *p);

/** Critical speed of the bed, (4 k EI / m^2)^(1/4).
 * @param t the [track] section
 * @return the speed (m/s) */
XD_API double xd_critical_speed(const xd_track_params *t);

#ifdef __cplusplus
}
#endif
#endif
