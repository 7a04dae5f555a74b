/* mission_margins.c -- stability margins of the baseline laws on the LFT (docs/mission.md section
 * 5.5): for each phase driven by the wheels, at the nominal values and at sampled spacecraft,
 * the loop of mission_loop.c broken at the body torque and
 *  - its disk margins (loop-at-a-time per body axis and multi-loop) by titop_margins_disk
 *    (Seiler, Packard and Gahinet 2020);
 *  - the classical margins of each axis's loop with the other two closed, L_i = 1/S_ii - 1
 *    (MATLAB loopsens' "Li"), by titop_margins_siso: the gain margins on both sides, the phase
 *    margin, their crossover frequencies and the delay margin. The disk of the disk margin
 *    contains the pure gain and pure phase changes, so the disk-based values bound these from
 *    below (Seiler et al. 2020, section "Disk margins and classical margins").
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "mission_internal.h"
#include "titop/lft.h"
#include "titop/margins.h"
#include "titop/spec.h"

/* Algorithmic constants: the frequency grid of the disk margins (refined between points by
 * titop_margins_disk). It starts above 0: the free-floating model keeps quasi-static motions the
 * attitude loop does not act on (an array turning freely about its drive), whose closed-loop
 * poles sit at 0 and make S(0) singular. MAXCROSS: the phase crossings kept per loop. */
#define NGRID 600
#define GRID_LO 1e-4 /* rad/s */
#define GRID_HI 1e4  /* rad/s */
#define MAXCROSS 64
#define DEG (180.0 / 3.14159265358979323846)

static titop_status axis_loop(const titop_lft *L, int i, titop_ss **out);
static titop_status classical(const titop_ss *P, const titop_ss *K, titop_mission_margin *r);

/* L_i of axis i: L = K P at the plant input (K outputs -T), inputs and outputs ordered [i, others],
 * the others closed by u_o = -y_o (titop_lft_star with -I_2). */
static titop_status axis_loop(const titop_lft *L, int i, titop_ss **out) {
  titop_status st = TITOP_OK;
  titop_lft *Lp = NULL, *neg = NULL, *Li = NULL;
  size_t idx[3] = {(size_t)i, (size_t)(i + 1) % 3, (size_t)(i + 2) % 3};
  double mi[4] = {-1.0, 0.0, 0.0, -1.0};
  TITOP_TRY(titop_lft_select(L, 3, idx, 3, idx, &Lp));
  TITOP_TRY(titop_lft_new_const(2, 2, mi, &neg));
  TITOP_TRY(titop_lft_star(Lp, neg, 2, 2, &Li));
  TITOP_TRY(titop_lft_nominal(Li, out));
done:
  titop_lft_free(Lp), titop_lft_free(neg), titop_lft_free(Li);
  return st;
}

/* The classical margins of the three axis loops of K P (its first 3 inputs: the body torques). */
static titop_status classical(const titop_ss *P, const titop_ss *K, titop_mission_margin *r) {
  titop_status st = TITOP_OK;
  titop_lft *Pl = NULL, *Kl = NULL, *L = NULL;
  titop_ss *Li = NULL;
  TITOP_TRY(titop_lft_new_ss(P, &Pl));
  TITOP_TRY(titop_lft_new_ss(K, &Kl));
  TITOP_TRY(titop_lft_mul(Kl, Pl, &L));
  for (int a = 0; a < 3; a++) {
    titop_margin_cross pc[MAXCROSS], gc[MAXCROSS];
    titop_margins cm;
    TITOP_TRY(axis_loop(L, a, &Li));
    TITOP_TRY(titop_margins_siso(Li, MAXCROSS, pc, gc, &cm));
    titop_ss_free(Li);
    Li = NULL;
    double up = INFINITY, down = 0.0, wu = NAN, wd = NAN;
    for (size_t k = 0; k < cm.n_phase && k < MAXCROSS; k++) {
      if (pc[k].margin > 1.0 && pc[k].margin < up) up = pc[k].margin, wu = pc[k].w;
      if (pc[k].margin < 1.0 && pc[k].margin > down) down = pc[k].margin, wd = pc[k].w;
    }
    r->cgm_up_db[a] = 20.0 * log10(up);     /* INFINITY: no crossing above 1 */
    r->cgm_down_db[a] = 20.0 * log10(down); /* -INFINITY: none below */
    r->w_gm_up[a] = wu;
    r->w_gm_down[a] = wd;
    r->cpm_deg[a] = cm.pm * DEG;
    r->w_pm[a] = cm.w_pm;
    r->dm[a] = cm.dm;
  }
done:
  titop_lft_free(Pl), titop_lft_free(Kl), titop_lft_free(L);
  titop_ss_free(Li);
  return st;
}

titop_status titop_mission_margins(const titop_mission *m, const titop_spec *spec, size_t nsamples, uint64_t seed,
                                   size_t cap, titop_mission_margin *out, size_t *nout) {
  TITOP_ENTER();
  if (!m || !spec || !nout || (cap && !out)) TITOP_FAIL(TITOP_E_NULL, "an argument is NULL");
  titop_status st = TITOP_OK;
  titop_lft *full = NULL;
  titop_ss *P = NULL;
  mission_loop lp = {0};
  double *vals = NULL;
  size_t nph = titop_scenario_nphases(mission__scenario_of(m)), cnt = 0;
  double grid[NGRID];
  for (size_t i = 0; i < NGRID; i++) grid[i] = GRID_LO * pow(GRID_HI / GRID_LO, (double)i / (NGRID - 1));
  *nout = 0;
  TITOP_TRY(titop_spec_build(spec, NULL, &full, NULL));
  TITOP_TRY(titop__calloc(titop_lft_nblocks(full) + 1, sizeof *vals, &vals));
  for (size_t p = 0; p < nph; p++) {
    if (!mission__loop_analysed(mission__law_of(m, p))) continue;
    TITOP_TRY(mission__loop_new(__func__, m, full, p, 0, &lp));
    for (size_t k = 0; k <= nsamples; k++) {
      titop_disk_margin loops[3], multi;
      TITOP_TRY(mission__loop_plant(&lp, m, full, k, seed, vals, &P));
      st = titop_margins_disk(P, lp.K, TITOP_LOOP_INPUT, 0.0, NGRID, grid, loops, &multi, NULL, NULL);
      if (st < 0 && st != TITOP_E_ARG) goto done; /* TITOP_E_ARG: the closed loop is unstable at the sample */
      if (cnt < cap) {
        titop_mission_margin *r = &out[cnt];
        memset(r, 0, sizeof *r);
        r->phase = p;
        r->sample = k;
        r->stable = st >= 0;
        if (r->stable) {
          for (int a = 0; a < 3; a++) {
            r->alpha[a] = loops[a].alpha;
            r->gm_db[a] = 20.0 * log10(fmin(1.0 / loops[a].gm_lo, loops[a].gm_hi));
            r->pm_deg[a] = loops[a].pm * DEG;
            r->w[a] = loops[a].w;
          }
          r->multi_alpha = multi.alpha;
          r->multi_gm_db = 20.0 * log10(fmin(1.0 / multi.gm_lo, multi.gm_hi));
          r->multi_pm_deg = multi.pm * DEG;
          TITOP_TRY(classical(P, lp.K, r));
        }
      }
      titop_ss_free(P);
      P = NULL;
      titop__err_reset();
      st = TITOP_OK;
      cnt++;
    }
    mission__loop_free(&lp);
  }
  *nout = cnt;
done:
  titop_lft_free(full);
  mission__loop_free(&lp);
  titop_ss_free(P);
  free(vals);
  return st;
}
