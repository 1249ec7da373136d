/* crossdyn CLI: `run` on a case with [longterm] cycles > 0: the settlement
 * loop, its snapshots in /longterm, progress on a terminal, a clean stop on
 * SIGINT/SIGTERM, and --restart.
 *
 * The run writes PATH.partial and renames it to PATH when the last cycle is
 * done, so a result at PATH is always complete and an older one survives a
 * failed run. A run that stops (a signal, a full disk, a solver failure)
 * keeps PATH.partial when it holds a snapshot: `--restart PATH` continues
 * from it. `--restart PATH` of a complete PATH extends a copy of it to more
 * cycles. Either way the command's case must be the file's (docs/longterm.md,
 * "Restart"). */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cli_impl.h"
#include "core/partial_impl.h"

/* Jumps are kept in memory and written with the next snapshot, so that the
 * file is only touched (and then flushed) at snapshots: a run killed in
 * between leaves the file of the last snapshot. */
typedef struct {
  xd_output *out;
  xd_longterm_jump *jumps;
  size_t n, cap;
  long snapshots; /* written by this run */
  int beyond;     /* stopped beyond the ballast layer: no restart helps */
  /* the last snapshot, for the summary line and --stats */
  size_t nose;    /* the node nearest the nose */
  double cycle, tonnage, nose_settlement, contact_force_max;
  long passes, rejected, logged;
  xd_solver_stats last; /* the counters of the loop's last pass */
} sink_state;

static int sink_snapshot(void *ctx, const xd_longterm_snapshot *s,
                         xd_error *err) {
  sink_state *S = ctx;
  XD_TRY(xd_output_longterm_reserve(S->out, S->n, err));
  for (size_t i = 0; i < S->n; ++i)
    XD_TRY(xd_output_longterm_jump(S->out, &S->jumps[i], err));
  S->n = 0;
  XD_TRY(xd_output_longterm_snapshot(S->out, s, err));
  S->snapshots++;
  S->cycle = s->cycle, S->tonnage = s->tonnage;
  S->nose_settlement = S->nose < s->n_nodes ? s->settlement[S->nose] : NAN;
  S->contact_force_max = s->contact_force_max;
  S->passes = s->passes, S->rejected = s->rejected, S->logged = s->jumps;
  return XD_OK;
}

static int sink_jump(void *ctx, const xd_longterm_jump *j, xd_error *err) {
  sink_state *S = ctx;
  if (S->n == S->cap) {
    size_t cap = S->cap ? 2 * S->cap : 256;
    xd_longterm_jump *p = realloc(S->jumps, cap * sizeof *p);
    if (!p) return xd_error_set(err, XD_ERR_NOMEM, "out of memory (jumps)");
    S->jumps = p, S->cap = cap;
  }
  S->jumps[S->n++] = *j;
  return XD_OK;
}

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* Copy src to dst (created or truncated); XD_ERR_IO naming the path. */
static int copy_file(const char *src, const char *dst, xd_error *err) {
  int in = open(src, O_RDONLY);
  if (in < 0)
    return xd_error_set(err, XD_ERR_IO, "--restart: cannot read '%s': %s",
                        src, strerror(errno));
  int out = open(dst, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (out < 0) {
    int e = errno;
    close(in);
    return xd_error_set(err, XD_ERR_IO, "--restart: cannot create '%s': %s",
                        dst, strerror(e));
  }
  char buf[1 << 16];
  int rc = XD_OK;
  for (;;) {
    ssize_t n = read(in, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      rc = xd_error_set(err, XD_ERR_IO, "--restart: cannot read '%s': %s",
                        src, strerror(errno));
      break;
    }
    for (ssize_t off = 0; off < n && rc == XD_OK;) {
      ssize_t w = write(out, buf + off, (size_t)(n - off));
      if (w < 0)
        rc = xd_error_set(err, XD_ERR_IO, "--restart: cannot write '%s': %s",
                          dst, strerror(errno));
      else
        off += w;
    }
    if (rc != XD_OK) break;
  }
  close(in);
  if (close(out) != 0 && rc == XD_OK)
    rc = xd_error_set(err, XD_ERR_IO, "--restart: cannot write '%s': %s", dst,
                      strerror(errno));
  if (rc != XD_OK) remove(dst);
  return rc;
}

/* The keys a restart may change: the cycles (to more) and the snapshots;
 * the tables are compared by their content. */
static const char *const restart_free_keys[] = {
    "longterm.cycles", "longterm.snapshot_cycles", "longterm.snapshots",
    "output.file", "geometry.table", "track.gap_table", NULL};

/* Do a run's table bytes differ from the file's embedded ones? */
static int text_differs(const char *a, size_t na, const char *b, size_t nb) {
  return (a != NULL) != (b != NULL) ||
         (a && (na != nb || memcmp(a, b, na) != 0));
}

/* The command's case against the one recorded in the file. */
static int check_case(const xd_cli_run *r, const char *src,
                      const xd_input_record *rec, xd_error *err) {
  xd_case *fc = NULL;
  xd_params fp;
  int rc = xd_case_load_string(rec->case_name[0] ? rec->case_name : "file",
                               rec->case_text, ".", &fc, err);
  if (rc == XD_OK) rc = xd_case_resolve(fc, &fp, NULL, err);
  xd_case_destroy(&fc);
  if (rc != XD_OK)
    return xd_error_set(err, XD_ERR_INPUT,
                        "--restart %s: its /input/case does not resolve", src);
  char diff[XD_ERROR_MSG_MAX];
  size_t n = xd_params_diff(&fp, r->params, restart_free_keys, diff,
                            sizeof diff);
  size_t len = 0, gap_len = 0;
  const char *table = xd_geometry_table_text(r->geom, &len);
  const char *gap = xd_beam_gap_table_text(r->beam, &gap_len);
  const int table_differs =
      text_differs(table, len, rec->table_text, rec->table_len);
  const int gap_differs = text_differs(gap, gap_len, rec->gap_text,
                                       rec->gap_len);
  const size_t m = n + (size_t)table_differs + (size_t)gap_differs;
  if (m == 0) return XD_OK;
  const char *what[] = {
      n ? diff : NULL,
      table_differs ? "[geometry] table: its content differs from "
                      "/input/geometry_table"
                    : NULL,
      gap_differs ? "[track] gap_table: its content differs from "
                    "/input/gap_table"
                  : NULL};
  char all[XD_ERROR_MSG_MAX] = "";
  for (size_t i = 0; i < sizeof what / sizeof what[0]; ++i)
    if (what[i])
      snprintf(all + strlen(all), sizeof all - strlen(all), "%s%s",
               all[0] ? "; " : "", what[i]);
  return xd_error_set(err, XD_ERR_INPUT,
                      "--restart %s: the case differs from the file's in %zu "
                      "key%s (file vs command); only a larger [longterm] "
                      "cycles and the snapshots may change: %s",
                      src, m, m == 1 ? "" : "s", all);
}

typedef enum { FRESH, CONTINUE, NOTHING } restart_kind;

/* Decide where a restart reads from, check the case, and prepare
 * PATH.partial. */
static int prepare_restart(const xd_cli_run *r, restart_kind *kind,
                           xd_error *err) {
  char src[XD_PATH_MAX + 16], partial[XD_PATH_MAX + 16];
  snprintf(partial, sizeof partial, "%s.partial", r->path);
  snprintf(src, sizeof src, "%s.partial", r->restart_path);
  int from_partial = exists(src);
  /* a partial another process writes is neither read nor copied over */
  if (from_partial) XD_TRY(xd_partial_check(r->restart_path, err));
  XD_TRY(xd_partial_check(r->path, err));
  if (!from_partial) snprintf(src, sizeof src, "%s", r->restart_path);
  if (!exists(src))
    return xd_error_set(err, XD_ERR_INPUT,
                        "--restart %s: no such file (nor %s.partial)",
                        r->restart_path, r->restart_path);
  /* the content is checked before any of it is copied; a complete file
   * must be a lifecycle (a .partial may stop before its first snapshot) */
  char label[XD_PATH_MAX + 32];
  snprintf(label, sizeof label, "--restart %s", src);
  XD_TRY(xd_output_check_file(src, label, from_partial ? NULL : "/longterm",
                              err));
  xd_input_record rec;
  XD_TRY(xd_input_read(src, &rec, err));
  int rc = check_case(r, src, &rec, err);
  const double C = r->params->longterm.cycles, N = rec.cycles_reached;
  xd_input_free(&rec);
  XD_TRY(rc);
  if (N > C)
    return xd_error_set(err, XD_ERR_INPUT,
                        "--restart %s: the file is at %.0f cycles already, "
                        "beyond [longterm] cycles = %.0f",
                        src, N, C);
  if (!from_partial && N >= C) {
    *kind = NOTHING;
    fprintf(stderr,
            "crossdyn: %s is already at its %.0f cycles ([longterm] cycles = "
            "%.0f): nothing to run; give a larger longterm.cycles to extend "
            "it\n",
            src, N, C);
    return XD_OK;
  }
  if (strcmp(src, partial) != 0) XD_TRY(copy_file(src, partial, err));
  *kind = N < 0.0 ? FRESH : CONTINUE;
  return XD_OK;
}

static int open_output(const xd_cli_run *r, restart_kind kind,
                       xd_output **out, xd_longterm_restart *state,
                       xd_error *err) {
  if (kind == FRESH)
    return xd_cli_create_output(r->path, r->c, r->case_file, r->params,
                                r->beam, r->geom, r->cmdline, out, err);
  XD_TRY(xd_output_open_restart(r->path, out, state, err));
  char *text = NULL;
  int rc = xd_case_resolved_text(r->c, r->params, &text, err);
  if (rc == XD_OK) rc = xd_output_update_case(*out, text, r->params, err);
  free(text);
  if (rc == XD_OK) rc = xd_output_history(*out, r->cmdline, err);
  return rc;
}

/* The loop; the range-of-validity criteria it exceeded are warned and
 * flagged in the file (docs/cases.md, "Range of validity"). */
static int run_loop(const xd_cli_run *r, xd_output *out,
                    const xd_longterm_restart *state, sink_state *S,
                    xd_error *err) {
  xd_validity v;
  xd_validity_init(&v);
  xd_pass *pass = NULL;
  XD_TRY(xd_pass_create(xd_beam_num_nodes(r->beam), &pass, err));
  pass->stop = xd_cli_stop_flag();
  S->out = out;
  xd_longterm_sink sink = {sink_snapshot, sink_jump, S,
                           xd_cli_progress_wanted(r->quiet) ? stderr : NULL,
                           xd_cli_stop_flag(), &v};
  if (!r->quiet)
    printf("long-term loop: %.0f cycles%s, output %s\n",
           r->params->longterm.cycles, state ? " (restarted)" : "", r->path);
  int rc = xd_longterm_run(r->params, r->beam, r->geom, pass, state, &sink,
                           stderr, err);
  S->last = pass->stats;
  xd_pass_destroy(&pass);
  xd_validity_warn(&v, stderr);
  S->beyond = v.item[XD_VALIDITY_SETTLEMENT].value > XD_VALIDITY_BALLAST_DEPTH;
  if (rc == XD_OK) rc = xd_output_write_validity(out, &v, err);
  return rc;
}

/* --stats of a lifecycle: its counters (of the whole run, restarts
 * included: the file's), then the integrator's of its last pass. */
static void print_stats(const xd_cli_run *r, const sink_state *S) {
  printf("lifecycle statistics:\n");
  printf("  cycles                       = %.0f\n", S->cycle);
  printf("  dynamic passes               = %ld\n", S->passes);
  printf("  rejected cycle jumps         = %ld\n", S->rejected);
  printf("  jumps logged                 = %ld\n", S->logged);
  printf("  snapshots written (this run) = %ld\n", S->snapshots);
  xd_cli_print_stats(stdout, "solver statistics of the last pass", &S->last,
                     xd_solver_of(r->params));
}

int xd_cli_run_longterm(const xd_cli_run *r, xd_error *err) {
  restart_kind kind = FRESH;
  if (r->restart_path) XD_TRY(prepare_restart(r, &kind, err));
  if (kind == NOTHING) return XD_OK;
  xd_output *out = NULL;
  xd_longterm_restart state;
  memset(&state, 0, sizeof state);
  sink_state S;
  memset(&S, 0, sizeof S);
  S.nose = xd_beam_nearest_node(r->beam, r->params->geometry.nose_position);
  S.nose_settlement = S.contact_force_max = NAN;
  int rc = open_output(r, kind, &out, &state, err);
  if (rc == XD_OK)
    rc = run_loop(r, out, kind == CONTINUE ? &state : NULL, &S, err);
  free(S.jumps);
  if (rc == XD_OK) rc = xd_output_close(&out, err);
  /* a stopped run keeps PATH.partial when it holds a snapshot */
  int keep = kind == CONTINUE || S.snapshots > 0;
  if (out) {
    xd_output_abort(&out, keep);
    if (keep) { /* say so in the one message of the failure */
      char msg[XD_ERROR_MSG_MAX];
      snprintf(msg, sizeof msg, "%s", err->msg);
      if (S.beyond) /* a restart would stop at the same cycle again */
        snprintf(err->msg, sizeof err->msg,
                 "%.500s; %.200s.partial holds the last complete snapshot",
                 msg, r->path);
      else
        snprintf(err->msg, sizeof err->msg,
                 "%.500s; %.200s.partial holds the last complete snapshot: "
                 "continue with the same command and --restart %.200s",
                 msg, r->path, r->path);
    }
  }
  xd_longterm_restart_free(&state);
  if (rc == XD_OK && !r->quiet && S.snapshots > 0)
    printf("nose settlement %.3f mm at %.0f cycles (%.4g Mt), peak contact "
           "force of the last pass %.2f kN, %ld passes\n",
           1e3 * S.nose_settlement, S.cycle, S.tonnage / 1e9,
           1e-3 * S.contact_force_max, S.passes);
  if (rc == XD_OK && !r->quiet) printf("wrote %s\n", r->path);
  if (rc == XD_OK && r->stats) print_stats(r, &S);
  return rc;
}
