/* sim_sensor.c -- sensor measurement models (docs/simulator.md section 10.4): sampling at the
 * sensor's rate with zero-order hold, noise, bias, scale factor, quantisation.
 *
 * Gyro, each axis (Farrenkopf's model in Crassidis' discrete form, simulation.md F.1), sample
 * period T = 1 / rate:                                                        [sim-sens-gyro]
 *   beta_{k+1} = beta_k + sigma_u sqrt(T) N1                       (rate random walk, rrw)
 *   b_{k+1}    = a b_k + B sqrt(1 - a^2) N3,  a = exp(-T / SIM_TAU_BIAS) (bias instability B, Gauss-Markov)
 *   w_m        = (1 + sf) w + bias + (beta_{k+1} + beta_k) / 2 + b_{k+1}
 *                + sqrt(sigma_v^2 / T + sigma_u^2 T / 12) N2 + rho sqrt(rate / 2) N5
 * (sigma_v: arw, rad/sqrt(s); rho: the one-sided white-noise density); then rounded to the
 * quantisation step. Star tracker: the sensor frame's quaternion times a small rotation
 *   q_m = q (x) [cos(|e|/2); sin(|e|/2) e / |e|],  e = bias + lfe sin(n t + phi) + nea N4  [sim-sens-str]
 * (per axis, in the sensor frame; n the orbit rate, or 2 pi / LFE_PERIOD without an orbit; phi
 * uniform, drawn once). Tachometer: (1 + sf) Omega + bias + rho sqrt(rate / 2) N5, quantised.
 *
 * Every noise source of every sensor draws from its own stream of the library's Philox generator
 * (titop/rng.h): stream 16 m + source (m the sensor's index among the spec's sensors and
 * thrusters, the source N1..N5, the initial bias, the LFE phase), sub-stream the sample index
 * k, so that sample k of a source is a pure function of (seed, sensor, source, k): the same seed
 * gives bit-identical measurements whatever else changes, another seed changes only them.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "io/spec_internal.h"
#include "sim_internal.h"
#include "titop/rng.h"

/* ---- algorithmic constants -------------------------------------------------------------------
 * SIM_TAU_BIAS (sim_internal.h) the correlation time of the bias-instability Gauss-Markov process.
 * LFE_PERIOD  period of the star tracker's low-frequency error without an orbit, s (the
 *             thermo-elastic error is orbit-periodic: 95 min at 700 km).
 * SAMPLE_TOL  a sampling instant within this many steps of a grid time is on it.            */
#define LFE_PERIOD 5700.0
#define SAMPLE_TOL 1e-6
/* RING_SPARE  readings of a delay line beyond delay / step: the one at or before t - delay, the
 *             current one, and one for round-off in the ratio.                                   */
#define RING_SPARE 3.0

enum { SRC_RRW = 1, SRC_ARW = 2, SRC_GM = 3, SRC_NEA = 4, SRC_WHITE = 5, SRC_GM0 = 6, SRC_LFE = 7 };

const cJSON *sim__spec_item(const titop_spec *spec, const char *list, const char *name, size_t *index) {
  const cJSON *arr = spec__field(spec->root, list), *it;
  size_t i = 0;
  cJSON_ArrayForEach(it, arr) {
    const cJSON *n = spec__field(it, "name");
    if (cJSON_IsString(n) && strcmp(n->valuestring, name) == 0) {
      *index = i;
      return it;
    }
    i++;
  }
  return NULL;
}

/* A noise field: one number (every axis) or 1 or 3 numbers; 0 when absent. */
static titop_status nums3(const titop_spec *spec, const cJSON *noise, const char *key, spec_path *p, double v[3],
                          int *given) {
  const cJSON *n = noise ? spec__field(noise, key) : NULL;
  v[0] = v[1] = v[2] = 0.0;
  if (!n) return TITOP_OK;
  size_t l = spec__path_key(p, key);
  titop_status st = TITOP_OK;
  if (cJSON_IsArray(n)) {
    int cnt = cJSON_GetArraySize(n);
    if (cnt != 1 && cnt != 3) {
      st = spec__fail(spec, p, TITOP_E_SPEC, "expected 1 or 3 values (one per axis), got %d", cnt);
    } else {
      for (int i = 0; i < cnt && st >= 0; i++) {
        size_t l2 = spec__path_index(p, (size_t)i);
        st = spec__num(spec, cJSON_GetArrayItem(n, i), p, &v[i]);
        spec__path_pop(p, l2);
      }
      if (cnt == 1) v[1] = v[2] = v[0];
    }
  } else {
    st = spec__num(spec, n, p, &v[0]);
    v[1] = v[2] = v[0];
  }
  spec__path_pop(p, l);
  if (st < 0) return titop__err_wrap(st, "titop_sim_new");
  for (int i = 0; i < 3; i++)
    if (!isfinite(v[i])) return spec__fail(spec, p, TITOP_E_SPEC, "noise.%s: not finite", key);
  *given = 1;
  return TITOP_OK;
}

titop_status sim__sensor_build(titop_sim *s, const titop_spec *spec) {
  size_t n = 0;
  for (size_t i = 0; i < s->nsens_out; i++)
    if (i == 0 || s->outputs[i].mount != s->outputs[i - 1].mount) n++;
  if (!n) return TITOP_OK;
  if (!(s->sens = calloc(n, sizeof *s->sens))) TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  for (size_t i = 0; i < s->nsens_out; i++) {
    if (i > 0 && s->outputs[i].mount == s->outputs[i - 1].mount) {
      s->sens[s->nsens - 1].nout++;
      continue;
    }
    sim_sensor *se = &s->sens[s->nsens++];
    se->mount = s->outputs[i].mount;
    se->out0 = i;
    se->nout = 1;
    se->kind = s->outputs[i].kind;
    size_t k = 0;
    const cJSON *node = sim__spec_item(spec, "sensors", spec->mounts[se->mount].name, &k), *noise = spec__field(node, "noise");
    spec_path p;
    spec__path_init(&p, "sensors");
    spec__path_index(&p, k);
    titop_status st = spec__num_field(spec, node, "rate", 0.0, &p, &se->rate);
    if (st >= 0) st = spec__num_field(spec, node, "delay", 0.0, &p, &se->delay);
    if (st < 0) return titop__err_wrap(st, "titop_sim_new");
    if (!(se->rate >= 0.0) || !isfinite(se->rate)) return spec__fail(spec, &p, TITOP_E_SPEC, "rate: must be >= 0 Hz");
    if (!(se->delay >= 0.0) || !isfinite(se->delay)) return spec__fail(spec, &p, TITOP_E_SPEC, "delay: must be >= 0 s");
    int given = se->rate > 0.0 || se->delay > 0.0;
    size_t l = spec__path_key(&p, "noise");
    if ((st = nums3(spec, noise, "nea", &p, se->nea, &given)) < 0) return st;
    if ((st = nums3(spec, noise, "arw", &p, se->arw, &given)) < 0) return st;
    if ((st = nums3(spec, noise, "rrw", &p, se->rrw, &given)) < 0) return st;
    if ((st = nums3(spec, noise, "bias", &p, se->bias, &given)) < 0) return st;
    if ((st = nums3(spec, noise, "bias_instability", &p, se->binst, &given)) < 0) return st;
    if ((st = nums3(spec, noise, "scale_factor", &p, se->sf, &given)) < 0) return st;
    if ((st = nums3(spec, noise, "lfe", &p, se->lfe, &given)) < 0) return st;
    if ((st = nums3(spec, noise, "density", &p, se->dens, &given)) < 0) return st;
    if ((st = nums3(spec, noise, "quantization", &p, se->quant, &given)) < 0) return st;
    spec__path_pop(&p, l);
    se->model = given;
  }
  sim__sensor_reset(s);
  return TITOP_OK;
}

/* n standard normal deviates of sample k of a source. */
static void draw(const titop_sim *s, const sim_sensor *se, unsigned src, long k, size_t n, double *z) {
  titop_rng r;
  titop_rng_init(&r, s->seed, 16u * (uint64_t)se->mount + src, (uint64_t)k);
  for (size_t i = 0; i < n; i++) z[i] = titop_rng_normal(&r);
}

void sim__sensor_reset(titop_sim *s) {
  for (size_t i = 0; i < s->nsens; i++) {
    sim_sensor *se = &s->sens[i];
    double z[3];
    se->k = -1;
    memset(se->beta, 0, sizeof se->beta);
    draw(s, se, SRC_GM0, 0, 3, z);
    for (int a = 0; a < 3; a++) se->gm[a] = se->binst[a] * z[a]; /* the stationary distribution */
    titop_rng r;
    titop_rng_init(&r, s->seed, 16u * (uint64_t)se->mount + SRC_LFE, 0);
    for (int a = 0; a < 3; a++) se->lph[a] = 2.0 * 3.14159265358979323846 * titop_rng_uniform(&r);
    memset(se->held, 0, sizeof se->held);
    se->rbn = se->rb0 = 0;
  }
  sim__fgs_reset(s);
}

/* The delay lines must hold delay / step + 1 readings: grown (oldest first) before a run, when the
 * step may have changed. */
titop_status sim__sensor_prepare(titop_sim *s) {
  for (size_t i = 0; i < s->nsens; i++) {
    sim_sensor *se = &s->sens[i];
    if (!se->model || !(se->delay > 0.0)) continue;
    double need = ceil(se->delay / s->step) + RING_SPARE;
    if (need > 1e8)
      return titop__err_set(TITOP_E_ARG, "titop_sim_run", "sensor '%s': delay %g s is %.3g steps of %g s", s->ynames[se->out0],
                            se->delay, need, s->step);
    size_t cap = (size_t)need, no = se->nout;
    if (cap <= se->rbcap) continue;
    double *t = malloc(cap * sizeof *t), *y = malloc(cap * no * sizeof *y);
    if (!t || !y) {
      free(t);
      free(y);
      return titop__err_set(TITOP_E_NOMEM, "titop_sim_run", "out of memory for the delay line of sensor '%s' (%zu readings)",
                            s->ynames[se->out0], cap);
    }
    for (size_t k = 0; k < se->rbn; k++) {
      size_t j = (se->rb0 + k) % se->rbcap;
      t[k] = se->rbt[j];
      memcpy(y + k * no, se->rby + j * no, no * sizeof *y);
    }
    free(se->rbt);
    free(se->rby);
    se->rbt = t;
    se->rby = y;
    se->rbcap = cap;
    se->rb0 = 0;
  }
  return TITOP_OK;
}

void sim__sensor_free(titop_sim *s) {
  for (size_t i = 0; i < s->nsens; i++) {
    free(s->sens[i].rbt);
    free(s->sens[i].rby);
  }
  free(s->sens);
}

/* Push the ideal reading y at t into the delay line (once per time), dropping what is older than
 * the last reading at or before t - delay. */
static void ring_push(const titop_sim *s, sim_sensor *se, double t, const double *y) {
  size_t no = se->nout;
  if (se->rbn && t <= se->rbt[(se->rb0 + se->rbn - 1) % se->rbcap] + SAMPLE_TOL * s->step) return;
  if (se->rbn == se->rbcap) { /* full (cannot happen after sim__sensor_prepare): the oldest goes */
    se->rb0 = (se->rb0 + 1) % se->rbcap;
    se->rbn--;
  }
  size_t j = (se->rb0 + se->rbn++) % se->rbcap;
  se->rbt[j] = t;
  memcpy(se->rby + j * no, y, no * sizeof *y);
  while (se->rbn >= 2 && se->rbt[(se->rb0 + 1) % se->rbcap] <= t - se->delay) {
    se->rb0 = (se->rb0 + 1) % se->rbcap;
    se->rbn--;
  }
}

/* The ideal reading at tq = t - delay [sim-sens-delay]: linear interpolation between the readings
 * at the steps around tq (a quaternion: its normalised chord, the nearer sign of the second end);
 * before the first reading, the first reading. */
static void ring_read(const sim_sensor *se, double tq, double *y) {
  size_t no = se->nout, j0 = se->rb0, k = 0;
  if (tq <= se->rbt[j0] || se->rbn == 1) {
    memcpy(y, se->rby + j0 * no, no * sizeof *y);
    return;
  }
  while (k + 2 < se->rbn && se->rbt[(se->rb0 + k + 1) % se->rbcap] <= tq) k++;
  size_t ja = (se->rb0 + k) % se->rbcap, jb = (se->rb0 + k + 1) % se->rbcap;
  const double *ya = se->rby + ja * no, *yb = se->rby + jb * no;
  double a = fmin(1.0, (tq - se->rbt[ja]) / (se->rbt[jb] - se->rbt[ja])), sg = 1.0, n = 0.0;
  if (se->kind == SO_QUAT) {
    double d = 0.0;
    for (size_t c = 0; c < no; c++) d += ya[c] * yb[c];
    sg = d < 0.0 ? -1.0 : 1.0;
  }
  for (size_t c = 0; c < no; c++) {
    y[c] = (1.0 - a) * ya[c] + a * sg * yb[c];
    n += y[c] * y[c];
  }
  if (se->kind == SO_QUAT)
    for (size_t c = 0; c < no; c++) y[c] /= sqrt(n);
}

static double quantise(double v, double q) { return q > 0.0 ? q * floor(v / q + 0.5) : v; }

/* 1 when a modelled sensor has a sampling instant at t not yet taken (the run then evaluates the
 * ideal outputs for sim__sensor_sample; otherwise it skips them). */
int sim__sensor_due(const titop_sim *s, double t) {
  if (!(s->effects & TITOP_SIM_EFFECT_SENSORS)) return 0;
  for (size_t i = 0; i < s->nsens; i++) {
    const sim_sensor *se = &s->sens[i];
    double T = se->rate > 0.0 ? 1.0 / se->rate : s->step;
    if (se->model && (se->delay > 0.0 || (long)floor(t / T + SAMPLE_TOL * s->step / T) > se->k)) return 1; /* a delay line takes every step */
  }
  return 0;
}

/* Sample every modelled sensor due at t (its sampling instant j / rate reached since its last
 * sample) from the ideal outputs y; the bias processes step through any skipped instants. */
void sim__sensor_sample(titop_sim *s, double t, const double *y) {
  if (!(s->effects & TITOP_SIM_EFFECT_SENSORS)) return;
  for (size_t i = 0; i < s->nsens; i++) {
    sim_sensor *se = &s->sens[i];
    if (!se->model) continue;
    double T = se->rate > 0.0 ? 1.0 / se->rate : s->step;
    long j = (long)floor(t / T + SAMPLE_TOL * s->step / T);
    if (se->delay > 0.0) ring_push(s, se, t, y + se->out0);
    if (j <= se->k) continue;
    double z[3], beta0[3];
    for (long k = se->k + 1; k <= j; k++) { /* the bias processes, one instant at a time */
      double a = exp(-T / SIM_TAU_BIAS);
      memcpy(beta0, se->beta, sizeof beta0);
      if (k > 0) {
        draw(s, se, SRC_RRW, k, 3, z);
        for (int c = 0; c < 3; c++) se->beta[c] += se->rrw[c] * sqrt(T) * z[c];
        draw(s, se, SRC_GM, k, 3, z);
        for (int c = 0; c < 3; c++) se->gm[c] = a * se->gm[c] + se->binst[c] * sqrt(1.0 - a * a) * z[c];
      }
    }
    se->k = j;
    const double *yi = y + se->out0;
    double yd[4];
    if (se->delay > 0.0) {
      ring_read(se, t - se->delay, yd);
      yi = yd;
    }
    double wn[3];
    draw(s, se, SRC_WHITE, j, 3, z);
    for (int c = 0; c < 3; c++) wn[c] = se->dens[c] * sqrt(0.5 / T) * z[c];
    if (se->kind == SO_GYRO) {
      double na[3];
      draw(s, se, SRC_ARW, j, 3, na);
      for (size_t c = 0; c < 3 && c < se->nout; c++) {
        double sd = sqrt(se->arw[c] * se->arw[c] / T + se->rrw[c] * se->rrw[c] * T / 12.0);
        double v = (1.0 + se->sf[c]) * yi[c] + se->bias[c] + 0.5 * (se->beta[c] + beta0[c]) + se->gm[c] + sd * na[c] + wn[c];
        se->held[c] = quantise(v, se->quant[c]);
      }
    } else if (se->kind == SO_QUAT) {
      double e[3], ne[3], w = s->orb_n > 0.0 ? s->orb_n : 2.0 * 3.14159265358979323846 / LFE_PERIOD;
      draw(s, se, SRC_NEA, j, 3, ne);
      for (int c = 0; c < 3; c++) e[c] = se->bias[c] + se->lfe[c] * sin(w * t + se->lph[c]) + se->nea[c] * ne[c];
      double th = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), cs = cos(0.5 * th), sn = th > 0.0 ? sin(0.5 * th) / th : 0.5;
      double d[4] = {cs, sn * e[0], sn * e[1], sn * e[2]}, q[4];
      const double *p = yi;
      q[0] = p[0] * d[0] - p[1] * d[1] - p[2] * d[2] - p[3] * d[3];
      q[1] = p[0] * d[1] + p[1] * d[0] + p[2] * d[3] - p[3] * d[2];
      q[2] = p[0] * d[2] - p[1] * d[3] + p[2] * d[0] + p[3] * d[1];
      q[3] = p[0] * d[3] + p[1] * d[2] - p[2] * d[1] + p[3] * d[0];
      if (q[0] < 0.0)
        for (int c = 0; c < 4; c++) q[c] = -q[c];
      for (int c = 0; c < 4; c++) se->held[c] = quantise(q[c], se->quant[0]);
    } else if (se->kind == SO_FGS) { /* exposure mean, NEA, field of view (sim_optics.c) */
      double ne[2];
      draw(s, se, SRC_NEA, j, 2, ne);
      sim__fgs_sample(s, se, yi, ne, se->held);
      for (int c = 0; c < 2; c++) se->held[c] = quantise(se->held[c], se->quant[c]);
    } else { /* tachometer */
      se->held[0] = quantise((1.0 + se->sf[0]) * yi[0] + se->bias[0] + wn[0], se->quant[0]);
    }
  }
}

const sim_sensor *sim__sensor_at(const titop_sim *s, size_t out, double *period) {
  if (!s || !(s->effects & TITOP_SIM_EFFECT_SENSORS)) return NULL;
  for (size_t i = 0; i < s->nsens; i++) {
    const sim_sensor *se = &s->sens[i];
    if (out >= se->out0 && out < se->out0 + se->nout) {
      if (!se->model) return NULL;
      *period = se->rate > 0.0 ? 1.0 / se->rate : s->step;
      return se;
    }
  }
  return NULL;
}

/* The held measurements in place of the ideal readings (zero-order hold). */
void sim__sensor_apply(const titop_sim *s, double *y) {
  if (!(s->effects & TITOP_SIM_EFFECT_SENSORS)) return;
  for (size_t i = 0; i < s->nsens; i++) {
    const sim_sensor *se = &s->sens[i];
    if (!se->model || se->k < 0) continue;
    memcpy(y + se->out0, se->held, se->nout * sizeof *y);
  }
}
