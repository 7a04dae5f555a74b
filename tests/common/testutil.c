/* testutil.c -- see testutil.h. */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#ifndef TITOP_SHARED_DATA_DIR
#define TITOP_SHARED_DATA_DIR "../shared/data"
#endif

const char *tu_data_path(const char *rel) {
  static char buf[4096];
  const char *root = getenv("TITOP_SHARED_DATA");
  snprintf(buf, sizeof buf, "%s/%s", root && root[0] ? root : TITOP_SHARED_DATA_DIR, rel);
  return buf;
}

double *tu_rand(uint64_t seed, uint64_t stream, size_t m, size_t n) {
  titop_rng r;
  double *x = malloc((m * n + 1) * sizeof *x);
  titop_rng_init(&r, seed, stream, 0);
  for (size_t i = 0; i < m * n; i++) x[i] = 2.0 * titop_rng_uniform(&r) - 1.0;
  return x;
}

int tu_freqresp(const titop_ss *g, double w, double complex *out) {
  titop_mat a, b, c, d;
  size_t nx, nu, ny;
  titop_ss_dims(g, &nx, &nu, &ny);
  titop_ss_get_abcd(g, &a, &b, &c, &d);
  double complex *h = malloc((nx * nx + 1) * sizeof *h), *x = malloc((nx * nu + 1) * sizeof *x);
  lapack_int *ipiv = malloc((nx + 1) * sizeof *ipiv);
  for (size_t j = 0; j < nx; j++)
    for (size_t i = 0; i < nx; i++) h[i + j * nx] = (i == j ? I * w : 0.0) - TITOP_MAT(&a, i, j);
  for (size_t j = 0; j < nu; j++)
    for (size_t i = 0; i < nx; i++) x[i + j * nx] = TITOP_MAT(&b, i, j);
  int info = 0;
  if (nx && nu)
    info = LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)nx, (lapack_int)nu, (lapack_complex_double *)h,
                         (lapack_int)nx, ipiv, (lapack_complex_double *)x, (lapack_int)nx);
  for (size_t j = 0; j < nu; j++)
    for (size_t i = 0; i < ny; i++) {
      double complex s = TITOP_MAT(&d, i, j);
      for (size_t k = 0; k < nx; k++) s += TITOP_MAT(&c, i, k) * x[k + j * nx];
      out[i + j * ny] = s;
    }
  free(h);
  free(x);
  free(ipiv);
  return info;
}

double tu_freq_relerr(const titop_ss *g1, const titop_ss *g2, size_t nw, const double *w, double floor) {
  size_t nu, ny, nu2, ny2;
  titop_ss_dims(g1, NULL, &nu, &ny);
  titop_ss_dims(g2, NULL, &nu2, &ny2);
  if (nu != nu2 || ny != ny2) return INFINITY;
  double complex *a = malloc((nu * ny + 1) * sizeof *a), *b = malloc((nu * ny + 1) * sizeof *b);
  double worst = 0.0;
  for (size_t k = 0; k < nw; k++) {
    if (tu_freqresp(g1, w[k], a) || tu_freqresp(g2, w[k], b)) {
      worst = INFINITY;
      break;
    }
    double num = 0.0, den = 0.0;
    for (size_t i = 0; i < nu * ny; i++) {
      num += creal((a[i] - b[i]) * conj(a[i] - b[i]));
      den += creal(a[i] * conj(a[i]));
    }
    double e = sqrt(num) / fmax(sqrt(den), floor);
    if (!(e <= worst)) worst = e; /* NaN propagates */
  }
  free(a);
  free(b);
  return worst;
}

const double *tu_static_gain(const titop_ss *g, size_t *ld) {
  titop_mat d;
  titop_ss_get_abcd(g, NULL, NULL, NULL, &d);
  *ld = d.ld;
  return d.data;
}

double tu_rel(double a, double b, double floor) { return fabs(a - b) / fmax(fabs(b), floor); }

size_t tu_slicot_tokens(const char *path, char ***tokens) {
  static char *tok[4096];
  static char text[65536];
  FILE *f = fopen(path, "r");
  size_t n = 0;
  if (!f) return 0;
  size_t len = fread(text, 1, sizeof text - 1, f);
  fclose(f);
  text[len] = '\0';
  char *p = strchr(text, '\n'); /* line 1 is a title */
  if (!p) return 0;
  for (char *t = strtok(p + 1, " \t\r\n"); t && n < 4096; t = strtok(NULL, " \t\r\n")) tok[n++] = t;
  *tokens = tok;
  return n;
}

int tu_slicot_res_matrix(const char *path, const char *heading, size_t rows, size_t cols, double *out) {
  FILE *f = fopen(path, "r");
  char line[1024];
  int found = 0;
  if (!f) return -1;
  while (fgets(line, sizeof line, f))
    if (strstr(line, heading)) {
      found = 1;
      break;
    }
  for (size_t i = 0; found && i < rows; i++)
    for (size_t j = 0; j < cols; j++)
      if (fscanf(f, "%lf", &out[i + j * rows]) != 1) found = 0;
  fclose(f);
  return found ? 0 : -1;
}

void tu_tokens_matrix(char **tok, size_t *pos, size_t rows, size_t cols, int rowwise, double *out) {
  for (size_t a = 0; a < (rowwise ? rows : cols); a++)
    for (size_t b = 0; b < (rowwise ? cols : rows); b++) {
      size_t i = rowwise ? a : b, j = rowwise ? b : a;
      out[i + j * rows] = strtod(tok[(*pos)++], NULL);
    }
}

/* ---- uncertain models ---------------------------------------------------- */

titop_param tu_param(const char *name, size_t i) {
  titop_param p;
  titop_param_init_range(&p, name, 0.5, -1.0 - 0.1 * (double)i, 2.0 + 0.1 * (double)i);
  return p;
}

titop_lft *tu_rand_lft(uint64_t seed, size_t nx, size_t nu, size_t ny, size_t nblk, const char *const *names,
                       const size_t *reps) {
  size_t nw = 0;
  titop_param par[16];
  for (size_t b = 0; b < nblk; b++) {
    nw += reps[b];
    par[b] = tu_param(names[b], b);
  }
  size_t rows = nx + nw + ny, cols = nx + nw + nu;
  double *m = tu_rand(seed, 0, rows ? rows : 1, cols ? cols : 1);
  /* A: shift to the left half-plane so that frequency responses are tame */
  for (size_t i = 0; i < nx; i++) m[i + i * rows] -= 2.0;
  /* Dzw small: well posed for every Delta in the box */
  double scale = 0.3 / ((double)(nw ? nw : 1) * 1.0);
  for (size_t j = nx; j < nx + nw; j++)
    for (size_t i = nx; i < nx + nw; i++) m[i + j * rows] *= scale;
  titop_lft *a = NULL;
  titop_lft_new(nx, nu, ny, nblk, par, reps, m, rows ? rows : 1, &a);
  free(m);
  return a;
}

int tu_lft_freq(const titop_lft *a, const double *values, double w, double complex *out) {
  titop_ss *g = NULL;
  titop_status st = values ? titop_lft_eval_values(a, values, &g) : titop_lft_nominal(a, &g);
  if (st < 0) return -1;
  int r = tu_freqresp(g, w, out);
  titop_ss_free(g);
  return r;
}

void tu_zmul(size_t m, size_t k, size_t n, const double complex *a, const double complex *b, double complex *c) {
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < m; i++) {
      double complex s = 0;
      for (size_t l = 0; l < k; l++) s += a[i + l * m] * b[l + j * k];
      c[i + j * m] = s;
    }
}

int tu_zinv(size_t n, double complex *a) {
  double complex *x = calloc(n * n + 1, sizeof *x);
  lapack_int *ipiv = malloc((n + 1) * sizeof *ipiv);
  for (size_t i = 0; i < n; i++) x[i + i * n] = 1.0;
  int info = LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, (lapack_complex_double *)a,
                           (lapack_int)n, ipiv, (lapack_complex_double *)x, (lapack_int)n);
  memcpy(a, x, n * n * sizeof *a);
  free(x);
  free(ipiv);
  return info;
}

double tu_zrelerr(size_t n, const double complex *a, const double complex *b, double floor) {
  double num = 0.0, den = 0.0;
  for (size_t i = 0; i < n; i++) {
    num += creal((a[i] - b[i]) * conj(a[i] - b[i]));
    den += creal(b[i] * conj(b[i]));
  }
  return sqrt(num) / fmax(sqrt(den), floor);
}

titop_lft *tu_lft_param(const char *name, double nom, double lo, double hi) {
  titop_param p;
  titop_lft *l = NULL;
  if (titop_param_init_range(&p, name, nom, lo, hi) != TITOP_OK) return NULL;
  titop_lft_new_param(&p, &l);
  return l;
}

int tu_chain_mul(titop_lft **acc, titop_lft *f) {
  titop_lft *t = NULL;
  if (!*acc) {
    *acc = f;
    return 0;
  }
  titop_status st = titop_lft_mul(*acc, f, &t);
  titop_lft_free(*acc);
  titop_lft_free(f);
  *acc = t;
  return st == TITOP_OK ? 0 : -1;
}

/* ---- TITOP checks --------------------------------------------------------- */

int tu_dc_gain(const titop_ss *g, double *out) {
  titop_mat a, b, c, d;
  size_t nx, nu, ny;
  titop_ss_dims(g, &nx, &nu, &ny);
  titop_ss_get_abcd(g, &a, &b, &c, &d);
  titop_mat *x = NULL;
  titop_mat_copy(&b, &x);
  if (nx && titop_la_solve(&a, x, NULL) < 0) {
    titop_mat_free(x);
    return -1;
  }
  for (size_t j = 0; j < nu; j++)
    for (size_t i = 0; i < ny; i++) {
      double s = TITOP_MAT(&d, i, j);
      for (size_t k = 0; k < nx; k++) s -= TITOP_MAT(&c, i, k) * TITOP_MAT(x, k, j);
      out[i + j * ny] = s;
    }
  titop_mat_free(x);
  return 0;
}

void tu_parallel_axis(double m, const double c[3], const double j[9], const double p[3], double d[36]) {
  /* r = P - c;  D = [m I, m [r]x; m [r]x^T, J + m (|r|^2 I - r r^T)] */
  double r[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]}, rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  double s[9] = {0, r[2], -r[1], -r[2], 0, r[0], r[1], -r[0], 0}; /* [r]x column-major */
  memset(d, 0, 36 * sizeof *d);
  for (int a = 0; a < 3; a++) {
    d[a + 6 * a] = m;
    for (int b = 0; b < 3; b++) {
      d[a + 6 * (3 + b)] = m * s[a + 3 * b];
      d[3 + b + 6 * a] = m * s[a + 3 * b];
      d[3 + a + 6 * (3 + b)] = j[a + 3 * b] + m * ((a == b) * rr - r[a] * r[b]);
    }
  }
}

size_t tu_chan(const titop_lft *a, titop_chan kind, const char *name) {
  size_t nu, ny;
  titop_lft_dims(a, NULL, NULL, &nu, &ny);
  size_t n = kind == TITOP_CHAN_INPUT ? nu : ny;
  for (size_t i = 0; i < n; i++)
    if (strcmp(titop_lft_get_name(a, kind, i), name) == 0) return i;
  fprintf(stderr, "tu_chan: no %s channel named '%s'\n", kind == TITOP_CHAN_INPUT ? "input" : "output", name);
  abort();
}

titop_ss *tu_ss_rotated(size_t n, size_t m, size_t p, const double *q, const double *a, const double *b,
                        const double *c, const double *d) {
  double *a2 = calloc(n * n + 1, sizeof *a2), *b2 = calloc(n * m + 1, sizeof *b2), *c2 = calloc(p * n + 1, sizeof *c2);
  titop_ss *g = NULL;
  if (a2 && b2 && c2) {
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < n; i++) {
        double s = 0.0;
        for (size_t k = 0; k < n; k++)
          for (size_t l = 0; l < n; l++) s += q[k + i * n] * a[k + l * n] * q[l + j * n];
        a2[i + j * n] = s;
      }
    for (size_t j = 0; j < m; j++)
      for (size_t i = 0; i < n; i++) {
        double s = 0.0;
        for (size_t k = 0; k < n; k++) s += q[k + i * n] * b[k + j * n];
        b2[i + j * n] = s;
      }
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < p; i++) {
        double s = 0.0;
        for (size_t k = 0; k < n; k++) s += c[i + k * p] * q[k + j * n];
        c2[i + j * p] = s;
      }
    if (titop_ss_new(n, m, p, a2, b2, c2, d, &g) < 0) g = NULL;
  }
  free(a2);
  free(b2);
  free(c2);
  return g;
}
