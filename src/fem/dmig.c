/* dmig.c -- NASTRAN DMIG (direct matrix input at grid points) reader for bulk data and punch
 * files (MSC Nastran Quick Reference Guide, DMIG entry):
 *   header   DMIG NAME "0" IFO TIN TOUT POLAR (blank) NCOL
 *   column   DMIG NAME GJ CJ (blank) G1 C1 A1 B1 / G2 C2 A2 B2 / ...
 * Field layouts: small field (8 characters, fields 2-9 of a line in columns 9-72), large
 * field (a '*' after the card name or in column 1 of a continuation: 16-character fields,
 * four per line), free field (commas; eight fields per line, missing ones blank). The data
 * fields of all the lines of a card form one stream; column entries are groups of four
 * (G, C, A, B), an all-blank group is padding. IFO 1 square and 6 symmetric (one triangle,
 * mirrored), 2 and 9 rectangular (column GJ = 1..NCOL when NCOL > 0); TIN 1, 2 real,
 * 3, 4 complex (B imaginary, or phase in degrees when POLAR = 1). Comment lines ('$') are
 * skipped; other cards and their continuations are ignored. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fem_internal.h"

/* Algorithmic constants */
#define SYM_PAIR_TOL 1e-12 /* IFO 6: |A(i,j) - A(j,i)| <= tol max(|A(i,j)|, |A(j,i)|) when both are given */
#define FIELD_MAX 16
#define PI 3.14159265358979323846

typedef struct {
  char s[FIELD_MAX + 1];
} field;

typedef struct {
  long gj, cj, gi, ci;
  double a, b;
  size_t line;
} dentry;

typedef struct {
  char name[FIELD_MAX + 1];
  long ifo, tin, tout, polar, ncol;
  size_t line;
  dentry *e;
  size_t n, cap;
} dmat;

typedef struct {
  dmat *m;
  size_t n, cap;
} dlist;

/* One card being assembled: its data fields (fields 2.. of each line). */
typedef struct {
  field *f;
  size_t n, cap;
  size_t line;
  int is_dmig;
} card;

static titop_status push_field(card *c, const char *s, size_t len) {
  if (c->n == c->cap) {
    size_t cap = c->cap ? 2 * c->cap : 64;
    field *nf = realloc(c->f, cap * sizeof *nf);
    if (!nf) return titop__err_set(TITOP_E_NOMEM, __func__, "out of memory");
    c->f = nf;
    c->cap = cap;
  }
  while (len > 0 && isspace((unsigned char)*s)) {
    s++;
    len--;
  }
  while (len > 0 && isspace((unsigned char)s[len - 1])) len--;
  if (len > FIELD_MAX) len = FIELD_MAX;
  memcpy(c->f[c->n].s, s, len);
  c->f[c->n].s[len] = '\0';
  c->n++;
  return TITOP_OK;
}

/* Append the data fields of one physical line; first = 1 for the card's first line. */
static titop_status line_fields(card *c, const char *s, size_t len) {
  titop_status st = TITOP_OK;
  if (len > 80) len = 80;
  if (memchr(s, ',', len)) { /* free field */
    size_t k = 0, nf = 0, b = 0;
    int large = 0;
    while (k < len && s[k] != ',') k++;
    for (size_t q = 0; q < k; q++)
      if (s[q] == '*') large = 1;
    size_t per = large ? 4 : 8;
    b = k + 1;
    while (b <= len && nf < per) {
      size_t e = b;
      while (e < len && s[e] != ',') e++;
      if ((st = push_field(c, s + b, e - b)) < 0) return st;
      nf++;
      b = e + 1;
    }
    for (; nf < per; nf++)
      if ((st = push_field(c, "", 0)) < 0) return st;
    return TITOP_OK;
  }
  int large = 0;
  for (size_t q = 0; q < 8 && q < len; q++)
    if (s[q] == '*') large = 1;
  size_t w = large ? 16 : 8, per = large ? 4 : 8;
  for (size_t k = 0; k < per; k++) {
    size_t b = 8 + k * w;
    size_t l = b >= len ? 0 : (b + w <= len ? w : len - b);
    if ((st = push_field(c, l ? s + b : "", l)) < 0) return st;
  }
  return TITOP_OK;
}

/* Name field (first field) of a line, upper case, without '*'; free or fixed format. */
static void card_name(const char *s, size_t len, char *out) {
  size_t e = 0, n = 0;
  const char *comma = memchr(s, ',', len < 80 ? len : 80);
  e = comma ? (size_t)(comma - s) : (len < 8 ? len : 8);
  for (size_t k = 0; k < e && n < 8; k++)
    if (!isspace((unsigned char)s[k]) && s[k] != '*') out[n++] = (char)toupper((unsigned char)s[k]);
  out[n] = '\0';
}

static int blank(const field *f) { return f->s[0] == '\0'; }

static int to_long(const field *f, long *v) {
  if (blank(f)) {
    *v = 0;
    return 1;
  }
  return titop__fem_parse_long(f->s, strlen(f->s), v);
}

/* Interpret one complete DMIG card. */
static titop_status take_card(const char *func, const char *label, card *c, dlist *l) {
  titop_status st = TITOP_OK;
  const char *name = c->n ? c->f[0].s : "";
  long g = 0, cj = 0;
  dmat *m = NULL;
  int cx = 0;
  if (c->n < 4) FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG card too short", label, c->line);
  if (name[0] == '\0') FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG card without a matrix name", label, c->line);
  if (!to_long(&c->f[1], &g))
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s: field 3 ('%s') is not an integer", label, c->line, name, c->f[1].s);
  if (g == 0) { /* header */
    dmat hd;
    memset(&hd, 0, sizeof hd);
    snprintf(hd.name, sizeof hd.name, "%s", name);
    hd.line = c->line;
    const char *what[] = {"IFO", "TIN", "TOUT", "POLAR"};
    long *dst[] = {&hd.ifo, &hd.tin, &hd.tout, &hd.polar};
    for (int k = 0; k < 4; k++)
      if ((size_t)(2 + k) >= c->n || !to_long(&c->f[2 + k], dst[k]))
        FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s header: %s ('%s') is not an integer", label, c->line, name, what[k],
                 (size_t)(2 + k) < c->n ? c->f[2 + k].s : "");
    if (c->n > 7 && !to_long(&c->f[7], &hd.ncol))
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s header: NCOL ('%s') is not an integer", label, c->line, name, c->f[7].s);
    if (!(hd.ifo == 1 || hd.ifo == 2 || hd.ifo == 6 || hd.ifo == 9))
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s: IFO = %ld not supported (1 square, 6 symmetric, 2 or 9 rectangular)",
               label, c->line, name, hd.ifo);
    if (hd.tin < 1 || hd.tin > 4)
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s: TIN = %ld is not 1..4", label, c->line, name, hd.tin);
    if (hd.ncol < 0 || (size_t)hd.ncol > TITOP_FEM_MAX_DIM)
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s: NCOL = %ld out of range", label, c->line, name, hd.ncol);
    for (size_t k = 0; k < l->n; k++)
      if (strcmp(l->m[k].name, hd.name) == 0)
        FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s: second header (first at line %zu)", label, c->line, name, l->m[k].line);
    if (l->n == l->cap) {
      size_t cap = l->cap ? 2 * l->cap : 8;
      dmat *nm = realloc(l->m, cap * sizeof *nm);
      if (!nm) FEM_GOTO(TITOP_E_NOMEM, "%s: out of memory", label);
      l->m = nm;
      l->cap = cap;
    }
    l->m[l->n++] = hd;
    goto done;
  }
  for (size_t k = 0; k < l->n; k++)
    if (strcmp(l->m[k].name, name) == 0) m = &l->m[k];
  if (!m) FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s: column entry before the matrix header", label, c->line, name);
  if (g < 0 || !to_long(&c->f[2], &cj) || cj < 0 || cj > 6)
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s: column GJ = %ld, CJ = '%s' invalid", label, c->line, name, g, c->f[2].s);
  cx = m->tin >= 3;
  for (size_t k = 4; k + 3 < c->n + 3; k += 4) {
    if (k + 3 >= c->n) {
      /* a last, partial group must be blank */
      for (size_t q = k; q < c->n; q++)
        if (!blank(&c->f[q]))
          FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s: incomplete entry (G C A B) at field %zu", label, c->line, name, q + 2);
      break;
    }
    const field *f = c->f + k;
    if (blank(&f[0]) && blank(&f[1]) && blank(&f[2]) && blank(&f[3])) continue;
    dentry e;
    e.gj = g;
    e.cj = cj;
    e.line = c->line;
    e.b = 0.0;
    if (!to_long(&f[0], &e.gi) || e.gi <= 0 || !to_long(&f[1], &e.ci) || e.ci < 0 || e.ci > 6)
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s: row G = '%s', C = '%s' invalid", label, c->line, name, f[0].s, f[1].s);
    if (!titop__fem_parse_double(f[2].s, strlen(f[2].s), 1, &e.a))
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s: value '%s' is not a number", label, c->line, name, f[2].s);
    if (cx && !blank(&f[3]) && !titop__fem_parse_double(f[3].s, strlen(f[3].s), 1, &e.b))
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s: imaginary part '%s' is not a number", label, c->line, name, f[3].s);
    if (!cx && !blank(&f[3]))
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s: real matrix (TIN = %ld) with an imaginary part '%s'", label, c->line,
               name, m->tin, f[3].s);
    if (cx && m->polar == 1) {
      double r = e.a, ph = e.b * PI / 180.0;
      e.a = r * cos(ph);
      e.b = r * sin(ph);
    }
    if (m->n == m->cap) {
      size_t cap = m->cap ? 2 * m->cap : 64;
      dentry *ne = realloc(m->e, cap * sizeof *ne);
      if (!ne) FEM_GOTO(TITOP_E_NOMEM, "%s: out of memory", label);
      m->e = ne;
      m->cap = cap;
    }
    m->e[m->n++] = e;
  }
done:
  return st;
}

static int cmp_dof(const void *a, const void *b) {
  const titop_fem_dof *x = a, *y = b;
  if (x->grid != y->grid) return x->grid < y->grid ? -1 : 1;
  return (x->comp > y->comp) - (x->comp < y->comp);
}

/* Sorted unique labels; returns the count. */
static size_t uniq(titop_fem_dof *d, size_t n) {
  if (n == 0) return 0;
  qsort(d, n, sizeof *d, cmp_dof);
  size_t w = 1;
  for (size_t k = 1; k < n; k++)
    if (cmp_dof(&d[k], &d[w - 1]) != 0) d[w++] = d[k];
  return w;
}

static size_t find_dof(const titop_fem_dof *d, size_t n, long g, long c) {
  titop_fem_dof key = {g, (int)c};
  const titop_fem_dof *p = bsearch(&key, d, n, sizeof *d, cmp_dof);
  return p ? (size_t)(p - d) : (size_t)-1;
}

/* Build the sparse matrix of one DMIG. */
static titop_status build(const char *func, const char *label, const dmat *m, titop_spmat **out) {
  titop_status st = TITOP_OK;
  titop_fem_dof *rd = NULL, *cd = NULL;
  size_t nr = 0, nc = 0;
  fem_trip tr, given;
  titop_spmat *g = NULL;
  int square = m->ifo == 1 || m->ifo == 6, colnum = !square && m->ncol > 0;
  titop__fem_trip_init(&tr, m->tin >= 3);
  titop__fem_trip_init(&given, m->tin >= 3);
  FEM_TRY(titop__calloc(2 * m->n + 1, sizeof *rd, &rd));
  FEM_TRY(titop__calloc(m->n + 1, sizeof *cd, &cd));
  for (size_t k = 0; k < m->n; k++) {
    rd[nr].grid = m->e[k].gi;
    rd[nr++].comp = (int)m->e[k].ci;
    if (square) {
      rd[nr].grid = m->e[k].gj;
      rd[nr++].comp = (int)m->e[k].cj;
    } else if (!colnum) {
      cd[nc].grid = m->e[k].gj;
      cd[nc++].comp = (int)m->e[k].cj;
    }
  }
  nr = uniq(rd, nr);
  if (square) {
    memcpy(cd, rd, (nr < m->n + 1 ? nr : m->n + 1) * sizeof *cd);
    free(cd);
    cd = NULL;
    FEM_TRY(titop__calloc(nr + 1, sizeof *cd, &cd));
    memcpy(cd, rd, nr * sizeof *cd);
    nc = nr;
  } else if (colnum) {
    nc = (size_t)m->ncol;
    free(cd);
    cd = NULL;
    FEM_TRY(titop__calloc(nc + 1, sizeof *cd, &cd));
    for (size_t j = 0; j < nc; j++) {
      cd[j].grid = (long)j + 1;
      cd[j].comp = 0;
    }
  } else {
    nc = uniq(cd, nc);
  }
  for (size_t k = 0; k < m->n; k++) {
    const dentry *e = &m->e[k];
    size_t i = find_dof(rd, nr, e->gi, e->ci), j = 0;
    if (colnum) {
      if (e->gj < 1 || e->gj > m->ncol)
        FEM_GOTO(TITOP_E_SPEC, "%s:%zu: DMIG %s: column %ld outside 1..NCOL = %ld", label, e->line, m->name, e->gj,
                 m->ncol);
      j = (size_t)(e->gj - 1);
    } else {
      j = find_dof(cd, nc, e->gj, e->cj);
    }
    FEM_TRY(titop__fem_trip_add(&given, i, j, e->a, e->b));
  }
  if (m->ifo != 6) {
    FEM_TRY(titop__fem_trip_build(&given, nr, nc, m->name, out));
  } else {
    /* symmetric: mirror the given triangle; an entry given on both sides must agree */
    FEM_TRY(titop__fem_trip_build(&given, nr, nc, m->name, &g));
    for (size_t j = 0; j < nc; j++)
      for (size_t q = g->p[j]; q < g->p[j + 1]; q++) {
        size_t i = g->i[q];
        double a = g->x[q], b = g->z ? g->z[q] : 0.0, ta = 0.0, tb = 0.0;
        FEM_TRY(titop__fem_trip_add(&tr, i, j, a, b));
        if (i == j) continue;
        /* the transposed entry (j, i) */
        size_t lo = g->p[i], hi = g->p[i + 1], r = (size_t)-1;
        while (lo < hi) {
          size_t mid = lo + (hi - lo) / 2;
          if (g->i[mid] < j)
            lo = mid + 1;
          else
            hi = mid;
        }
        if (lo < g->p[i + 1] && g->i[lo] == j) r = lo;
        if (r == (size_t)-1) {
          FEM_TRY(titop__fem_trip_add(&tr, j, i, a, b));
          continue;
        }
        ta = g->x[r];
        tb = g->z ? g->z[r] : 0.0;
        double d = hypot(a - ta, b - tb), s = fmax(hypot(a, b), hypot(ta, tb));
        if (d > SYM_PAIR_TOL * s)
          FEM_GOTO(TITOP_E_SPEC,
                   "%s: DMIG %s declared symmetric (IFO 6) but (%ld,%d)-(%ld,%d) = %.10g and (%ld,%d)-(%ld,%d) = %.10g",
                   label, m->name, rd[i].grid, rd[i].comp, cd[j].grid, cd[j].comp, a, rd[j].grid, rd[j].comp,
                   cd[i].grid, cd[i].comp, ta);
      }
    FEM_TRY(titop__fem_trip_build(&tr, nr, nc, m->name, out));
  }
  (*out)->rdof = rd;
  (*out)->cdof = cd;
  rd = cd = NULL;
done:
  free(rd);
  free(cd);
  titop_spmat_free(g);
  titop__fem_trip_free(&tr);
  titop__fem_trip_free(&given);
  return st;
}

static titop_status read_dmig(const char *func, const char *label, const void *data, size_t size, const char *only,
                              titop_fem_matset **out) {
  titop_status st = TITOP_OK;
  fem_text tx;
  card c;
  dlist l;
  titop_fem_matset *set = NULL;
  titop_spmat *a = NULL;
  const char *s = NULL;
  size_t len = 0;
  label = label ? label : "(buffer)";
  memset(&c, 0, sizeof c);
  memset(&l, 0, sizeof l);
  titop__fem_text_init(&tx, label, data, size);
  {
    const unsigned char *b = data;
    for (size_t k = 0; k < size && k < 4096; k++)
      if (b[k] == 0 || (b[k] < 32 && b[k] != '\n' && b[k] != '\r' && b[k] != '\t'))
        FEM_GOTO(TITOP_E_SPEC, "%s: not a NASTRAN bulk-data or punch file: binary byte 0x%02x at offset %zu", label, b[k],
                 k);
  }
  for (;;) {
    int have = titop__fem_text_next(&tx, &s, &len);
    int cont = 0;
    if (have) {
      if (len > 0 && s[0] == '$') continue;
      if (titop__fem_blank(s, len)) continue;
      cont = s[0] == '+' || s[0] == '*' || s[0] == ',' || (len >= 1 && titop__fem_blank(s, len < 8 ? len : 8));
    }
    if (have && cont) {
      if (c.is_dmig) FEM_TRY(line_fields(&c, s, len));
      continue;
    }
    if (c.is_dmig) FEM_TRY(take_card(func, label, &c, &l));
    c.n = 0;
    c.is_dmig = 0;
    if (!have) break;
    char nm[9];
    card_name(s, len, nm);
    if (strcmp(nm, "DMIG") == 0) {
      c.is_dmig = 1;
      c.line = tx.line;
      FEM_TRY(line_fields(&c, s, len));
    }
  }
  if (l.n == 0) FEM_GOTO(TITOP_E_SPEC, "%s: no DMIG matrix in the file", label);
  FEM_TRY(titop__matset_new(&set));
  for (size_t k = 0; k < l.n; k++) {
    if (only && strcmp(only, l.m[k].name) != 0) continue;
    FEM_TRY(build(func, label, &l.m[k], &a));
    st = titop__matset_push(set, a);
    a = NULL;
    if (st < 0) FEM_GOTO(st, "%s: out of memory", label);
  }
  if (only && set->n == 0) {
    char names[512];
    size_t w = 0;
    names[0] = '\0';
    for (size_t k = 0; k < l.n && w + 20 < sizeof names; k++)
      w += (size_t)snprintf(names + w, sizeof names - w, "%s%s", k ? ", " : "", l.m[k].name);
    FEM_GOTO(TITOP_E_UNKNOWN_NAME, "%s: no DMIG named '%s' (matrices: %s)", label, only, names);
  }
  *out = set;
  set = NULL;
done:
  for (size_t k = 0; k < l.n; k++) free(l.m[k].e);
  free(l.m);
  free(c.f);
  titop_spmat_free(a);
  titop_fem_matset_free(set);
  return st;
}

titop_status titop_fem_read_dmig_mem(const char *label, const void *data, size_t size, titop_fem_matset **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!data && size) TITOP_FAIL(TITOP_E_NULL, "data is NULL");
  return read_dmig(__func__, label, data, size, NULL, out);
}

titop_status titop_fem_read_dmig(const char *path, titop_fem_matset **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!path) TITOP_FAIL(TITOP_E_NULL, "path is NULL");
  return titop__fem_read_set_file(__func__, path, read_dmig, NULL, out);
}

titop_status titop_fem_read_dmig_named(const char *path, const char *name, titop_spmat **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!path || !name) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !path ? "path" : "name");
  return titop__fem_read_named_file(__func__, path, read_dmig, name, out);
}
