/* op4.c -- NASTRAN OUTPUT4 reader, text and binary (MSC Nastran DMAP Programmer's Guide,
 * OUTPUT4 module; layouts checked against shared/data/nastran/op4_formats and
 * shared/data/README.md):
 *   header  NCOL NROW NF NTYPE NAME FORMAT   (text: 4I8, A8, Fortran format such as 1P,3E23.16;
 *                                             binary: one record of 4 words + 8 characters)
 *           NROW < 0 flags BIGMAT; NTYPE 1 real single, 2 real double, 3 complex single,
 *           4 complex double; NF 6 = symmetric.
 *   column  ICOL IROW NW then data.
 *           IROW > 0: dense, the values of rows IROW, IROW+1, ...; text: NW numbers (a complex
 *           value is two numbers), binary: NW words (a double is two words).
 *           IROW = 0: strings; each string header is one word IS = IROW + 65536 (L + 1)
 *           or, BIGMAT, two words (L + 1, IROW); then L words of values (a double is two words,
 *           a complex double four). NW counts every word of the column, headers included.
 *           In text each string (header line then its values) starts on a new line.
 *   end     the column ICOL = NCOL + 1 (one dummy value) closes the matrix.
 * Binary files are Fortran sequential records (4-byte length before and after each record),
 * in either byte order, detected from the 24-byte header record. Exact zeros are not stored. */
#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fem_internal.h"

/* Algorithmic constants */
#define SYM_TOL_SINGLE 1e-6  /* form 6: max |A - A^T| / max |A| allowed, single-precision data */
#define SYM_TOL_DOUBLE 1e-10 /* the same for double-precision data */
#define HDR_BYTES 24         /* binary header record: NCOL NROW NF NTYPE NAME(2 words) */

/* One matrix being read. */
typedef struct {
  char name[9];
  long ncol, nrow;
  long form, type;
  int bigmat, keep;
  long lastcol;
  fem_trip tr;
} op4_mat;

/* Words per value of a type (single 1, double 2, complex x2) and numbers per value (text). */
static int words_per_value(long type) { return type == 1 ? 1 : type == 4 ? 4 : 2; }
static int is_complex(long type) { return type == 3 || type == 4; }
static int is_double(long type) { return type == 2 || type == 4; }

/* Names seen, for the "unknown name" message. */
typedef struct {
  char *buf;
  size_t len, cap;
} namelist;

static void names_add(namelist *l, const char *name) {
  size_t n = strlen(name) + 3;
  if (l->len + n + 1 > l->cap) {
    size_t cap = l->cap ? 2 * l->cap : 256;
    while (cap < l->len + n + 1) cap *= 2;
    char *b = realloc(l->buf, cap);
    if (!b) return; /* the list is only for a message */
    l->buf = b;
    l->cap = cap;
  }
  l->len += (size_t)snprintf(l->buf + l->len, l->cap - l->len, "%s%s", l->len ? ", " : "", name);
}

/* Validate the header fields; `where` is "file:line" or "file: record r". */
static titop_status check_header(const char *func, const char *where, op4_mat *a) {
  titop_status st = TITOP_OK;
  if (a->ncol < 0 || a->nrow == 0 || (size_t)a->ncol > TITOP_FEM_MAX_DIM || (size_t)labs(a->nrow) > TITOP_FEM_MAX_DIM)
    FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': size NROW = %ld, NCOL = %ld out of range (|NROW| 1..%zu)", where, a->name,
             a->nrow, a->ncol, (size_t)TITOP_FEM_MAX_DIM);
  if (a->type < 1 || a->type > 4)
    FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': NTYPE = %ld is not 1..4 (real/complex, single/double)", where, a->name,
             a->type);
  if (a->form < 1 || a->form > 16)
    FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': form NF = %ld is not a NASTRAN matrix form", where, a->name, a->form);
  a->bigmat = a->nrow < 0;
  if (a->nrow < 0) a->nrow = -a->nrow;
done:
  return st;
}

static titop_status add_value(op4_mat *a, long row, long col, double re, double im) {
  if (!a->keep || (re == 0.0 && im == 0.0)) return TITOP_OK;
  return titop__fem_trip_add(&a->tr, (size_t)(row - 1), (size_t)(col - 1), re, im);
}

/* Close a matrix: build, check the symmetric form, push (or drop when not kept). */
static titop_status finish(const char *func, const char *where, op4_mat *a, titop_fem_matset *set) {
  titop_status st = TITOP_OK;
  titop_spmat *m = NULL;
  double asym = 0.0;
  if (!a->keep) goto done;
  FEM_TRY(titop__fem_trip_build(&a->tr, (size_t)a->nrow, (size_t)a->ncol, a->name, &m));
  if (a->form == 6) {
    if (a->nrow != a->ncol)
      FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s' declared symmetric (form 6) but %ld x %ld", where, a->name, a->nrow,
               a->ncol);
    FEM_TRY(titop_spmat_symmetry(m, &asym));
    if (asym > (is_double(a->type) ? SYM_TOL_DOUBLE : SYM_TOL_SINGLE))
      FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s' declared symmetric (form 6) but max |A - A^T| / max |A| = %.3g", where,
               a->name, asym);
  }
  st = titop__matset_push(set, m);
  m = NULL;
  if (st < 0) st = titop__err_wrap(st, func);
done:
  titop_spmat_free(m);
  titop__fem_trip_free(&a->tr);
  return st;
}

/* ---- text ----------------------------------------------------------------------------- */

typedef struct {
  fem_text tx;
  fem_ffmt fmt;
  const char *s; /* current data line and the next unread field in it */
  size_t len, field;
} op4_text;

/* Read `count` numbers (fixed-width fields, a new line first), in out[] or discarded. */
static titop_status text_numbers(const char *func, op4_text *t, const char *name, size_t count, double *out) {
  titop_status st = TITOP_OK;
  size_t got = 0;
  while (got < count) {
    if (!titop__fem_text_next(&t->tx, &t->s, &t->len))
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix '%s': truncated (%zu of %zu numbers of a column or string)", t->tx.label,
               t->tx.line, name, got, count);
    size_t w = (size_t)t->fmt.width, nf = 0;
    for (size_t b = 0; b < t->len && got < count; b += w) {
      size_t l = b + w <= t->len ? w : t->len - b;
      double v = 0.0;
      if (nf == (size_t)t->fmt.per) break;
      if (titop__fem_blank(t->s + b, l)) break;
      if (!titop__fem_parse_double(t->s + b, l, 0, &v))
        FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix '%s': field '%.*s' is not a number (format %ldE%ld)", t->tx.label,
                 t->tx.line, name, (int)l, t->s + b, t->fmt.per, t->fmt.width);
      if (out) out[got] = v;
      got++;
      nf++;
    }
    if (nf == 0)
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix '%s': expected numbers (%zu of %zu read)", t->tx.label, t->tx.line, name,
               got, count);
    if (nf * w < t->len && !titop__fem_blank(t->s + nf * w, t->len - nf * w) && got == count)
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix '%s': unexpected data after the last value", t->tx.label, t->tx.line, name);
  }
done:
  return st;
}

/* Skip the dummy numbers of the closing column: lines of numbers in any width (NASTRAN writes
 * them with the width of the previous matrix's format), counted by sequential strtod. */
static titop_status text_skip(const char *func, op4_text *t, const char *name, size_t count) {
  titop_status st = TITOP_OK;
  size_t got = 0;
  while (got < count) {
    char tmp[256];
    if (!titop__fem_text_next(&t->tx, &t->s, &t->len))
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix '%s': truncated in the closing column", t->tx.label, t->tx.line, name);
    size_t l = t->len < sizeof tmp - 1 ? t->len : sizeof tmp - 1, n = 0;
    memcpy(tmp, t->s, l);
    tmp[l] = '\0';
    for (size_t k = 0; k < l; k++)
      if (tmp[k] == 'D' || tmp[k] == 'd') tmp[k] = 'E';
    char *p = tmp, *e = NULL;
    for (;;) {
      while (*p == ' ' || *p == '\t') p++;
      if (!*p) break;
      strtod(p, &e);
      if (e == p)
        FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix '%s': closing column: '%.20s' is not a number", t->tx.label, t->tx.line,
                 name, p);
      p = e;
      n++;
    }
    if (n == 0)
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix '%s': closing column: numbers expected", t->tx.label, t->tx.line, name);
    got += n;
  }
done:
  return st;
}

/* Integers of a line (column header, string header). */
static titop_status text_ints(const char *func, op4_text *t, const char *name, const char *what, size_t want,
                              long *v) {
  titop_status st = TITOP_OK;
  const char *tok[4];
  size_t tl[4], nt = 0;
  int more = 0;
  const char *s = NULL;
  size_t len = 0;
  if (!titop__fem_text_next(&t->tx, &s, &len))
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix '%s': truncated: %s expected", t->tx.label, t->tx.line, name, what);
  nt = titop__fem_tokens(s, len, tok, tl, 4, &more);
  if (nt != want || more)
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix '%s': %s expected (%zu integers), found '%.*s'", t->tx.label, t->tx.line,
             name, what, want, (int)(len > 60 ? 60 : len), s);
  for (size_t k = 0; k < nt; k++)
    if (!titop__fem_parse_long(tok[k], tl[k], &v[k]))
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix '%s': %s: '%.*s' is not an integer", t->tx.label, t->tx.line, name, what,
               (int)tl[k], tok[k]);
done:
  return st;
}

/* Store n values (numbers in buf) of column col from row r0. */
static titop_status store_values(const char *func, const char *where, op4_mat *a, long col, long r0, size_t n,
                                 const double *buf) {
  titop_status st = TITOP_OK;
  int cx = is_complex(a->type);
  if (r0 < 1 || (size_t)r0 - 1 + n > (size_t)a->nrow)
    FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column %ld: rows %ld..%ld outside 1..%ld", where, a->name, col, r0,
             r0 + (long)n - 1, a->nrow);
  for (size_t k = 0; k < n; k++) FEM_TRY(add_value(a, r0 + (long)k, col, buf[cx ? 2 * k : k], cx ? buf[2 * k + 1] : 0.0));
done:
  return st;
}

static titop_status read_text(const char *func, const char *label, const char *data, size_t size, const char *only,
                              titop_fem_matset *set, namelist *names) {
  titop_status st = TITOP_OK;
  op4_text t;
  op4_mat a;
  double *buf = NULL;
  size_t cap = 0;
  char where[512];
  memset(&t, 0, sizeof t);
  memset(&a, 0, sizeof a);
  titop__fem_text_init(&t.tx, label, data, size);
  titop__fem_trip_init(&a.tr, 0);
  for (;;) {
    const char *s = NULL;
    size_t len = 0;
    long v[3];
    /* header (blank lines between matrices are tolerated) */
    int have = 0;
    while ((have = titop__fem_text_next(&t.tx, &s, &len)) && titop__fem_blank(s, len)) {
    }
    if (!have) break;
    snprintf(where, sizeof where, "%s:%zu", t.tx.label, t.tx.line);
    memset(&a, 0, sizeof a);
    if (len < 33)
      FEM_GOTO(TITOP_E_SPEC, "%s: not an OUTPUT4 header (NCOL NROW NF NTYPE as 4I8, NAME, format): '%.*s'", where,
               (int)(len > 60 ? 60 : len), s);
    long hv[4];
    for (int k = 0; k < 4; k++)
      if (!titop__fem_parse_long(s + 8 * k, 8, &hv[k]))
        FEM_GOTO(TITOP_E_SPEC, "%s: not an OUTPUT4 header: field %d ('%.8s') is not an integer", where, k + 1, s + 8 * k);
    a.ncol = hv[0];
    a.nrow = hv[1];
    a.form = hv[2];
    a.type = hv[3];
    {
      size_t nl = 0;
      for (size_t k = 32; k < 40 && k < len; k++)
        if (!isspace((unsigned char)s[k]) && nl < 8) a.name[nl++] = s[k];
      a.name[nl] = '\0';
    }
    if (a.name[0] == '\0') FEM_GOTO(TITOP_E_SPEC, "%s: OUTPUT4 header without a matrix name", where);
    FEM_TRY(check_header(func, where, &a));
    if (len <= 40 || !titop__fem_parse_ffmt(s + 40, len - 40, &t.fmt) || t.fmt.letter == 'I')
      FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': the header's Fortran format ('%.*s') is not like 1P,3E23.16", where,
               a.name, (int)(len > 40 ? (len - 40 > 30 ? 30 : len - 40) : 0), len > 40 ? s + 40 : "");
    names_add(names, a.name);
    a.keep = !only || strcmp(only, a.name) == 0;
    titop__fem_trip_init(&a.tr, is_complex(a.type));
    a.lastcol = 0;
    int wpv = words_per_value(a.type), npv = is_complex(a.type) ? 2 : 1;
    for (;;) {
      FEM_TRY(text_ints(func, &t, a.name, "column header ICOL IROW NW", 3, v));
      snprintf(where, sizeof where, "%s:%zu", t.tx.label, t.tx.line);
      long icol = v[0], irow = v[1], nw = v[2];
      if (nw < 0 || (size_t)nw > size)
        FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': NW = %ld words cannot fit in the file", where, a.name, nw);
      if (icol > a.ncol) { /* closing record: NW dummy numbers, whatever their width */
        FEM_TRY(text_skip(func, &t, a.name, (size_t)nw));
        break;
      }
      if (icol < 1 || icol <= a.lastcol)
        FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column %ld out of order (after %ld)", where, a.name, icol, a.lastcol);
      a.lastcol = icol;
      if (irow < 0) FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column %ld: IROW = %ld < 0", where, a.name, icol, irow);
      if (irow > 0) { /* dense column: NW numbers */
        if (nw % npv)
          FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column %ld: NW = %ld is not a whole number of complex values", where,
                   a.name, icol, nw);
        if ((size_t)nw > cap) {
          double *nb = realloc(buf, (size_t)nw * sizeof *nb);
          if (!nb) FEM_GOTO(TITOP_E_NOMEM, "%s: out of memory", where);
          buf = nb;
          cap = (size_t)nw;
        }
        FEM_TRY(text_numbers(func, &t, a.name, (size_t)nw, buf));
        FEM_TRY(store_values(func, where, &a, icol, irow, (size_t)(nw / npv), buf));
        continue;
      }
      long left = nw; /* sparse column: strings */
      while (left > 0) {
        long l = 0, r0 = 0;
        if (a.bigmat) {
          FEM_TRY(text_ints(func, &t, a.name, "BIGMAT string header L+1 IROW", 2, v));
          l = v[0] - 1;
          r0 = v[1];
          left -= 2;
        } else {
          FEM_TRY(text_ints(func, &t, a.name, "string header IS", 1, v));
          if (v[0] < 65536)
            FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix '%s': string header IS = %ld < 65536", t.tx.label, t.tx.line, a.name,
                     v[0]);
          l = v[0] / 65536 - 1;
          r0 = v[0] - 65536 * (l + 1);
          left -= 1;
        }
        snprintf(where, sizeof where, "%s:%zu", t.tx.label, t.tx.line);
        if (l < 1 || l > left || l % wpv)
          FEM_GOTO(TITOP_E_SPEC,
                   "%s: matrix '%s': column %ld: string of L = %ld words (%d per value) does not fit the %ld words left",
                   where, a.name, icol, l, wpv, left);
        left -= l;
        size_t nv = (size_t)(l / wpv), nn = nv * (size_t)npv;
        if (nn > cap) {
          double *nb = realloc(buf, nn * sizeof *nb);
          if (!nb) FEM_GOTO(TITOP_E_NOMEM, "%s: out of memory", where);
          buf = nb;
          cap = nn;
        }
        FEM_TRY(text_numbers(func, &t, a.name, nn, buf));
        FEM_TRY(store_values(func, where, &a, icol, r0, nv, buf));
      }
      if (left != 0)
        FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column %ld: strings overrun NW = %ld", where, a.name, icol, nw);
    }
    FEM_TRY(finish(func, where, &a, set));
  }
done:
  titop__fem_trip_free(&a.tr);
  free(buf);
  return st;
}

/* ---- binary ----------------------------------------------------------------------------- */

typedef struct {
  const unsigned char *b;
  size_t size, pos;
  int swap;       /* big-endian file */
  size_t rec;     /* 1-based number of the record last read */
  size_t recpos;  /* its byte offset */
  const unsigned char *p; /* payload of the current record */
  size_t plen;
  const char *label;
} op4_bin;

static uint32_t rd32(const unsigned char *p, int swap) {
  return swap ? ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | p[3]
              : ((uint32_t)p[3] << 24) | ((uint32_t)p[2] << 16) | ((uint32_t)p[1] << 8) | p[0];
}
static long rdint(const unsigned char *p, int swap) { return (long)(int32_t)rd32(p, swap); }
static double rdreal(const unsigned char *p, int dbl, int swap) {
  if (!dbl) {
    uint32_t u = rd32(p, swap);
    float f;
    memcpy(&f, &u, sizeof f);
    return (double)f;
  }
  uint64_t lo = rd32(p, swap), hi = rd32(p + 4, swap);
  uint64_t u = swap ? (lo << 32) | hi : (hi << 32) | lo;
  double d;
  memcpy(&d, &u, sizeof d);
  return d;
}

/* Next record; 0 at a clean end of file. */
static titop_status bin_record(const char *func, op4_bin *r, int *got) {
  titop_status st = TITOP_OK;
  uint32_t n = 0;
  *got = 0;
  if (r->pos == r->size) goto done;
  r->rec++;
  r->recpos = r->pos;
  if (r->size - r->pos < 4)
    FEM_GOTO(TITOP_E_SPEC, "%s: record %zu (byte %zu): truncated record marker", r->label, r->rec, r->pos);
  n = rd32(r->b + r->pos, r->swap);
  if ((size_t)n > r->size - r->pos - 4 || r->size - r->pos - 4 - n < 4)
    FEM_GOTO(TITOP_E_SPEC, "%s: record %zu (byte %zu): truncated (length %u, %zu bytes left)", r->label, r->rec, r->pos,
             (unsigned)n, r->size - r->pos - 4);
  if (rd32(r->b + r->pos + 4 + n, r->swap) != n)
    FEM_GOTO(TITOP_E_SPEC, "%s: record %zu (byte %zu): trailing record marker differs from the leading one", r->label,
             r->rec, r->pos);
  r->p = r->b + r->pos + 4;
  r->plen = n;
  r->pos += (size_t)n + 8;
  *got = 1;
done:
  return st;
}

static titop_status read_binary(const char *func, const char *label, const unsigned char *data, size_t size,
                                const char *only, titop_fem_matset *set, namelist *names) {
  titop_status st = TITOP_OK;
  op4_bin r;
  op4_mat a;
  char where[512];
  int got = 0;
  memset(&r, 0, sizeof r);
  memset(&a, 0, sizeof a);
  titop__fem_trip_init(&a.tr, 0);
  r.b = data;
  r.size = size;
  r.label = label;
  r.swap = rd32(data, 0) != HDR_BYTES;
  for (;;) {
    FEM_TRY(bin_record(func, &r, &got));
    if (!got) break;
    snprintf(where, sizeof where, "%s: record %zu (byte %zu)", label, r.rec, r.recpos);
    memset(&a, 0, sizeof a);
    if (r.plen != HDR_BYTES)
      FEM_GOTO(TITOP_E_SPEC, "%s: expected a %d-byte OUTPUT4 header record, found %zu bytes", where, HDR_BYTES, r.plen);
    a.ncol = rdint(r.p, r.swap);
    a.nrow = rdint(r.p + 4, r.swap);
    a.form = rdint(r.p + 8, r.swap);
    a.type = rdint(r.p + 12, r.swap);
    {
      size_t nl = 0;
      for (size_t k = 16; k < 24; k++)
        if (isgraph(r.p[k])) a.name[nl++] = (char)r.p[k];
        else if (r.p[k] != ' ' && r.p[k] != 0)
          FEM_GOTO(TITOP_E_SPEC, "%s: matrix name holds a non-printable byte 0x%02x", where, r.p[k]);
      a.name[nl] = '\0';
    }
    if (a.name[0] == '\0') FEM_GOTO(TITOP_E_SPEC, "%s: OUTPUT4 header without a matrix name", where);
    FEM_TRY(check_header(func, where, &a));
    names_add(names, a.name);
    a.keep = !only || strcmp(only, a.name) == 0;
    titop__fem_trip_init(&a.tr, is_complex(a.type));
    int wpv = words_per_value(a.type), cx = is_complex(a.type), dbl = is_double(a.type);
    for (;;) {
      FEM_TRY(bin_record(func, &r, &got));
      snprintf(where, sizeof where, "%s: record %zu (byte %zu)", label, r.rec, r.recpos);
      if (!got) FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': truncated: end of file before the closing column", where, a.name);
      if (r.plen < 12 || r.plen % 4)
        FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column record of %zu bytes (not 12 + 4 k)", where, a.name, r.plen);
      long icol = rdint(r.p, r.swap), irow = rdint(r.p + 4, r.swap), nw = rdint(r.p + 8, r.swap);
      if (icol > a.ncol) break; /* closing record (its NW counts values, not words: not checked) */
      if (nw < 0 || (size_t)nw != (r.plen - 12) / 4)
        FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column %ld: NW = %ld but the record holds %zu words", where, a.name,
                 icol, nw, (r.plen - 12) / 4);
      if (icol < 1 || icol <= a.lastcol)
        FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column %ld out of order (after %ld)", where, a.name, icol, a.lastcol);
      a.lastcol = icol;
      const unsigned char *w = r.p + 12;
      if (irow < 0) FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column %ld: IROW = %ld < 0", where, a.name, icol, irow);
      if (irow > 0) {
        if (nw % wpv)
          FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column %ld: NW = %ld is not a whole number of values", where, a.name,
                   icol, nw);
        long nv = nw / wpv;
        if (irow - 1 + nv > a.nrow)
          FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column %ld: rows %ld..%ld outside 1..%ld", where, a.name, icol, irow,
                   irow + nv - 1, a.nrow);
        for (long k = 0; k < nv; k++) {
          const unsigned char *q = w + 4 * (size_t)(k * wpv);
          double re = rdreal(q, dbl, r.swap), im = cx ? rdreal(q + 4 * (wpv / 2), dbl, r.swap) : 0.0;
          if (!isfinite(re) || !isfinite(im))
            FEM_GOTO(TITOP_E_NONFINITE, "%s: matrix '%s': column %ld row %ld: value not finite", where, a.name, icol,
                     irow + k);
          FEM_TRY(add_value(&a, irow + k, icol, re, im));
        }
        continue;
      }
      long left = nw, at = 0;
      while (left > 0) {
        long l = 0, r0 = 0;
        if (a.bigmat) {
          if (left < 2) FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column %ld: truncated string header", where, a.name, icol);
          l = rdint(w + 4 * (size_t)at, r.swap) - 1;
          r0 = rdint(w + 4 * (size_t)at + 4, r.swap);
          at += 2;
          left -= 2;
        } else {
          long is = rdint(w + 4 * (size_t)at, r.swap);
          if (is < 65536)
            FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column %ld: string header IS = %ld < 65536", where, a.name, icol, is);
          l = is / 65536 - 1;
          r0 = is - 65536 * (l + 1);
          at += 1;
          left -= 1;
        }
        if (l < 1 || l > left || l % wpv)
          FEM_GOTO(TITOP_E_SPEC,
                   "%s: matrix '%s': column %ld: string of L = %ld words (%d per value) does not fit the %ld words left",
                   where, a.name, icol, l, wpv, left);
        long nv = l / wpv;
        if (r0 < 1 || r0 - 1 + nv > a.nrow)
          FEM_GOTO(TITOP_E_SPEC, "%s: matrix '%s': column %ld: rows %ld..%ld outside 1..%ld", where, a.name, icol, r0,
                   r0 + nv - 1, a.nrow);
        for (long k = 0; k < nv; k++) {
          const unsigned char *q = w + 4 * (size_t)(at + k * wpv);
          double re = rdreal(q, dbl, r.swap), im = cx ? rdreal(q + 4 * (wpv / 2), dbl, r.swap) : 0.0;
          if (!isfinite(re) || !isfinite(im))
            FEM_GOTO(TITOP_E_NONFINITE, "%s: matrix '%s': column %ld row %ld: value not finite", where, a.name, icol,
                     r0 + k);
          FEM_TRY(add_value(&a, r0 + k, icol, re, im));
        }
        at += l;
        left -= l;
      }
    }
    FEM_TRY(finish(func, where, &a, set));
  }
done:
  titop__fem_trip_free(&a.tr);
  return st;
}

/* ---- entry points ------------------------------------------------------------------------ */

static titop_status read_op4(const char *func, const char *label, const void *data, size_t size, const char *only,
                             titop_fem_matset **out) {
  titop_status st = TITOP_OK;
  titop_fem_matset *set = NULL;
  namelist names = {NULL, 0, 0};
  const unsigned char *b = data;
  label = label ? label : "(buffer)";
  FEM_TRY(titop__matset_new(&set));
  if (size >= 4 && (rd32(b, 0) == HDR_BYTES || rd32(b, 1) == HDR_BYTES))
    FEM_TRY(read_binary(func, label, b, size, only, set, &names));
  else {
    for (size_t k = 0; k < size && k < 4096; k++)
      if (b[k] == 0 || (b[k] < 32 && b[k] != '\n' && b[k] != '\r' && b[k] != '\t'))
        FEM_GOTO(TITOP_E_SPEC,
                 "%s: not an OUTPUT4 file: binary byte 0x%02x at offset %zu and no 24-byte binary header record", label,
                 b[k], k);
    FEM_TRY(read_text(func, label, data, size, only, set, &names));
  }
  if (names.len == 0) FEM_GOTO(TITOP_E_SPEC, "%s: no OUTPUT4 matrix in the file", label);
  if (only && set->n == 0)
    FEM_GOTO(TITOP_E_UNKNOWN_NAME, "%s: no matrix named '%s' (matrices: %s)", label, only, names.buf ? names.buf : "");
  *out = set;
  set = NULL;
done:
  free(names.buf);
  titop_fem_matset_free(set);
  return st;
}

titop_status titop_fem_read_op4_mem(const char *label, const void *data, size_t size, titop_fem_matset **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!data && size) TITOP_FAIL(TITOP_E_NULL, "data is NULL");
  return read_op4(__func__, label, data, size, NULL, out);
}

titop_status titop_fem_read_op4(const char *path, titop_fem_matset **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!path) TITOP_FAIL(TITOP_E_NULL, "path is NULL");
  return titop__fem_read_set_file(__func__, path, read_op4, NULL, out);
}

titop_status titop_fem_read_op4_named(const char *path, const char *name, titop_spmat **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!path || !name) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !path ? "path" : "name");
  char key[9];
  size_t n = 0;
  for (const char *c = name; *c && n < 8; c++) key[n++] = *c;
  while (n > 0 && key[n - 1] == ' ') n--;
  key[n] = '\0';
  return titop__fem_read_named_file(__func__, path, read_op4, key, out);
}
