/* text.c -- whole-file loading, a line cursor and Fortran-style number fields for the fem
 * readers. Numbers: C strtod after mapping the Fortran exponent letter D to E; NASTRAN's short
 * exponent form ("1.5-3" = 1.5E-3, "2.+4") where the caller allows it (bulk data fields).
 * Every parser takes an explicit length: buffers are not assumed NUL-terminated (the fuzz
 * targets hand over raw bytes). */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fem_internal.h"

/* Algorithmic constants */
#define NUM_MAX 64 /* longest number field accepted (characters, blanks trimmed) */

titop_status titop__fem_slurp(const char *func, const char *path, char **buf, size_t *size) {
  *buf = NULL;
  *size = 0;
  FILE *f = fopen(path, "rb");
  if (!f) return titop__err_set(TITOP_E_IO, func, "%s: cannot open: %s", path, strerror(errno));
  size_t cap = 1 << 16, n = 0;
  char *b = malloc(cap);
  if (!b) {
    fclose(f);
    return titop__err_set(TITOP_E_NOMEM, func, "%s: out of memory", path);
  }
  for (;;) {
    if (cap - n < 2) {
      if (cap >= TITOP_FEM_MAX_FILE) {
        free(b);
        fclose(f);
        return titop__err_set(TITOP_E_OVERFLOW, func, "%s: larger than %zu bytes", path, (size_t)TITOP_FEM_MAX_FILE);
      }
      char *nb = realloc(b, 2 * cap);
      if (!nb) {
        free(b);
        fclose(f);
        return titop__err_set(TITOP_E_NOMEM, func, "%s: out of memory", path);
      }
      b = nb;
      cap *= 2;
    }
    size_t r = fread(b + n, 1, cap - n - 1, f);
    n += r;
    if (r == 0) break;
  }
  int bad = ferror(f);
  fclose(f);
  if (bad) {
    free(b);
    return titop__err_set(TITOP_E_IO, func, "%s: read error", path);
  }
  b[n] = '\0';
  *buf = b;
  *size = n;
  return TITOP_OK;
}

void titop__fem_text_init(fem_text *t, const char *label, const void *data, size_t size) {
  t->label = label ? label : "(buffer)";
  t->buf = data;
  t->size = data ? size : 0;
  t->pos = 0;
  t->line = 0;
}

int titop__fem_text_next(fem_text *t, const char **s, size_t *len) {
  if (t->pos >= t->size) return 0;
  const char *b = t->buf + t->pos;
  size_t rem = t->size - t->pos;
  const char *nl = memchr(b, '\n', rem);
  size_t l = nl ? (size_t)(nl - b) : rem;
  t->pos += nl ? l + 1 : l;
  if (l > 0 && b[l - 1] == '\r') l--;
  t->line++;
  *s = b;
  *len = l;
  return 1;
}

/* Copy the trimmed field into tmp (NUL-terminated); 0 when empty or too long. */
static int trim_copy(const char *s, size_t len, char *tmp) {
  while (len > 0 && isspace((unsigned char)s[0])) {
    s++;
    len--;
  }
  while (len > 0 && isspace((unsigned char)s[len - 1])) len--;
  if (len == 0 || len >= NUM_MAX) return 0;
  memcpy(tmp, s, len);
  tmp[len] = '\0';
  return 1;
}

int titop__fem_parse_double(const char *s, size_t len, int short_exp, double *v) {
  char tmp[NUM_MAX + 2];
  if (!trim_copy(s, len, tmp)) return 0;
  size_t n = strlen(tmp);
  for (size_t k = 0; k < n; k++) {
    if (tmp[k] == 'D' || tmp[k] == 'd') tmp[k] = 'E';
    if (tmp[k] == '\0' || isspace((unsigned char)tmp[k])) return 0; /* no embedded blanks */
  }
  if (short_exp) {
    /* NASTRAN "1.5-3": a sign after the first digit or point and not after an E is an exponent. */
    for (size_t k = 1; k < n; k++) {
      if ((tmp[k] == '+' || tmp[k] == '-') && tmp[k - 1] != 'E' && tmp[k - 1] != 'e' &&
          (isdigit((unsigned char)tmp[k - 1]) || tmp[k - 1] == '.')) {
        memmove(tmp + k + 1, tmp + k, n - k + 1);
        tmp[k] = 'E';
        n++;
        break;
      }
    }
  }
  /* strtod accepts "inf", "nan" and hex floats; a FE file has none of them. */
  for (size_t k = 0; k < n; k++)
    if (!(isdigit((unsigned char)tmp[k]) || tmp[k] == '.' || tmp[k] == '+' || tmp[k] == '-' || tmp[k] == 'E' ||
          tmp[k] == 'e'))
      return 0;
  char *end = NULL;
  errno = 0;
  double d = strtod(tmp, &end);
  if (end == tmp || *end != '\0') return 0;
  if (!isfinite(d)) return 0;
  *v = d;
  return 1;
}

int titop__fem_parse_long(const char *s, size_t len, long *v) {
  char tmp[NUM_MAX + 2];
  if (!trim_copy(s, len, tmp)) return 0;
  char *end = NULL;
  errno = 0;
  long r = strtol(tmp, &end, 10);
  if (end == tmp || *end != '\0' || errno == ERANGE) return 0;
  *v = r;
  return 1;
}

size_t titop__fem_tokens(const char *s, size_t len, const char **tok, size_t *tlen, size_t max, int *more) {
  size_t n = 0, k = 0;
  if (more) *more = 0;
  while (k < len) {
    while (k < len && isspace((unsigned char)s[k])) k++;
    if (k >= len) break;
    size_t b = k;
    while (k < len && !isspace((unsigned char)s[k])) k++;
    if (n == max) {
      if (more) *more = 1;
      break;
    }
    tok[n] = s + b;
    tlen[n] = k - b;
    n++;
  }
  return n;
}

int titop__fem_blank(const char *s, size_t len) {
  for (size_t k = 0; k < len; k++)
    if (!isspace((unsigned char)s[k])) return 0;
  return 1;
}

int titop__fem_has(const char *s, size_t len, const char *needle) {
  size_t m = strlen(needle);
  if (m == 0) return 1;
  if (m > len) return 0;
  for (size_t k = 0; k + m <= len; k++) {
    size_t q = 0;
    while (q < m && toupper((unsigned char)s[k + q]) == toupper((unsigned char)needle[q])) q++;
    if (q == m) return 1;
  }
  return 0;
}

int titop__fem_parse_ffmt(const char *s, size_t len, fem_ffmt *f) {
  char b[48];
  size_t n = 0;
  for (size_t k = 0; k < len && n + 1 < sizeof b; k++)
    if (!isspace((unsigned char)s[k])) b[n++] = (char)toupper((unsigned char)s[k]);
  b[n] = '\0';
  const char *p = b;
  if (*p == '(') p++;
  const char *q = p; /* optional scale factor kP, with or without a comma */
  while (isdigit((unsigned char)*q)) q++;
  if (*q == 'P') {
    p = q + 1;
    if (*p == ',') p++;
  }
  long per = 0, w = 0;
  while (isdigit((unsigned char)*p)) {
    per = per * 10 + (*p - '0');
    if (per > 1000) return 0;
    p++;
  }
  if (per == 0) per = 1;
  char letter = *p;
  if (!(letter == 'I' || letter == 'E' || letter == 'D' || letter == 'F' || letter == 'G')) return 0;
  p++;
  while (isdigit((unsigned char)*p)) {
    w = w * 10 + (*p - '0');
    if (w > 100) return 0;
    p++;
  }
  if (w == 0) return 0;
  f->per = per;
  f->width = w;
  f->letter = letter;
  return 1;
}

titop_status titop__fem_read_mat_file(const char *func, const char *path, titop__fem_mat_reader rd, titop_spmat **out) {
  char *buf = NULL;
  size_t size = 0;
  titop_status st = titop__fem_slurp(func, path, &buf, &size);
  if (st < 0) return st;
  st = rd(func, path, buf, size, out);
  free(buf);
  return st;
}

titop_status titop__fem_read_set_file(const char *func, const char *path, titop__fem_set_reader rd, const char *only,
                                      titop_fem_matset **out) {
  char *buf = NULL;
  size_t size = 0;
  titop_status st = titop__fem_slurp(func, path, &buf, &size);
  if (st < 0) return st;
  st = rd(func, path, buf, size, only, out);
  free(buf);
  return st;
}

titop_status titop__fem_read_named_file(const char *func, const char *path, titop__fem_set_reader rd, const char *only,
                                        titop_spmat **out) {
  titop_fem_matset *set = NULL;
  titop_status st = titop__fem_read_set_file(func, path, rd, only, &set);
  if (st < 0) return st;
  *out = set->mat[0];
  set->n = 0;
  titop_fem_matset_free(set);
  return st;
}
