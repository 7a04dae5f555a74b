/* cmd_fem.c -- `titop fem cb` (Craig-Bampton reduction of an FE model) and `titop fem titop`
 * (the cantilevered modal data of a flexible TITOP body, with a spec fragment that uses it).
 *
 * DOF lists (1-based): items separated by commas, each an index `i`, a range `i-j`, or a
 * NASTRAN grid and components `G:123456` (matrices with DOF labels, such as DMIG). A port is
 * one or more groups `DOFS@x,y,z` separated by ';': every DOF of a group belongs to a grid at
 * (x, y, z) and is tied rigidly to the port (RBE2, titop/fem_cb.h); the port point is the first
 * group's position. A DOF's component is its label's, or (i - 1) mod 6 + 1 for a matrix
 * without labels (six DOFs per grid, translations first).
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

enum { OPT_K = 1100, OPT_M, OPT_FORMAT, OPT_BOUNDARY, OPT_PORT, OPT_MODES, OPT_METHOD, OPT_PARENT, OPT_CHILD,
       OPT_KEEP, OPT_DAMPING, OPT_SPEC, OPT_NAME };

/* A port as parsed: its legs (DOF, component, grid position). */
typedef struct fem_port_arg {
  char *name;
  size_t n;
  size_t *dof;
  int *comp;
  double *pos;
} fem_port_arg;

/* Everything a `titop fem` run reads. */
typedef struct fem_args {
  const char *verb; /* "fem cb" or "fem titop" */
  const char *kpath, *mpath, *format, *out, *spec, *name;
  size_t nbdof;
  size_t *bdof;
  size_t nport; /* ports[0] is P for `fem titop` */
  fem_port_arg *ports;
  titop_cb_opts opts;
  size_t keep;
  double damping;
  titop_spmat *k, *m;
} fem_args;

static void args_free(fem_args *a) {
  for (size_t i = 0; i < a->nport; i++) {
    free(a->ports[i].name);
    free(a->ports[i].dof);
    free(a->ports[i].comp);
    free(a->ports[i].pos);
  }
  free(a->ports);
  free(a->bdof);
  titop_spmat_free(a->k);
  titop_spmat_free(a->m);
}

/* ---- parsing ------------------------------------------------------------------------ */

/* "FILE" or "FILE:NAME" (NAME: the matrix of an OUTPUT4 or punch file) read by titop_fem_read. */
static int read_matrix(const fem_args *a, const char *arg, const char *what, titop_spmat **out) {
  char *path = strdup(arg), *name = NULL;
  if (!path) return cli_fail(a->verb, TITOP_E_NOMEM);
  char *colon = strrchr(path, ':');
  if (colon && colon != path && !strchr(colon, '/')) {
    *colon = '\0';
    name = colon + 1;
  }
  titop_status st = titop_fem_read(path, a->format, name && name[0] ? name : NULL, out);
  int rc = CLI_OK;
  if (st < 0) {
    fprintf(stderr, "titop %s: %s: %s\n", a->verb, what, titop_errmsg());
    rc = CLI_BAD_INPUT;
  } else if (titop_spmat_is_complex(*out)) {
    fprintf(stderr, "titop %s: %s: %s is complex (real K and M expected)\n", a->verb, what, arg);
    rc = CLI_BAD_INPUT;
  }
  free(path);
  return rc;
}

/* Append DOF d (0-based) with component c (0..5, or -1: none) to the list. */
static int push_dof(size_t **dof, int **comp, size_t *n, size_t *cap, size_t d, int c) {
  if (*n == *cap) {
    size_t nc = *cap ? 2 * *cap : 16;
    size_t *nd = realloc(*dof, nc * sizeof *nd);
    if (!nd) return -1;
    *dof = nd;
    int *ncp = realloc(*comp, nc * sizeof *ncp);
    if (!ncp) return -1;
    *comp = ncp;
    *cap = nc;
  }
  (*dof)[*n] = d;
  (*comp)[(*n)++] = c;
  return 0;
}

/* One item of a DOF list: i, i-j or GRID:components, appended. CLI_OK, CLI_BAD_INPUT (message
 * printed) or -1 (not an item: the caller names it). */
static int parse_item(const fem_args *a, const char *opt, const char *it, size_t **dof, int **comp, size_t *count,
                      size_t *have) {
  size_t n = 0, nlab = 0;
  titop_spmat_dims(a->k, &n, NULL, NULL);
  const titop_fem_dof *lab = titop_spmat_row_dofs(a->k, &nlab);
  char *end;
  const char *colon = strchr(it, ':');
  errno = 0;
  if (colon) { /* grid:components */
    long g = strtol(it, &end, 10);
    if (end != colon || !colon[1] || errno) return -1;
    if (!lab) {
      fprintf(stderr, "titop %s: %s: '%s': GRID:components needs a matrix with DOF labels (DMIG); %s has none: "
                      "give 1-based indices\n", a->verb, opt, it, a->kpath);
      return CLI_BAD_INPUT;
    }
    for (const char *c = colon + 1; *c; c++) {
      if (*c < '1' || *c > '6') return -1;
      size_t k = 0;
      while (k < nlab && !(lab[k].grid == g && lab[k].comp == *c - '0')) k++;
      if (k == nlab) {
        fprintf(stderr, "titop %s: %s: grid %ld component %c is not a DOF of %s\n", a->verb, opt, g, *c, a->kpath);
        return CLI_BAD_INPUT;
      }
      if (push_dof(dof, comp, count, have, k, *c - '1') < 0) return cli_fail(a->verb, TITOP_E_NOMEM);
    }
    return CLI_OK;
  }
  long i = strtol(it, &end, 10), j = i;
  if (end == it || errno) return -1;
  if (*end == '-') {
    const char *e1 = end + 1;
    j = strtol(e1, &end, 10);
    if (end == e1 || *end || errno) return -1;
  } else if (*end)
    return -1;
  if (i < 1 || j < i || (size_t)j > n) {
    fprintf(stderr, "titop %s: %s: '%s': DOFs are 1-based, ascending within a range, up to %zu (the size of K)\n",
            a->verb, opt, it, n);
    return CLI_BAD_INPUT;
  }
  for (long d = i; d <= j; d++) {
    int c = lab ? lab[d - 1].comp - 1 : (int)((d - 1) % 6);
    if (push_dof(dof, comp, count, have, (size_t)(d - 1), c) < 0) return cli_fail(a->verb, TITOP_E_NOMEM);
  }
  return CLI_OK;
}

/* Parse a DOF list against K (its size, its labels if any); the components of the DOFs in
 * comp (0..5, -1 for a scalar point). Returns CLI_OK or CLI_BAD_INPUT, naming the item. */
static int parse_dofs(const fem_args *a, const char *opt, const char *text, size_t **dof, int **comp, size_t *nd) {
  size_t count = 0, have = 0;
  char *buf = strdup(text), *save = NULL;
  if (!buf) return cli_fail(a->verb, TITOP_E_NOMEM);
  int rc = CLI_OK;
  for (char *it = strtok_r(buf, ",", &save); it && rc == CLI_OK; it = strtok_r(NULL, ",", &save)) {
    rc = parse_item(a, opt, it, dof, comp, &count, &have);
    if (rc < 0) {
      fprintf(stderr, "titop %s: %s: '%s' is not a DOF item (i, i-j or GRID:123456)\n", a->verb, opt, it);
      rc = CLI_BAD_INPUT;
    }
  }
  free(buf);
  *nd = count;
  if (rc == CLI_OK && count == 0) {
    fprintf(stderr, "titop %s: %s: no DOF given\n", a->verb, opt);
    rc = CLI_BAD_INPUT;
  }
  return rc;
}

/* Parse "[NAME=]DOFS@x,y,z[;DOFS@x,y,z...]" into a port (named `name` when the text has none). */
static int parse_port(const fem_args *a, const char *opt, const char *text, const char *name, fem_port_arg *p) {
  memset(p, 0, sizeof *p);
  const char *eq = strchr(text, '=');
  if (eq && (!strchr(text, '@') || eq < strchr(text, '@'))) {
    p->name = strndup(text, (size_t)(eq - text));
    text = eq + 1;
  } else
    p->name = name ? strdup(name) : NULL;
  if (!p->name || !p->name[0]) {
    fprintf(stderr, "titop %s: %s: '%s': give the port as NAME=DOFS@x,y,z\n", a->verb, opt, text);
    return CLI_BAD_INPUT;
  }
  char *buf = strdup(text), *save = NULL;
  if (!buf) return cli_fail(a->verb, TITOP_E_NOMEM);
  int rc = CLI_OK;
  for (char *grp = strtok_r(buf, ";", &save); grp && rc == CLI_OK; grp = strtok_r(NULL, ";", &save)) {
    char *at = strchr(grp, '@');
    double x[3];
    int used = 0;
    if (!at || sscanf(at + 1, "%lf,%lf,%lf%n", &x[0], &x[1], &x[2], &used) != 3 || at[1 + used] ||
        !isfinite(x[0] + x[1] + x[2])) {
      fprintf(stderr, "titop %s: %s: '%s': a group is DOFS@x,y,z (the grid's position, m)\n", a->verb, opt, grp);
      rc = CLI_BAD_INPUT;
      break;
    }
    *at = '\0';
    size_t *d = NULL, nd = 0;
    int *c = NULL;
    rc = parse_dofs(a, opt, grp, &d, &c, &nd);
    size_t n0 = p->n;
    size_t *nd2 = rc == CLI_OK ? realloc(p->dof, (n0 + nd) * sizeof *nd2) : NULL;
    if (nd2) p->dof = nd2;
    int *nc2 = nd2 ? realloc(p->comp, (n0 + nd) * sizeof *nc2) : NULL;
    if (nc2) p->comp = nc2;
    double *np2 = nc2 ? realloc(p->pos, 3 * (n0 + nd) * sizeof *np2) : NULL;
    if (np2) p->pos = np2;
    if (rc == CLI_OK && !np2) rc = cli_fail(a->verb, TITOP_E_NOMEM);
    for (size_t k = 0; rc == CLI_OK && k < nd; k++) {
      if (c[k] < 0 || c[k] > 5) {
        fprintf(stderr, "titop %s: %s: DOF %zu is a scalar point (component 0): only grid DOFs can be tied\n", a->verb,
                opt, d[k] + 1);
        rc = CLI_BAD_INPUT;
        break;
      }
      p->dof[n0 + k] = d[k];
      p->comp[n0 + k] = c[k];
      memcpy(p->pos + 3 * (n0 + k), x, sizeof x);
    }
    if (rc == CLI_OK) p->n = n0 + nd;
    free(d);
    free(c);
  }
  free(buf);
  return rc;
}

static int parse_size(const fem_args *a, const char *opt, const char *arg, size_t min, size_t *out) {
  char *end;
  errno = 0;
  long v = strtol(arg, &end, 10);
  if (end == arg || *end || errno || v < (long)min) {
    fprintf(stderr, "titop %s: %s %s: an integer >= %zu\n", a->verb, opt, arg, min);
    return CLI_USAGE;
  }
  *out = (size_t)v;
  return CLI_OK;
}

/* ---- output ------------------------------------------------------------------------- */

/* The titop_fem_port view of a parsed port (legs only). */
static titop_fem_port port_view(const fem_port_arg *p) {
  titop_fem_port fp;
  memset(&fp, 0, sizeof fp);
  fp.name = p->name;
  memcpy(fp.point, p->pos, sizeof fp.point);
  fp.nleg = p->n;
  fp.leg_dof = p->dof;
  fp.leg_comp = p->comp;
  fp.leg_pos = p->pos;
  return fp;
}

static void print_cb_info(const titop_cb *cb) {
  titop_cb_info in;
  titop_cb_get_info(cb, &in);
  printf("Craig-Bampton: %zu DOFs -> %zu boundary coordinates + %zu fixed-interface modes (%s%s)\n", in.n, in.nb, in.nq,
         in.method == TITOP_CB_SPARSE ? "CHOLMOD + ARPACK" : "dense LAPACK",
         in.projected ? ", exact projection" : "");
  if (in.nmassless) printf("  %zu massless interior DOFs condensed statically\n", in.nmassless);
  printf("  eigen residual %.1e, M-orthogonality %.1e, |K_bq|/|K_bb| %.1e\n", in.eig_resid, in.orth_resid, in.kbq_resid);
}

/* Print frequencies (rad/s) as Hz, at most 12. */
static void print_freqs(const char *what, size_t n, const double *w) {
  printf("  %s (Hz):", what);
  for (size_t k = 0; k < n && k < 12; k++) printf(" %.6g", w[k] / (2.0 * 3.14159265358979323846));
  printf(n > 12 ? " ... (%zu)\n" : "\n", n);
}

static int run_cb(fem_args *a) {
  titop_fem_port *fp = calloc(a->nport + 1, sizeof *fp);
  if (!fp) return cli_fail(a->verb, TITOP_E_NOMEM);
  for (size_t i = 0; i < a->nport; i++) fp[i] = port_view(&a->ports[i]);
  titop_cb *cb = NULL;
  titop_status st = titop_cb_new(a->k, a->m, NULL, a->nbdof, a->bdof, a->nport, fp, &a->opts, &cb);
  free(fp);
  if (st < 0) return cli_fail(a->verb, st);
  print_cb_info(cb);
  size_t nb, nq, nmap;
  titop_cb_dims(cb, &nb, &nq);
  const titop_mat *kc, *mc;
  titop_cb_get_matrices(cb, &kc, &mc, NULL);
  const double *w = titop_cb_get_omega(cb);
  print_freqs("fixed-interface frequencies", nq, w);
  const titop_cb_coord *map = titop_cb_get_dofmap(cb, &nmap);
  /* the DOF map: kind (0 physical DOF, 1 port motion, 2 mode), 1-based index, 1-based component */
  double *dm = calloc(3 * nmap + 1, sizeof *dm), *kd = calloc(nmap * nmap + 1, sizeof *kd),
         *md = calloc(nmap * nmap + 1, sizeof *md);
  char *pnames = calloc(a->nport * 64 + 1, 1);
  int rc = CLI_OK;
  if (!dm || !kd || !md || !pnames) rc = cli_fail(a->verb, TITOP_E_NOMEM);
  for (size_t r = 0; rc == CLI_OK && r < nmap; r++) {
    dm[r] = map[r].kind;
    dm[r + nmap] = (double)map[r].index + 1.0;
    dm[r + 2 * nmap] = map[r].kind == TITOP_CB_COORD_MODE ? 0.0 : map[r].comp + 1.0;
    for (size_t c = 0; c < nmap; c++) {
      kd[r + nmap * c] = TITOP_MAT(kc, r, c);
      md[r + nmap * c] = TITOP_MAT(mc, r, c);
    }
  }
  for (size_t i = 0; rc == CLI_OK && i < a->nport; i++)
    snprintf(pnames + strlen(pnames), 64, "%s%.60s", i ? "," : "", a->ports[i].name);
  if (rc == CLI_OK) {
    titop_io_array v[] = {{"K_cb", nmap, nmap, kd, NULL},
                          {"M_cb", nmap, nmap, md, NULL},
                          {"omega", nq, 1, w, NULL},
                          {"dofmap", nmap, 3, dm, NULL},
                          {"ports", 0, 0, NULL, pnames}};
    st = titop_io_write_mat_arrays(a->out, sizeof v / sizeof v[0], v, "fem_cb");
    if (st < 0) rc = cli_fail(a->verb, st);
    else printf("wrote %s: K_cb, M_cb (%zu x %zu), omega (%zu), dofmap, ports\n", a->out, nmap, nmap, nq);
  }
  free(dm);
  free(kd);
  free(md);
  free(pnames);
  titop_cb_free(cb);
  return rc;
}

/* A rows x cols column-major matrix as JSON rows. */
static void json_rows(FILE *f, size_t rows, size_t cols, const double *x, size_t ld, const char *indent) {
  fputc('[', f);
  for (size_t r = 0; r < rows; r++) {
    fprintf(f, "%s%s[", r ? ",\n" : "\n", indent);
    for (size_t c = 0; c < cols; c++) fprintf(f, "%s%.17g", c ? ", " : "", x[r + ld * c]);
    fputc(']', f);
  }
  fputc(']', f);
}

/* The spec fragment: a "flexible" body holding the modal data inline (docs/spec.md section 4). */
static int write_fragment(const fem_args *a, size_t nm, const double *dp, const double *lp, const double *phi,
                          const double *w) {
  cli_afile af;
  if (cli_afile_open(a->verb, a->spec, 1, &af) != CLI_OK) return CLI_BAD_INPUT;
  FILE *f = af.fp;
  const double *pp = a->ports[0].pos;
  size_t nc = a->nport - 1;
  fprintf(f, "{\"name\": \"%s\", \"type\": \"flexible\",\n \"description\": \"Craig-Bampton reduction of %s, %s by "
             "titop fem titop: %zu fixed-interface modes, clamped at P\",\n",
          a->name, a->kpath, a->mpath, a->opts.nmodes);
  fprintf(f, " \"parent_point\": [%.17g, %.17g, %.17g],\n \"ports\": {", pp[0], pp[1], pp[2]);
  for (size_t c = 0; c < nc; c++) {
    const double *x = a->ports[c + 1].pos;
    fprintf(f, "%s\"%s\": [%.17g, %.17g, %.17g]", c ? ", " : "", a->ports[c + 1].name, x[0], x[1], x[2]);
  }
  fprintf(f, "},\n \"mass_matrix\": ");
  json_rows(f, 6, 6, dp, 6, "   ");
  fprintf(f, ",\n \"modes\": {\"damping\": %.17g,\n  \"omega\": [", a->damping);
  for (size_t k = 0; k < nm; k++) fprintf(f, "%s%.17g", k ? ", " : "", w[k]);
  fprintf(f, "],\n  \"participation\": ");
  json_rows(f, nm, 6, lp, nm, "   ");
  fprintf(f, ",\n  \"shapes\": {");
  for (size_t c = 0; c < nc; c++) {
    /* Phi_C is 6 nchild x nm: rows 6c..6c+5 are port c; the spec wants nm x 6 (row k = mode k) */
    fprintf(f, "%s\"%s\": [", c ? ",\n   " : "", a->ports[c + 1].name);
    for (size_t k = 0; k < nm; k++) {
      fprintf(f, "%s[", k ? ",\n    " : "\n    ");
      for (size_t j = 0; j < 6; j++) fprintf(f, "%s%.17g", j ? ", " : "", phi[6 * c + j + 6 * nc * k]);
      fputc(']', f);
    }
    fputc(']', f);
  }
  fprintf(f, "}}}\n");
  return cli_afile_commit(a->verb, &af);
}

static int run_titop(fem_args *a) {
  titop_fem_port *fp = calloc(a->nport, sizeof *fp);
  const char **children = calloc(a->nport, sizeof *children);
  if (!fp || !children) {
    free(fp);
    free(children);
    return cli_fail(a->verb, TITOP_E_NOMEM);
  }
  for (size_t i = 0; i < a->nport; i++) fp[i] = port_view(&a->ports[i]);
  for (size_t i = 1; i < a->nport; i++) children[i - 1] = a->ports[i].name;
  titop_cb *cb = NULL;
  titop_cb_flex *fl = NULL;
  titop_status st = titop_cb_new(a->k, a->m, NULL, 0, NULL, a->nport, fp, &a->opts, &cb);
  if (st >= 0) st = titop_cb_flex_new(cb, "P", a->nport - 1, children, &fl);
  free(fp);
  free(children);
  if (st < 0) {
    titop_cb_free(cb);
    return cli_fail(a->verb, st);
  }
  print_cb_info(cb);
  titop_cb_free(cb);
  size_t nm, nc = a->nport - 1;
  const double *dp, *lp, *phi, *w;
  titop_cb_flex_get(fl, &nm, &dp, &lp, &phi, &w);
  int rc = CLI_OK;
  if (a->keep > nm) {
    fprintf(stderr, "titop %s: --keep %zu: the reduced model has %zu cantilever modes\n", a->verb, a->keep, nm);
    titop_cb_flex_free(fl);
    return CLI_BAD_INPUT;
  }
  size_t nk = a->keep ? a->keep : nm;
  /* effective masses (titop.md 3.2): the translational ones of the kept modes against the mass */
  double eff[6] = {0};
  for (size_t k = 0; k < nk; k++)
    for (size_t c = 0; c < 6; c++) eff[c] += lp[k + nm * c] * lp[k + nm * c];
  print_freqs("cantilever frequencies", nk, w);
  printf("  mass %.6g kg; kept modes carry %.2f %% (x), %.2f %% (y), %.2f %% (z) of it as effective mass\n", dp[0],
         100 * eff[0] / dp[0], 100 * eff[1] / dp[7], 100 * eff[2] / dp[14]);
  /* the kept modes: L_P nk x 6, Phi per child nk x 6 (row k = mode k at the port) */
  double *lk = calloc(6 * nk + 1, sizeof *lk), *sh = calloc(6 * nk * (nc ? nc : 1) + 1, sizeof *sh);
  double *pts = calloc(3 * a->nport, sizeof *pts);
  titop_io_array *v = calloc(5 + nc, sizeof *v);
  char (*vn)[72] = calloc(nc + 1, sizeof *vn);
  if (rc == CLI_OK && (!lk || !sh || !pts || !v || !vn)) rc = cli_fail(a->verb, TITOP_E_NOMEM);
  if (rc == CLI_OK) {
    for (size_t k = 0; k < nk; k++)
      for (size_t c = 0; c < 6; c++) lk[k + nk * c] = lp[k + nm * c];
    for (size_t i = 0; i < a->nport; i++)
      for (size_t c = 0; c < 3; c++) pts[i + a->nport * c] = a->ports[i].pos[c];
    size_t nv = 0;
    v[nv++] = (titop_io_array){"D_P", 6, 6, dp, NULL};
    v[nv++] = (titop_io_array){"L_P", nk, 6, lk, NULL};
    v[nv++] = (titop_io_array){"omega", nk, 1, w, NULL};
    v[nv++] = (titop_io_array){"points", a->nport, 3, pts, NULL};
    for (size_t c = 0; c < nc; c++) {
      double *s = sh + 6 * nk * c;
      for (size_t k = 0; k < nk; k++)
        for (size_t j = 0; j < 6; j++) s[k + nk * j] = phi[6 * c + j + 6 * nc * k];
      snprintf(vn[c], sizeof vn[c], "Phi_%.60s", a->ports[c + 1].name);
      v[nv++] = (titop_io_array){vn[c], nk, 6, s, NULL};
    }
    st = titop_io_write_mat_arrays(a->out, nv, v, "fem_titop");
    if (st < 0) rc = cli_fail(a->verb, st);
    else {
      printf("wrote %s: D_P, L_P, omega (%zu modes), points", a->out, nk);
      for (size_t c = 0; c < nc; c++) printf(", %s", vn[c]);
      printf("\n");
    }
  }
  if (rc == CLI_OK && a->spec) {
    rc = write_fragment(a, nk, dp, lk, phi, w);
    if (rc == CLI_OK) printf("wrote %s: a \"flexible\" body '%s' for a spec (docs/spec.md section 4)\n", a->spec, a->name);
  }
  free(lk);
  free(sh);
  free(pts);
  free(v);
  free(vn);
  titop_cb_flex_free(fl);
  return rc;
}

/* ---- the verb ----------------------------------------------------------------------- */

int cmd_fem(int argc, char **argv) {
  const cli_verb *v = cli_find_verb("fem");
  if (argc < 2 || (strcmp(argv[1], "cb") != 0 && strcmp(argv[1], "titop") != 0))
    return cli_usage(v, "expected `fem cb` or `fem titop`");
  int is_cb = strcmp(argv[1], "cb") == 0;
  static const struct option opts[] = {{"K", required_argument, NULL, OPT_K},
                                       {"M", required_argument, NULL, OPT_M},
                                       {"format", required_argument, NULL, OPT_FORMAT},
                                       {"boundary", required_argument, NULL, OPT_BOUNDARY},
                                       {"port", required_argument, NULL, OPT_PORT},
                                       {"parent", required_argument, NULL, OPT_PARENT},
                                       {"child", required_argument, NULL, OPT_CHILD},
                                       {"modes", required_argument, NULL, OPT_MODES},
                                       {"method", required_argument, NULL, OPT_METHOD},
                                       {"keep", required_argument, NULL, OPT_KEEP},
                                       {"damping", required_argument, NULL, OPT_DAMPING},
                                       {"spec", required_argument, NULL, OPT_SPEC},
                                       {"name", required_argument, NULL, OPT_NAME},
                                       {"output", required_argument, NULL, 'o'},
                                       {NULL, 0, NULL, 0}};
  fem_args a;
  memset(&a, 0, sizeof a);
  a.verb = is_cb ? "fem cb" : "fem titop";
  a.name = "fem";
  titop_cb_defaults(&a.opts);
  const char *boundary = NULL, *parent = NULL;
  size_t nports_arg = 0;
  const char **port_args = calloc((size_t)argc, sizeof *port_args);
  if (!port_args) return cli_fail(a.verb, TITOP_E_NOMEM);
  int rc = CLI_OK, c;
  optind = 2;
  opterr = 0;
  while (rc == CLI_OK && (c = getopt_long(argc, argv, ":o:", opts, NULL)) != -1) {
    switch (c) {
      case OPT_K: a.kpath = optarg; break;
      case OPT_M: a.mpath = optarg; break;
      case OPT_FORMAT: a.format = optarg; break;
      case OPT_BOUNDARY: boundary = optarg; break;
      case OPT_PARENT: parent = optarg; break;
      case OPT_PORT:
      case OPT_CHILD:
        if ((c == OPT_PORT) != is_cb) rc = cli_usage(v, "--%s belongs to `fem %s`", c == OPT_PORT ? "port" : "child",
                                                      is_cb ? "titop" : "cb");
        port_args[nports_arg++] = optarg;
        break;
      case OPT_MODES: rc = parse_size(&a, "--modes", optarg, 1, &a.opts.nmodes); break;
      case OPT_KEEP: rc = parse_size(&a, "--keep", optarg, 1, &a.keep); break;
      case OPT_METHOD:
        if (strcmp(optarg, "auto") == 0) a.opts.method = TITOP_CB_AUTO;
        else if (strcmp(optarg, "dense") == 0) a.opts.method = TITOP_CB_DENSE;
        else if (strcmp(optarg, "sparse") == 0) a.opts.method = TITOP_CB_SPARSE;
        else rc = cli_usage(v, "--method %s: auto, dense or sparse", optarg);
        break;
      case OPT_DAMPING: {
        char *end;
        a.damping = strtod(optarg, &end);
        if (end == optarg || *end || !(a.damping >= 0.0) || !isfinite(a.damping))
          rc = cli_usage(v, "--damping %s: a damping ratio >= 0", optarg);
        break;
      }
      case OPT_SPEC: a.spec = optarg; break;
      case OPT_NAME: a.name = optarg; break;
      case 'o': a.out = optarg; break;
      case ':': rc = cli_usage(v, "%s needs a value", argv[optind - 1]); break;
      default: rc = cli_usage(v, "unknown option %s", argv[optind - 1]); break;
    }
  }
  if (rc == CLI_OK && optind < argc) rc = cli_usage(v, "unexpected argument %s", argv[optind]);
  if (rc == CLI_OK && (!a.kpath || !a.mpath)) rc = cli_usage(v, "--K and --M are required");
  if (rc == CLI_OK && !a.out) rc = cli_usage(v, "-o FILE.mat is required");
  if (rc == CLI_OK && is_cb && !boundary && nports_arg == 0) rc = cli_usage(v, "give --boundary DOFS and/or --port");
  if (rc == CLI_OK && !is_cb && !parent) rc = cli_usage(v, "--parent DOFS@x,y,z is required");
  if (rc == CLI_OK && is_cb && (parent || a.spec || a.keep)) rc = cli_usage(v, "--parent, --spec, --keep belong to `fem titop`");
  if (rc == CLI_OK && !is_cb && boundary) rc = cli_usage(v, "--boundary belongs to `fem cb`");
  if (rc == CLI_OK) rc = read_matrix(&a, a.kpath, "--K", &a.k);
  if (rc == CLI_OK) rc = read_matrix(&a, a.mpath, "--M", &a.m);
  if (rc == CLI_OK && boundary) {
    int *comp = NULL;
    rc = parse_dofs(&a, "--boundary", boundary, &a.bdof, &comp, &a.nbdof);
    free(comp);
  }
  size_t np = nports_arg + (parent ? 1 : 0);
  if (rc == CLI_OK && np && !(a.ports = calloc(np, sizeof *a.ports))) rc = cli_fail(a.verb, TITOP_E_NOMEM);
  if (rc == CLI_OK && parent) {
    rc = parse_port(&a, "--parent", parent, "P", &a.ports[0]);
    a.nport = 1;
    if (rc == CLI_OK && strcmp(a.ports[0].name, "P") != 0) {
      fprintf(stderr, "titop %s: --parent: the parent port is P (drop '%s=')\n", a.verb, a.ports[0].name);
      rc = CLI_BAD_INPUT;
    }
  }
  for (size_t i = 0; rc == CLI_OK && i < nports_arg; i++) {
    rc = parse_port(&a, is_cb ? "--port" : "--child", port_args[i], NULL, &a.ports[a.nport]);
    a.nport++;
  }
  free(port_args);
  if (rc == CLI_OK) rc = is_cb ? run_cb(&a) : run_titop(&a);
  args_free(&a);
  return rc;
}
