/* spec_modal.c -- flexible bodies of a spec: modal data inline or from files ("flexible"),
 * from the library's FE beam ("beam") or from an FE model reduced by Craig-Bampton ("fem");
 * uncertain frequencies and damping ratios (docs/spec.md section 4).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "titop/elements.h"
#include "err.h"
#include "elements/elements_internal.h"
#include "spec_internal.h"

/* ---- flexible bodies --------------------------------------------------------------------- */

/* Frequencies as quantities: "frequency_uncertainty" makes the first modes parameters
 * <name>1.. centred on the data (rad/s, +-percent), shared by every body naming them. */
static titop_status frequencies(titop_spec *s, const cJSON *o, const double *omega, size_t nk, spec_path *p,
                                titop_qty *q, size_t *par_index) {
  const cJSON *fu = spec__field(o, "frequency_uncertainty");
  for (size_t k = 0; k < nk; k++) q[k] = titop_qty_num(omega[k]);
  if (!fu) return TITOP_OK;
  size_t l = spec__path_key(p, "frequency_uncertainty");
  const char *name = spec__field(fu, "name")->valuestring;
  double pct = 0.0, nm = (double)nk;
  titop_status st = spec__num_field(s, fu, "percent", 0.0, p, &pct);
  if (st >= 0) st = spec__num_field(s, fu, "modes", (double)nk, p, &nm);
  if (st >= 0 && !(pct > 0.0 && pct < 100.0)) {
    size_t lp = spec__path_key(p, "percent");
    st = spec__fail(s, p, TITOP_E_RANGE, "%g must be in (0, 100): a frequency must stay > 0", pct);
    spec__path_pop(p, lp);
  }
  if (st >= 0 && nm > (double)nk) {
    size_t lp = spec__path_key(p, "modes");
    st = spec__fail(s, p, TITOP_E_DIM, "%g modes made uncertain, but the body keeps %zu", nm, nk);
    spec__path_pop(p, lp);
  }
  for (size_t k = 0; st >= 0 && k < (size_t)nm; k++) {
    char pname[96];
    snprintf(pname, sizeof pname, "%s%zu", name, k + 1);
    titop_param par;
    memset(&par, 0, sizeof par);
    par.name = pname;
    par.unit = "rad/s";
    par.nominal = omega[k];
    par.lo = omega[k] * (1.0 - pct / 100.0);
    par.hi = omega[k] * (1.0 + pct / 100.0);
    st = spec__add_param(s, &par, p);
    par_index[k] = (size_t)spec__find_param(s, pname);
  }
  for (size_t k = 0; st >= 0 && k < (size_t)nm; k++) q[k] = titop_qty_par(s->params[par_index[k]]);
  spec__path_pop(p, l);
  return st;
}

/* Damping ratios: one quantity for all modes or one per mode, each >= 0. */
static titop_status dampings(titop_spec *s, const cJSON *o, const char *key, size_t nk, spec_path *p, spec_store *a,
                             titop_qty *xi) {
  if (!spec__field(o, key)) {
    for (size_t k = 0; k < nk; k++) xi[k] = titop_qty_num(0.0);
    return TITOP_OK;
  }
  size_t n = 0;
  titop_status st = spec__qvec_field(s, o, key, 0, 0, nk ? nk : 1, p, a, xi, &n);
  if (st < 0) return st;
  if (n == 1)
    for (size_t k = 1; k < nk; k++) xi[k] = xi[0];
  else if (n != nk) {
    size_t l = spec__path_key(p, key);
    st = spec__fail(s, p, TITOP_E_DIM, "%zu damping ratios for %zu modes: give one, or one per mode", n, nk);
    spec__path_pop(p, l);
    return st;
  }
  for (size_t k = 0; k < nk && st >= 0; k++) {
    size_t l = spec__path_key(p, key);
    if (n > 1) spec__path_index(p, k);
    st = spec__sign_check(s, &xi[k], 0, p, NULL);
    spec__path_pop(p, l);
  }
  return st;
}

titop_status spec__make_flexible(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_body **out) {
  const cJSON *o = b->node, *modes = spec__field(o, "modes");
  titop_flex_spec *fsp = &b->elem.flex;
#define fs (*fsp)
  titop_status st = TITOP_OK;
  double *dp = NULL, *lp = NULL, *phi = NULL, *om = NULL;
  titop_qty *qom = NULL, *qxi = NULL;
  size_t *pidx = NULL, nr, nc;
  if ((st = spec__vec_field(s, o, "parent_point", 3, (const double[3]){0, 0, 0}, p, fs.parent)) < 0) return st;
  const cJSON *mm = spec__field(o, "mass_matrix");
  if (!!mm == !!spec__field(o, "mass")) return spec__fail(s, p, TITOP_E_SPEC, "give exactly one of mass (with cog, inertia) and mass_matrix");
  if (mm) {
    size_t l = spec__path_key(p, "mass_matrix");
    st = spec__matrix(s, mm, 6, 6, p, &dp, &nr, &nc);
    spec__path_pop(p, l);
    if (st < 0) return st;
    if (spec__field(o, "cog") || spec__field(o, "inertia")) {
      free(dp);
      return spec__fail(s, p, TITOP_E_SPEC, "cog and inertia go with mass, not with mass_matrix");
    }
    fs.dp = dp;
  } else {
    if ((st = spec__qty_field(s, o, "mass", NULL, p, a, &fs.mass)) >= 0) st = spec__sign_check(s, &fs.mass, 1, p, "mass");
    if (st >= 0) st = spec__qvec3_field(s, o, "cog", p, a, fs.cog);
    if (st >= 0) st = spec__inertia_field(s, o, "inertia", 0, p, a, fs.inertia);
    if (st < 0) return st;
  }
  size_t l0 = spec__path_key(p, "modes");
  const cJSON *w = spec__field(modes, "omega"), *f = spec__field(modes, "freq");
  size_t nm = 0;
  if (!!w == !!f) st = spec__fail(s, p, TITOP_E_SPEC, "give exactly one of omega (rad/s) and freq (Hz)");
  const cJSON *wn = w ? w : f;
  size_t cap = cJSON_IsArray(wn) ? (size_t)cJSON_GetArraySize(wn) : 100000;
  if (st >= 0) st = titop__calloc(cap, sizeof *qom, &qom) < 0 ? spec__fail(s, p, TITOP_E_NOMEM, "out of memory") : TITOP_OK;
  if (st >= 0) st = spec__qvec_field(s, modes, w ? "omega" : "freq", 0, 0, cap, p, a, qom, &nm);
  if (st >= 0 && nm == 0) st = spec__fail(s, p, TITOP_E_SPEC, "no modes: use a rigid body instead");
  if (st >= 0 && f) /* Hz to rad/s: 2 pi f, an exact scaling of a parameter */
    for (size_t k = 0; k < nm && st >= 0; k++) {
      if (!qom[k].par && !qom[k].expr) {
        qom[k].value *= 2.0 * 3.14159265358979323846;
        continue;
      }
      titop_lft *src = NULL, *r = NULL;
      if (qom[k].par)
        st = titop_lft_new_param(qom[k].par, &src);
      else
        st = titop_lft_copy(qom[k].expr, &src);
      if (st >= 0) st = titop_lft_scale(src, 2.0 * 3.14159265358979323846, &r);
      titop_lft_free(src);
      if (st < 0) {
        st = spec__wrap(s, p, st);
        break;
      }
      if ((st = spec__keep_lft(s, p, a, r)) < 0) break;
      qom[k] = titop_qty_expr(r);
    }
  for (size_t k = 0; k < nm && st >= 0; k++) {
    size_t l = spec__path_key(p, w ? "omega" : "freq");
    spec__path_index(p, k);
    st = spec__sign_check(s, &qom[k], 1, p, NULL);
    spec__path_pop(p, l);
  }
  size_t keep = nm;
  if (st >= 0 && spec__field(modes, "keep")) {
    double kk;
    st = spec__num_field(s, modes, "keep", 0.0, p, &kk);
    if (st >= 0 && (kk < 1 || kk > (double)nm)) {
      size_t l = spec__path_key(p, "keep");
      st = spec__fail(s, p, TITOP_E_DIM, "keep = %g: between 1 and the %zu modes given", kk, nm);
      spec__path_pop(p, l);
    }
    keep = (size_t)kk;
  }
  /* participation factors: nm x 6 */
  if (st >= 0) {
    size_t l = spec__path_key(p, "participation");
    st = spec__matrix(s, spec__field(modes, "participation"), nm, 6, p, &lp, &nr, &nc);
    spec__path_pop(p, l);
  }
  /* mode shapes: one nm x 6 matrix per child port, every port */
  const cJSON *shapes = spec__field(modes, "shapes");
  for (const cJSON *c = shapes ? shapes->child : NULL; c && st >= 0; c = c->next) {
    int known = 0;
    for (size_t k = 0; k < b->nports; k++) known = known || strcmp(b->port_names[k], c->string) == 0;
    if (!known) {
      size_t l = spec__path_key(p, "shapes");
      spec__path_key(p, c->string);
      st = spec__fail(s, p, TITOP_E_UNKNOWN_NAME, "'%s' is not a port of body '%s'", c->string, b->name);
      spec__path_pop(p, l);
    }
  }
  if (st >= 0 && b->nports)
    st = titop__calloc(6 * b->nports * nm, sizeof *phi, &phi) < 0 ? spec__fail(s, p, TITOP_E_NOMEM, "out of memory") : TITOP_OK;
  for (size_t k = 0; k < b->nports && st >= 0; k++) {
    const cJSON *sh = shapes ? spec__field(shapes, b->port_names[k]) : NULL;
    if (!sh) {
      st = spec__fail(s, p, TITOP_E_SPEC, "no mode shapes for port '%s' (modes.shapes.%s: %zu x 6)", b->port_names[k],
                      b->port_names[k], nm);
      break;
    }
    double *m = NULL;
    size_t l = spec__path_key(p, "shapes");
    spec__path_key(p, b->port_names[k]);
    st = spec__matrix(s, sh, nm, 6, p, &m, &nr, &nc);
    spec__path_pop(p, l);
    for (size_t j = 0; st >= 0 && j < nm; j++) /* row j of the file: mode j at the port */
      for (size_t c = 0; c < 6; c++) phi[6 * k + c + 6 * b->nports * j] = m[j + nm * c];
    free(m);
  }
  if (st >= 0) st = titop__calloc(nm, sizeof *qxi, &qxi) < 0 ? spec__fail(s, p, TITOP_E_NOMEM, "out of memory") : TITOP_OK;
  if (st >= 0) st = dampings(s, modes, "damping", nm, p, a, qxi);
  spec__path_pop(p, l0);
  /* uncertain frequencies need numeric data */
  if (st >= 0 && spec__field(o, "frequency_uncertainty")) {
    st = titop__calloc(keep, sizeof *om, &om) < 0 ? spec__fail(s, p, TITOP_E_NOMEM, "out of memory") : TITOP_OK;
    if (st >= 0) st = titop__calloc(keep, sizeof *pidx, &pidx) < 0 ? spec__fail(s, p, TITOP_E_NOMEM, "out of memory") : TITOP_OK;
    for (size_t k = 0; st >= 0 && k < keep; k++) {
      if (qom[k].par || qom[k].expr) {
        size_t l = spec__path_key(p, "frequency_uncertainty");
        st = spec__fail(s, p, TITOP_E_SPEC, "mode %zu: the frequency is already a parameter expression", k + 1);
        spec__path_pop(p, l);
      }
      om[k] = qom[k].value;
    }
    if (st >= 0) st = frequencies(s, o, om, keep, p, qom, pidx);
  }
  fs.ports = spec__ports_of(b);
  fs.nmodes = nm;
  fs.nkeep = keep;
  fs.lp = lp;
  fs.phi = phi;
  fs.phi_rows = 6 * b->nports;
  fs.omega = qom;
  fs.xi = qxi;
  if (st >= 0) st = titop_body_new_flexible(b->name, &fs, out);
#undef fs
  /* the arrays the spec points into stay with the body (the simulator reads them) */
  void *const kept[] = {dp, lp, phi, qom, qxi};
  titop_status ks = spec__store_keep_all(s, p, a, sizeof kept / sizeof kept[0], kept);
  free(om);
  free(pidx);
  return st < 0 ? st : ks < 0 ? ks : st;
}

/* The modes a "beam" or "fem" body keeps: "keep" (the lowest n) or "select" (mode numbers,
 * 1 = lowest, ascending), out of nmax available; idx holds 0-based selected modes. */
typedef struct spec_pick {
  size_t keep; /* 0: all (or the selection) */
  size_t n;    /* selected modes (0: no "select") */
  size_t *idx;
} spec_pick;

static titop_status pick_read(titop_spec *s, const cJSON *o, size_t nmax, spec_path *p, spec_pick *pk) {
  const cJSON *sel = spec__field(o, "select");
  memset(pk, 0, sizeof *pk);
  if (sel && spec__field(o, "keep")) return spec__fail(s, p, TITOP_E_SPEC, "give at most one of keep and select");
  double kk = 0.0;
  titop_status st = spec__num_field(s, o, "keep", 0.0, p, &kk);
  if (st >= 0 && spec__field(o, "keep") && (kk < 1 || kk > (double)nmax)) {
    size_t l = spec__path_key(p, "keep");
    st = spec__fail(s, p, TITOP_E_DIM, "keep = %g: between 1 and the %zu modes available", kk, nmax);
    spec__path_pop(p, l);
  }
  pk->keep = (size_t)kk;
  if (st < 0 || !sel) return st;
  size_t n = (size_t)cJSON_GetArraySize(sel);
  if (n == 0) return spec__fail(s, p, TITOP_E_SPEC, "select lists no mode");
  double *v = NULL;
  if (titop__calloc(n, sizeof *v, &v) < 0 || titop__calloc(n, sizeof *pk->idx, &pk->idx) < 0) {
    free(v);
    return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  }
  st = spec__vec_field(s, o, "select", n, NULL, p, v);
  for (size_t k = 0; st >= 0 && k < n; k++) {
    if (v[k] != floor(v[k]) || v[k] < 1 || v[k] > (double)nmax || (k && v[k] <= v[k - 1])) {
      size_t l = spec__path_key(p, "select");
      spec__path_index(p, k);
      st = spec__fail(s, p, TITOP_E_SPEC, "%g: mode numbers are integers from 1 to %zu, ascending", v[k], nmax);
      spec__path_pop(p, l);
    }
    pk->idx[k] = (size_t)v[k] - 1; /* 1-based in the spec */
  }
  free(v);
  pk->n = n;
  return st;
}

/* Keep the picked modes of md: the selection, else the first "keep" (titop_modal_select). */
static titop_status pick_apply(titop_spec *s, const spec_pick *pk, spec_path *p, titop_modal *md) {
  titop_status st = TITOP_OK;
  if (pk->n)
    st = titop_modal_select(md, pk->n, pk->idx);
  else if (pk->keep && pk->keep < md->nmodes) {
    size_t *first = NULL;
    if (titop__calloc(pk->keep, sizeof *first, &first) < 0) return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
    for (size_t k = 0; k < pk->keep; k++) first[k] = k;
    st = titop_modal_select(md, pk->keep, first);
    free(first);
  }
  return st < 0 ? spec__wrap(s, p, st) : st;
}

/* The modal data md (taken over: kept with the body) as a flexible body: the frequencies
 * (numbers, or parameters with "frequency_uncertainty") and one damping quantity for all modes
 * ("damping", default 0), through titop_body_new_modal. Shared by "beam" and "fem". */
static titop_status finish_modal(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_modal *md,
                                 titop_body **out) {
  const cJSON *o = b->node;
  titop_status st = TITOP_OK;
  titop_qty *qom = NULL, *qxi = NULL;
  size_t *pidx = NULL, nk = md->nmodes;
  b->elem.modal = md;
  if (titop__calloc(nk, sizeof *qom, &qom) < 0 || titop__calloc(nk, sizeof *qxi, &qxi) < 0 ||
      titop__calloc(nk, sizeof *pidx, &pidx) < 0)
    st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  if (st >= 0) st = frequencies(s, o, md->omega, nk, p, qom, pidx);
  if (st >= 0) {
    titop_qty zeta = titop_qty_num(0.0);
    st = spec__qty_field(s, o, "damping", &zeta, p, a, &qxi[0]);
    if (st >= 0) st = spec__sign_check(s, &qxi[0], 0, p, "damping");
    for (size_t k = 1; k < nk; k++) qxi[k] = qxi[0];
  }
  if (st >= 0) st = titop_body_new_modal(b->name, md, 0, qom, qxi, out);
  b->elem.omega = qom;
  b->elem.xi = qxi;
  void *const kept[] = {qom, qxi};
  titop_status ks = spec__store_keep_all(s, p, a, sizeof kept / sizeof kept[0], kept);
  free(pidx);
  return st < 0 ? st : ks < 0 ? ks : st;
}

titop_status spec__make_beam(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_body **out) {
  const cJSON *o = b->node;
  titop_beam_spec *bsp = &b->elem.beam;
#define bs (*bsp)
  titop_status st = TITOP_OK;
  struct {
    const char *key;
    double *v;
  } nums[] = {{"length", &bs.length}, {"young", &bs.young}, {"shear", &bs.shear}, {"density", &bs.density},
              {"area", &bs.area},     {"iy", &bs.iy},       {"iz", &bs.iz},       {"torsion", &bs.torsion},
              {"polar", &bs.polar}};
  for (size_t k = 0; k < sizeof nums / sizeof nums[0] && st >= 0; k++) {
    st = spec__num_field(s, o, nums[k].key, 0.0, p, nums[k].v);
    if (st >= 0 && !(strcmp(nums[k].key, "polar") == 0 ? *nums[k].v >= 0.0 : *nums[k].v > 0.0)) {
      size_t l = spec__path_key(p, nums[k].key);
      st = spec__fail(s, p, TITOP_E_RANGE, "%g must be %s 0", *nums[k].v, strcmp(nums[k].key, "polar") ? ">" : ">=");
      spec__path_pop(p, l);
    }
  }
  double ne = 0.0, keep = 0.0;
  if (st >= 0) st = spec__num_field(s, o, "elements", 0.0, p, &ne);
  if (st >= 0 && ne < 1) {
    size_t l = spec__path_key(p, "elements");
    st = spec__fail(s, p, TITOP_E_RANGE, "at least 1 element");
    spec__path_pop(p, l);
  }
  if (st >= 0) st = spec__num_field(s, o, "keep", 0.0, p, &keep);
  bs.nelem = (size_t)ne;
  bs.nkeep = (size_t)keep;
  bs.ports = spec__ports_of(b);
  const cJSON *lum = spec__field(o, "lumped");
  titop_beam_lumped *lm = NULL;
  size_t nl = lum ? (size_t)cJSON_GetArraySize(lum) : 0;
  if (st >= 0 && nl) st = titop__calloc(nl, sizeof *lm, &lm) < 0 ? spec__fail(s, p, TITOP_E_NOMEM, "out of memory") : TITOP_OK;
  size_t i = 0;
  for (const cJSON *c = lum ? lum->child : NULL; c && st >= 0; c = c->next, i++) {
    size_t l = spec__path_key(p, "lumped");
    spec__path_index(p, i);
    st = spec__num_field(s, c, "position", 0.0, p, &lm[i].x);
    if (st >= 0) st = spec__num_field(s, c, "mass", 0.0, p, &lm[i].mass);
    if (st >= 0) st = spec__vec_field(s, c, "offset", 3, (const double[3]){0, 0, 0}, p, lm[i].offset);
    const cJSON *ji = spec__field(c, "inertia");
    if (st >= 0 && ji) {
      size_t n3 = (size_t)cJSON_GetArraySize(ji);
      st = spec__vec_field(s, c, "inertia", n3, NULL, p, lm[i].inertia);
    }
    spec__path_pop(p, l);
  }
  bs.nlumped = nl;
  bs.lumped = lm;
  titop_modal *md = NULL;
  spec_pick pk;
  if (st >= 0) st = pick_read(s, o, 6 * bs.nelem, p, &pk);
  if (st >= 0 && pk.n) bs.nkeep = pk.idx[pk.n - 1] + 1;
  if (st >= 0) {
    st = titop_beam_modal(b->name, &bs, &md);
    if (st < 0) st = spec__wrap(s, p, st);
  }
  if (st >= 0) st = pick_apply(s, &pk, p, md);
  free(pk.idx);
#undef bs
  titop_status ks = spec__store_keep(s, p, a, lm);
  if (st < 0 || ks < 0) {
    titop_modal_free(md);
    return st < 0 ? st : ks;
  }
  return finish_modal(s, b, p, a, md, out);
}

/* ---- "fem": an FE model reduced by Craig-Bampton ------------------------------------------ */

/* The interface of one port (ties[name]): whole grids (no "component") and single DOFs tied
 * rigidly to the port point (titop_fem_port); 1-based DOFs checked against the n of K. The
 * arrays are kept in a (the port borrows them). */
static titop_status fem_port(titop_spec *s, const cJSON *ties, const char *name, const double point[3], size_t n,
                             spec_path *p, spec_store *a, titop_fem_port *fp) {
  memset(fp, 0, sizeof *fp);
  fp->name = name;
  memcpy(fp->point, point, sizeof fp->point);
  size_t l = spec__path_key(p, "ties");
  const cJSON *t = spec__field(ties, name);
  titop_status st = TITOP_OK;
  size_t nt = t ? (size_t)cJSON_GetArraySize(t) : 0;
  if (nt == 0) st = spec__fail(s, p, TITOP_E_SPEC, "port '%s' is tied to no DOF (ties.%s: [{dof, position}, ...])", name, name);
  size_t *ldof = NULL, *gdof = NULL;
  int *lcomp = NULL;
  double *lpos = NULL, *gpos = NULL;
  if (st >= 0 && (titop__calloc(nt, sizeof *ldof, &ldof) < 0 || titop__calloc(nt, sizeof *gdof, &gdof) < 0 ||
                  titop__calloc(nt, sizeof *lcomp, &lcomp) < 0 || titop__calloc(3 * nt, sizeof *lpos, &lpos) < 0 ||
                  titop__calloc(3 * nt, sizeof *gpos, &gpos) < 0))
    st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  if (st >= 0) spec__path_key(p, name);
  size_t i = 0;
  for (const cJSON *c = t ? t->child : NULL; c && st >= 0; c = c->next, i++) {
    size_t li = spec__path_index(p, i);
    double dof = 0.0, comp = 0.0, pos[3];
    int grid = !spec__field(c, "component");
    st = spec__num_field(s, c, "dof", 0.0, p, &dof);
    if (st >= 0 && !grid) st = spec__num_field(s, c, "component", 0.0, p, &comp);
    if (st >= 0) st = spec__vec_field(s, c, "position", 3, NULL, p, pos);
    if (st >= 0 && (dof < 1 || dof + (grid ? 5 : 0) > (double)n)) {
      size_t ld = spec__path_key(p, "dof");
      if (grid)
        st = spec__fail(s, p, TITOP_E_DIM, "%g: the grid's six DOFs %g..%g must lie in 1..%zu (the size of K)", dof, dof,
                        dof + 5, n);
      else
        st = spec__fail(s, p, TITOP_E_DIM, "%g: must lie in 1..%zu (the size of K)", dof, n);
      spec__path_pop(p, ld);
    }
    if (st >= 0 && !grid && (comp < 1 || comp > 6)) {
      size_t lc = spec__path_key(p, "component");
      st = spec__fail(s, p, TITOP_E_RANGE, "%g: 1..6 (u_x u_y u_z theta_x theta_y theta_z)", comp);
      spec__path_pop(p, lc);
    }
    if (st >= 0 && grid) {
      gdof[fp->ngrid] = (size_t)dof - 1;
      memcpy(gpos + 3 * fp->ngrid++, pos, sizeof pos);
    } else if (st >= 0) {
      ldof[fp->nleg] = (size_t)dof - 1;
      lcomp[fp->nleg] = (int)comp - 1;
      memcpy(lpos + 3 * fp->nleg++, pos, sizeof pos);
    }
    spec__path_pop(p, li);
  }
  spec__path_pop(p, l);
  fp->leg_dof = ldof;
  fp->leg_comp = lcomp;
  fp->leg_pos = lpos;
  fp->grid_dof0 = gdof;
  fp->grid_pos = gpos;
  void *const kept[] = {ldof, gdof, lcomp, lpos, gpos};
  titop_status ks = spec__store_keep_all(s, p, a, sizeof kept / sizeof kept[0], kept);
  return st < 0 ? st : ks;
}

/* The clamped-at-P modal data of a Craig-Bampton model as a titop_modal record (caller frees). */
static titop_status fem_modal(titop_spec *s, const spec_body *b, const titop_cb_flex *f, const double parent[3],
                              spec_path *p, titop_modal **out) {
  size_t nm = 0, np = b->nports;
  const double *dp, *lp, *phi, *om;
  titop_cb_flex_get(f, &nm, &dp, &lp, &phi, &om);
  titop_modal *md = NULL;
  if (titop__calloc(1, sizeof *md, &md) < 0) return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  md->nmodes = nm;
  md->nports = np;
  memcpy(md->dp, dp, sizeof md->dp);
  memcpy(md->parent, parent, sizeof md->parent);
  int bad = titop__calloc(nm, sizeof *md->omega, &md->omega) < 0 || titop__calloc(6 * nm, sizeof *md->lp, &md->lp) < 0 ||
            titop__calloc(6 * np * nm + 1, sizeof *md->phi, &md->phi) < 0 ||
            titop__calloc(3 * np + 1, sizeof *md->points, &md->points) < 0 ||
            titop__calloc(np + 1, sizeof *md->port_names, &md->port_names) < 0;
  for (size_t k = 0; !bad && k < np; k++) bad = titop__strdup(b->port_names[k], &md->port_names[k]) < 0;
  if (bad) {
    titop_modal_free(md);
    return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  }
  memcpy(md->omega, om, nm * sizeof *om);
  memcpy(md->lp, lp, 6 * nm * sizeof *lp);
  if (np) memcpy(md->phi, phi, 6 * np * nm * sizeof *phi);
  if (np) memcpy(md->points, b->port_points, 3 * np * sizeof *md->points);
  *out = md;
  return TITOP_OK;
}

titop_status spec__make_fem(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_body **out) {
  const cJSON *o = b->node, *ties = spec__field(o, "ties");
  titop_status st = TITOP_OK;
  titop_spmat *k = NULL, *m = NULL;
  titop_fem_port *fp = NULL;
  titop_cb *cb = NULL;
  titop_cb_flex *fl = NULL;
  titop_modal *md = NULL;
  spec_pick pk = {0, 0, NULL};
  double parent[3], nq = 20.0;
  size_t n = 0, nn = 0, np = b->nports;
  titop_cb_opts opts; /* first: a library call resets the error message */
  titop_cb_defaults(&opts);
  if ((st = spec__vec_field(s, o, "parent_point", 3, (const double[3]){0, 0, 0}, p, parent)) < 0) return st;
  size_t l = spec__path_key(p, "stiffness");
  st = spec__fe_matrix(s, spec__field(o, "stiffness"), p, &k);
  spec__path_pop(p, l);
  if (st >= 0) {
    l = spec__path_key(p, "mass");
    st = spec__fe_matrix(s, spec__field(o, "mass"), p, &m);
    spec__path_pop(p, l);
  }
  if (st >= 0) {
    titop_spmat_dims(k, &n, NULL, NULL);
    titop_spmat_dims(m, &nn, NULL, NULL);
    if (nn != n) st = spec__fail(s, p, TITOP_E_DIM, "stiffness is %zu x %zu but mass is %zu x %zu", n, n, nn, nn);
  }
  /* ties: "P" (the parent port) and every child port, nothing else */
  for (size_t j = 0; j < np && st >= 0; j++)
    if (strcmp(b->port_names[j], "P") == 0)
      st = spec__fail(s, p, TITOP_E_SPEC, "a child port named 'P' clashes with the parent port's ties (ties.P)");
  for (const cJSON *c = ties ? ties->child : NULL; c && st >= 0; c = c->next) {
    int known = strcmp(c->string, "P") == 0;
    for (size_t j = 0; j < np; j++) known = known || strcmp(b->port_names[j], c->string) == 0;
    if (!known) {
      l = spec__path_key(p, "ties");
      spec__path_key(p, c->string);
      st = spec__fail(s, p, TITOP_E_UNKNOWN_NAME, "'%s' is neither P nor a port of body '%s'", c->string, b->name);
      spec__path_pop(p, l);
    }
  }
  if (st >= 0 && titop__calloc(np + 1, sizeof *fp, &fp) < 0) st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  if (st >= 0) st = fem_port(s, ties, "P", parent, n, p, a, &fp[0]);
  for (size_t j = 0; j < np && st >= 0; j++)
    st = fem_port(s, ties, b->port_names[j], b->port_points + 3 * j, n, p, a, &fp[j + 1]);
  /* the reduction: every port a boundary, P clamped, the children released */
  if (st >= 0) st = spec__num_field(s, o, "fem_modes", 20.0, p, &nq);
  if (st >= 0 && nq < 1) {
    l = spec__path_key(p, "fem_modes");
    st = spec__fail(s, p, TITOP_E_RANGE, "%g: at least 1 fixed-interface mode", nq);
    spec__path_pop(p, l);
  }
  opts.nmodes = (size_t)nq;
  const cJSON *meth = spec__field(o, "method");
  if (meth) opts.method = strcmp(meth->valuestring, "dense") == 0 ? TITOP_CB_DENSE
                          : strcmp(meth->valuestring, "sparse") == 0 ? TITOP_CB_SPARSE : TITOP_CB_AUTO;
  if (st >= 0 && (st = titop_cb_new(k, m, NULL, 0, NULL, np + 1, fp, &opts, &cb)) < 0) st = spec__wrap(s, p, st);
  const char **children = NULL;
  if (st >= 0 && titop__calloc(np + 1, sizeof *children, &children) < 0) st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  for (size_t j = 0; j < np && st >= 0; j++) children[j] = b->port_names[j];
  if (st >= 0 && (st = titop_cb_flex_new(cb, "P", np, children, &fl)) < 0) st = spec__wrap(s, p, st);
  if (st >= 0) st = fem_modal(s, b, fl, parent, p, &md);
  if (st >= 0) st = pick_read(s, o, md->nmodes, p, &pk);
  if (st >= 0) st = pick_apply(s, &pk, p, md);
  free(pk.idx);
  free(children);
  free(fp);
  titop_cb_flex_free(fl);
  titop_cb_free(cb);
  titop_spmat_free(k);
  titop_spmat_free(m);
  if (st < 0) {
    titop_modal_free(md);
    return st;
  }
  return finish_modal(s, b, p, a, md, out);
}
