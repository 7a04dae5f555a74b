/* spcm_build.c -- the SPCM spacecraft built through the C API, element by element, and exported.
 *
 * Problem. The spacecraft of data/spcm.json (data/README.md gives the source of every value):
 * bus, two solar-array wings on SADMs sharing the array angle sigma_SA = tan(theta/4), HGA boom
 * with mechanism and dish, payload bench on a hexapod isolator with the telescope structure on
 * it, four reaction wheels in a pyramid on their own isolators, a sloshing tank, 12 thrusters,
 * a star tracker, two gyros, a fine guidance sensor, four tachometers and the telescope's line
 * of sight with its fast steering mirror. This program builds it with the library's functions
 * only (titop_param_*, titop_body_new_*, titop_beam_modal, titop_tree_*, titop_channels_*,
 * titop_optics_*, titop_lft_*) in the order docs/spec.md section 7 describes,
 * with the numbers the spec computes (the same expressions, evaluated the same way), and
 * writes the model with titop_io_write_mat.
 * Check. The same spacecraft read from data/spcm.json by titop_spec_build must give the same
 * model, entry for entry (==) in M = [A B; C D] with Delta, the same channel and block names:
 * the spec is a faithful front end of the C API. tests/io/test_io_spec_api.py compares this
 * program's file with `titop build data/spcm.json` and with the Python binding's build.
 * Usage: spcm_build [SPEC [OUT.mat]] (defaults: the source tree's data/spcm.json, no file).
 * Exit 0 when the two models agree, 1 otherwise.
 */
#include <fnmatch.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "titop/titop.h"
#include "titop/channels.h"
#include "titop/io.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define RPM (PI / 30.0)

#define TRY(call)                                                                            \
  do {                                                                                       \
    titop_status st_ = (call);                                                               \
    if (st_ < 0) {                                                                           \
      fprintf(stderr, "%s failed: %s: %s\n", #call, titop_status_name(st_), titop_errmsg()); \
      exit(2);                                                                               \
    }                                                                                        \
  } while (0)

/* ---- parameters, as the spec's "parameters" section defines them ------------------------ */

enum { P_MB, P_JXX, P_JYY, P_JZZ, P_JXY, P_JXZ, P_JYZ, P_CX, P_CY, P_CZ, P_SIG, P_KSADM, P_JM, P_MBENCH, P_JBX,
       P_JBY, P_JBZ, P_KISO, P_KR, P_KA, P_JRW, P_W1, P_W2, P_W3, P_W4, P_S1, P_S2, P_S3, P_S4, P_S5, P_S6, NPAR };
static titop_param par[NPAR];
static titop_param p_sa[6], p_hga[6], p_tel[5]; /* frequency parameters, from the FE data */

static void percent(titop_param *p, const char *name, double nom, double pct, const char *unit) {
  double h = fabs(nom) * pct / 100.0; /* the spec's "percent" */
  TRY(titop_param_init_range(p, name, nom, nom - h, nom + h));
  p->unit = unit;
}

static void delta(titop_param *p, const char *name, double nom, double h, const char *unit) {
  TRY(titop_param_init_range(p, name, nom, nom - h, nom + h));
  p->unit = unit;
}

static void make_params(void) {
  const double a = 2.0, b = 2.2, c = 2.8;
  percent(&par[P_MB], "m_B", 1300, 10, "kg");
  percent(&par[P_JXX], "J_B_xx", 1300.0 / 12 * (pow(b, 2) + pow(c, 2)), 15, "kg m^2");
  percent(&par[P_JYY], "J_B_yy", 1300.0 / 12 * (pow(a, 2) + pow(c, 2)), 15, "kg m^2");
  percent(&par[P_JZZ], "J_B_zz", 1300.0 / 12 * (pow(a, 2) + pow(b, 2)), 15, "kg m^2");
  delta(&par[P_JXY], "J_B_xy", 0, 20, "kg m^2");
  delta(&par[P_JXZ], "J_B_xz", 0, 20, "kg m^2");
  delta(&par[P_JYZ], "J_B_yz", 0, 20, "kg m^2");
  delta(&par[P_CX], "cog_B_x", 0, 0.01, "m");
  delta(&par[P_CY], "cog_B_y", 0, 0.01, "m");
  delta(&par[P_CZ], "cog_B_z", 0, 0.02, "m");
  TRY(titop_param_init_range(&par[P_SIG], "sigma_SA", 0, -1, 1));
  par[P_SIG].kind = TITOP_PARAM_VARYING;
  percent(&par[P_KSADM], "k_SADM", 15800, 20, "N m/rad");
  percent(&par[P_JM], "J_m_SADM", 2e-5, 50, "kg m^2");
  percent(&par[P_MBENCH], "m_bench", 150, 5, "kg");
  percent(&par[P_JBX], "J_bench_xx", 25.6, 10, "kg m^2");
  percent(&par[P_JBY], "J_bench_yy", 25.6, 10, "kg m^2");
  percent(&par[P_JBZ], "J_bench_zz", 49.0, 10, "kg m^2");
  percent(&par[P_KISO], "k_iso", 5.0e5, 20, "N/m");
  percent(&par[P_KR], "k_RW_r", 5.0e4, 20, "N/m");
  percent(&par[P_KA], "k_RW_a", 1.5e5, 20, "N/m");
  percent(&par[P_JRW], "J_RW", 0.0796, 5, "kg m^2");
  const char *sp[4] = {"RW1_speed", "RW2_speed", "RW3_speed", "RW4_speed"};
  for (int i = 0; i < 4; i++) {
    TRY(titop_param_init_range(&par[P_W1 + i], sp[i], (i % 2 ? 1000.0 : -1000.0) * RPM, -4000 * RPM, 4000 * RPM));
    par[P_W1 + i].kind = TITOP_PARAM_VARYING;
    par[P_W1 + i].unit = "rad/s";
  }
  const char *sl[6] = {"Slosh_m1", "Slosh_m2", "Slosh_m3", "Slosh_m4", "Slosh_m5", "Slosh_m6"};
  const double sm[6] = {111.1, 111.1, 2.79, 2.79, 0.71, 0.71};
  for (int i = 0; i < 6; i++) percent(&par[P_S1 + i], sl[i], sm[i], 20, "kg");
}

/* R = A B, summed as the spec's rotation product (so every rounding is the same). */
static void mul3(const double *a, const double *b, double *r) {
  double t[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) t[i + 3 * j] = a[i] * b[3 * j] + a[i + 3] * b[1 + 3 * j] + a[i + 6] * b[2 + 3 * j];
  memcpy(r, t, sizeof t);
}

static const double EYE[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};

/* An axis-angle rotation as the spec evaluates {"axis", "angle"}: I R. */
static void axis_angle(double x, double y, double z, double th, double *r) {
  double ax[3] = {x, y, z}, ri[9], nn = sqrt(x * x + y * y + z * z);
  for (int k = 0; k < 3; k++) ax[k] /= nn;
  TRY(titop_geom_rot_axis(ax, th, ri));
  mul3(EYE, ri, r);
}

/* A dcm given by rows, stored column-major. */
static void rows3(const double m[3][3], double *r) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) r[i + 3 * j] = m[i][j];
}

/* ---- bodies ---------------------------------------------------------------------------------- */

static titop_body *make_bus(void) {
  static const char *const names[24] = {"sa1", "sa2", "hga", "iso", "rw1", "rw2", "rw3", "rw4", "tank", "STR", "GYRc",
                                        "GYRf", "THR1", "THR2", "THR3", "THR4", "THR5", "THR6", "THR7", "THR8",
                                        "THR9", "THR10", "THR11", "THR12"};
  /* declared ports, then the ports the spec creates for the sensors and thrusters on the bus */
  static const double pts[72] = {0, 1.6, 0,    0, -1.6, 0,   -1.0, 0, -1.0, 0, 0, 1.4,     0.45, 0.45, -0.9,
                                 -0.45, 0.45, -0.9, -0.45, -0.45, -0.9, 0.45, -0.45, -0.9, 0, 0, -0.3,
                                 0.9, 0.9, 1.4, 0.2, 0, 0.5, -0.2, 0, 0.5,
                                 -1.0, 1.1, 0,  -1.0, -1.1, 0, 1.0, 1.1, 0,  1.0, -1.1, 0,  0, -1.1, 1.4, 0, -1.1, -1.4,
                                 0, 1.1, 1.4,   0, 1.1, -1.4,  1.0, 0, -1.4, -1.0, 0, -1.4, 1.0, 0, 1.4,  -1.0, 0, 1.4};
  titop_rigid_spec s;
  memset(&s, 0, sizeof s);
  s.mass = titop_qty_par(&par[P_MB]);
  for (int k = 0; k < 3; k++) {
    s.cog[k] = titop_qty_par(&par[P_CX + k]);
    s.inertia[k] = titop_qty_par(&par[P_JXX + k]);
    s.inertia[3 + k] = titop_qty_par(&par[P_JXY + k]);
  }
  s.ports.n = 24;
  s.ports.names = names;
  s.ports.points = pts;
  titop_body *b = NULL;
  TRY(titop_body_new_rigid("bus", &s, &b));
  return b;
}

/* A beam's modal data with uncertain frequencies (the spec's "frequency_uncertainty"). */
static titop_body *beam_body(const char *name, const titop_beam_spec *bs, const size_t *pick, size_t npick,
                             titop_param *fp, const char *fpname, size_t nfp, int fresh, double xi) {
  titop_modal *md = NULL;
  TRY(titop_beam_modal(name, bs, &md));
  if (pick) TRY(titop_modal_select(md, npick, pick));
  titop_qty om[16], qx[16];
  for (size_t k = 0; k < md->nmodes; k++) {
    om[k] = titop_qty_num(md->omega[k]);
    qx[k] = titop_qty_num(xi);
  }
  for (size_t k = 0; k < nfp; k++) {
    if (fresh) {
      static char pnames[3][8][32];
      static int slot = 0;
      char *pn = pnames[slot / 8][slot % 8];
      slot++;
      snprintf(pn, 32, "%s%zu", fpname, k + 1);
      memset(&fp[k], 0, sizeof fp[k]);
      fp[k].name = pn;
      fp[k].unit = "rad/s";
      fp[k].nominal = md->omega[k];
      fp[k].lo = md->omega[k] * (1.0 - 10 / 100.0);
      fp[k].hi = md->omega[k] * (1.0 + 10 / 100.0);
    }
    om[k] = titop_qty_par(&fp[k]);
  }
  titop_body *b = NULL;
  TRY(titop_body_new_modal(name, md, 0, om, qx, &b));
  titop_modal_free(md);
  return b;
}

static titop_body *make_wing(const char *name, const double dcm_rows[3][3], int first) {
  const double e = 70e9, nu = 0.35, b = 2.2, t = 0.04;
  titop_beam_spec bs;
  memset(&bs, 0, sizeof bs);
  bs.length = 3 * 4.143;
  bs.nelem = 60;
  bs.young = e;
  bs.shear = e / (2 * (1 + nu));
  bs.density = 43.2 / (4.143 * b * t);
  bs.area = b * t;
  bs.iy = b * pow(t, 3) / (12 * (1 - pow(nu, 2)));
  bs.iz = t * pow(b, 3) / 12;
  bs.torsion = b * pow(t, 3) / 3;
  bs.polar = (b * pow(t, 3) + t * pow(b, 3)) / 12;
  bs.nkeep = 8; /* "select": [1, 2, 3, 4, 5, 8] */
  const size_t pick[6] = {0, 1, 2, 3, 4, 7};
  titop_body *beam = beam_body(name, &bs, pick, 6, p_sa, "SA_w", 6, first, 0.003);
  double mount[9];
  rows3(dcm_rows, mount);
  titop_joint_spec js;
  memset(&js, 0, sizeof js);
  js.axis[0] = 1.0;
  js.mount = mount;
  js.sigma = &par[P_SIG];
  js.mode = TITOP_JOINT_TORQUE;
  js.stiffness = titop_qty_par(&par[P_KSADM]);
  js.damping = titop_qty_num(18);
  js.inertia = titop_qty_num(0.0);
  js.motor_inertia = titop_qty_par(&par[P_JM]);
  js.gear_ratio = 160;
  js.disturbance = 1;
  titop_body *wing = NULL;
  TRY(titop_body_new_joint(beam, &js, &wing));
  titop_body_free(beam);
  return wing;
}

static titop_body *make_hga(void) {
  const double ro = 0.04, ri = 0.038, ih = PI / 4 * (pow(ro, 4) - pow(ri, 4));
  titop_beam_lumped lm[2];
  memset(lm, 0, sizeof lm);
  lm[0].x = 1.8;
  lm[0].mass = 5.0;
  lm[0].inertia[0] = lm[0].inertia[1] = lm[0].inertia[2] = 0.02;
  lm[1].x = 1.8;
  lm[1].mass = 6.0;
  lm[1].offset[0] = 0.2;
  lm[1].inertia[0] = 0.48;
  lm[1].inertia[1] = 0.24;
  lm[1].inertia[2] = 0.24;
  titop_beam_spec bs;
  memset(&bs, 0, sizeof bs);
  bs.length = 1.8;
  bs.nelem = 36;
  bs.young = 70e9;
  bs.shear = 26.9e9;
  bs.density = 2700;
  bs.area = PI * (pow(ro, 2) - pow(ri, 2));
  bs.iy = ih;
  bs.iz = ih;
  bs.torsion = 2 * ih;
  bs.nkeep = 6;
  bs.nlumped = 2;
  bs.lumped = lm;
  return beam_body("hga", &bs, NULL, 0, p_hga, "HGA_w", 6, 1, 0.003);
}

static titop_body *make_iso(void) {
  static const char *const names[2] = {"tel", "LOS"}; /* LOS: the telescope frame's port */
  static const double pts[6] = {0, 0, 0.5, 0, 0, 0.75};
  const double rb = 0.70, rt = 0.55, h = 0.30;
  const double ab[6] = {15 * DEG, 105 * DEG, 135 * DEG, 225 * DEG, 255 * DEG, 345 * DEG};
  const double at[6] = {45 * DEG, 75 * DEG, 165 * DEG, 195 * DEG, 285 * DEG, 315 * DEG};
  double dir[18], pt[18];
  titop_qty k[6], c[6];
  for (int j = 0; j < 6; j++) { /* the spec's hexapod: base (rb, ab, 0) to top (rt, at, h) */
    double bj[3] = {rb * cos(ab[j]), rb * sin(ab[j]), 0.0}, tj[3] = {rt * cos(at[j]), rt * sin(at[j]), h};
    double d[3] = {tj[0] - bj[0], tj[1] - bj[1], tj[2] - bj[2]}, nn = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int q = 0; q < 3; q++) {
      dir[3 * j + q] = d[q] / nn;
      pt[3 * j + q] = tj[q];
    }
    k[j] = titop_qty_par(&par[P_KISO]);
    c[j] = titop_qty_num(936);
  }
  titop_isolator_spec s;
  memset(&s, 0, sizeof s);
  s.center[2] = h;
  s.form = TITOP_ISO_STRUTS;
  s.nstruts = 6;
  s.strut_dir = dir;
  s.strut_pt = pt;
  s.strut_k = k;
  s.strut_c = c;
  s.mass = titop_qty_par(&par[P_MBENCH]);
  s.cog[0] = titop_qty_num(0), s.cog[1] = titop_qty_num(0), s.cog[2] = titop_qty_num(0.5);
  for (int q = 0; q < 3; q++) {
    s.inertia[q] = titop_qty_par(&par[P_JBX + q]);
    s.inertia[3 + q] = titop_qty_num(0.0);
  }
  s.ports.n = 2;
  s.ports.names = names;
  s.ports.points = pts;
  titop_body *b = NULL;
  TRY(titop_body_new_isolator("iso", &s, &b));
  return b;
}

static titop_body *make_tel(void) {
  static const char *const names[2] = {"m1", "m2"};
  static const double pts[6] = {0.25, 0, 0, 2.7, 0, 0};
  const double e = 70e9, a = 6.4e7 / e;
  titop_beam_lumped lm[2];
  memset(lm, 0, sizeof lm);
  lm[0].x = 0.25;
  lm[0].mass = 100;
  lm[0].inertia[0] = 21.1, lm[0].inertia[1] = 10.75, lm[0].inertia[2] = 10.75;
  lm[1].x = 2.7;
  lm[1].mass = 30;
  lm[1].inertia[0] = 1.84, lm[1].inertia[1] = 0.92, lm[1].inertia[2] = 0.92;
  titop_beam_spec bs;
  memset(&bs, 0, sizeof bs);
  bs.length = 2.7;
  bs.nelem = 54;
  bs.young = e;
  bs.shear = 26.9e9;
  bs.density = 170 / 2.7 / a;
  bs.area = a;
  bs.iy = 1.05 * 3.6e7 / e;
  bs.iz = 3.6e7 / e;
  bs.torsion = 1.5e7 / 26.9e9;
  bs.polar = pow(0.75, 2) * a;
  bs.nkeep = 5;
  bs.nlumped = 2;
  bs.lumped = lm;
  bs.ports.n = 2;
  bs.ports.names = names;
  bs.ports.points = pts;
  return beam_body("tel", &bs, NULL, 0, p_tel, "TEL_w", 5, 1, 0.005);
}

/* k_a r^2 / 2 as the spec evaluates "k_RW_a*rw_r^2/2": (k_a * 0.15^2) * (1/2). */
static titop_lft *rocking(void) {
  titop_lft *p = NULL, *s1 = NULL, *s2 = NULL;
  TRY(titop_lft_new_param(&par[P_KA], &p));
  TRY(titop_lft_scale(p, pow(0.15, 2), &s1));
  TRY(titop_lft_scale(s1, 1.0 / 2, &s2));
  titop_lft_free(p);
  titop_lft_free(s1);
  return s2;
}

static titop_body *make_rwiso(int i, titop_lft *rock[2]) {
  static const char *const names[1] = {"wheel"};
  static const double pts[3] = {0, 0, 0.02};
  titop_isolator_spec s;
  memset(&s, 0, sizeof s);
  s.center[2] = 0.02;
  s.form = TITOP_ISO_DIAG;
  rock[0] = rocking();
  rock[1] = rocking();
  s.k_diag[0] = titop_qty_par(&par[P_KR]);
  s.k_diag[1] = titop_qty_par(&par[P_KR]);
  s.k_diag[2] = titop_qty_par(&par[P_KA]);
  s.k_diag[3] = titop_qty_expr(rock[0]);
  s.k_diag[4] = titop_qty_expr(rock[1]);
  s.k_diag[5] = titop_qty_num(1e5);
  const double cr = 2 * 0.05 * sqrt(5e4 * 10.0), ca = 2 * 0.05 * sqrt(1.5e5 * 10.0);
  const double cd[6] = {cr, cr, ca, 1.0, 1.0, 6.3};
  for (int k = 0; k < 6; k++) s.c_diag[k] = titop_qty_num(cd[k]);
  s.mass = titop_qty_num(1.0);
  s.cog[0] = titop_qty_num(0), s.cog[1] = titop_qty_num(0), s.cog[2] = titop_qty_num(0.02);
  const double j[6] = {0.005, 0.005, 0.01, 0, 0, 0};
  for (int k = 0; k < 6; k++) s.inertia[k] = titop_qty_num(j[k]);
  s.ports.n = 1;
  s.ports.names = names;
  s.ports.points = pts;
  char name[32];
  snprintf(name, sizeof name, "rwiso%d", i + 1);
  titop_body *b = NULL;
  TRY(titop_body_new_isolator(name, &s, &b));
  return b;
}

static titop_body *make_wheel(int i) {
  titop_wheel_spec w;
  memset(&w, 0, sizeof w);
  w.center[2] = 0.06;
  w.axis[2] = 1.0;
  w.mass = titop_qty_num(9.0);
  w.axial = titop_qty_par(&par[P_JRW]);
  w.transverse = titop_qty_num(0.06);
  w.speed = titop_qty_par(&par[P_W1 + i]);
  char name[32];
  snprintf(name, sizeof name, "rw%d", i + 1);
  titop_body *b = NULL;
  TRY(titop_body_new_wheel(name, &w, &b));
  return b;
}

/* stiffness (m)*(w)^2 and damping 2*(xi)*(m)*(w) as the spec evaluates them */
static titop_body *make_tank(titop_lft *lfts[12]) {
  const double w[3] = {0.0745, 0.1370, 0.1739};
  titop_slosh_mode md[6];
  memset(md, 0, sizeof md);
  for (int i = 0; i < 6; i++) {
    titop_lft *p = NULL;
    md[i].dir[i % 2] = 1.0;
    md[i].mass = titop_qty_par(&par[P_S1 + i]);
    TRY(titop_lft_new_param(&par[P_S1 + i], &p));
    TRY(titop_lft_scale(p, pow(w[i / 2], 2), &lfts[2 * i]));
    titop_lft *t = NULL;
    TRY(titop_lft_scale(p, 2 * 0.005, &t));
    TRY(titop_lft_scale(t, w[i / 2], &lfts[2 * i + 1]));
    titop_lft_free(t);
    titop_lft_free(p);
    md[i].stiffness = titop_qty_expr(lfts[2 * i]);
    md[i].damping = titop_qty_expr(lfts[2 * i + 1]);
  }
  titop_slosh_spec s;
  memset(&s, 0, sizeof s);
  s.fixed_mass = titop_qty_num(77.0);
  for (int k = 0; k < 6; k++) s.fixed_inertia[k] = titop_qty_num(0.0);
  s.nmodes = 6;
  s.modes = md;
  titop_body *b = NULL;
  TRY(titop_body_new_slosh("tank", &s, &b));
  return b;
}

/* ---- channels ---------------------------------------------------------------------------------- */

typedef struct {
  const char *name;
  titop_sensor_kind kind;
  const char *source;
  double rot[9];
} sensor;

static int visible(const char *name) {
  static const char *const created[16] = {"bus.STR.", "bus.GYRc.", "bus.GYRf.", "iso.LOS.", "bus.THR1.", "bus.THR2.",
                                          "bus.THR3.", "bus.THR4.", "bus.THR5.", "bus.THR6.", "bus.THR7.", "bus.THR8.",
                                          "bus.THR9.", "bus.THR10.", "bus.THR11.", "bus.THR12."};
  for (int k = 0; k < 16; k++)
    if (strncmp(name, created[k], strlen(created[k])) == 0) return 0;
  return 1;
}

/* Append x to the list v of n names unless it is there. */
static void add_unique(char **v, size_t *n, char *x) {
  for (size_t j = 0; j < *n; j++)
    if (strcmp(v[j], x) == 0) return;
  v[(*n)++] = x;
}

/* names matched by the patterns, in pattern order, without repetition */
static size_t match(const char *const *pats, size_t np, char **cand, size_t nc, char **out) {
  size_t n = 0;
  for (size_t p = 0; p < np; p++)
    for (size_t i = 0; i < nc; i++) {
      if (fnmatch(pats[p], cand[i], 0) != 0) continue;
      size_t j = 0;
      while (j < n && strcmp(out[j], cand[i]) != 0) j++;
      if (j == n) out[n++] = cand[i];
    }
  return n;
}

static titop_lft *build(void) {
  make_params();
  const double w1[3][3] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, w2[3][3] = {{0, 0, 1}, {-1, 0, 0}, {0, -1, 0}};
  const double tr[3][3] = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
  titop_lft *rock[8], *slosh[12];
  titop_body *b[15];
  b[0] = make_bus();
  b[1] = make_wing("sa1", w1, 1);
  b[2] = make_wing("sa2", w2, 0);
  b[3] = make_hga();
  b[4] = make_iso();
  b[5] = make_tel();
  for (int i = 0; i < 4; i++) b[6 + i] = make_rwiso(i, rock + 2 * i);
  for (int i = 0; i < 4; i++) b[10 + i] = make_wheel(i);
  b[14] = make_tank(slosh);
  /* attachments in the spec's order, with the orientations it computes */
  double r_hga[9], r_tel[9], r_rw[4][9];
  axis_angle(0, 0, 1, PI, r_hga);
  rows3(tr, r_tel);
  for (int i = 0; i < 4; i++) {
    double rz[9], ry[9];
    axis_angle(0, 0, 1, (45 + 90 * i) * DEG, rz);
    double ax[3] = {0, 1, 0}, r2[9];
    TRY(titop_geom_rot_axis(ax, atan(sqrt(2)), r2));
    mul3(rz, r2, ry);
    memcpy(r_rw[i], ry, sizeof ry);
  }
  titop_tree *t = NULL;
  TRY(titop_tree_new(&t));
  for (int i = 0; i < 15; i++) TRY(titop_tree_add(t, b[i]));
  TRY(titop_tree_attach(t, "sa1", "bus", "sa1", NULL)); /* joint bodies carry their mounting */
  TRY(titop_tree_attach(t, "sa2", "bus", "sa2", NULL));
  TRY(titop_tree_attach(t, "hga", "bus", "hga", r_hga));
  TRY(titop_tree_attach(t, "iso", "bus", "iso", EYE));
  TRY(titop_tree_attach(t, "tel", "iso", "tel", r_tel));
  for (int i = 0; i < 4; i++) {
    char iso[32], rw[32], port[32];
    snprintf(iso, sizeof iso, "rwiso%d", i + 1);
    snprintf(rw, sizeof rw, "rw%d", i + 1);
    snprintf(port, sizeof port, "rw%d", i + 1);
    TRY(titop_tree_attach(t, iso, "bus", port, r_rw[i]));
  }
  for (int i = 0; i < 4; i++) {
    char iso[32], rw[32];
    snprintf(iso, sizeof iso, "rwiso%d", i + 1);
    snprintf(rw, sizeof rw, "rw%d", i + 1);
    TRY(titop_tree_attach(t, rw, iso, "wheel", EYE));
  }
  TRY(titop_tree_attach(t, "tank", "bus", "tank", EYE));
  titop_lft *l0 = NULL, *r = NULL;
  TRY(titop_tree_build(t, TITOP_ROOT_FREE, &l0));
  /* thrusters (spcm-data.md section 7) */
  static const double thr[12][3] = {{1, 0, 0},  {1, 0, 0},  {-1, 0, 0}, {-1, 0, 0}, {0, 1, 0},  {0, 1, 0},
                                    {0, -1, 0}, {0, -1, 0}, {0, 0, 1},  {0, 0, 1},  {0, 0, -1}, {0, 0, -1}};
  for (int i = 0; i < 12; i++) {
    char port[32], name[32];
    snprintf(port, sizeof port, "bus.THR%d", i + 1);
    snprintf(name, sizeof name, "THR%d", i + 1);
    TRY(titop_channels_thruster(l0, port, thr[i], name, &r));
    titop_lft_free(l0);
    l0 = r;
  }
  /* sensors, in the spec's order */
  sensor sen[8] = {{"STR", TITOP_SENSOR_STAR_TRACKER, "bus.STR", {0}},   {"GYRc", TITOP_SENSOR_GYRO, "bus.GYRc", {0}},
                   {"GYRf", TITOP_SENSOR_GYRO, "bus.GYRf", {0}},          {"FGS", TITOP_SENSOR_FGS, NULL, {0}}, /* on the LOS */
                   {"TACH1", TITOP_SENSOR_TACHOMETER, "rw1", {0}},        {"TACH2", TITOP_SENSOR_TACHOMETER, "rw2", {0}},
                   {"TACH3", TITOP_SENSOR_TACHOMETER, "rw3", {0}},        {"TACH4", TITOP_SENSOR_TACHOMETER, "rw4", {0}}};
  axis_angle(0, 1, 0, -30 * DEG, sen[0].rot);
  for (int k = 1; k < 8; k++) memcpy(sen[k].rot, EYE, sizeof EYE);
  /* the channels to keep: the spec's "inputs" and "outputs" patterns */
  static const char *const ipat[7] = {"bus.P.*", "THR*", "rw?.Tm", "sa?.joint.T", "sa?.joint.Td", "rw?.imb.*",
                                      "LOS.fsm_*"};
  static const char *const opat[10] = {"bus.P.*", "STR.*", "GYRc.*", "GYRf.*", "FGS.*", "TACH?.*", "sa?.joint.ddq",
                                       "tel.m1.*", "tel.m2.*", "LOS.*"};
  /* the telescope (docs/optics.md): the SPCM prescription, T = the bench frame with its origin
   * at the M1 vertex (0.75 m above the isolator's P); M1 and M2 on the telescope structure's
   * ports (tel frame -> T: the tel orientation), the FSM and the detector on the bench */
  titop_optics_spec os;
  TRY(titop_optics_spec_defaults(&os));
  os.sep = 2.4530355;
  TRY(titop_optics_rc_conics(os.r1, os.r2, os.sep, &os.k1, &os.k2));
  titop_optics *optics = NULL;
  TRY(titop_optics_new(&os, &optics));
  const double p_m1[3] = {0, 0, 0.5 + 0.25 - 0.75}, p_m2[3] = {0, 0, 0.5 + 2.7 - 0.75}, p_frame[3] = {0, 0, 0};
  titop_optics_mount mounts[TITOP_OPTICS_NELEM] = {{"tel.m1", p_m1, r_tel}, {"tel.m2", p_m2, r_tel}, {NULL, NULL, NULL},
                                                   {NULL, NULL, NULL},     {"iso.LOS", p_frame, EYE}};
  double los_gain[60];
  char los_src[30][TITOP_CHANNEL_NAME_MAX];
  size_t los_ports = 0;
  TRY(titop_optics_los_gain(optics, mounts, los_gain, los_src, &los_ports));
  char *los_out[2] = {"LOS.thx", "LOS.thy"}, *los_in[2] = {"LOS.fsm_tip", "LOS.fsm_tilt"};
  size_t nu, ny;
  titop_lft_dims(l0, NULL, NULL, &nu, &ny);
  char **cin = calloc(nu + 2, sizeof *cin), **cout = calloc(ny + 26, sizeof *cout), **in = calloc(nu + 2, sizeof *in);
  char **out = calloc(ny + 26, sizeof *out), **raw = calloc(ny + 56, sizeof *raw), **in0 = calloc(nu, sizeof *in0);
  char sname[8][3][TITOP_CHANNEL_NAME_MAX], ssrc[8][3][TITOP_CHANNEL_NAME_MAX];
  size_t nsn[8], nss[8], nci = 0, nco = 0;
  for (size_t i = 0; i < nu; i++)
    if (visible(titop_lft_get_name(l0, TITOP_CHAN_INPUT, i))) cin[nci++] = (char *)titop_lft_get_name(l0, TITOP_CHAN_INPUT, i);
  for (size_t i = 0; i < ny; i++)
    if (visible(titop_lft_get_name(l0, TITOP_CHAN_OUTPUT, i))) cout[nco++] = (char *)titop_lft_get_name(l0, TITOP_CHAN_OUTPUT, i);
  size_t nbody_out = nco;
  for (int k = 0; k < 8; k++) {
    if (sen[k].source) {
      TRY(titop_channels_sensor_names(sen[k].kind, sen[k].name, sen[k].source, sname[k], &nsn[k], ssrc[k], &nss[k]));
    } else { /* the fine guidance sensor measures the telescope's line of sight */
      snprintf(sname[k][0], TITOP_CHANNEL_NAME_MAX, "%s.thx", sen[k].name);
      snprintf(sname[k][1], TITOP_CHANNEL_NAME_MAX, "%s.thy", sen[k].name);
      nsn[k] = 2;
      nss[k] = 0;
    }
    for (size_t j = 0; j < nsn[k]; j++) cout[nco++] = sname[k][j];
  }
  for (int j = 0; j < 2; j++) {
    cout[nco++] = los_out[j];
    cin[nci++] = los_in[j];
  }
  size_t ni = match(ipat, 7, cin, nci, in), no = match(opat, 10, cout, nco, out), nraw = 0, ni0 = 0;
  for (size_t i = 0; i < ni; i++) /* the FSM inputs exist once the LOS channel is added */
    if (strncmp(in[i], "LOS.", 4) != 0) in0[ni0++] = in[i];
  int used[8] = {0};
  for (size_t i = 0; i < no; i++) {
    int body = 0;
    for (size_t j = 0; j < nbody_out; j++) body = body || strcmp(cout[j], out[i]) == 0;
    if (body) raw[nraw++] = out[i];
    for (int k = 0; k < 8; k++)
      for (size_t j = 0; j < nsn[k]; j++) used[k] = used[k] || strcmp(sname[k][j], out[i]) == 0;
  }
  for (int k = 0; k < 8; k++)
    for (size_t j = 0; used[k] && j < nss[k]; j++) raw[nraw++] = ssrc[k][j];
  for (size_t j = 0; j < 6 * los_ports; j++) add_unique(raw, &nraw, los_src[j]); /* the LOS's port motions */
  /* select, reduce, sensors, final order, structural pass (docs/spec.md section 7) */
  titop_lft *l = NULL, *red = NULL;
  TRY(titop_lft_select_names(l0, nraw, (const char *const *)raw, ni0, (const char *const *)in0, &l));
  TRY(titop_lft_reduce(l, 0.0, &red, NULL));
  titop_lft_free(l);
  l = red;
  for (int k = 0; k < 8; k++) {
    if (!used[k] || !sen[k].source) continue;
    TRY(titop_channels_sensor(l, sen[k].kind, sen[k].source, sen[k].rot, sen[k].name, &r));
    titop_lft_free(l);
    l = r;
  }
  TRY(titop_optics_los_channel(l, optics, mounts, "LOS", &r));
  titop_lft_free(l);
  l = r;
  { /* the FGS: copies of the two LOS outputs (the last two) */
    size_t nu2, ny2;
    titop_lft_dims(l, NULL, NULL, &nu2, &ny2);
    size_t *rows = calloc(ny2 + 2, sizeof *rows), *cols = calloc(nu2, sizeof *cols);
    for (size_t i = 0; i < ny2; i++) rows[i] = i;
    rows[ny2] = ny2 - 2;
    rows[ny2 + 1] = ny2 - 1;
    for (size_t i = 0; i < nu2; i++) cols[i] = i;
    TRY(titop_lft_select(l, ny2 + 2, rows, nu2, cols, &r));
    TRY(titop_lft_set_name(r, TITOP_CHAN_OUTPUT, ny2, "FGS.thx"));
    TRY(titop_lft_set_name(r, TITOP_CHAN_OUTPUT, ny2 + 1, "FGS.thy"));
    free(rows);
    free(cols);
    titop_lft_free(l);
    l = r;
  }
  titop_optics_free(optics);
  TRY(titop_lft_select_names(l, no, (const char *const *)out, ni, (const char *const *)in, &r));
  titop_lft_free(l);
  TRY(titop_lft_sminreal(r, &l, NULL));
  titop_lft_free(r);
  free(cin);
  free(cout);
  free(in);
  free(out);
  free(raw);
  free(in0);
  titop_lft_free(l0);
  titop_tree_free(t);
  for (int i = 0; i < 15; i++) titop_body_free(b[i]);
  for (int i = 0; i < 8; i++) titop_lft_free(rock[i]);
  for (int i = 0; i < 12; i++) titop_lft_free(slosh[i]);
  return l;
}

/* ---- the check --------------------------------------------------------------------------------- */

static int same_model(const titop_lft *x, const titop_lft *y) {
  size_t d1[4], d2[4];
  titop_lft_dims(x, &d1[0], &d1[1], &d1[2], &d1[3]);
  titop_lft_dims(y, &d2[0], &d2[1], &d2[2], &d2[3]);
  if (memcmp(d1, d2, sizeof d1) != 0 || titop_lft_nblocks(x) != titop_lft_nblocks(y)) {
    printf("dimensions differ: C API %zu states, %zu Delta, %zu x %zu; spec %zu, %zu, %zu x %zu\n", d1[0], d1[1], d1[3],
           d1[2], d2[0], d2[1], d2[3], d2[2]);
    return 0;
  }
  titop_mat m1[4], m2[4];
  titop_lft_get_abcd(x, &m1[0], &m1[1], &m1[2], &m1[3]);
  titop_lft_get_abcd(y, &m2[0], &m2[1], &m2[2], &m2[3]);
  size_t diff = 0;
  for (int q = 0; q < 4; q++)
    for (size_t j = 0; j < m1[q].cols; j++)
      for (size_t i = 0; i < m1[q].rows; i++) diff += !(TITOP_MAT(&m1[q], i, j) == TITOP_MAT(&m2[q], i, j));
  for (size_t i = 0; i < d1[2]; i++)
    diff += strcmp(titop_lft_get_name(x, TITOP_CHAN_INPUT, i), titop_lft_get_name(y, TITOP_CHAN_INPUT, i)) != 0;
  for (size_t i = 0; i < d1[3]; i++)
    diff += strcmp(titop_lft_get_name(x, TITOP_CHAN_OUTPUT, i), titop_lft_get_name(y, TITOP_CHAN_OUTPUT, i)) != 0;
  for (size_t b = 0; b < titop_lft_nblocks(x); b++) {
    titop_param p1, p2;
    size_t r1, r2;
    titop_lft_get_block(x, b, &p1, &r1, NULL);
    titop_lft_get_block(y, b, &p2, &r2, NULL);
    diff += strcmp(p1.name, p2.name) != 0 || r1 != r2 || p1.nominal != p2.nominal || p1.lo != p2.lo || p1.hi != p2.hi;
  }
  printf("C API vs spec: %zu states, %zu Delta channels, %zu inputs, %zu outputs, %zu blocks: %zu differences\n",
         d1[0], d1[1], d1[2], d1[3], titop_lft_nblocks(x), diff);
  return diff == 0;
}

int main(int argc, char **argv) {
  const char *spec_path = argc > 1 ? argv[1] : TITOP_SOURCE_DIR "/data/spcm.json";
  titop_lft *c_model = build(), *s_model = NULL;
  titop_spec *s = NULL;
  TRY(titop_spec_read_file(spec_path, &s));
  TRY(titop_spec_build(s, NULL, &s_model, NULL));
  int ok = same_model(c_model, s_model);
  if (argc > 2) {
    titop_export_meta meta = {NULL, "examples/c/spcm_build.c"};
    TRY(titop_io_write_mat(argv[2], c_model, &meta));
    printf("wrote %s\n", argv[2]);
  }
  printf("%s\n", ok ? "PASS: the C API and the spec give the same model" : "FAIL");
  titop_lft_free(c_model);
  titop_lft_free(s_model);
  titop_spec_free(s);
  return ok ? 0 : 1;
}
