/* campaign_sched.c -- the engines of `titop campaign` (cli_campaign.h, docs/campaign.md section 5):
 * which process runs which run. Every engine is the same master/worker loop: the master hands
 * one run index at a time to whichever worker is free (dynamic scheduling: a slow run does not
 * hold the others), records the row the worker sends back, and hands it the next index. The rows
 * are pure functions of the index (titop/campaign.h), so the engine never changes the table.
 *   in-process   -j 1: the master runs each run itself
 *   processes    -j W: W forked workers on pipes; a worker that dies (a crash inside a run) has
 *                its run recorded as failed and is replaced
 *   MPI          mpirun -np P: rank 0 the master, ranks 1..P-1 the workers (built with
 *                TITOP_HAVE_MPI; the master polls with MPI_Iprobe and sleeps between polls,
 *                so its rank costs no core) */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#ifdef TITOP_HAVE_MPI
#include <mpi.h>
#endif

#include "cli_campaign.h"

#define STOP UINT64_MAX
#define POLL_NS 2000000L /* the MPI master's sleep between two polls: 2 ms */

/* ---- pipes ---------------------------------------------------------------------------------- */

static int write_all(int fd, const void *p, size_t n) {
  const char *c = p;
  while (n) {
    ssize_t k = write(fd, c, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return -1;
    c += k, n -= (size_t)k;
  }
  return 0;
}

static int read_all(int fd, void *p, size_t n) {
  char *c = p;
  while (n) {
    ssize_t k = read(fd, c, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return -1;
    c += k, n -= (size_t)k;
  }
  return 0;
}

/* A message: its length, then its bytes. */
static int send_msg(int fd, const char *text) {
  uint64_t n = strlen(text);
  return write_all(fd, &n, sizeof n) || write_all(fd, text, n) ? -1 : 0;
}

static char *recv_msg(int fd) {
  uint64_t n;
  if (read_all(fd, &n, sizeof n)) return NULL;
  char *t = malloc(n + 1);
  if (!t || read_all(fd, t, n)) {
    free(t);
    return NULL;
  }
  t[n] = '\0';
  return t;
}

/* The row of a run whose worker died: recorded as failed, the campaign goes on. */
static char *died_row(titop_campaign *c, uint64_t k, int wstatus) {
  char why[128];
  if (WIFSIGNALED(wstatus)) snprintf(why, sizeof why, "worker died: signal %d (%s)", WTERMSIG(wstatus),
                                     strsignal(WTERMSIG(wstatus)));
  else snprintf(why, sizeof why, "worker died: exit status %d", WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1);
  size_t np = titop_campaign_nparams(c);
  double *p = malloc((np ? np : 1) * sizeof *p);
  uint64_t seed = 0;
  char *text = NULL;
  if (p && titop_campaign_draw(c, k, p, &seed) >= 0) text = camp_row_text(c, k, seed, p, TITOP_E_STATE, why, NULL);
  free(p);
  return text;
}

/* ---- forked workers --------------------------------------------------------------------------- */

typedef struct worker {
  pid_t pid;
  int job, res; /* pipes: index to the worker, row from it */
  uint64_t run; /* the run it is doing, STOP when idle */
} worker;

/* The worker process: runs until told to stop or the master goes away. */
static void worker_main(titop_campaign *c, int job, int res) {
  prctl(PR_SET_PDEATHSIG, SIGKILL); /* a killed master leaves no orphan running on */
  signal(SIGINT, SIG_IGN);          /* ^C stops the master, which then stops the workers */
  for (;;) {
    uint64_t k;
    if (read_all(job, &k, sizeof k) || k == STOP) _exit(0);
    char *text = camp_work(c, k);
    if (!text || send_msg(res, text)) _exit(3);
    free(text);
  }
}

static int spawn(camp_master *m, worker *w, worker *all, int nall) {
  int a[2], b[2];
  if (pipe(a) || pipe(b)) {
    fprintf(stderr, "titop %s: pipe: %s\n", m->verb, strerror(errno));
    return CLI_BAD_INPUT;
  }
  fflush(NULL);
  pid_t pid = fork();
  if (pid < 0) {
    fprintf(stderr, "titop %s: fork: %s\n", m->verb, strerror(errno));
    return CLI_BAD_INPUT;
  }
  if (pid == 0) {
    close(a[1]), close(b[0]);
    for (int i = 0; i < nall; i++)
      if (all[i].pid > 0 && &all[i] != w) close(all[i].job), close(all[i].res);
    worker_main(m->c, a[0], b[1]);
  }
  close(a[0]), close(b[1]);
  w->pid = pid, w->job = a[1], w->res = b[0], w->run = STOP;
  return CLI_OK;
}

/* Give w its next run (or stop it). 1 when it got one. */
static int hand(camp_master *m, worker *w) {
  uint64_t k = camp_master_next(m);
  w->run = k;
  if (write_all(w->job, &k, sizeof k) == 0) return k != STOP;
  return -1;
}

static void reap(worker *w, int *wstatus) {
  close(w->job), close(w->res);
  waitpid(w->pid, wstatus, 0);
  w->pid = 0;
}

int camp_run_local(camp_master *m, int nworkers) {
  int rc = CLI_OK;
  if (nworkers <= 1) { /* in this process */
    for (uint64_t k; rc == CLI_OK && (k = camp_master_next(m)) != STOP;) {
      char *text = camp_work(m->c, k);
      rc = text ? camp_master_record(m, k, text) : cli_fail(m->verb, TITOP_E_NOMEM);
      free(text);
    }
    return rc;
  }
  signal(SIGPIPE, SIG_IGN); /* a dead worker's pipe is an error return, not a signal */
  worker *w = calloc((size_t)nworkers, sizeof *w);
  struct pollfd *pf = calloc((size_t)nworkers, sizeof *pf);
  if (!w || !pf) rc = cli_fail(m->verb, TITOP_E_NOMEM);
  int busy = 0;
  for (int i = 0; rc == CLI_OK && i < nworkers; i++) {
    if ((rc = spawn(m, &w[i], w, nworkers)) != CLI_OK) break;
    int h = hand(m, &w[i]);
    busy += h == 1;
  }
  while (rc == CLI_OK && busy > 0) {
    for (int i = 0; i < nworkers; i++) pf[i].fd = w[i].pid > 0 && w[i].run != STOP ? w[i].res : -1, pf[i].events = POLLIN;
    if (poll(pf, (nfds_t)nworkers, -1) < 0) {
      if (errno == EINTR) continue;
      rc = CLI_BAD_INPUT;
      break;
    }
    for (int i = 0; rc == CLI_OK && i < nworkers; i++) {
      if (pf[i].fd < 0 || !(pf[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      uint64_t k = w[i].run;
      char *text = recv_msg(w[i].res);
      if (!text) { /* the worker died inside run k: record it, replace the worker */
        int ws = 0;
        reap(&w[i], &ws);
        text = died_row(m->c, k, ws);
        if ((rc = text ? camp_master_record(m, k, text) : cli_fail(m->verb, TITOP_E_NOMEM)) == CLI_OK)
          rc = spawn(m, &w[i], w, nworkers);
      } else {
        rc = camp_master_record(m, k, text);
      }
      free(text);
      if (rc != CLI_OK) break;
      int h = hand(m, &w[i]);
      if (h != 1) busy--;
      if (h < 0) rc = CLI_BAD_INPUT;
    }
  }
  for (int i = 0; w && i < nworkers; i++)
    if (w[i].pid > 0) {
      uint64_t k = STOP;
      if (w[i].run != STOP) kill(w[i].pid, SIGKILL); /* an error in the master: stop at once */
      else if (write_all(w[i].job, &k, sizeof k)) kill(w[i].pid, SIGKILL);
      int ws;
      reap(&w[i], &ws);
    }
  free(w), free(pf);
  return rc;
}

/* ---- MPI ---------------------------------------------------------------------------------------- */

int camp_mpi_active(void) {
#ifdef TITOP_HAVE_MPI
  static const char *const env[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"};
  for (size_t i = 0; i < sizeof env / sizeof env[0]; i++)
    if (getenv(env[i])) return 1;
#endif
  return 0;
}

#ifdef TITOP_HAVE_MPI
enum { TAG_JOB = 1, TAG_STOP = 2, TAG_ROW = 3 };

static void mpi_sleep(void) {
  struct timespec ts = {0, POLL_NS};
  nanosleep(&ts, NULL);
}

static int mpi_master(camp_master *m, int size) {
  int rc = CLI_OK, busy = 0;
  uint64_t *run = calloc((size_t)size, sizeof *run), stop = STOP;
  if (!run) return cli_fail(m->verb, TITOP_E_NOMEM);
  for (int r = 1; r < size; r++) {
    uint64_t k = camp_master_next(m);
    run[r] = k;
    if (k == STOP) MPI_Send(&stop, 1, MPI_UINT64_T, r, TAG_STOP, MPI_COMM_WORLD);
    else MPI_Send(&k, 1, MPI_UINT64_T, r, TAG_JOB, MPI_COMM_WORLD), busy++;
  }
  while (busy > 0) {
    int flag = 0;
    MPI_Status s;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_ROW, MPI_COMM_WORLD, &flag, &s);
    if (!flag) {
      mpi_sleep();
      continue;
    }
    int len = 0;
    MPI_Get_count(&s, MPI_CHAR, &len);
    char *text = malloc((size_t)len + 1);
    if (!text) {
      rc = cli_fail(m->verb, TITOP_E_NOMEM);
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    MPI_Recv(text, len, MPI_CHAR, s.MPI_SOURCE, TAG_ROW, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    text[len] = '\0';
    if (rc == CLI_OK) rc = camp_master_record(m, run[s.MPI_SOURCE], text);
    free(text);
    uint64_t k = rc == CLI_OK ? camp_master_next(m) : STOP;
    run[s.MPI_SOURCE] = k;
    if (k == STOP) MPI_Send(&stop, 1, MPI_UINT64_T, s.MPI_SOURCE, TAG_STOP, MPI_COMM_WORLD), busy--;
    else MPI_Send(&k, 1, MPI_UINT64_T, s.MPI_SOURCE, TAG_JOB, MPI_COMM_WORLD);
  }
  free(run);
  return rc;
}

static void mpi_worker(titop_campaign *c) {
  for (;;) {
    uint64_t k;
    MPI_Status s;
    MPI_Recv(&k, 1, MPI_UINT64_T, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &s);
    if (s.MPI_TAG == TAG_STOP) return;
    char *text = camp_work(c, k);
    if (!text) MPI_Abort(MPI_COMM_WORLD, 3);
    MPI_Send(text, (int)strlen(text), MPI_CHAR, 0, TAG_ROW, MPI_COMM_WORLD);
    free(text);
  }
}
#endif

int camp_run_mpi(const char *verb, const char *dir, camp_settings *set, int quiet, int report) {
#ifdef TITOP_HAVE_MPI
  int rank = 0, size = 1, rc = CLI_OK;
  MPI_Init(NULL, NULL);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (rank == 0) {
    camp_master m;
    /* the master opens (and checks) the directory before any worker starts: a refusal stops all */
    rc = camp_master_open(&m, verb, dir, set, quiet);
    int ok = rc == CLI_OK;
    MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (ok) {
      if (!quiet)
        fprintf(stderr, "titop %s: %zu runs to do on %d MPI ranks (%d workers)\n", verb, m.ntodo, size,
                size > 1 ? size - 1 : 1);
      rc = size > 1 ? mpi_master(&m, size) : camp_run_local(&m, 1);
      if (rc == CLI_OK) rc = camp_master_finish(&m, report);
    }
    camp_master_close(&m);
  } else {
    int ok = 0;
    MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
    titop_spec *spec = NULL;
    titop_scenario *sc = NULL;
    titop_campaign *c = NULL;
    if (ok && (rc = camp_open(verb, set, &spec, &sc, &c)) == CLI_OK) mpi_worker(c);
    else if (ok) MPI_Abort(MPI_COMM_WORLD, rc);
    titop_campaign_free(c);
    titop_scenario_free(sc);
    titop_spec_free(spec);
    camp_settings_free(set);
  }
  MPI_Finalize();
  return rc;
#else
  (void)dir, (void)set, (void)quiet, (void)report;
  fprintf(stderr, "titop %s: this titop was built without MPI (cmake -DTITOP_MPI=ON)\n", verb);
  return CLI_USAGE;
#endif
}
