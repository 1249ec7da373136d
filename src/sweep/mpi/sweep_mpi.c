/* crossdyn sweeps over MPI ranks: a work queue on rank 0 (docs/sweeps.md).
 *
 * Rank 0 checks the directory and orders the cases (largest expected cost
 * first). Every other rank asks rank 0 for a case, runs it (its own HDF5
 * file and status file), and asks again with the index it finished; rank 0
 * answers with the next case or -1 (nothing left, or stopped). Rank 0 runs
 * cases too: a second thread serves the queue (the only thread that calls
 * MPI meanwhile, hence MPI_THREAD_SERIALIZED), polling with MPI_Iprobe and
 * a 2 ms sleep so that it does not take a core from the cases; it reads the
 * finished cases' status files and rewrites index.csv, while the main
 * thread alone uses HDF5. This is the library crossdyn_mpi: libcrossdyn
 * does not link MPI. */
#include <math.h>
#include <mpi.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sweep/sweep_impl.h"

enum { TAG_REQUEST = 1201, TAG_ASSIGN = 1202 };

typedef struct {
  const xd_sweep *sw;
  const xd_sweep_options *o;
  xd_sweep_result *res;
  size_t *order, n, next;
  int size, stop_all, dirty;
  double last_csv;
  pthread_mutex_t lock;
  xd_error err; /* the serving thread's first failure */
  int rc;
} queue;

static int stopped(const xd_sweep_options *o) { return o->stop && *o->stop; }

static long take(queue *q) {
  pthread_mutex_lock(&q->lock);
  long i = -1;
  if (stopped(q->o)) q->stop_all = 1;
  if (!q->stop_all && q->next < q->n) i = (long)q->order[q->next++];
  pthread_mutex_unlock(&q->lock);
  return i;
}

/* Put r into res[i] (ownership of its snapshots moves). Lock held. */
static void store(queue *q, size_t i, xd_sweep_result *r) {
  xd_sweep_result_reset(&q->res[i]);
  q->res[i] = *r;
  r->snapshot_cycle = r->snapshot_nose_settlement = NULL;
  r->n_snapshots = 0;
  if (r->status == XD_SWEEP_INTERRUPTED) q->stop_all = 1;
  q->dirty = 1;
}

/* index.csv after a case (at most every 10 s for large sweeps). Lock held. */
static void refresh_csv(queue *q) {
  if (!q->dirty) return;
  if (q->sw->n_cases > 1000 && xd_sweep_now() - q->last_csv < 10.0) return;
  xd_error e;
  xd_error_clear(&e);
  if (xd_sweep_write_index_csv(q->sw, q->o->dir, q->res, &e) != XD_OK &&
      q->rc == XD_OK) {
    q->rc = e.code;
    q->err = e;
  }
  q->dirty = 0;
  q->last_csv = xd_sweep_now();
}

static void finished(queue *q, long i, long stop) {
  xd_sweep_result r;
  memset(&r, 0, sizeof r);
  xd_sweep_result_reset(&r);
  xd_error e;
  xd_error_clear(&e);
  int rc = i >= 0 ? xd_sweep_read_status(q->sw, q->o->dir, (size_t)i, &r, &e)
                  : XD_OK;
  pthread_mutex_lock(&q->lock);
  if (rc != XD_OK && q->rc == XD_OK) q->rc = rc, q->err = e;
  if (i >= 0 && rc == XD_OK) store(q, (size_t)i, &r);
  if (stop) q->stop_all = 1;
  refresh_csv(q);
  pthread_mutex_unlock(&q->lock);
  xd_sweep_result_reset(&r);
}

static void *serve(void *arg) {
  queue *q = arg;
  int active = q->size - 1;
  const struct timespec nap = {0, 2000000};
  while (active > 0) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_REQUEST, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      nanosleep(&nap, NULL);
      continue;
    }
    long msg[2];
    MPI_Recv(msg, 2, MPI_LONG, st.MPI_SOURCE, TAG_REQUEST, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    finished(q, msg[0], msg[1]);
    long next = take(q);
    MPI_Send(&next, 1, MPI_LONG, st.MPI_SOURCE, TAG_ASSIGN, MPI_COMM_WORLD);
    if (next < 0) --active;
  }
  return NULL;
}

/* Rank 0's own cases, while serve() hands out the others. */
static int work_root(queue *q, xd_error *err) {
  int rc = XD_OK;
  for (long i; rc == XD_OK && (i = take(q)) >= 0;) {
    xd_sweep_result r;
    memset(&r, 0, sizeof r);
    rc = xd_sweep_run_case(q->sw, (size_t)i, q->o, 0, &r, err);
    pthread_mutex_lock(&q->lock);
    store(q, (size_t)i, &r);
    refresh_csv(q);
    pthread_mutex_unlock(&q->lock);
    xd_sweep_result_reset(&r);
  }
  return rc;
}

static int run_root(queue *q, int threaded, xd_error *err) {
  pthread_t th;
  int rc = XD_OK;
  if (threaded && pthread_create(&th, NULL, serve, q) != 0) threaded = 0;
  if (threaded) {
    rc = work_root(q, err);
    if (rc != XD_OK) { /* stop handing out; let the ranks finish */
      pthread_mutex_lock(&q->lock);
      q->stop_all = 1;
      pthread_mutex_unlock(&q->lock);
    }
    pthread_join(th, NULL);
  } else {
    serve(q); /* no threads: rank 0 only hands out */
  }
  if (rc == XD_OK && q->rc != XD_OK) rc = q->rc, *err = q->err;
  if (rc == XD_OK) rc = xd_sweep_write_index(q->sw, q->o->dir, q->res, err);
  if (rc == XD_OK && (q->stop_all || stopped(q->o)))
    rc = xd_error_set(err, XD_ERR_INTERRUPTED,
                      "sweep interrupted: %s/index.csv says what is done; "
                      "the same command runs the rest",
                      q->o->dir);
  return rc;
}

static int run_worker(const xd_sweep *sw, const xd_sweep_options *o, int rank,
                      xd_error *err) {
  long msg[2] = {-1, 0};
  int rc = XD_OK;
  for (;;) {
    MPI_Send(msg, 2, MPI_LONG, 0, TAG_REQUEST, MPI_COMM_WORLD);
    long i = -1;
    MPI_Recv(&i, 1, MPI_LONG, 0, TAG_ASSIGN, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (i < 0) break;
    xd_sweep_result r;
    memset(&r, 0, sizeof r);
    int c = xd_sweep_run_case(sw, (size_t)i, o, rank, &r, err);
    if (c != XD_OK && rc == XD_OK) rc = c;
    msg[0] = c == XD_OK ? i : -1;
    msg[1] = r.status == XD_SWEEP_INTERRUPTED || stopped(o) || c != XD_OK;
    xd_sweep_result_reset(&r);
  }
  if (rc == XD_OK && stopped(o))
    rc = xd_error_set(err, XD_ERR_INTERRUPTED, "sweep interrupted");
  return rc;
}

/* Rank 0: check the directory and order the work; the verdict to all. */
static int start(queue *q, int rank, xd_error *err) {
  int rc = XD_OK;
  if (rank == 0) {
    rc = xd_sweep_check_dir(q->sw, q->o->dir, q->res, err);
    if (rc == XD_OK) rc = xd_sweep_make_dir(q->o->dir, err);
    if (rc == XD_OK) rc = xd_sweep_order(q->sw, q->res, &q->order, &q->n, err);
  }
  int code = rc;
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (rank != 0 && code != XD_OK)
    rc = xd_error_set(err, code, "rank 0 refused the sweep (its message)");
  return rc;
}

int xd_sweep_run_mpi(const xd_sweep *sw, const xd_sweep_options *o,
                     xd_sweep_result *res, xd_error *err) {
  int rank = 0, size = 1, level = MPI_THREAD_SINGLE;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size == 1) return xd_sweep_run(sw, o, res, err);
  MPI_Query_thread(&level);
  queue q;
  memset(&q, 0, sizeof q);
  q.sw = sw, q.o = o, q.res = res, q.size = size;
  q.last_csv = xd_sweep_now();
  pthread_mutex_init(&q.lock, NULL);
  xd_error_clear(&q.err);
  int rc = start(&q, rank, err);
  if (rc == XD_OK)
    rc = rank == 0 ? run_root(&q, level >= MPI_THREAD_SERIALIZED, err)
                   : run_worker(sw, o, rank, err);
  pthread_mutex_destroy(&q.lock);
  free(q.order);
  return rc;
}

/* ---- initialisation ---- */

static int launched_by_mpi(void) {
  static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK",
                                     "PMI_RANK", "PMI_SIZE",
                                     "MPI_LOCALNRANKS", NULL};
  for (size_t k = 0; vars[k]; ++k)
    if (getenv(vars[k])) return 1;
  return 0;
}

int xd_sweep_mpi_init(int *argc, char ***argv, int *rank, int *size) {
  *rank = 0, *size = 1;
  if (!launched_by_mpi()) return 0;
  int provided = MPI_THREAD_SINGLE;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided) !=
      MPI_SUCCESS)
    return 0;
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
  return 1;
}

void xd_sweep_mpi_finalize(void) {
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  if (init && !fin) MPI_Finalize();
}
