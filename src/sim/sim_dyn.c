/* sim_dyn.c -- equations of motion of the link tree (docs/simulator.md sections 3-4):
 * kinematics, the recursive Newton-Euler algorithm with modal links, the joint-space mass
 * matrix, the state derivative, the energy and momenta, the ideal sensor outputs.
 *
 * References: R. Featherstone, Rigid Body Dynamics Algorithms, Springer 2008 (spatial
 * algebra, Table 5.1 RNEA, section 6.1 mass matrix from inverse dynamics); P. W. Likins,
 * "Dynamics and control of flexible space vehicles", JPL TR 32-1329, 1970 (hybrid
 * coordinates); the joint-space equations solved by the sparse L^T L factorisation along the dof
 * tree (Featherstone section 6.5, Tables 6.3-6.4). Spatial vectors are written translation first, V = [v; w] with v the velocity
 * of the body point at the link origin, f = [F; M] with M about the origin.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>


#include "err.h"
#include "sim_internal.h"

/* ---- small vector algebra ------------------------------------------------------------------ */

static void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static void mv3(const double r[9], const double v[3], double o[3]) {
  for (int i = 0; i < 3; i++) o[i] = r[i] * v[0] + r[i + 3] * v[1] + r[i + 6] * v[2];
}

static void mtv3(const double r[9], const double v[3], double o[3]) {
  for (int i = 0; i < 3; i++) o[i] = r[3 * i] * v[0] + r[3 * i + 1] * v[1] + r[3 * i + 2] * v[2];
}

static void mm3(const double a[9], const double b[9], double c[9]) {
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 3; i++) c[i + 3 * j] = a[i] * b[3 * j] + a[i + 3] * b[1 + 3 * j] + a[i + 6] * b[2 + 3 * j];
}

static void mv6(const double m[36], const double v[6], double o[6]) {
  for (int i = 0; i < 6; i++) {
    double s = 0.0;
    for (int j = 0; j < 6; j++) s += m[i + 6 * j] * v[j];
    o[i] = s;
  }
}

/* motion cross product V x m = [w x m_v + v x m_w; w x m_w] */
static void crm(const double V[6], const double m[6], double o[6]) {
  double a[3], b[3];
  cross(V + 3, m, a);
  cross(V, m + 3, b);
  for (int i = 0; i < 3; i++) o[i] = a[i] + b[i];
  cross(V + 3, m + 3, o + 3);
}

/* force cross product V x* f = [w x F; w x M + v x F] */
static void crf(const double V[6], const double f[6], double o[6]) {
  double a[3], b[3];
  cross(V + 3, f, o);
  cross(V + 3, f + 3, a);
  cross(V, f, b);
  for (int i = 0; i < 3; i++) o[3 + i] = a[i] + b[i];
}

/* parent motion -> child coordinates: w_c = R^T w_p, v_c = R^T (v_p + w_p x pt) */
static void xmot(const sim_link *l, const double mp[6], double mc[6]) {
  double t[3];
  cross(mp + 3, l->pt, t);
  for (int i = 0; i < 3; i++) t[i] += mp[i];
  mtv3(l->R, t, mc);
  mtv3(l->R, mp + 3, mc + 3);
}

/* child force -> parent coordinates, added: F_p += R F_c, M_p += R M_c + pt x R F_c */
static void xfor_add(const sim_link *l, const double fc[6], double fp[6]) {
  double F[3], M[3], t[3];
  mv3(l->R, fc, F);
  mv3(l->R, fc + 3, M);
  cross(l->pt, F, t);
  for (int i = 0; i < 3; i++) {
    fp[i] += F[i];
    fp[3 + i] += M[i] + t[i];
  }
}

void sim__rot_axis(const double e[3], double a, double r[9]) {
  double c = cos(a), s = sin(a), v = 1.0 - c;
  r[0] = c + e[0] * e[0] * v;
  r[1] = e[1] * e[0] * v + e[2] * s;
  r[2] = e[2] * e[0] * v - e[1] * s;
  r[3] = e[0] * e[1] * v - e[2] * s;
  r[4] = c + e[1] * e[1] * v;
  r[5] = e[2] * e[1] * v + e[0] * s;
  r[6] = e[0] * e[2] * v + e[1] * s;
  r[7] = e[1] * e[2] * v - e[0] * s;
  r[8] = c + e[2] * e[2] * v;
}

/* q = [q0 q1 q2 q3] (any norm) -> the rotation of the normalised quaternion, body -> inertial */
void sim__quat_dcm(const double qin[4], double a[9]) {
  double n = sqrt(qin[0] * qin[0] + qin[1] * qin[1] + qin[2] * qin[2] + qin[3] * qin[3]);
  double q0 = qin[0] / n, q1 = qin[1] / n, q2 = qin[2] / n, q3 = qin[3] / n;
  a[0] = 1 - 2 * (q2 * q2 + q3 * q3);
  a[1] = 2 * (q1 * q2 + q0 * q3);
  a[2] = 2 * (q1 * q3 - q0 * q2);
  a[3] = 2 * (q1 * q2 - q0 * q3);
  a[4] = 1 - 2 * (q1 * q1 + q3 * q3);
  a[5] = 2 * (q2 * q3 + q0 * q1);
  a[6] = 2 * (q1 * q3 + q0 * q2);
  a[7] = 2 * (q2 * q3 - q0 * q1);
  a[8] = 1 - 2 * (q1 * q1 + q2 * q2);
}

/* ---- kinematics ------------------------------------------------------------------------------- */

/* mphi . (the source link's modal coordinates in v, stride-free from offset off) */
static double modal_dot(const titop_sim *s, const sim_link *l, const double *v) {
  const sim_link *src = &s->links[l->msrc];
  double q = 0.0;
  for (size_t k = 0; k < src->nm; k++) q += l->mphi[k] * v[src->mdof + k];
  return q;
}

static double joint_coord(const titop_sim *s, const sim_link *l, double t, const double *x) {
  if (l->jtype == SJ_PRESCRIBED) return l->q0 + l->rate * t;
  if (l->msrc != SIZE_MAX) return modal_dot(s, l, x + 7);
  return x[7 + l->dof];
}

/* The generalised force of a joint, S^T f (added to the modal coordinates it is driven by). */
static void joint_force(const titop_sim *s, const sim_link *l, double extra_acc, double *tau) {
  const double *f = l->jtype == SJ_PRISMATIC ? l->f : l->f + 3;
  double t = l->axis[0] * f[0] + l->axis[1] * f[1] + l->axis[2] * f[2];
  if (l->msrc != SIZE_MAX) {
    const sim_link *src = &s->links[l->msrc];
    for (size_t k = 0; k < src->nm; k++) tau[6 + src->mdof + k] += l->mphi[k] * t;
  } else if (l->dof != SIZE_MAX) {
    tau[6 + l->dof] = t + extra_acc;
  }
}

/* Joint transforms and absolute poses of every link at (t, x) (eq. (S2)). */
void sim__kinematics(titop_sim *s, double t, const double *x) {
  for (size_t i = 0; i < s->nlink; i++) {
    sim_link *l = &s->links[i];
    if (l->jtype == SJ_FREE) {
      sim__quat_dcm(x + 3, l->R);
      memcpy(l->pt, x, 3 * sizeof *x);
      memcpy(l->A, l->R, sizeof l->A);
      memcpy(l->o, x, sizeof l->o);
      continue;
    }
    memcpy(l->pt, l->p, sizeof l->pt);
    if (l->jtype == SJ_REVOLUTE || l->jtype == SJ_PRESCRIBED) {
      double r[9];
      sim__rot_axis(l->axis, joint_coord(s, l, t, x), r);
      mm3(l->R0, r, l->R);
    } else {
      memcpy(l->R, l->R0, sizeof l->R);
      if (l->jtype == SJ_PRISMATIC) {
        double d = joint_coord(s, l, t, x), e[3];
        mv3(l->R0, l->axis, e);
        for (int k = 0; k < 3; k++) l->pt[k] += e[k] * d;
      }
    }
    const sim_link *p = &s->links[l->parent];
    double op[3];
    mm3(p->A, l->R, l->A);
    mv3(p->A, l->pt, op);
    for (int k = 0; k < 3; k++) l->o[k] = p->o[k] + op[k];
  }
}

/* Joint motion S qd (child coordinates). */
static void joint_motion(const sim_link *l, double qd, double vj[6]) {
  memset(vj, 0, 6 * sizeof *vj);
  if (l->jtype == SJ_PRISMATIC)
    for (int k = 0; k < 3; k++) vj[k] = l->axis[k] * qd;
  else if (l->jtype == SJ_REVOLUTE || l->jtype == SJ_PRESCRIBED)
    for (int k = 0; k < 3; k++) vj[3 + k] = l->axis[k] * qd;
}

static double joint_rate(const titop_sim *s, const sim_link *l, const double *vel) {
  if (!vel) return 0.0;
  if (l->jtype == SJ_PRESCRIBED) return l->rate;
  if (l->msrc != SIZE_MAX) return modal_dot(s, l, vel + 6);
  if (l->dof == SIZE_MAX) return 0.0;
  return vel[6 + l->dof];
}

/* Velocities of every link for generalised speeds vel (prescribed joints at their rate). */
static void velocities(titop_sim *s, const double *vel) {
  for (size_t i = 0; i < s->nlink; i++) {
    sim_link *l = &s->links[i];
    if (l->jtype == SJ_FREE) {
      memcpy(l->V, vel, 6 * sizeof *vel);
      continue;
    }
    double vj[6], xv[6];
    joint_motion(l, joint_rate(s, l, vel), vj);
    xmot(l, s->links[l->parent].V, xv);
    for (int k = 0; k < 6; k++) l->V[k] = xv[k] + vj[k];
  }
}

/* ---- inverse dynamics (RNEA) ------------------------------------------------------------------ */

/* tau = M(q) acc + C(q, vel) (+ external wrenches when u != NULL): Featherstone Table 5.1 with the
 * modal link's momentum h = I V + L^T eta' and modal equation tau_eta = L A + eta'' (eq. (S4), (S5)).
 * vel NULL: zero velocities (mass-matrix columns). Kinematics must be current. */
static void rnea(titop_sim *s, const double *vel, const double *acc, const double *u, double *tau) {
  for (size_t i = 0; i < s->nlink; i++) {
    sim_link *l = &s->links[i];
    double vj[6], t6[6];
    if (l->jtype == SJ_FREE) {
      if (vel)
        memcpy(l->V, vel, 6 * sizeof *vel);
      else
        memset(l->V, 0, sizeof l->V);
      memcpy(l->Ac, acc, 6 * sizeof *acc);
    } else {
      double qd = joint_rate(s, l, vel);
      double qdd = l->msrc != SIZE_MAX ? modal_dot(s, l, acc + 6) : l->dof == SIZE_MAX ? 0.0 : acc[6 + l->dof];
      const sim_link *p = &s->links[l->parent];
      xmot(l, p->V, l->V);
      xmot(l, p->Ac, l->Ac);
      joint_motion(l, qd, vj);
      for (int k = 0; k < 6; k++) l->V[k] += vj[k];
      crm(l->V, vj, t6);
      joint_motion(l, qdd, vj);
      for (int k = 0; k < 6; k++) l->Ac[k] += vj[k] + t6[k];
    }
    double h[6], f[6];
    mv6(l->Isp, l->V, h);
    mv6(l->Isp, l->Ac, f);
    for (size_t k = 0; k < l->nm; k++) {
      double ed = vel ? vel[6 + l->mdof + k] : 0.0, edd = acc[6 + l->mdof + k], la = 0.0;
      for (int j = 0; j < 6; j++) {
        double lk = l->L[k + l->nm * j];
        h[j] += lk * ed;
        f[j] += lk * edd;
        la += lk * l->Ac[j];
      }
      tau[6 + l->mdof + k] = la + edd;
    }
    crf(l->V, h, t6);
    for (int k = 0; k < 6; k++) l->f[k] = f[k] + t6[k];
  }
  if (u) {
    for (int k = 0; k < 6; k++) s->links[0].f[k] -= s->fenv[k]; /* the environment (sim_env.c) */
    for (size_t i = 0; s->wheel_dist && i < s->nwheel; i++) /* wheel harmonics on the housings (sim_wheel.c) */
      for (int k = 0; k < 6; k++) s->links[s->links[s->wheels[i].rotor].parent].f[k] -= s->wheels[i].fh[k];
    for (size_t i = 0; i < s->nin; i++) {
      const sim_input *in = &s->inputs[i];
      if (in->kind == SI_WRENCH) {
        s->links[in->link].f[in->comp] -= u[i];
      } else if (in->kind == SI_THRUST) {
        double F[3] = {in->dir[0] * u[i], in->dir[1] * u[i], in->dir[2] * u[i]}, m[3];
        cross(in->pt, F, m);
        for (int k = 0; k < 3; k++) {
          s->links[in->link].f[k] -= F[k];
          s->links[in->link].f[3 + k] -= m[k];
        }
      }
    }
  }
  for (size_t i = s->nlink; i-- > 0;) {
    sim_link *l = &s->links[i];
    if (l->jtype == SJ_FREE) {
      memcpy(tau, l->f, 6 * sizeof *tau);
      continue;
    }
    joint_force(s, l, l->dof != SIZE_MAX ? s->dofs[l->dof].extra * acc[6 + l->dof] : 0.0, tau);
    xfor_add(l, l->f, s->links[l->parent].f);
  }
}

/* Column k >= 6 of the mass matrix: the generalised forces of a unit acceleration of dof k at rest
 * (Featherstone 6.1). A non-root dof moves only the subtree of its link (a modal coordinate: no
 * link at all), and its reaction climbs the chain of ancestors; every other entry is 0. Same
 * arithmetic on the links it touches as rnea(). The root's columns: root_block(). */
static void mass_column(titop_sim *s, size_t k, double *col) {
  size_t n = s->n;
  memset(col, 0, n * sizeof *col);
  size_t d = k - 6, l0 = s->dofs[d].link, end = s->lend[l0];
  int mode = s->dofs[d].kind == SD_MODE;
  for (size_t i = l0; i < end; i++) {
    sim_link *l = &s->links[i];
    s->desc[i] = i == l0 || s->desc[l->parent];
    if (!s->desc[i]) continue;
    if (i == l0)
      joint_motion(l, mode ? 0.0 : 1.0, l->Ac);
    else {
      double vj[6];
      xmot(l, s->links[l->parent].Ac, l->Ac);
      if (mode && l->msrc == l0) { /* a port joint driven by this mode */
        joint_motion(l, l->mphi[d - s->links[l0].mdof], vj);
        for (int r = 0; r < 6; r++) l->Ac[r] += vj[r];
      }
    }
    mv6(l->Isp, l->Ac, l->f);
    for (size_t j = 0; j < l->nm; j++) {
      double unit = (mode && i == l0 && l->mdof + j == d) ? 1.0 : 0.0, la = 0.0;
      for (int r = 0; r < 6; r++) {
        double lk = l->L[j + l->nm * r];
        l->f[r] += lk * unit;
        la += lk * l->Ac[r];
      }
      col[6 + l->mdof + j] = la + unit;
    }
  }
  for (size_t i = end; i-- > l0;) {
    sim_link *l = &s->links[i];
    if (!s->desc[i]) continue;
    if (l->jtype == SJ_FREE) {
      memcpy(col, l->f, 6 * sizeof *col);
      continue;
    }
    joint_force(s, l, l->dof == d ? s->dofs[d].extra : 0.0, col);
    if (i != l0) xfor_add(l, l->f, s->links[l->parent].f);
  }
  /* the ancestors carry the reaction (their accelerations are zero) */
  for (size_t c = l0; s->links[c].jtype != SJ_FREE;) {
    sim_link *l = &s->links[c], *p = &s->links[l->parent];
    memset(p->f, 0, sizeof p->f);
    xfor_add(l, l->f, p->f);
    if (p->jtype == SJ_FREE)
      memcpy(col, p->f, 6 * sizeof *col);
    else
      joint_force(s, p, 0.0, col);
    c = l->parent;
  }
}

/* The root's 6 x 6 block of the mass matrix: at rest with every other dof locked each link moves
 * rigidly with the root, so the block is the composite rigid-body inertia of the tree at the root,
 * Ic_p += X^T Ic_c X from the leaves up (Featherstone Table 6.2, CRBA). One pass of 6 transformed
 * columns per link instead of six full inverse-dynamics passes; the root columns' other rows are
 * the root rows of the other columns (symmetry). */
static void root_block(titop_sim *s, double *M) {
  for (size_t i = 0; i < s->nlink; i++) memcpy(s->links[i].Ic, s->links[i].Isp, sizeof s->links[i].Ic);
  for (size_t i = s->nlink; i-- > 1;) {
    sim_link *l = &s->links[i];
    double *ip = s->links[l->parent].Ic;
    for (int j = 0; j < 6; j++) {
      double e[6] = {0}, m[6], f[6];
      e[j] = 1.0;
      xmot(l, e, m);
      mv6(l->Ic, m, f);
      xfor_add(l, f, ip + 6 * j);
    }
  }
  for (size_t j = 0; j < 6; j++) {
    for (size_t i = 0; i < 6; i++) M[i + s->n * j] = s->links[0].Ic[i + 6 * j];
    for (size_t i = 6; i < s->n; i++) M[i + s->n * j] = M[j + s->n * i];
  }
}

/* The mass matrix's dof tree (Featherstone 6.5, branch-induced sparsity): lam[k] < k is the dof
 * before k on its path to the root -- the previous dof of the same link, else the last dof of the
 * nearest ancestor link that has one (the root's 6 speeds in a chain) -- SIZE_MAX for dof 0. M_ij is
 * 0 unless i and j lie on one path (a unit acceleration of dof j at rest moves only j's subtree and
 * its reaction climbs j's ancestors; a link's modes and joint count as one link), so M = L^T L
 * stays within the pattern. lastd: workspace of nlink entries. Returns -1 when the dofs are not
 * grouped by link in link order (the builders' invariant the factorisation relies on). */
int sim__dof_tree(const titop_sim *s, size_t *lam, size_t *lastd) {
  size_t d = 0;
  for (size_t k = 0; k < 6; k++) lam[k] = k ? k - 1 : SIZE_MAX;
  for (size_t i = 0; i < s->nlink; i++) {
    size_t last = i ? lastd[s->links[i].parent] : 5;
    for (; d < s->ndof && s->dofs[d].link == i; d++) {
      lam[6 + d] = last;
      last = 6 + d;
    }
    lastd[i] = last;
  }
  return d == s->ndof ? 0 : -1;
}

/* M = L^T L in place (the lower triangle), along the dof tree: Featherstone Table 6.3 (LTL), no
 * fill-in; O(n d^2) for depth d instead of n^3 / 3. Returns the first non-positive pivot + 1, 0 when
 * M is positive definite. */
static size_t ltl_factor(const titop_sim *s, double *M) {
  size_t n = s->n;
  const size_t *lam = s->lam;
  for (size_t k = n; k-- > 0;) {
    if (!(M[k + n * k] > 0.0)) return k + 1;
    double dk = sqrt(M[k + n * k]);
    M[k + n * k] = dk;
    for (size_t i = lam[k]; i != SIZE_MAX; i = lam[i]) M[k + n * i] /= dk;
    for (size_t i = lam[k]; i != SIZE_MAX; i = lam[i])
      for (size_t j = i; j != SIZE_MAX; j = lam[j]) M[i + n * j] -= M[k + n * i] * M[k + n * j];
  }
  return 0;
}

/* x = (L^T L)^-1 x: L^T by back-substitution, then L forward (Featherstone Table 6.4). */
static void ltl_solve(const titop_sim *s, const double *L, double *x) {
  size_t n = s->n;
  const size_t *lam = s->lam;
  for (size_t i = n; i-- > 0;) {
    x[i] /= L[i + n * i];
    for (size_t j = lam[i]; j != SIZE_MAX; j = lam[j]) x[j] -= L[i + n * j] * x[i];
  }
  for (size_t i = 0; i < n; i++) {
    for (size_t j = lam[i]; j != SIZE_MAX; j = lam[j]) x[i] -= L[i + n * j] * x[j];
    x[i] /= L[i + n * i];
  }
}

/* ---- the state derivative ----------------------------------------------------------------------- */

/* Applied generalised forces at t: springs, dampers, modal stiffness and damping, isolators, the
 * commands acting on dofs (eq. (S6)), the wheels' and the array drives' effects. */
static void applied(const titop_sim *s, double t, const double *x, const double *u, double *q) {
  size_t nd = s->ndof;
  const double *qd = x + 7, *ud = x + 13 + nd;
  memset(q, 0, s->n * sizeof *q);
  for (size_t d = 0; d < nd; d++) {
    const sim_dof *df = &s->dofs[d];
    if (df->kind == SD_JOINT) q[6 + d] = -df->k * (qd[d] - df->ref) - df->c * ud[d];
    if (df->kind == SD_MODE || df->kind == SD_SLOSH) q[6 + d] = -df->k * qd[d] - df->c * ud[d];
  }
  for (size_t i = 0; i < s->niso; i++) {
    const sim_iso *is = &s->isos[i];
    for (size_t a = 0; a < 6; a++) {
      double v = 0.0;
      for (size_t b = 0; b < 6; b++) v += is->K[a + 6 * b] * qd[is->dof0 + b] + is->D[a + 6 * b] * ud[is->dof0 + b];
      q[6 + is->dof0 + a] -= v;
    }
  }
  for (size_t i = 0; i < s->nin; i++)
    if (s->inputs[i].kind == SI_DOF && !s->dofs[s->inputs[i].dof].wheel1) q[6 + s->inputs[i].dof] += u[i];
  for (size_t i = 0; i < s->nwheel; i++) { /* motor torque limited, friction (sim_wheel.c) */
    const sim_wheel *w = &s->wheels[i];
    q[6 + w->dof] += sim__wheel_torque(s, w, w->input == SIZE_MAX ? 0.0 : u[w->input], qd[w->dof], ud[w->dof]);
  }
  for (size_t i = 0; i < s->nsadm; i++) q[6 + s->sadms[i].dof] += sim__sadm_torque(s, &s->sadms[i], t); /* sim_sadm.c */
}

/* The commands as applied at t: the thrusters' modulated thrust (sim_thr.c); the others as given. */
static const double *applied_commands(titop_sim *s, double t, const double *u) {
  if (!s->nthr) return u;
  memcpy(s->ueff, u, s->nin * sizeof *u);
  for (size_t i = 0; i < s->nthr; i++) s->ueff[s->thrs[i].input] = sim__thr_force(s, &s->thrs[i], t, u[s->thrs[i].input]);
  return s->ueff;
}

titop_status sim__deriv(titop_sim *s, double t, const double *x, const double *u, double *dx) {
  size_t n = s->n, nd = s->ndof;
  const double *vel = x + 7 + nd;
  sim__kinematics(s, t, x);
  u = applied_commands(s, t, u);
  sim__env_wrench(s, t, x, s->fenv);
  s->wheel_dist = sim__wheel_disturbance(s, x);
  /* bias: C(q, v) minus the external wrenches */
  memset(s->acc, 0, n * sizeof *s->acc);
  rnea(s, vel, s->acc, u, s->tau);
  /* mass matrix, column by column (Featherstone 6.1) */
  for (size_t k = 6; k < n; k++) mass_column(s, k, s->M + n * k);
  root_block(s, s->M);
  for (size_t j = 0; j < n; j++) /* symmetrise: the two triangles agree to round-off */
    for (size_t i = j + 1; i < n; i++) s->M[i + n * j] = 0.5 * (s->M[i + n * j] + s->M[j + n * i]);
  size_t bad = ltl_factor(s, s->M);
  if (bad)
    return titop__err_set(TITOP_E_NOTSPD, "titop_sim", "mass matrix not positive definite at t = %.9g (pivot of '%s')", t,
                          s->xnames[7 + nd + bad - 1]);
  applied(s, t, x, u, s->rhs);
  for (size_t i = 0; i < n; i++) s->rhs[i] -= s->tau[i];
  ltl_solve(s, s->M, s->rhs);
  /* kinematic equations (S1): r' = A(q) v, q' = q (x) [0; w] / 2, positions' = speeds */
  const double *q = x + 3, *w = vel + 3;
  double a[9];
  sim__quat_dcm(q, a);
  mv3(a, vel, dx);
  dx[3] = -0.5 * (q[1] * w[0] + q[2] * w[1] + q[3] * w[2]);
  dx[4] = 0.5 * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]);
  dx[5] = 0.5 * (q[0] * w[1] + q[3] * w[0] - q[1] * w[2]);
  dx[6] = 0.5 * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
  for (size_t d = 0; d < nd; d++) dx[7 + d] = vel[6 + d];
  memcpy(dx + 7 + nd, s->rhs, n * sizeof *dx);
  sim__optics_deriv(s, x, u, dx); /* the fast steering mirrors (sim_optics.c) */
  return TITOP_OK;
}

/* ---- invariants and outputs ---------------------------------------------------------------------- */

void sim__invariants(titop_sim *s, double t, const double *x, double inv[8]) {
  size_t nd = s->ndof;
  const double *vel = x + 7 + nd, *qd = x + 7;
  sim__kinematics(s, t, x);
  velocities(s, vel);
  double T = 0.0, U = 0.0, H[3] = {0, 0, 0}, P[3] = {0, 0, 0};
  for (size_t i = 0; i < s->nlink; i++) {
    const sim_link *l = &s->links[i];
    double h[6];
    mv6(l->Isp, l->V, h);
    T += 0.5 * (h[0] * l->V[0] + h[1] * l->V[1] + h[2] * l->V[2] + h[3] * l->V[3] + h[4] * l->V[4] + h[5] * l->V[5]);
    for (size_t k = 0; k < l->nm; k++) { /* eta'^T L V + |eta'|^2 / 2 */
      double ed = vel[6 + l->mdof + k], lv = 0.0;
      for (int j = 0; j < 6; j++) {
        lv += l->L[k + l->nm * j] * l->V[j];
        h[j] += l->L[k + l->nm * j] * ed;
      }
      T += ed * lv + 0.5 * ed * ed;
    }
    double lN[3], kN[3], rl[3];
    mv3(l->A, h, lN);
    mv3(l->A, h + 3, kN);
    cross(l->o, lN, rl);
    for (int k = 0; k < 3; k++) {
      P[k] += lN[k];
      H[k] += kN[k] + rl[k];
    }
  }
  for (size_t d = 0; d < nd; d++) {
    const sim_dof *df = &s->dofs[d];
    T += 0.5 * df->extra * vel[6 + d] * vel[6 + d];
    if (df->kind == SD_JOINT) U += 0.5 * df->k * (qd[d] - df->ref) * (qd[d] - df->ref);
    if (df->kind == SD_MODE || df->kind == SD_SLOSH) U += 0.5 * df->k * qd[d] * qd[d];
  }
  for (size_t i = 0; i < s->niso; i++)
    for (size_t a = 0; a < 6; a++)
      for (size_t b = 0; b < 6; b++) U += 0.5 * qd[s->isos[i].dof0 + a] * s->isos[i].K[a + 6 * b] * qd[s->isos[i].dof0 + b];
  inv[0] = T;
  inv[1] = U;
  memcpy(inv + 2, H, sizeof H);
  memcpy(inv + 5, P, sizeof P);
}

/* A rotation matrix (column-major, orthonormal) to a quaternion, scalar first, q0 >= 0. */
static void dcm_quat(const double a[9], double q[4]) {
  double tr = a[0] + a[4] + a[8];
  if (tr > 0.0) {
    double r = sqrt(1.0 + tr) * 2.0;
    q[0] = 0.25 * r;
    q[1] = (a[5] - a[7]) / r;
    q[2] = (a[6] - a[2]) / r;
    q[3] = (a[1] - a[3]) / r;
  } else if (a[0] > a[4] && a[0] > a[8]) {
    double r = sqrt(1.0 + a[0] - a[4] - a[8]) * 2.0;
    q[0] = (a[5] - a[7]) / r;
    q[1] = 0.25 * r;
    q[2] = (a[3] + a[1]) / r;
    q[3] = (a[6] + a[2]) / r;
  } else if (a[4] > a[8]) {
    double r = sqrt(1.0 + a[4] - a[0] - a[8]) * 2.0;
    q[0] = (a[6] - a[2]) / r;
    q[1] = (a[3] + a[1]) / r;
    q[2] = 0.25 * r;
    q[3] = (a[7] + a[5]) / r;
  } else {
    double r = sqrt(1.0 + a[8] - a[0] - a[4]) * 2.0;
    q[0] = (a[1] - a[3]) / r;
    q[1] = (a[6] + a[2]) / r;
    q[2] = (a[7] + a[5]) / r;
    q[3] = 0.25 * r;
  }
  if (q[0] < 0.0)
    for (int k = 0; k < 4; k++) q[k] = -q[k];
}

void sim__outputs(titop_sim *s, double t, const double *x, double *y) {
  size_t nd = s->ndof;
  const double *vel = x + 7 + nd;
  sim__kinematics(s, t, x);
  velocities(s, vel);
  double qn = sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]), a[9], vN[3];
  sim__quat_dcm(x + 3, a);
  mv3(a, vel, vN);
  for (size_t i = 0; i < s->nout; i++) {
    const sim_output *o = &s->outputs[i];
    switch (o->kind) {
      case SO_ROOTQ: y[i] = x[3 + o->comp] / qn; break;
      case SO_ROOTW: y[i] = vel[3 + o->comp]; break;
      case SO_ROOTR: y[i] = x[o->comp]; break;
      case SO_ROOTV: y[i] = vN[o->comp]; break;
      case SO_POS: y[i] = x[7 + o->dof]; break;
      case SO_SPEED: y[i] = vel[6 + o->dof]; break;
      case SO_GYRO: {
        double w[3];
        mtv3(o->rot, s->links[o->link].V + 3, w);
        y[i] = w[o->comp];
        break;
      }
      case SO_LOS:
      case SO_FGS: break; /* sim__optics_outputs */
      default: {
        double as[9], q[4];
        mm3(s->links[o->link].A, o->rot, as);
        dcm_quat(as, q);
        y[i] = q[o->comp];
      }
    }
  }
  if (s->nopt) sim__optics_outputs(s, x, y);
}
