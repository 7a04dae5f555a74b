/* mt_util.h -- helpers shared by the pointing-metrics tests (header only, not part of libtitop).
 *
 * EXPECT asserts a status and a substring of titop_errmsg(); mt_white fills a seeded
 * Gaussian sequence (titop/rng.h); mt_batch_se is the batch-means standard error of the mean
 * of a correlated sequence (the sampling error used by the time-domain oracles). */
#ifndef TITOP_TESTS_METRICS_MT_UTIL_H
#define TITOP_TESTS_METRICS_MT_UTIL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "titop/metrics.h"
#include "titop/rng.h"

#define MT_PI 3.141592653589793238462643383279502884

#define EXPECT(call, code, substr)                                                                      \
  do {                                                                                                  \
    titop_status st_ = (call);                                                                          \
    if (st_ != (code)) fail_msg("%s: got %s (%s)", #call, titop_status_name(st_), titop_errmsg());     \
    if (!strstr(titop_errmsg(), substr)) fail_msg("%s: message '%s' lacks '%s'", #call, titop_errmsg(), substr); \
  } while (0)

#define OK(call)                                                                                        \
  do {                                                                                                  \
    titop_status st_ = (call);                                                                          \
    if (st_ != TITOP_OK) fail_msg("%s: %s (%s)", #call, titop_status_name(st_), titop_errmsg());        \
  } while (0)

/* n standard normal deviates times sigma from stream (seed, stream). */
static inline void mt_white(uint64_t seed, uint64_t stream, size_t n, double sigma, double *x) {
  titop_rng r;
  titop_rng_init(&r, seed, stream, 0);
  for (size_t i = 0; i < n; i++) x[i] = sigma * titop_rng_normal(&r);
}

/* Batch-means estimate of the standard error of the mean of x[0..n-1] with nb batches
 * (valid when a batch is much longer than the correlation length). */
static inline double mt_batch_se(size_t n, const double *x, size_t nb) {
  size_t len = n / nb;
  double mean = 0.0, bm[1000];
  for (size_t b = 0; b < nb; b++) {
    double s = 0.0;
    for (size_t i = 0; i < len; i++) s += x[b * len + i];
    bm[b] = s / (double)len;
    mean += bm[b] / (double)nb;
  }
  double v = 0.0;
  for (size_t b = 0; b < nb; b++) v += (bm[b] - mean) * (bm[b] - mean);
  return sqrt(v / (double)(nb - 1) / (double)nb);
}

static inline titop_metrics_spec mt_spec(titop_metrics_index idx, titop_metrics_rpe rpe, double dt, double dts,
                                         double ts) {
  titop_metrics_spec s;
  titop_metrics_spec_defaults(&s);
  s.index = idx;
  s.rpe = rpe;
  s.dt = dt;
  s.dts = dts;
  s.ts = ts;
  return s;
}

#endif
