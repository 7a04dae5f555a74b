/* cli_campaign.h -- the pieces of `titop campaign` (docs/campaign.md): the campaign directory
 * (settings, one file per run, the results table: campaign_store.c; the summary: campaign_summary.c) and the
 * engines that hand runs to workers (in-process, forked processes, MPI ranks: campaign_sched.c).
 *
 * The directory DIR of a campaign:
 *   DIR/campaign.json        the settings (spec, scenario with their content hashes, n, seed,
 *                            kind, method, step, controller, shard): a resume or a merge checks them
 *   DIR/runs/run_<k>.json    run k's row (run, seed, status, message, parameters, metrics), written
 *                            atomically by the master when the run ends: the campaign's state
 *   DIR/results.csv, .mat    the rows done, by run index, rewritten atomically as runs end
 *   DIR/summary.json, .md    the statistics, worst cases and quantile statements; PNGs drawn by
 *                            scripts/campaign_report.py
 * Only the master process writes to DIR. */
#ifndef TITOP_CLI_CAMPAIGN_H
#define TITOP_CLI_CAMPAIGN_H

#include <stddef.h>
#include <stdint.h>

#include "cli.h"

/* What defines a campaign (campaign.json). Two directories hold parts of one campaign when
 * everything but the paths, the shard and the engine agrees. */
typedef struct camp_settings {
  char *spec, *scenario;     /* absolute paths */
  char spec_hash[17], scenario_hash[17]; /* FNV-1a 64 of the files' bytes, hex */
  uint64_t n, seed;
  int linear;
  int have_method;
  titop_sim_method method;
  double step;               /* 0: the method's default */
  char *controller, *ctl_args; /* absolute path or NULL; args or NULL */
  char controller_hash[17];
  uint64_t shard_k, shard_n; /* this directory runs k with k mod shard_n = shard_k - 1 (1/1: all) */
} camp_settings;

/* One run's row. */
typedef struct camp_row {
  uint64_t run, seed;
  int code;                  /* titop_status of the run */
  char *message;
  double *param, *metric;    /* nparams, ncols values */
  char *text;                /* the row's JSON, as written in runs/ */
} camp_row;

/* The state of the master: the campaign, the rows done, the output directory. */
typedef struct camp_master {
  const char *verb, *dir;
  camp_settings set;
  titop_spec *spec;
  titop_scenario *sc;
  titop_campaign *c;
  size_t nrow, caprow;
  camp_row *rows;            /* the rows done, any order (sorted when the table is written) */
  unsigned char *done;       /* n flags */
  uint64_t next;             /* the next run index to consider */
  size_t nfail, ntodo, ndone_here; /* failures among the rows; runs this process must do; done so far */
  double t0, last_table, last_progress;
  double record_cpu;         /* CPU seconds the master spent recording rows (the per-message cost) */
  int quiet;
} camp_master;

/* ---- campaign_store.c ------------------------------------------------------------------- */

void camp_settings_free(camp_settings *s);
/* Fill the hashes and absolute paths of s (paths as given). CLI_OK or CLI_BAD_INPUT. */
int camp_settings_resolve(const char *verb, camp_settings *s);
/* Read the spec and scenario of s and make the campaign (method, controller). CLI_OK or CLI_BAD_INPUT. */
int camp_open(const char *verb, const camp_settings *s, titop_spec **spec, titop_scenario **sc, titop_campaign **c);
/* Read DIR/campaign.json into s. CLI_OK, CLI_BAD_INPUT (message printed). */
int camp_settings_read(const char *verb, const char *dir, camp_settings *s);
/* 0 when a and b define the same campaign (shards aside), else the first field that differs in *field. */
int camp_settings_differ(const camp_settings *a, const camp_settings *b, const char **field);

/* A row's JSON text (caller frees; NULL when out of memory): metric NULL for a run without metrics. */
char *camp_row_text(const titop_campaign *c, uint64_t k, uint64_t seed, const double *param, titop_status code,
                    const char *msg, const double *metric);
/* Run k in this process: its row's JSON text (caller frees). NULL only when out of memory. */
char *camp_work(titop_campaign *c, uint64_t k);
/* Parse a row's JSON text against the campaign's parameters and columns. CLI_OK or CLI_BAD_INPUT. */
int camp_row_parse(const char *verb, const titop_campaign *c, const char *text, const char *origin, camp_row *r);
void camp_row_free(camp_row *r);

/* The master: create or resume DIR (settings checked against campaign.json, the rows of runs/
 * loaded); open the campaign. CLI_OK or CLI_BAD_INPUT/CLI_USAGE. */
int camp_master_open(camp_master *m, const char *verb, const char *dir, camp_settings *set, int quiet);
void camp_master_close(camp_master *m);
/* The next run this directory must do (its shard, not done), or UINT64_MAX when none is left. */
uint64_t camp_master_next(camp_master *m);
/* Record run k's row text (from any worker): runs/run_<k>.json, the table when due, progress. */
int camp_master_record(camp_master *m, uint64_t k, char *text);
/* The final table, the summary, and (report != 0) the PNG report. */
int camp_master_finish(camp_master *m, int report);
/* Merge directories into m (already opened on the output): their rows, checked. */
int camp_master_merge(camp_master *m, size_t ndir, char **dirs);

/* A number as JSON: finite values as numbers (round-trip digits), NaN as null, +-Inf as "inf"/"-inf". */
struct cJSON *camp_jnum(double v);
/* The whole file, NUL-terminated (caller frees); NULL with errno on failure; len may be NULL. */
char *camp_read_file(const char *path, size_t *len);
/* Write text to path atomically. CLI_OK or CLI_BAD_INPUT (message printed). */
int camp_write_text(const char *verb, const char *path, const char *text);

/* ---- campaign_summary.c ----------------------------------------------------------------- */

/* DIR/summary.json from the rows done. CLI_OK or CLI_BAD_INPUT. */
int camp_write_summary(camp_master *m);

/* ---- campaign_sched.c ------------------------------------------------------------------- */

/* Every run the master still has, on nworkers forked worker processes (1: in this process).
 * A worker that dies records its run as failed ("worker died: signal N") and is replaced. */
int camp_run_local(camp_master *m, int nworkers);
/* 1 when this process was started by mpirun / srun with more than one rank (MPI built in). */
int camp_mpi_active(void);
/* Under MPI: rank 0 is the master (m opened by it only), ranks 1..P-1 the workers; dynamic
 * scheduling, one run per message. The workers' settings come from the master. */
int camp_run_mpi(const char *verb, const char *dir, camp_settings *set, int quiet, int report);

#endif
