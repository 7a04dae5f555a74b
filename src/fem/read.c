/* read.c -- one FE matrix from a file of any supported format, the format given, taken from
 * the extension or recognised from the content (titop_fem_read). Shared by the spec's "fem"
 * bodies and the `titop fem` command, so both accept the same files in the same way.
 */
#include <stdio.h>
#include <string.h>

#include "titop/fem.h"
#include "err.h"

/* Algorithmic constants */
#define SNIFF_BYTES 4096 /* the head of a file read to recognise its format */

static const struct {
  const char *ext, *fmt;
} EXT_FMT[] = {{".mtx", "mtx"},  {".rsa", "hb"},    {".rb", "hb"},    {".hb", "hb"},   {".op4", "op4"},
               {".pch", "dmig"}, {".dmig", "dmig"}, {".bdf", "dmig"}, {".dat", "dmig"}};

/* The format of a file from its head: Matrix Market banner; a DMIG card; a binary OUTPUT4
 * (a non-text byte); a Harwell-Boeing header (type code such as RSA at the start of line 3);
 * else a text OUTPUT4 file. NULL when the file cannot be read. */
static const char *sniff(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  char head[SNIFF_BYTES + 1];
  size_t n = fread(head, 1, SNIFF_BYTES, f);
  fclose(f);
  head[n] = '\0';
  if (strncmp(head, "%%MatrixMarket", 14) == 0) return "mtx";
  for (size_t i = 0; i < n; i++)
    if (head[i] == '\0' || ((unsigned char)head[i] < 9) || ((unsigned char)head[i] > 13 && (unsigned char)head[i] < 32))
      return "op4"; /* binary */
  if (strstr(head, "DMIG")) return "dmig";
  const char *l3 = head;
  for (int k = 0; k < 2 && l3; k++) {
    l3 = strchr(l3, '\n');
    if (l3) l3++;
  }
  if (l3 && strchr("RCP", l3[0]) && strchr("SUHZR", l3[1]) && l3[2] == 'A') return "hb";
  return "op4";
}

titop_status titop_fem_read(const char *path, const char *format, const char *name, titop_spmat **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!path) TITOP_FAIL(TITOP_E_NULL, "path is NULL");
  const char *fmt = format;
  if (!fmt) {
    const char *ext = strrchr(path, '.');
    for (size_t k = 0; ext && k < sizeof EXT_FMT / sizeof EXT_FMT[0]; k++)
      if (strcmp(ext, EXT_FMT[k].ext) == 0) fmt = EXT_FMT[k].fmt;
  }
  if (!fmt && !(fmt = sniff(path))) TITOP_FAIL(TITOP_E_IO, "%s: cannot be opened", path);
  int named = strcmp(fmt, "op4") == 0 || strcmp(fmt, "dmig") == 0;
  if (!named && strcmp(fmt, "mtx") != 0 && strcmp(fmt, "hb") != 0)
    TITOP_FAIL(TITOP_E_ARG, "format '%s': one of mtx, hb, op4, dmig", fmt);
  if (!named && name) TITOP_FAIL(TITOP_E_ARG, "%s: a %s file holds one matrix, no name '%s' to choose", path, fmt, name);
  titop_status st;
  if (!named)
    st = strcmp(fmt, "mtx") == 0 ? titop_fem_read_mtx(path, out) : titop_fem_read_hb(path, out);
  else if (name)
    st = strcmp(fmt, "op4") == 0 ? titop_fem_read_op4_named(path, name, out) : titop_fem_read_dmig_named(path, name, out);
  else { /* the file's only matrix */
    titop_fem_matset *set = NULL;
    st = strcmp(fmt, "op4") == 0 ? titop_fem_read_op4(path, &set) : titop_fem_read_dmig(path, &set);
    size_t n = titop_fem_matset_count(set);
    if (st >= 0 && n != 1) {
      char names[256] = "";
      for (size_t k = 0; k < n && strlen(names) < 200; k++)
        snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", k ? ", " : "", titop_fem_matset_name(set, k));
      st = titop__err_set(TITOP_E_ARG, __func__, "%s holds %zu matrices (%s): name the one to read", path, n, names);
    }
    if (st >= 0) st = titop_fem_matset_take(set, titop_fem_matset_name(set, 0), out);
    titop_fem_matset_free(set);
  }
  return st;
}
