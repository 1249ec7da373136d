/* crossdyn CLI: `run` on a case with [longterm] cycles > 0: the settlement
 * loop, its snapshots in /longterm, progress on a terminal, a clean stop on
 * SIGINT/SIGTERM, and --restart. */
#include <signal.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli_impl.h"

static volatile sig_atomic_t stop_flag = 0;
static void on_signal(int sig) {
  (void)sig;
  stop_flag = 1;
}

/* Jumps are kept in memory and written with the next snapshot, so that the
 * file is only touched (and then flushed) at snapshots: a run killed in
 * between leaves the file of the last snapshot. */
typedef struct {
  xd_output *out;
  xd_longterm_jump *jumps;
  size_t n, cap;
} sink_state;

static int sink_snapshot(void *ctx, const xd_longterm_snapshot *s,
                         xd_error *err) {
  sink_state *S = ctx;
  for (size_t i = 0; i < S->n; ++i)
    XD_TRY(xd_output_longterm_jump(S->out, &S->jumps[i], err));
  S->n = 0;
  return xd_output_longterm_snapshot(S->out, s, err);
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

int xd_cli_run_longterm(const xd_cli_run *r, xd_error *err) {
  xd_output *out = NULL;
  xd_longterm_restart state;
  memset(&state, 0, sizeof state);
  xd_pass *pass = NULL;
  int rc = xd_pass_create(xd_beam_num_nodes(r->beam), &pass, err);
  if (rc == XD_OK)
    rc = r->restart_path
             ? xd_output_open_restart(r->restart_path, &out, &state, err)
             : xd_output_create(r->path, r->case_text, r->params, r->beam,
                                r->cmdline, &out, err);
  if (rc == XD_OK) {
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sink_state S = {out, NULL, 0, 0};
    xd_longterm_sink sink = {sink_snapshot, sink_jump, &S,
                             (!r->quiet && isatty(STDOUT_FILENO)) ? stdout
                                                                  : NULL,
                             &stop_flag};
    if (!r->quiet)
      printf("long-term loop: %.0f cycles%s, output %s\n",
             r->params->longterm.cycles,
             r->restart_path ? " (restarted)" : "",
             r->restart_path ? r->restart_path : r->path);
    rc = xd_longterm_run(r->params, r->beam, r->geom, pass,
                         r->restart_path ? &state : NULL, &sink, stderr, err);
    free(S.jumps);
  }
  if (out) {
    xd_error e2;
    xd_error_clear(&e2);
    int rc2 = xd_output_close(&out, rc == XD_OK ? err : &e2);
    if (rc == XD_OK) rc = rc2;
  }
  xd_longterm_restart_free(&state);
  xd_pass_destroy(&pass);
  if (rc == XD_OK && !r->quiet)
    printf("wrote %s\n", r->restart_path ? r->restart_path : r->path);
  return rc;
}
