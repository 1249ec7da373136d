/** @file
 * @brief crossdyn: parameter sweeps (issue #12; docs/sweeps.md).
 *
 * A sweep is a base case, fixed overrides for every case and a list of
 * cases, each a list of overrides "section.key=value". Every case is the
 * base case plus the fixed overrides plus its own, loaded, overridden and
 * resolved like any case (xd_case_load_file, xd_case_set,
 * xd_case_resolve): a case that does not resolve is bad input naming the
 * case index and the key. A sweep comes from a sweep file (SWEEP.ini: the
 * axes, lists and ranges and Latin hypercube samples, combined as a product
 * or a zip) or is built case by case (xd_sweep_create, xd_sweep_add_case;
 * the calibration's Jacobian columns).
 *
 * Running writes DIR/case-NNNN.h5 (NNNN the case index, from 0) through a
 * runner the caller gives (the crossdyn program's is the path of `crossdyn
 * run`: src/cli), a status file DIR/case-NNNN.status per case run (done or
 * failed with its message, wall time, host, rank, headline metrics) and
 * DIR/index.csv and DIR/index.h5 over all cases. The state of a sweep is its
 * directory: a second run skips the cases whose file is complete and whose
 * embedded case (/input/case) is the case's, and refuses a directory whose
 * files belong to other cases. xd_sweep_run runs the cases in this process;
 * xd_sweep_run_mpi (library crossdyn_mpi, built when CMake finds MPI) hands
 * them out over the ranks of MPI_COMM_WORLD. libcrossdyn itself does not
 * use MPI. */
#ifndef CROSSDYN_SWEEP_H
#define CROSSDYN_SWEEP_H

#include "crossdyn/export.h"

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

#include "crossdyn/case.h"
#include "crossdyn/error.h"
#include "crossdyn/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A sweep: a base case, fixed overrides and the cases' own overrides,
 * every case checked. Opaque. */
typedef struct xd_sweep xd_sweep;

/** Read a sweep file, expand its axes and check every case (docs/sweeps.md).
 * @param path the sweep file
 * @param warn the cases' warnings, once per distinct text (may be NULL)
 * @param out the new sweep (xd_sweep_destroy)
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT naming the file, line, section and key of
 *         a bad entry, or the case index, its overrides and the key for a
 *         case that does not resolve; another XD_ERR_* code otherwise */
XD_API int xd_sweep_load_file(const char *path, FILE *warn, xd_sweep **out,
                              xd_error *err);

/** An empty sweep on a base case file.
 * @param base_path the base case (NULL: the embedded default case)
 * @param fixed overrides "section.key=value" of every case
 * @param n_fixed their number
 * @param out the new sweep (xd_sweep_destroy)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_sweep_create(const char *base_path, const char *const *fixed,
                           size_t n_fixed, xd_sweep **out, xd_error *err);
/** Append a case; it is checked at once.
 * @param sw the sweep
 * @param overrides "section.key=value" of the case
 * @param n their number
 * @param warn the case's warnings (may be NULL)
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT naming its index and the key (the sweep
 *         is unchanged); another XD_ERR_* code otherwise */
XD_API int xd_sweep_add_case(xd_sweep *sw, const char *const *overrides,
                             size_t n, FILE *warn, xd_error *err);
/** Free a sweep and set *sw to NULL (NULL and *sw NULL allowed).
 * @param sw the handle (*sw is freed) */
XD_API void xd_sweep_destroy(xd_sweep **sw);

/** @param sw the sweep @return the number of cases */
XD_API size_t xd_sweep_num_cases(const xd_sweep *sw);
/** @param sw the sweep @return the name: the sweep file's stem, or "sweep" */
XD_API const char *xd_sweep_name(const xd_sweep *sw);
/** @param sw the sweep
 * @return the sweep file's text ("" for a sweep built case by case) */
XD_API const char *xd_sweep_text(const xd_sweep *sw);
/** @param sw the sweep @param i a case
 * @return the number of case i's own overrides (its axes) */
XD_API size_t xd_sweep_num_overrides(const xd_sweep *sw, size_t i);
/** @param sw the sweep @param i a case @param k an override of it
 * @return the override as given, "section.key=value" */
XD_API const char *xd_sweep_override(const xd_sweep *sw, size_t i, size_t k);
/** @param sw the sweep @return the number of keys that vary */
XD_API size_t xd_sweep_num_keys(const xd_sweep *sw);
/** @param sw the sweep @param k a varied key, in axis order
 * @return "section.key" */
XD_API const char *xd_sweep_key(const xd_sweep *sw, size_t k);
/** @param sw the sweep @param k a varied key
 * @return its SI unit ("" for a word or a number) */
XD_API const char *xd_sweep_key_units(const xd_sweep *sw, size_t k);
/** @param sw the sweep @param i a case @param k a varied key
 * @return the SI value of key k in case i (NaN for a word) */
XD_API double xd_sweep_value(const xd_sweep *sw, size_t i, size_t k);
/** The expected cost of case i, relative (nodes x time steps x passes x a
 * solver factor): the work queue hands out the largest first.
 * @param sw the sweep
 * @param i a case
 * @return the cost (relative) */
XD_API double xd_sweep_cost(const xd_sweep *sw, size_t i);
/** Case i loaded, overridden and resolved.
 * @param sw the sweep
 * @param i a case
 * @param c the case (the caller's to destroy)
 * @param p its resolved parameters
 * @param warn its warnings (may be NULL)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_sweep_case(const xd_sweep *sw, size_t i, xd_case **c,
                         xd_params *p, FILE *warn, xd_error *err);

/* ---- results ---- */

/** The state of one case of a sweep. */
typedef enum {
  XD_SWEEP_NOT_RUN = 0, /**< not run (yet) */
  XD_SWEEP_DONE = 1,    /**< its file is complete */
  XD_SWEEP_FAILED = 2,  /**< it failed; code and message say why */
  XD_SWEEP_INTERRUPTED = 3 /**< stopped by a signal; the rest not run */
} xd_sweep_status;

/** One case's record. Metrics are NaN (passes -1) when not available: a
 * failed case, or the long-term ones of a single pass. */
typedef struct {
  xd_sweep_status status;        /**< not run, done, failed, interrupted */
  int code;                      /**< the failure's XD_ERR_* (0 when done) */
  char message[XD_ERROR_MSG_MAX]; /**< the failure's message */
  double wall_time;              /**< s, of the run that made the file */
  char host[64];                 /**< the host that ran it */
  int rank;                      /**< MPI rank (0 in a serial run) */
  double peak_contact_force;     /**< N: max over the pass, or over the
                                    snapshots' passes of a lifecycle */
  double max_support_load;       /**< N/m, likewise */
  /** @{ N, lifecycle: the peak contact force of the first and the last
   * pass */
  double contact_force_first, contact_force_last;
  /** @} */
  double nose_settlement;        /**< m, at the node nearest the nose, last
                                    cycle */
  long passes;                   /**< dynamic passes of a lifecycle */
  size_t n_snapshots;            /**< snapshots of a lifecycle */
  /** @{ owned: their cycles and the nose settlement there (m) */
  double *snapshot_cycle, *snapshot_nose_settlement;
  /** @} */
} xd_sweep_result;

/** Results for n cases, all not run.
 * @param n cases
 * @param err set on failure
 * @return the results (xd_sweep_results_free), or NULL */
XD_API xd_sweep_result *xd_sweep_results_create(size_t n, xd_error *err);
/** Free n results and their arrays and set *r to NULL (NULL and *r NULL
 * allowed).
 * @param r the handle (*r is freed)
 * @param n the number of results */
XD_API void xd_sweep_results_free(xd_sweep_result **r, size_t n);
/** @param s a status @return its word in the index ("done", ...) */
XD_API const char *xd_sweep_status_name(xd_sweep_status s);

/* ---- running ---- */

/** Run one resolved case to the HDF5 file path (written as path.partial and
 * renamed on success; a long-term case may continue path.partial when it
 * exists). cmdline is recorded in the file. XD_OK or a failure with err. */
typedef int (*xd_sweep_runner)(void *ctx, const xd_case *c, xd_params *p,
                               const char *path, const char *cmdline,
                               xd_error *err);

/** How xd_sweep_run and xd_sweep_run_mpi run the cases. */
typedef struct {
  const char *dir;          /**< the sweep's directory (created) */
  xd_sweep_runner run;      /**< runs one case */
  void *run_ctx;            /**< passed to run */
  const char *command;      /**< recorded in each file, "... --case N"
                               appended (NULL: "sweep") */
  FILE *progress;           /**< one line per case, or NULL */
  const volatile sig_atomic_t *stop; /**< set by a signal: stop, or NULL */
} xd_sweep_options;

/** Check DIR against the sweep (it need not exist): a case file there whose
 * /input/case is not its case, or a case file beyond the cases, is
 * XD_ERR_INPUT listing the indices. Fills res with the cases already done
 * (status files, or the metrics of a complete file without one).
 * @param sw the sweep
 * @param dir DIR
 * @param res one record per case
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_sweep_check_dir(const xd_sweep *sw, const char *dir,
                              xd_sweep_result *res, xd_error *err);

/** The cases still to run (not done in res), largest expected cost first:
 * @param sw the sweep
 * @param res the records
 * @param order the case indices (free() them)
 * @param n their number
 * @param err set on failure
 * @return XD_OK or XD_ERR_NOMEM */
XD_API int xd_sweep_order(const xd_sweep *sw, const xd_sweep_result *res,
                          size_t **order, size_t *n, xd_error *err);

/** Run case i now (creating DIR) and write its status file; res is its
 * record. XD_OK when the case ran, failed or was interrupted (see
 * res->status); a failure only when the status file cannot be written.
 * @param sw the sweep
 * @param i the case
 * @param o the options
 * @param rank this process's MPI rank (0 in a serial run)
 * @param res the case's record
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_sweep_run_case(const xd_sweep *sw, size_t i,
                             const xd_sweep_options *o, int rank,
                             xd_sweep_result *res, xd_error *err);

/** The restart check of one case (what xd_sweep_check_dir does for each):
 * res is its record when its file in DIR is complete and its case's (then
 * done), else not run.
 * @param sw the sweep
 * @param dir DIR
 * @param i the case
 * @param res its record
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT when the file is another case's */
XD_API int xd_sweep_check_case(const xd_sweep *sw, const char *dir, size_t i,
                               xd_sweep_result *res, xd_error *err);

/** Read the status file of case i in DIR.
 * @param sw the sweep
 * @param dir DIR
 * @param i the case
 * @param res its record (not run when there is no status file)
 * @param err set on failure
 * @return XD_OK (also when there is no status file) or an XD_ERR_* code */
XD_API int xd_sweep_read_status(const xd_sweep *sw, const char *dir, size_t i,
                                xd_sweep_result *res, xd_error *err);

/** Write DIR/index.csv and DIR/index.h5 (each as .partial, renamed).
 * @param sw the sweep
 * @param dir DIR
 * @param res one record per case
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_sweep_write_index(const xd_sweep *sw, const char *dir,
                                const xd_sweep_result *res, xd_error *err);
/** Write DIR/index.csv only (as .partial, renamed).
 * @param sw the sweep
 * @param dir DIR
 * @param res one record per case
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_sweep_write_index_csv(const xd_sweep *sw, const char *dir,
                                    const xd_sweep_result *res, xd_error *err);

/** The whole sweep in this process: check DIR, run every case not done
 * (largest first), the index after each case and at the end. XD_OK when
 * every case ran (some may have failed: count them in res),
 * XD_ERR_INTERRUPTED when the stop flag ended it, another failure when
 * DIR is refused or cannot be written.
 * @param sw the sweep
 * @param o the options
 * @param res one record per case
 * @param err set on failure
 * @return as above */
XD_API int xd_sweep_run(const xd_sweep *sw, const xd_sweep_options *o,
                        xd_sweep_result *res, xd_error *err);

/** The same over the ranks of MPI_COMM_WORLD (MPI initialised by the
 * caller with at least MPI_THREAD_SERIALIZED): rank 0 checks DIR and hands
 * the cases out one at a time, largest first, to whichever rank asks, and
 * runs cases itself meanwhile (a second thread serves the queue); every
 * rank writes its cases' files; rank 0 writes the index, and its res holds
 * every case. Collective: every rank calls it with the same sweep.
 * In library crossdyn_mpi (CMake target crossdyn::crossdyn_mpi).
 * @param sw the sweep
 * @param o the options
 * @param res one record per case (complete on rank 0)
 * @param err set on failure
 * @return as xd_sweep_run */
XD_API int xd_sweep_run_mpi(const xd_sweep *sw, const xd_sweep_options *o,
                            xd_sweep_result *res, xd_error *err);
/** crossdyn_mpi: MPI_Init_thread (MPI_THREAD_SERIALIZED) when the process
 * was started by mpirun, mpiexec or srun with MPI (their environment): 1
 * and this rank and the size; else 0 and MPI is not touched.
 * @param argc main's argc
 * @param argv main's argv
 * @param rank this process's rank (0 without MPI)
 * @param size the number of ranks (1 without MPI)
 * @return 1 when MPI was initialised, else 0 */
XD_API int xd_sweep_mpi_init(int *argc, char ***argv, int *rank, int *size);
/** crossdyn_mpi: MPI_Finalize when MPI is initialised and not yet
 * finalised. */
XD_API void xd_sweep_mpi_finalize(void);

#ifdef __cplusplus
}
#endif
#endif
