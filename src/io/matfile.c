/* matfile.c -- the .mat writers: an uncertain model [io-mat-1], a state-space system
 * [io-mat-ss] and a set of evaluated samples [io-samples] (DESIGN section 6,
 * shared/reference/lft.md section F.3, docs/io.md sections 1-3).
 *
 * Every writer computes everything that can fail numerically first (the nominal
 * closing, the samples), then writes a temporary file with libmatio (MAT v5,
 * uncompressed), closes it, scans its structure (titop__mat_scan: a short write is
 * caught even if a layer below did not report it) and only then renames it over the
 * destination (atomic.c) [io-atomic].
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "io_internal.h"

/* Algorithmic constants */
enum { WARN_CAP = 1024 }; /* a kept warning message */

static titop_status put_ss(const char *fn, titop__matw *w, const titop_ss *g, const char *const names[4]);
static titop_status put_names(const char *fn, titop__matw *w, const char *var, const char *what, size_t n,
                              const char *const *names);
static titop_status put_lft_names(const char *fn, titop__matw *w, const titop_lft *a);
static titop_status finish_file(const char *fn, titop__matw *w, titop__afile *af, const char *path);
static void keep_warning(titop_status st, char *buf, const char *prefix);

/* ---- helpers ------------------------------------------------------------- */

/* The four matrices of g as variables names[0..3]. */
static titop_status put_ss(const char *fn, titop__matw *w, const titop_ss *g, const char *const names[4]) {
  titop_mat m[4];
  titop_status st = TITOP_OK;
  TITOP_IO_TRY(titop_ss_get_abcd(g, &m[0], &m[1], &m[2], &m[3]));
  for (int k = 0; k < 4; k++)
    TITOP_IO_PUT(w, titop__mv_matrix(fn, names[k], m[k].rows, m[k].cols, m[k].data, m[k].ld, &v_));
done:
  return st;
}

static titop_status put_names(const char *fn, titop__matw *w, const char *var, const char *what, size_t n,
                              const char *const *names) {
  titop_status st = TITOP_OK;
  TITOP_IO_PUT(w, titop__mv_cellstr(fn, var, n, names, 0, what, &v_));
done:
  return st;
}

/* InputName, OutputName, StateName and DeltaName of an LFT. */
static titop_status put_lft_names(const char *fn, titop__matw *w, const titop_lft *a) {
  static const char *const var[3] = {"InputName", "OutputName", "StateName"};
  static const char *const what[3] = {"input", "output", "state"};
  static const titop_chan kind[3] = {TITOP_CHAN_INPUT, TITOP_CHAN_OUTPUT, TITOP_CHAN_STATE};
  titop_status st = TITOP_OK;
  const char **names = NULL;
  char **dnames = NULL;
  size_t n = 0, nd = 0;
  for (int k = 0; k < 3; k++) {
    TITOP_IO_TRY(titop__lft_names(fn, a, kind[k], &names, &n));
    TITOP_IO_TRY(put_names(fn, w, var[k], what[k], n, names));
    free(names);
    names = NULL;
  }
  TITOP_IO_TRY(titop__delta_names(fn, a, &dnames, &nd));
  TITOP_IO_TRY(put_names(fn, w, "DeltaName", "Delta channel", nd, (const char *const *)dnames));
done:
  free(names);
  titop__names_free(dnames, nd);
  return st;
}

/* Close the file, check what reached the disk, rename it over path. */
static titop_status finish_file(const char *fn, titop__matw *w, titop__afile *af, const char *path) {
  titop_status st = TITOP_OK;
  char what[1200];
  TITOP_IO_TRY(titop__matw_close(fn, w));
  TITOP_IO_TRY(titop__afile_finish(fn, af));
  snprintf(what, sizeof what, "%s: the written temporary file", path);
  TITOP_IO_TRY(titop__mat_scan(fn, af->tmp, what));
  TITOP_IO_TRY(titop__afile_commit(fn, af));
done:
  return st;
}

/* Keep the message of the first warning (later calls reset the thread's message). */
static void keep_warning(titop_status st, char *buf, const char *prefix) {
  if (st > 0 && buf[0] == '\0') snprintf(buf, WARN_CAP, "%s%s", prefix, titop_errmsg());
}

/* ---- exported functions -------------------------------------------------- */

titop_status titop_io_write_mat(const char *path, const titop_lft *a, const titop_export_meta *meta) {
  static const char *const nominal_names[4] = {"A", "B", "C", "D"};
  const char *fn = __func__;
  TITOP_ENTER();
  if (!path) TITOP_FAIL(TITOP_E_NULL, "path is NULL");
  if (!a) TITOP_FAIL(TITOP_E_NULL, "a is NULL");
  if (!path[0]) TITOP_FAIL(TITOP_E_ARG, "path is empty");
  size_t nx = 0, nw = 0, nu = 0, ny = 0, k = titop_lft_nblocks(a);
  titop_lft_dims(a, &nx, &nw, &nu, &ny);
  if (meta && meta->reduce) {
    const titop_reduce_info *r = meta->reduce;
    if (r->nw_after != nw || r->nx_after != nx)
      TITOP_FAIL(TITOP_E_ARG, "meta->reduce: nw_after = %zu, nx_after = %zu, but a has nw = %zu, nx = %zu", r->nw_after,
                 r->nx_after, nw, nx);
    if (!isfinite(r->tol) || !isfinite(r->residual))
      TITOP_FAIL(TITOP_E_NONFINITE, "meta->reduce: tol = %g, residual = %g: not finite", r->tol, r->residual);
  }

  titop_status st = TITOP_OK;
  titop_ss *g = NULL;
  titop__afile af;
  titop__matw w = {NULL, path};
  char warn[WARN_CAP] = "";
  double *bs = NULL;
  titop_mat am, bm, cm, dm;
  titop__afile_init(&af);

  /* the nominal model first: a model ill-posed at its nominal point fails before any file exists */
  TITOP_IO_TRY(titop_lft_nominal(a, &g));
  keep_warning(st, warn, "");
  TITOP_IO_TRY(titop__afile_open(fn, path, &af));
  TITOP_IO_TRY(titop__matw_open(fn, &w, af.tmp, path));
  TITOP_IO_TRY(put_ss(fn, &w, g, nominal_names));
  TITOP_IO_TRY(titop_lft_get_abcd(a, &am, &bm, &cm, &dm));
  TITOP_IO_PUT(&w, titop__mv_matrix(fn, "Ap", am.rows, am.cols, am.data, am.ld, &v_));
  TITOP_IO_PUT(&w, titop__mv_matrix(fn, "Bp", bm.rows, bm.cols, bm.data, bm.ld, &v_));
  TITOP_IO_PUT(&w, titop__mv_matrix(fn, "Cp", cm.rows, cm.cols, cm.data, cm.ld, &v_));
  TITOP_IO_PUT(&w, titop__mv_matrix(fn, "Dp", dm.rows, dm.cols, dm.data, dm.ld, &v_));
  TITOP_IO_PUT(&w, titop__mv_scalar(fn, "nw", (double)nw, &v_));
  TITOP_IO_PUT(&w, titop__mv_blk(fn, a, &v_));
  /* BlockStructure: k x 2, [-reps 0] per real repeated scalar block (MATLAB mussv coding) */
  TITOP_IO_TRY(titop__calloc(2 * k + 1, sizeof *bs, &bs));
  for (size_t b = 0; b < k; b++) {
    size_t reps = 0;
    TITOP_IO_TRY(titop_lft_get_block(a, b, NULL, &reps, NULL));
    bs[b] = -(double)reps;
  }
  TITOP_IO_PUT(&w, titop__mv_matrix(fn, "BlockStructure", k, 2, bs, k ? k : 1, &v_));
  TITOP_IO_TRY(put_lft_names(fn, &w, a));
  TITOP_IO_PUT(&w, titop__mv_meta(fn, "lft", nx, nw, meta, &v_));
  TITOP_IO_TRY(finish_file(fn, &w, &af, path));
done:
  if (w.mat) Mat_Close(w.mat);
  titop__afile_abort(&af);
  titop_ss_free(g);
  free(bs);
  if (st > 0) titop__err_set(st, fn, "%s", warn);
  return st;
}

titop_status titop_io_write_mat_ss(const char *path, const titop_ss *g) {
  static const char *const names4[4] = {"A", "B", "C", "D"};
  static const char *const var[3] = {"InputName", "OutputName", "StateName"};
  static const char *const what[3] = {"input", "output", "state"};
  static const titop_chan kind[3] = {TITOP_CHAN_INPUT, TITOP_CHAN_OUTPUT, TITOP_CHAN_STATE};
  const char *fn = __func__;
  TITOP_ENTER();
  if (!path) TITOP_FAIL(TITOP_E_NULL, "path is NULL");
  if (!g) TITOP_FAIL(TITOP_E_NULL, "g is NULL");
  if (!path[0]) TITOP_FAIL(TITOP_E_ARG, "path is empty");
  size_t nx = 0;
  titop_ss_dims(g, &nx, NULL, NULL);

  titop_status st = TITOP_OK;
  titop__afile af;
  titop__matw w = {NULL, path};
  const char **names = NULL;
  size_t n = 0;
  titop__afile_init(&af);
  TITOP_IO_TRY(titop__afile_open(fn, path, &af));
  TITOP_IO_TRY(titop__matw_open(fn, &w, af.tmp, path));
  TITOP_IO_TRY(put_ss(fn, &w, g, names4));
  for (int k = 0; k < 3; k++) {
    TITOP_IO_TRY(titop__ss_names(fn, g, kind[k], &names, &n));
    TITOP_IO_TRY(put_names(fn, &w, var[k], what[k], n, names));
    free(names);
    names = NULL;
  }
  TITOP_IO_PUT(&w, titop__mv_meta(fn, "ss", nx, 0, NULL, &v_));
  TITOP_IO_TRY(finish_file(fn, &w, &af, path));
done:
  if (w.mat) Mat_Close(w.mat);
  titop__afile_abort(&af);
  free(names);
  return st;
}

/* A MATLAB variable name: a letter, then letters, digits or underscores; at most 63 characters. */
static int valid_name(const char *s) {
  size_t n = strlen(s);
  if (n == 0 || n > 63 || !((s[0] >= 'a' && s[0] <= 'z') || (s[0] >= 'A' && s[0] <= 'Z'))) return 0;
  for (size_t i = 1; i < n; i++)
    if (!((s[i] >= 'a' && s[i] <= 'z') || (s[i] >= 'A' && s[i] <= 'Z') || (s[i] >= '0' && s[i] <= '9') || s[i] == '_'))
      return 0;
  return 1;
}

titop_status titop_io_write_mat_arrays(const char *path, size_t n, const titop_io_array *vars, const char *content) {
  const char *fn = __func__;
  TITOP_ENTER();
  if (!path) TITOP_FAIL(TITOP_E_NULL, "path is NULL");
  if (!vars && n) TITOP_FAIL(TITOP_E_NULL, "vars is NULL");
  if (!path[0]) TITOP_FAIL(TITOP_E_ARG, "path is empty");
  for (size_t k = 0; k < n; k++) {
    const titop_io_array *v = &vars[k];
    if (!v->name) TITOP_FAIL(TITOP_E_NULL, "vars[%zu].name is NULL", k);
    if (!valid_name(v->name) || strcmp(v->name, "meta") == 0)
      TITOP_FAIL(TITOP_E_ARG, "vars[%zu].name '%s' is not a MATLAB variable name (or is the reserved 'meta')", k, v->name);
    for (size_t j = 0; j < k; j++)
      if (strcmp(vars[j].name, v->name) == 0) TITOP_FAIL(TITOP_E_ARG, "vars[%zu].name '%s' repeats vars[%zu]", k, v->name, j);
    if (v->text) continue;
    if (v->rows && v->cols && !v->data) TITOP_FAIL(TITOP_E_NULL, "%s: data is NULL for %zu x %zu", v->name, v->rows, v->cols);
    for (size_t i = 0; i < v->rows * v->cols; i++)
      if (!isfinite(v->data[i]))
        TITOP_FAIL(TITOP_E_NONFINITE, "%s(%zu, %zu) = %g", v->name, i % v->rows + 1, i / v->rows + 1, v->data[i]);
  }
  titop_status st = TITOP_OK;
  titop__afile af;
  titop__matw w = {NULL, path};
  titop__afile_init(&af);
  TITOP_IO_TRY(titop__afile_open(fn, path, &af));
  TITOP_IO_TRY(titop__matw_open(fn, &w, af.tmp, path));
  for (size_t k = 0; k < n; k++) {
    const titop_io_array *v = &vars[k];
    if (v->text)
      TITOP_IO_PUT(&w, titop__mv_string(fn, v->name, v->text, v->name, &v_));
    else
      TITOP_IO_PUT(&w, titop__mv_matrix(fn, v->name, v->rows, v->cols, v->data, v->rows ? v->rows : 1, &v_));
  }
  TITOP_IO_PUT(&w, titop__mv_meta(fn, content ? content : "arrays", 0, 0, NULL, &v_));
  TITOP_IO_TRY(finish_file(fn, &w, &af, path));
done:
  if (w.mat) Mat_Close(w.mat);
  titop__afile_abort(&af);
  return st;
}

titop_status titop_io_write_samples(const char *path, const titop_lft *a, size_t n, uint64_t seed) {
  return titop_io_write_samples_cb(path, a, n, seed, NULL, NULL);
}

titop_status titop_io_write_samples_cb(const char *path, const titop_lft *a, size_t n, uint64_t seed,
                                       titop_io_progress progress, void *user) {
  static const char *const page_names[4] = {"A", "B", "C", "D"};
  const char *fn = "titop_io_write_samples";
  TITOP_ENTER();
  if (!path) TITOP_FAIL(TITOP_E_NULL, "path is NULL");
  if (!a) TITOP_FAIL(TITOP_E_NULL, "a is NULL");
  if (!path[0]) TITOP_FAIL(TITOP_E_ARG, "path is empty");
  size_t nx = 0, nw = 0, nu = 0, ny = 0, k = titop_lft_nblocks(a);
  titop_lft_dims(a, &nx, &nw, &nu, &ny);
  /* page sizes and totals, overflow-checked before any allocation */
  size_t rows[4] = {nx, nx, ny, ny}, cols[4] = {nx, nu, nx, nu}, total[4], nk = 0;
  for (int m = 0; m < 4; m++)
    if (!titop__mul_ok(rows[m], cols[m], &total[m]) || !titop__mul_ok(total[m], n, &total[m]))
      TITOP_FAIL(TITOP_E_OVERFLOW, "%s: %zu samples of a %zu x %zu matrix overflow size_t", page_names[m], n, rows[m],
                 cols[m]);
  if (!titop__mul_ok(n, k, &nk)) TITOP_FAIL(TITOP_E_OVERFLOW, "values: %zu samples x %zu parameters overflow", n, k);

  titop_status st = TITOP_OK;
  titop__afile af;
  titop__matw w = {NULL, path};
  char warn[WARN_CAP] = "", prefix[64];
  double *pages[4] = {NULL, NULL, NULL, NULL}, *values = NULL, *delta = NULL, *vals = NULL, *ctr = NULL,
         *hw = NULL;
  const char **pnames = NULL, **names = NULL;
  titop_lft_evaluator *ev = NULL;
  double *mbuf = NULL;
  size_t nn = 0;
  titop__afile_init(&af);

  for (int m = 0; m < 4; m++) TITOP_IO_TRY(titop__calloc(total[m], sizeof(double), &pages[m]));
  TITOP_IO_TRY(titop__calloc(nk, sizeof *values, &values));
  TITOP_IO_TRY(titop__calloc(nk, sizeof *delta, &delta));
  TITOP_IO_TRY(titop__calloc(k, sizeof *vals, &vals));
  TITOP_IO_TRY(titop__calloc(k, sizeof *ctr, &ctr));
  TITOP_IO_TRY(titop__calloc(k, sizeof *hw, &hw));
  TITOP_IO_TRY(titop__calloc(k, sizeof *pnames, &pnames));
  for (size_t b = 0; b < k; b++) {
    titop_param p;
    TITOP_IO_TRY(titop_lft_get_block(a, b, &p, NULL, NULL));
    pnames[b] = p.name;
    ctr[b] = titop_param_center(&p);
    hw[b] = titop_param_halfwidth(&p);
  }
  /* evaluate every sample before the file exists: a failing sample leaves nothing behind; one
   * evaluator for all (titop_lft_evaluator: the kernel of titop_lft_eval_values, no allocation) */
  TITOP_IO_TRY(titop_lft_evaluator_new(a, &ev));
  TITOP_IO_TRY(titop__calloc((nx + ny) * (nx + nu), sizeof *mbuf, &mbuf));
  for (size_t s = 0; s < n; s++) {
    const size_t ldm = nx + ny ? nx + ny : 1, r0[4] = {0, 0, nx, nx}, c0[4] = {0, nx, 0, nx};
    TITOP_IO_TRY(titop_lft_sample(a, seed, (uint64_t)s, vals));
    titop_status es = titop_lft_evaluator_eval(ev, vals, mbuf, ldm);
    if (es < 0) {
      char msg[WARN_CAP];
      snprintf(msg, sizeof msg, "%s", titop_errmsg());
      TITOP_IO_GOTO(es, "sample %zu of seed %llu: %s", s, (unsigned long long)seed, msg);
    }
    if (es > 0) {
      snprintf(prefix, sizeof prefix, "sample %zu: ", s);
      keep_warning(es, warn, prefix);
      if (st == TITOP_OK) st = es;
    }
    for (int q = 0; q < 4; q++)
      for (size_t j = 0; j < cols[q]; j++)
        memcpy(pages[q] + s * rows[q] * cols[q] + j * rows[q], mbuf + r0[q] + (c0[q] + j) * ldm, rows[q] * sizeof(double));
    for (size_t b = 0; b < k; b++) {
      values[s + b * n] = vals[b];
      delta[s + b * n] = (vals[b] - ctr[b]) / hw[b];
    }
    if (progress) progress(s + 1, n, user);
  }

  TITOP_IO_TRY(titop__afile_open(fn, path, &af));
  TITOP_IO_TRY(titop__matw_open(fn, &w, af.tmp, path));
  for (int q = 0; q < 4; q++) {
    size_t dims[3] = {rows[q], cols[q], n};
    TITOP_IO_PUT(&w, titop__mv_double(fn, page_names[q], 3, dims, pages[q], &v_));
  }
  TITOP_IO_PUT(&w, titop__mv_matrix(fn, "values", n, k, values, n ? n : 1, &v_));
  TITOP_IO_PUT(&w, titop__mv_matrix(fn, "delta", n, k, delta, n ? n : 1, &v_));
  TITOP_IO_PUT(&w, titop__mv_cellstr(fn, "ParameterName", k, pnames, 1, "parameter", &v_));
  TITOP_IO_PUT(&w, titop__mv_uint64(fn, "seed", seed, &v_));
  TITOP_IO_PUT(&w, titop__mv_blk(fn, a, &v_));
  {
    static const char *const var[3] = {"InputName", "OutputName", "StateName"};
    static const char *const what[3] = {"input", "output", "state"};
    static const titop_chan kind[3] = {TITOP_CHAN_INPUT, TITOP_CHAN_OUTPUT, TITOP_CHAN_STATE};
    for (int q = 0; q < 3; q++) {
      TITOP_IO_TRY(titop__lft_names(fn, a, kind[q], &names, &nn));
      TITOP_IO_TRY(put_names(fn, &w, var[q], what[q], nn, names));
      free(names);
      names = NULL;
    }
  }
  TITOP_IO_PUT(&w, titop__mv_meta(fn, "samples", nx, nw, NULL, &v_));
  TITOP_IO_TRY(finish_file(fn, &w, &af, path));
done:
  if (w.mat) Mat_Close(w.mat);
  titop__afile_abort(&af);
  titop_lft_evaluator_free(ev);
  free(mbuf);
  for (int q = 0; q < 4; q++) free(pages[q]);
  free(values);
  free(delta);
  free(vals);
  free(ctr);
  free(hw);
  free(pnames);
  free(names);
  if (st > 0) titop__err_set(st, fn, "%s", warn);
  return st;
}
