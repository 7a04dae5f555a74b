/* mission_budget.c -- the frequency-domain pointing budget of the baseline laws (docs/mission.md
 * section 5.6): each attitude or LOS requirement of a wheel phase evaluated without simulation,
 * as the variance of its index (titop_metrics_ss_var, simulation.md C.3) of the closed loop of the
 * phase's law on the LFT (the loop of mission_loop.c, shared with the margins) driven by the
 * random noise of the phase's sensors as the simulator models it (docs/simulator.md 10.4, 11):
 *   attitude (star tracker) or LOS (FGS) sensor: NEA n_k per sensor axis, sampled every T and
 *     held: white of intensity n_k^2 T (the held sequence's PSD n^2 T sinc^2(w T/2) at w << pi/T);
 *   rate sensor, per axis: ARW sigma_v (intensity sigma_v^2), the white density rho (one-sided:
 *     intensity rho^2 / 2), the bias instability B as the Gauss-Markov process of correlation
 *     time tau = SIM_TAU_BIAS, b' = -b/tau + w, intensity 2 B^2 / tau (stationary variance B^2).
 * Not modelled (deterministic or not stationary): sensor biases, the star tracker's orbit-periodic
 * LFE, scale factors, quantisation, rate random walk, wheel imbalance, harmonics and friction,
 * the array drives' ripple, environment torques, latency and the FGS exposure.
 *
 * Closed loop: the generalised plant [z; y] = [0 P_z; N P_y] [w; u] (z the root attitude and the
 * LOS, y the sensors with the noise N w added, u the body torque and the FSM commands) closed by
 * the law with titop_lft_star. With an FSM the law is u_T = -K(y - [G_fsm f; 0]), u_fsm = f, f the
 * PI-integrator w_f (s + w_i) / s^2 of -G_fsm^-1 y_los (ctl_baseline.c [ctl-fsm] in continuous time).
 * The value at the requirement's probability p: n_P(p) sigma per axis for APE, MPE, RPE[end],
 * RPE[centre], PDE; k_R(p) sqrt((var_x + var_y)/2) for the 2-axis LOS (Rayleigh, equal axes);
 * RPE[pooled] is itself a windowed RMS: sqrt(var) per axis, sqrt(var_x + var_y) for the LOS. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "mission_internal.h"
#include "sim/sim_internal.h"
#include "titop/lft.h"
#include "titop/metrics.h"
#include "titop/modred.h"
#include "titop/norms.h"
#include "titop/spec.h"

/* Algorithmic constants: the relative tolerance of the variance integrals (titop_metrics_ss_var);
 * the noise inputs of a loop: na + 6 at most (NEA per attitude axis; white and Gauss-Markov per
 * rate axis); the reduction of each signal's loop (signal_loop). */
#define VAR_RELTOL 1e-5 /* the sampled weights' narrow aliasing dips at multiples of 2 pi / ts beyond the
                           breakpoints hold the SPCM's LOS RPE and PDE estimates at a few 1e-6 */
#define MAXNOISE 9
#define CL_WMAX_NYQ 100.0   /* modes above this many Nyquist frequencies pi/ts are truncated */
#define SLOW_SHARE 1e-6     /* a quasi-static mode's random walk over 1/MISSION_SLOW_W s below this share
                               of a signal's variance is dropped */

/* The noise of a loop's sensors: N (inputs w, outputs the na + 3 sensor channels), intensities q. */
typedef struct noise {
  size_t nw, ng;            /* white inputs, Gauss-Markov states */
  double q[MAXNOISE];       /* intensities of the inputs (diagonal Q) */
  double d[(3 + 3) * MAXNOISE]; /* feedthrough (na + 3) x nw */
  double a[3], b[3 * MAXNOISE], c[6 * 3]; /* Gauss-Markov states: A diagonal, B (ng x nw), C ((na+3) x ng) */
} noise;

static void add_input(noise *nz, size_t ny, size_t ch, double q, int gm);
static void noise_model(const titop_mission *m, const mission_loop *lp, noise *nz);
static titop_status noise_ss(const noise *nz, size_t ny, titop_ss **out);
static titop_status law_ss(const mission_loop *lp, const ctl_law *l, const ctl_design *d, titop_ss **out);
static titop_status closed_loop(const mission_loop *lp, const titop_ss *P, const titop_ss *N, const titop_ss *B,
                                titop_ss **out);
static titop_status signal_loop(const titop_ss *G, size_t n, const size_t *sel, const double *q, double ts,
                               titop_ss **out, int *stable);

/* Add a white input of intensity q into sensor channel ch (ny channels). */
static void add_input(noise *nz, size_t ny, size_t ch, double q, int gm) {
  size_t j = nz->nw++;
  nz->q[j] = q;
  if (gm) { /* through 1/(s + 1/tau) */
    size_t g = nz->ng++;
    nz->a[g] = -1.0 / SIM_TAU_BIAS;
    nz->b[g + 3 * j] = 1.0;
    nz->c[ch + ny * g] = 1.0;
  } else {
    nz->d[ch + ny * j] = 1.0;
  }
}

static void noise_model(const titop_mission *m, const mission_loop *lp, noise *nz) {
  titop_sim *sim = titop_mission_sim(m);
  size_t ny = lp->na + 3;
  double T;
  memset(nz, 0, sizeof *nz);
  const sim_sensor *se = sim__sensor_at(sim, lp->meas, &T);
  for (size_t k = 0; se && k < lp->na; k++)
    if (se->nea[k] > 0.0) add_input(nz, ny, k, se->nea[k] * se->nea[k] * T, 0);
  se = sim__sensor_at(sim, lp->rate, &T);
  for (size_t c = 0; se && c < 3; c++) {
    double qw = se->arw[c] * se->arw[c] + 0.5 * se->dens[c] * se->dens[c];
    if (qw > 0.0) add_input(nz, ny, lp->na + c, qw, 0);
    if (se->binst[c] > 0.0) add_input(nz, ny, lp->na + c, 2.0 * se->binst[c] * se->binst[c] / SIM_TAU_BIAS, 1);
  }
}

static titop_status noise_ss(const noise *nz, size_t ny, titop_ss **out) {
  double A[9] = {0}, B[3 * MAXNOISE] = {0}, C[6 * 3] = {0};
  for (size_t g = 0; g < nz->ng; g++) {
    A[g + nz->ng * g] = nz->a[g];
    for (size_t j = 0; j < nz->nw; j++) B[g + nz->ng * j] = nz->b[g + 3 * j];
    for (size_t i = 0; i < ny; i++) C[i + ny * g] = nz->c[i + ny * g];
  }
  return titop_ss_new(nz->ng, nz->nw, ny, A, B, C, nz->d, out);
}

/* The law as the star product's lower block: inputs the sensors y (na + 3), outputs u = [T; fsm].
 * States [f (nfsm); x_K; I (nfsm when the FSM law has its PI zero w_i, else 0)]:
 * f' = F y + w_f w_i I, I' = -G_fsm^-1 y_los, x_K' = A_K x_K + B_K (y + M f),
 * T = -(C_K x_K + D_K (y + M f)), fsm = f, with M = [-G_fsm; 0] and F = [-w_f G_fsm^-1, 0]
 * (ctl_baseline.c [ctl-fsm] in continuous time: C(s) = w_f (s + w_i) / s^2). */
static titop_status law_ss(const mission_loop *lp, const ctl_law *l, const ctl_design *d, titop_ss **out) {
  titop_status st = TITOP_OK;
  titop_mat ak, bk, ck, dk;
  size_t nk, ny = lp->na + 3, nf = lp->nfsm, ni = nf && l->wfsmi > 0.0 ? nf : 0, n, nu = 3 + nf;
  titop_ss_dims(lp->K, &nk, NULL, NULL);
  titop_ss_get_abcd(lp->K, &ak, &bk, &ck, &dk);
  n = nf + nk + ni;
  double *A = NULL, *B = NULL, *C = NULL, *D = NULL, M[6 * 2] = {0}, F[2 * 6] = {0}, Gi[4] = {0};
  if (nf) {
    const double *G = d->Gfsm;
    double det = G[0] * G[3] - G[2] * G[1];
    if (!(fabs(det) > 0.0)) return titop__err_set(TITOP_E_SINGULAR, "titop_mission_budget", "the FSM does not steer the LOS (G_fsm singular)");
    Gi[0] = G[3] / det, Gi[1] = -G[1] / det, Gi[2] = -G[2] / det, Gi[3] = G[0] / det;
    for (int r = 0; r < 2; r++)
      for (int c = 0; c < 2; c++) {
        M[r + ny * c] = -G[r + 2 * c];
        F[r + 2 * c] = -l->wfsm * Gi[r + 2 * c];
      }
  }
  if ((st = titop__calloc(n * n + 1, sizeof *A, &A)) < 0 || (st = titop__calloc(n * ny + 1, sizeof *B, &B)) < 0 ||
      (st = titop__calloc(nu * n + 1, sizeof *C, &C)) < 0 || (st = titop__calloc(nu * ny + 1, sizeof *D, &D)) < 0)
    goto done;
  for (size_t i = 0; i < nf; i++)
    for (size_t j = 0; j < ny; j++) B[i + n * j] = F[i + 2 * j];
  for (size_t i = 0; i < ni; i++) { /* the PI zero [ctl-fsm]: I' = -G_fsm^-1 y_los, f' += w_f w_i I */
    for (size_t j = 0; j < 2; j++) B[nf + nk + i + n * j] = -Gi[i + 2 * j];
    A[i + n * (nf + nk + i)] = l->wfsm * l->wfsmi;
  }
  for (size_t i = 0; i < nk; i++) {
    for (size_t j = 0; j < nk; j++) A[nf + i + n * (nf + j)] = TITOP_MAT(&ak, i, j);
    for (size_t j = 0; j < nf; j++) { /* B_K M */
      double v = 0.0;
      for (size_t c = 0; c < ny; c++) v += TITOP_MAT(&bk, i, c) * M[c + ny * j];
      A[nf + i + n * j] = v;
    }
    for (size_t j = 0; j < ny; j++) B[nf + i + n * j] = TITOP_MAT(&bk, i, j);
  }
  for (size_t r = 0; r < 3; r++) {
    for (size_t j = 0; j < nf; j++) { /* -D_K M */
      double v = 0.0;
      for (size_t c = 0; c < ny; c++) v += TITOP_MAT(&dk, r, c) * M[c + ny * j];
      C[r + nu * j] = -v;
    }
    for (size_t j = 0; j < nk; j++) C[r + nu * (nf + j)] = -TITOP_MAT(&ck, r, j);
    for (size_t j = 0; j < ny; j++) D[r + nu * j] = -TITOP_MAT(&dk, r, j);
  }
  for (size_t i = 0; i < nf; i++) C[3 + i + nu * i] = 1.0;
  st = titop_ss_new(n, ny, nu, A, B, C, D, out);
done:
  free(A), free(B), free(C), free(D);
  return st;
}

/* The closed loop from the noise inputs to the performance outputs [root attitude; LOS]. */
static titop_status closed_loop(const mission_loop *lp, const titop_ss *P, const titop_ss *N, const titop_ss *B,
                                titop_ss **out) {
  titop_status st = TITOP_OK;
  titop_lft *Pl = NULL, *Pr = NULL, *Z = NULL, *Nl = NULL, *left = NULL, *a = NULL, *Bl = NULL, *cl = NULL;
  size_t ny = lp->na + 3, nz = lp->natt + lp->nlos, nw = 0, oi[TITOP_LOOP_MAXOUT];
  double zero[5 * MAXNOISE] = {0}; /* z does not depend on w directly */
  titop_ss_dims(N, NULL, &nw, NULL);
  for (size_t i = 0; i < nz; i++) oi[i] = ny + i;
  for (size_t i = 0; i < ny; i++) oi[nz + i] = i;
  size_t ii[5] = {0, 1, 2, 3, 4};
  TITOP_TRY(titop_lft_new_ss(P, &Pl));
  TITOP_TRY(titop_lft_select(Pl, nz + ny, oi, 3 + lp->nfsm, ii, &Pr)); /* outputs [z; y] */
  TITOP_TRY(titop_lft_new_const(nz, nw, zero, &Z));
  TITOP_TRY(titop_lft_new_ss(N, &Nl));
  TITOP_TRY(titop_lft_vcat(Z, Nl, &left));
  TITOP_TRY(titop_lft_hcat(left, Pr, &a)); /* inputs [w; u] */
  TITOP_TRY(titop_lft_new_ss(B, &Bl));
  TITOP_TRY(titop_lft_star(a, Bl, 3 + lp->nfsm, ny, &cl));
  TITOP_TRY(titop_lft_nominal(cl, out));
done:
  titop_lft_free(Pl), titop_lft_free(Pr), titop_lft_free(Z), titop_lft_free(Nl);
  titop_lft_free(left), titop_lft_free(a), titop_lft_free(Bl), titop_lft_free(cl);
  return st;
}

/* The closed loop G from the noise to the n outputs sel (a requirement's signal), reduced: made
 * minimal as the plant (mission__loop_reduce: round-off, the quasi-static part on its own scale;
 * what the noise does not reach or the signal does not see goes: the root attitude's integrators
 * duplicate the plant's rigid-body states, x_int - theta having no input; in an FGS phase the
 * gyro-propagated attitude about the LOS drifts, but the LOS does not see it), then the modes above
 * CL_WMAX_NYQ Nyquist frequencies truncated (the held noise's PSD falls as sinc^2(w T / 2) there:
 * the white model does not hold). stable: every pole left has zeta > 0 and is not quasi-static
 * (|s| > MISSION_SLOW_W): a random walk, e.g. the APE about the LOS in an FGS phase, is not. */
static titop_status signal_loop(const titop_ss *G, size_t n, const size_t *sel, const double *q, double ts,
                               titop_ss **out, int *stable) {
  titop_status st = TITOP_OK;
  titop_lft *Gl = NULL, *Gs = NULL;
  titop_ss *S = NULL, *Sm = NULL, *Sq = NULL, *Sslow = NULL;
  double *b = NULL, *d = NULL;
  size_t nu = 0, nx = 0, *ii = NULL;
  titop_mat am, bm, cm, dm;
  titop_ss_dims(G, NULL, &nu, NULL);
  TITOP_TRY(titop__calloc(nu + 1, sizeof *ii, &ii));
  for (size_t j = 0; j < nu; j++) ii[j] = j;
  TITOP_TRY(titop_lft_new_ss(G, &Gl));
  TITOP_TRY(titop_lft_select(Gl, n, sel, nu, ii, &Gs));
  TITOP_TRY(titop_lft_nominal(Gs, &S));
  TITOP_TRY(mission__loop_reduce(S, &Sm));
  /* unit-intensity inputs: B and D scaled by sqrt(q_j) */
  TITOP_TRY(titop_ss_get_abcd(Sm, &am, &bm, &cm, &dm));
  nx = am.rows;
  TITOP_TRY(titop__calloc(nx * nu + 1, sizeof *b, &b));
  TITOP_TRY(titop__calloc(n * nu + 1, sizeof *d, &d));
  for (size_t j = 0; j < nu; j++) {
    for (size_t i = 0; i < nx; i++) b[i + nx * j] = TITOP_MAT(&bm, i, j) * sqrt(q[j]);
    for (size_t i = 0; i < n; i++) d[i + n * j] = TITOP_MAT(&dm, i, j) * sqrt(q[j]);
  }
  {
    double *c = NULL;
    TITOP_TRY(titop__calloc(n * nx + 1, sizeof *c, &c));
    for (size_t j = 0; j < nx; j++)
      for (size_t i = 0; i < n; i++) c[i + n * j] = TITOP_MAT(&cm, i, j);
    double *a = NULL;
    if ((st = titop__calloc(nx * nx + 1, sizeof *a, &a)) >= 0) {
      for (size_t j = 0; j < nx; j++)
        for (size_t i = 0; i < nx; i++) a[i + nx * j] = TITOP_MAT(&am, i, j);
      st = titop_ss_new(nx, nu, n, a, b, c, d, &Sq);
    }
    free(a), free(c);
    if (st < 0) goto done;
  }
  /* the quasi-static modes left (|s| <= MISSION_SLOW_W): a random walk of diffusion C_s B_s, kept
   * (the signal is not stationary) when over 1/MISSION_SLOW_W s it would add more than SLOW_SHARE
   * of the rest's variance, else dropped (a cancellation the reduction did not see, e.g. the
   * gyro-propagated attitude about the LOS under the FSM's type-2 loop) */
  TITOP_TRY(titop_modred_modal(Sq, 0.0, MISSION_SLOW_W, 0, &Sslow));
  TITOP_TRY(titop_modred_modal(Sq, nextafter(MISSION_SLOW_W, INFINITY), CL_WMAX_NYQ * 3.14159265358979323846 / ts, 0, out));
  {
    titop_mat as, bs, cs;
    double h2 = 0.0, walk = 0.0;
    TITOP_TRY(titop_ss_get_abcd(Sslow, &as, &bs, &cs, NULL));
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < nu; j++) {
        double v = 0.0;
        for (size_t k = 0; k < as.rows; k++) v += TITOP_MAT(&cs, i, k) * TITOP_MAT(&bs, k, j);
        walk += v * v;
      }
    TITOP_TRY(titop_norm_h2(*out, &h2));
    *stable = !(walk / MISSION_SLOW_W > SLOW_SHARE * h2 * h2);
  }
  { /* and no unstable mode in the rest */
    size_t nr = 0, nm = 0;
    double *wn = NULL, *zeta = NULL;
    titop_ss_dims(*out, &nr, NULL, NULL);
    if ((st = titop__calloc(nr + 1, sizeof *wn, &wn)) >= 0 && (st = titop__calloc(nr + 1, sizeof *zeta, &zeta)) >= 0 &&
        (st = titop_ss_damp(*out, &nm, wn, zeta)) >= 0)
      for (size_t i = 0; i < nm; i++) *stable &= zeta[i] > 0.0;
    free(wn), free(zeta);
    if (st < 0) goto done;
  }
done:
  titop_lft_free(Gl), titop_lft_free(Gs);
  titop_ss_free(S), titop_ss_free(Sm), titop_ss_free(Sq), titop_ss_free(Sslow);
  free(ii), free(b), free(d);
  if (st < 0) {
    titop_ss_free(*out);
    *out = NULL;
  }
  return st;
}

/* The budget of requirement r on the closed loop G (outputs [att (natt); los (nlos)]) driven by
 * white noise of intensity Q = diag(nz->q). */
static titop_status budget_req(const mission_loop *lp, const titop_scenario_req *r, double ts, const titop_ss *G,
                               const noise *nz, titop_mission_budget_entry *e) {
  titop_metrics_spec s = r->metric;
  s.ts = ts;
  s.weight = TITOP_METRICS_WEIGHT_SAMPLED; /* the samples the time domain judges */
  int pooled = s.index == TITOP_METRICS_RPE && s.rpe == TITOP_METRICS_RPE_POOLED;
  int att = r->signal == TITOP_SIGNAL_ATTITUDE;
  size_t o0 = att ? 0 : lp->natt, ns = att ? lp->natt : lp->nlos, sel[3];
  if (ns == 0) return TITOP_OK; /* the model has not this signal: not evaluated */
  double var[3] = {0, 0, 0}, err[3] = {0, 0, 0}, kg, kr;
  size_t all[3] = {0, 1, 2};
  for (size_t a = 0; a < ns; a++) sel[a] = o0 + a;
  titop_status st = TITOP_OK;
  titop_ss *S = NULL;
  if (nz->nw) {
    if ((st = signal_loop(G, ns, sel, nz->q, ts, &S, &e->stable)) < 0) return st;
    if (e->stable) st = titop_metrics_ss_var(&s, S, ns, all, NULL, NULL, NULL, VAR_RELTOL, var, err);
    titop_ss_free(S);
    if (st >= 0 && !e->stable) return TITOP_OK;
  }
  if (st >= 0) st = titop_metrics_gauss_factor(r->probability, &kg);
  if (st >= 0) st = titop_metrics_rayleigh_factor(r->probability, &kr);
  if (st < 0) return titop__err_wrap(st, "titop_mission_budget");
  e->evaluated = 1;
  e->value = -1.0;
  for (size_t a = 0; a < ns; a++) {
    e->sigma[a] = sqrt(var[a]);
    e->relerr = fmax(e->relerr, var[a] > 0.0 ? err[a] / var[a] : 0.0);
    double f = pooled ? 1.0 : kg;
    if ((r->axes & (1u << a)) && f * e->sigma[a] > e->value) e->factor = f, e->value = f * e->sigma[a], e->worst_axis = a;
  }
  if (!att && (r->axes & TITOP_AXIS_LOS)) { /* the 2-axis angle */
    e->sigma[3] = sqrt(0.5 * (var[0] + var[1]));
    double f = pooled ? sqrt(2.0) : kr;
    if (f * e->sigma[3] > e->value) e->factor = f, e->value = f * e->sigma[3], e->worst_axis = 3;
  }
  return TITOP_OK;
}

titop_status titop_mission_budget(const titop_mission *m, const titop_spec *spec, size_t nsamples, uint64_t seed,
                                  size_t cap, titop_mission_budget_entry *out, size_t *nout) {
  TITOP_ENTER();
  if (!m || !spec || !nout || (cap && !out)) TITOP_FAIL(TITOP_E_NULL, "an argument is NULL");
  titop_status st = TITOP_OK;
  titop_lft *full = NULL;
  titop_ss *P = NULL, *N = NULL, *B = NULL, *G = NULL;
  mission_loop lp = {0};
  double *vals = NULL;
  const titop_scenario *sc = mission__scenario_of(m);
  const ctl_design *d = mission__design_of(m);
  size_t nph = titop_scenario_nphases(sc), nrq = titop_scenario_nreqs(sc), cnt = 0;
  *nout = 0;
  TITOP_TRY(titop_spec_build(spec, NULL, &full, NULL));
  TITOP_TRY(titop__calloc(titop_lft_nblocks(full) + 1, sizeof *vals, &vals));
  for (size_t p = 0; p < nph; p++) {
    const ctl_law *l = mission__law_of(m, p);
    size_t nr = 0;
    for (size_t i = 0; i < nrq; i++) {
      titop_scenario_req r;
      titop_scenario_get_req(sc, i, &r);
      nr += r.phase == p;
    }
    if (!nr || !mission__loop_analysed(l)) continue;
    noise nz;
    TITOP_TRY(mission__loop_new(__func__, m, full, p, 1, &lp));
    noise_model(m, &lp, &nz);
    TITOP_TRY(noise_ss(&nz, lp.na + 3, &N));
    TITOP_TRY(law_ss(&lp, l, d, &B));
    for (size_t k = 0; k <= nsamples; k++) {
      TITOP_TRY(mission__loop_plant(&lp, m, full, k, seed, vals, &P));
      TITOP_TRY(closed_loop(&lp, P, N, B, &G));
      for (size_t i = 0; i < nrq; i++) {
        titop_scenario_req r;
        titop_scenario_get_req(sc, i, &r);
        if (r.phase != p) continue;
        titop_mission_budget_entry e;
        memset(&e, 0, sizeof e);
        e.req = i;
        e.phase = p;
        e.sample = k;
        e.bound = r.bound;
        e.value = NAN;
        e.stable = 1;
        TITOP_TRY(budget_req(&lp, &r, l->ts, G, &nz, &e));
        if (cnt < cap) out[cnt] = e;
        cnt++;
      }
      titop_ss_free(P), titop_ss_free(G);
      P = G = NULL;
    }
    mission__loop_free(&lp);
    titop_ss_free(N), titop_ss_free(B);
    N = B = NULL;
  }
  *nout = cnt;
done:
  titop_lft_free(full);
  mission__loop_free(&lp);
  titop_ss_free(P), titop_ss_free(N), titop_ss_free(B), titop_ss_free(G);
  free(vals);
  return st;
}
