/* cli_model.c -- what the model verbs share: loading SPEC|model.mat, the options of the
 * build, and the printed summary (channels, parameters with occurrences, frequencies). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* Algorithmic constants */
#define FLEX_MIN_RAD 1e-6 /* poles below this (rad/s) are rigid-body or integrator poles, not modes */

static int ends_with(const char *s, const char *tail) {
  size_t n = strlen(s), m = strlen(tail);
  return n >= m && strcmp(s + n - m, tail) == 0;
}

void cli_build_defaults(cli_build *b) {
  titop_spec_build_opts_default(&b->opts);
}

int cli_build_option(cli_build *b, int opt, const char *arg, const cli_verb *v) {
  char *end = NULL;
  switch (opt) {
    case OPT_REDUCE:
      b->opts.tol = strtod(arg, &end);
      if (!end || *end || !(b->opts.tol >= 0.0)) return cli_usage(v, "--reduce %s: expected a tolerance >= 0", arg);
      b->opts.reduce = 1;
      return CLI_OK;
    case OPT_NO_REDUCE:
      b->opts.reduce = 0;
      return CLI_OK;
    case OPT_CLAMPED:
      b->opts.root = TITOP_ROOT_CLAMPED;
      return CLI_OK;
    default:
      return cli_usage(v, "unknown option");
  }
}

int cli_model_load(const char *verb, const char *path, const cli_build *b, cli_model *m) {
  memset(m, 0, sizeof *m);
  m->path = path;
  titop_status st;
  if (ends_with(path, ".mat")) {
    st = titop_io_read_mat(path, &m->lft);
    if (st < 0) return cli_fail(verb, st);
    return CLI_OK;
  }
  m->from_spec = 1;
  st = titop_spec_read_file(path, &m->spec);
  if (st < 0) return cli_fail(verb, st);
  st = titop_spec_build(m->spec, &b->opts, &m->lft, &m->info);
  if (st < 0) return cli_fail(verb, st);
  if (st > 0) fprintf(stderr, "titop %s: warning: %s\n", verb, titop_errmsg());
  m->reduced = b->opts.reduce;
  m->root = b->opts.root;
  return CLI_OK;
}

void cli_model_free(cli_model *m) {
  titop_lft_free(m->lft);
  titop_spec_free(m->spec);
  memset(m, 0, sizeof *m);
}

void cli_model_meta(const cli_model *m, titop_reduce_info *ri, titop_export_meta *meta) {
  memset(ri, 0, sizeof *ri);
  meta->reduce = NULL;
  meta->source = m->path;
  if (m->from_spec && m->reduced) {
    ri->nx_before = m->info.nx_assembled;
    ri->nx_after = m->info.nx;
    ri->nw_before = m->info.nw_assembled;
    ri->nw_after = m->info.nw;
    ri->tol = m->info.tol;
    ri->residual = m->info.residual;
    meta->reduce = ri;
  }
}

/* The flexible modes of the nominal model: wn > FLEX_MIN_RAD, sorted. *w, *z owned by the caller. */
static int cli_model_modes(const char *verb, const titop_lft *l, size_t *n, double **w, double **z) {
  titop_ss *g = NULL;
  size_t nx;
  *n = 0;
  *w = *z = NULL;
  titop_status st = titop_lft_nominal(l, &g);
  if (st < 0) return cli_fail(verb, st);
  titop_ss_dims(g, &nx, NULL, NULL);
  *w = malloc((nx ? nx : 1) * sizeof **w);
  *z = malloc((nx ? nx : 1) * sizeof **z);
  size_t nm = 0, k = 0;
  if (!*w || !*z || titop_ss_damp(g, &nm, *w, *z) < 0) {
    titop_ss_free(g);
    return cli_fail(verb, TITOP_E_NOMEM);
  }
  for (size_t i = 0; i < nm; i++)
    if ((*w)[i] > FLEX_MIN_RAD) {
      (*w)[k] = (*w)[i];
      (*z)[k] = (*z)[i];
      k++;
    }
  *n = k;
  titop_ss_free(g);
  return CLI_OK;
}

void cli_print_model(FILE *f, const cli_model *m, const titop_lft *before) {
  size_t nx, nw, nu, ny;
  titop_lft_dims(m->lft, &nx, &nw, &nu, &ny);
  if (m->from_spec)
    fprintf(f, "%s (%s): %zu bodies, %s\n", titop_spec_name(m->spec)[0] ? titop_spec_name(m->spec) : "spacecraft",
            m->path, m->info.nbodies, m->root == TITOP_ROOT_FREE ? "free-floating" : "clamped at the root");
  else
    fprintf(f, "%s: model read from a .mat file\n", m->path);
  fprintf(f, "model: %zu states, %zu Delta channels (parameter occurrences), %zu inputs, %zu outputs\n", nx, nw, nu, ny);
  if (m->from_spec && m->reduced)
    fprintf(f, "reduction: %zu -> %zu states, %zu -> %zu occurrences, relative residual %.2g (tolerance %.2g)\n",
            m->info.nx_assembled, nx, m->info.nw_assembled, nw, m->info.residual, m->info.tol);
  size_t nb = titop_lft_nblocks(m->lft), nvar = 0;
  for (size_t b = 0; b < nb; b++) {
    titop_param p;
    titop_lft_get_block(m->lft, b, &p, NULL, NULL);
    nvar += p.kind == TITOP_PARAM_VARYING;
  }
  fprintf(f, "parameters: %zu (%zu uncertain, %zu varying)\n", nb, nb - nvar, nvar);
  fprintf(f, "  %-14s %-9s %13s  %-29s %-8s %s\n", "name", "kind", "nominal", "range", "unit",
          before ? "occurrences (assembled -> reduced)" : "occurrences");
  for (size_t b = 0; b < nb; b++) {
    titop_param p;
    size_t reps, reps0 = 0, i0;
    titop_lft_get_block(m->lft, b, &p, &reps, NULL);
    if (before && titop_lft_find_block(before, p.name, &i0) == TITOP_OK) titop_lft_get_block(before, i0, NULL, &reps0, NULL);
    char range[64];
    snprintf(range, sizeof range, "[%.6g, %.6g]", p.lo, p.hi);
    fprintf(f, "  %-14s %-9s %13.6g  %-29s %-8s ", p.name, p.kind == TITOP_PARAM_VARYING ? "varying" : "uncertain",
            p.nominal, range, p.unit ? p.unit : "");
    if (before)
      fprintf(f, "%zu -> %zu\n", reps0, reps);
    else
      fprintf(f, "%zu\n", reps);
  }
}

int cli_print_modes(FILE *f, const char *verb, const titop_lft *l, size_t max) {
  size_t n;
  double *w = NULL, *z = NULL;
  int rc = cli_model_modes(verb, l, &n, &w, &z);
  if (rc != CLI_OK) return rc;
  size_t shown = max && max < n ? max : n;
  fprintf(f, "%s flexible modes of the nominal model (%zu in all): rad/s, Hz, damping ratio\n",
          shown < n ? "lowest" : "all", n);
  for (size_t k = 0; k < shown; k++)
    fprintf(f, "  %4zu  %14.6f  %12.6f  %9.5f\n", k + 1, w[k], w[k] / (2.0 * 3.14159265358979323846), z[k]);
  if (shown < n) fprintf(f, "  ... (titop info lists all %zu)\n", n);
  free(w);
  free(z);
  return CLI_OK;
}

int cli_method_parse(const char *s, titop_sim_method *m) {
  static const titop_sim_method all[3] = {TITOP_SIM_RK4, TITOP_SIM_EXPRK4, TITOP_SIM_CVODE};
  for (int i = 0; i < 3; i++)
    if (strcmp(s, cli_method_name(all[i])) == 0) return *m = all[i], 1;
  return 0;
}

const char *cli_method_name(titop_sim_method m) {
  return m == TITOP_SIM_EXPRK4 ? "exprk4" : m == TITOP_SIM_CVODE ? "cvode" : "rk4";
}
