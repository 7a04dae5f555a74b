/* cli.h -- shared pieces of the `titop` command: verb table, option parsing, messages.
 *
 * Exit codes (issue 4): 0 success, 1 bad input (a message naming the culprit on stderr),
 * 2 usage error. Each verb is one cmd_<verb>.c file with a `cli_verb` entry in main.c. */
#ifndef TITOP_CLI_H
#define TITOP_CLI_H

#include <stddef.h>
#include <stdio.h>

#include "titop/titop.h"

enum { CLI_OK = 0, CLI_BAD_INPUT = 1, CLI_USAGE = 2 };

typedef struct cli_verb {
  const char *name;
  int (*run)(int argc, char **argv); /* argv[0] is the verb */
  const char *summary;               /* one line for `titop --help` */
  const char *usage;                 /* full text for `titop <verb> --help` */
} cli_verb;

/* The verbs (one cmd_<file>.c each; the table is in main.c). */
int cmd_version(int argc, char **argv);
int cmd_validate(int argc, char **argv);
int cmd_schema(int argc, char **argv);
int cmd_build(int argc, char **argv);
int cmd_info(int argc, char **argv);
int cmd_eval(int argc, char **argv);
int cmd_sample(int argc, char **argv);
int cmd_fem(int argc, char **argv);
int cmd_metrics(int argc, char **argv);
int cmd_freq(int argc, char **argv);    /* cmd_analysis.c */
int cmd_norm(int argc, char **argv);    /* cmd_analysis.c */
int cmd_margins(int argc, char **argv); /* cmd_analysis.c */
int cmd_reduce(int argc, char **argv);  /* cmd_analysis.c */
int cmd_mu(int argc, char **argv);      /* cmd_analysis.c */
int cmd_sim(int argc, char **argv);       /* cmd_sim.c */
int cmd_linearize(int argc, char **argv); /* cmd_sim.c */
int cmd_mission(int argc, char **argv);   /* cmd_mission.c */
int cmd_campaign(int argc, char **argv);  /* cmd_campaign.c */

/* ---- models (cli_model.c) ----------------------------------------------------------- */

/* getopt_long codes of the options shared by the model verbs */
enum { OPT_REDUCE = 1000, OPT_NO_REDUCE, OPT_CLAMPED, OPT_CSV, OPT_SET, OPT_SEED, OPT_QUIET };

/* How a spec is built (--reduce TOL, --no-reduce, --clamped). */
typedef struct cli_build {
  titop_spec_build_opts opts;
} cli_build;

/* A model from SPEC (built) or from model.mat (read). */
typedef struct cli_model {
  const char *path;
  titop_lft *lft;
  int from_spec, reduced;
  titop_root_mode root;
  titop_spec *spec;
  titop_spec_build_info info;
} cli_model;

/* The simulator's integrators by name ("rk4", "exprk4", "cvode"): 1 and *m when s names one, else 0. */
int cli_method_parse(const char *s, titop_sim_method *m);
const char *cli_method_name(titop_sim_method m);

void cli_build_defaults(cli_build *b);
/* Apply one of OPT_REDUCE, OPT_NO_REDUCE, OPT_CLAMPED; CLI_USAGE on a bad value. */
int cli_build_option(cli_build *b, int opt, const char *arg, const cli_verb *v);
/* Load path: a .mat file (titop_io_read_mat) or a spec (read and built). CLI_OK or CLI_BAD_INPUT. */
int cli_model_load(const char *verb, const char *path, const cli_build *b, cli_model *m);
void cli_model_free(cli_model *m);
/* The export facts of a loaded model (ri is storage for meta->reduce). */
void cli_model_meta(const cli_model *m, titop_reduce_info *ri, titop_export_meta *meta);
/* The summary: source, sizes, reduction, parameters with occurrences (and those of `before`). */
void cli_print_model(FILE *f, const cli_model *m, const titop_lft *before);
/* The flexible modes of the nominal model (the first max, all if 0). */
int cli_print_modes(FILE *f, const char *verb, const titop_lft *l, size_t max);

/* ---- output files of the command (cli_file.c) -------------------------------------- */

/* A file written under a temporary name next to its destination and renamed over it on
 * commit (DESIGN section 3; the rules of docs/io.md section 4 [io-atomic]): on any failure
 * the temporary file is removed, nothing is left behind and an existing file is untouched. */
typedef struct cli_afile {
  char *final;   /* the destination (a symbolic link: its target) */
  char *tmp;     /* the temporary file, NULL once committed or aborted */
  FILE *fp;      /* stream on tmp (stream mode), else NULL */
  unsigned mode; /* permission bits given on commit: those of the file replaced, or 0666 & ~umask */
} cli_afile;

/* Create the temporary file of path. stream != 0: open it for writing (af->fp); 0: leave
 * it empty for another program to write (af->tmp is its name). CLI_OK or CLI_BAD_INPUT
 * (message on stderr naming path; af is then empty and needs no abort). */
int cli_afile_open(const char *verb, const char *path, int stream, cli_afile *af);
/* Flush, fsync and rename the temporary file over the destination. CLI_OK or CLI_BAD_INPUT
 * (message printed, temporary removed). */
int cli_afile_commit(const char *verb, cli_afile *af);
/* Remove the temporary file; af may be empty (already committed, aborted or failed to open). */
void cli_afile_abort(cli_afile *af);
/* Draw the columns of csv against its first column (rad/s) into png with /usr/bin/python3
 * and scripts/plot_sigma.py (python3-matplotlib); db: magnitudes in dB, else linear; xlog:
 * logarithmic frequency axis. CLI_OK or CLI_BAD_INPUT (message printed). */
int cli_plot(const char *verb, const char *csv, const char *png, const char *title, const char *ylabel, int xlog,
             int db);

/* cli_report -- draw the mission report of DIR (results.json, mission.mat, run.mat) with
 * scripts/mission_report.py ($TITOP_REPORT_SCRIPT overrides): PNG plots, report.md, index.html. */
int cli_report(const char *verb, const char *dir);
/* cli_script -- run /usr/bin/python3 scripts/<name> DIR ($<env> overrides the script's path):
 * the report drawers. CLI_OK or CLI_BAD_INPUT (message printed). */
int cli_script(const char *verb, const char *name, const char *env, const char *dir);

/* Report a library failure: "titop <verb>: <message>" on stderr; returns CLI_BAD_INPUT. */
int cli_fail(const char *verb, titop_status st);
/* Report a usage error with the verb's usage text; returns CLI_USAGE. */
int cli_usage(const cli_verb *v, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* 1 if argv contains --help or -h. */
int cli_wants_help(int argc, char **argv);
/* The verb table entry of `name` (NULL if none). */
const cli_verb *cli_find_verb(const char *name);

#endif
