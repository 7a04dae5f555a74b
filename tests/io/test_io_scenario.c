/* test_io_scenario.c -- the mission scenario file (titop/scenario.h; issue 9 "Mission
 * definition" and What-must-be-shown 6).
 * Oracles: data/scenario.json read back against the numbers written in it (spcm-data.md
 * section 9: 2700 s, 15 deg about X, the requirement bounds in arcseconds, the phase minima
 * and time-outs) and the last phase's room computed here; a table of bad scenarios, each a
 * single substitution in the good one, with the status, the JSON path and a phrase the message
 * must carry. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "testutil.h"
#include "titop/titop.h"
#include "titop/scenario.h"

#define SCENARIO TITOP_SOURCE_DIR "/data/scenario.json"
#define ARCSEC (3.14159265358979323846 / 180.0 / 3600.0)

static char *load(size_t *len) {
  FILE *f = fopen(SCENARIO, "rb");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *t = malloc((size_t)n + 1);
  assert_int_equal(fread(t, 1, (size_t)n, f), (size_t)n);
  t[n] = '\0';
  fclose(f);
  *len = (size_t)n;
  return t;
}

static void test_spcm_scenario(void **state) {
  (void)state;
  titop_scenario *sc = NULL;
  if (titop_scenario_read_file(SCENARIO, &sc) < 0) fail_msg("%s", titop_errmsg());
  assert_true(titop_scenario_duration(sc) == 2700.0);
  double ax[3], angle, omega;
  assert_int_equal(titop_scenario_slew(sc, ax, &angle, &omega), TITOP_OK);
  assert_true(ax[0] == 1.0 && ax[1] == 0.0 && ax[2] == 0.0);
  assert_true(fabs(angle - 15.0 * 3.14159265358979323846 / 180.0) < 1e-15);
  assert_true(omega == 0.012);
  assert_non_null(strstr(titop_scenario_spec_path(sc), "data/spcm.json"));
  /* phases: slew 653..1013 s, coarse 600..960 s, fine: the rest, 2700 - 653 - 600 at most */
  assert_int_equal(titop_scenario_nphases(sc), 3);
  titop_scenario_phase ph[3];
  for (size_t i = 0; i < 3; i++) assert_int_equal(titop_scenario_get_phase(sc, i, &ph[i]), TITOP_OK);
  assert_string_equal(ph[0].name, "slew");
  assert_string_equal(ph[2].name, "fine");
  assert_true(ph[0].min_duration == 653.0 && ph[0].max_duration == 1013.0 && ph[0].hold == 30.0);
  assert_true(ph[1].min_duration == 600.0 && ph[1].max_duration == 960.0 && ph[1].hold == 60.0);
  assert_true(ph[2].max_duration == 2700.0 - 653.0 - 600.0);
  assert_int_equal(ph[2].nactuators, 2);
  assert_string_equal(ph[2].actuators[1], "LOS.fsm_*");
  assert_string_equal(ph[2].sensors[0], "FGS");
  /* hand-over rules: slew on APE1, coarse on APE2 and RPE2, fine none */
  size_t ape1, ape2, rpe2;
  assert_int_equal(titop_scenario_find_req(sc, "APE1", &ape1), TITOP_OK);
  assert_int_equal(titop_scenario_find_req(sc, "APE2", &ape2), TITOP_OK);
  assert_int_equal(titop_scenario_find_req(sc, "RPE2", &rpe2), TITOP_OK);
  assert_int_equal(ph[0].nswitch, 1);
  assert_int_equal(ph[0].switch_reqs[0], ape1);
  assert_int_equal(ph[1].nswitch, 2);
  assert_int_equal(ph[1].switch_reqs[0], ape2);
  assert_int_equal(ph[1].switch_reqs[1], rpe2);
  assert_int_equal(ph[2].nswitch, 0);
  assert_int_equal(titop_scenario_find_req(sc, "APE9", &ape1), TITOP_E_UNKNOWN_NAME);
  /* requirements: the bounds of spcm-data.md section 9 */
  static const struct {
    const char *name;
    titop_metrics_index index;
    double bound, dt, dts;
    unsigned axes;
    titop_scenario_signal sig;
    size_t phase;
  } want[] = {
      {"APE1", TITOP_METRICS_APE, 180.0 * ARCSEC, 0, 0, TITOP_AXIS_X | TITOP_AXIS_Y | TITOP_AXIS_Z, TITOP_SIGNAL_ATTITUDE, 0},
      {"APE2", TITOP_METRICS_APE, 10.0 * ARCSEC, 0, 0, TITOP_AXIS_X | TITOP_AXIS_Y, TITOP_SIGNAL_ATTITUDE, 1},
      {"APE2z", TITOP_METRICS_APE, 60.0 * ARCSEC, 0, 0, TITOP_AXIS_Z, TITOP_SIGNAL_ATTITUDE, 1},
      {"RPE2", TITOP_METRICS_RPE, 1.0 * ARCSEC, 10, 0, TITOP_AXIS_X | TITOP_AXIS_Y, TITOP_SIGNAL_ATTITUDE, 1},
      {"APE3", TITOP_METRICS_APE, 0.1 * ARCSEC, 0, 0, TITOP_AXIS_LOS, TITOP_SIGNAL_LOS, 2},
      {"RPE3", TITOP_METRICS_RPE, 0.01 * ARCSEC, 10, 0, TITOP_AXIS_LOS, TITOP_SIGNAL_LOS, 2},
      {"PDE3", TITOP_METRICS_PDE, 0.02 * ARCSEC, 10, 300, TITOP_AXIS_LOS, TITOP_SIGNAL_LOS, 2},
  };
  assert_int_equal(titop_scenario_nreqs(sc), 7);
  for (size_t i = 0; i < 7; i++) {
    titop_scenario_req r;
    assert_int_equal(titop_scenario_get_req(sc, i, &r), TITOP_OK);
    assert_string_equal(r.name, want[i].name);
    assert_int_equal(r.metric.index, want[i].index);
    assert_true(fabs(r.bound - want[i].bound) <= 1e-15 * want[i].bound);
    if (want[i].dt > 0) assert_true(r.metric.dt == want[i].dt);
    if (want[i].dts > 0) assert_true(r.metric.dts == want[i].dts);
    assert_int_equal(r.axes, want[i].axes);
    assert_int_equal(r.signal, want[i].sig);
    assert_int_equal(r.phase, want[i].phase);
    assert_true(r.probability == 0.95);
    assert_int_equal(r.interp, TITOP_METRICS_TEMPORAL);
  }
  titop_scenario_req r;
  assert_int_equal(titop_scenario_get_req(sc, 7, &r), TITOP_E_ARG);
  titop_scenario_free(sc);
  titop_scenario_free(NULL);
}

/* Each case replaces `from` (first occurrence) by `to` in data/scenario.json. */
static void test_bad_scenarios(void **state) {
  (void)state;
  static const struct {
    const char *what, *from, *to, *path, *phrase;
    titop_status st;
  } cases[] = {
      {"unknown phase", "\"phase\": \"coarse\", \"index\": \"APE\", \"signal\": \"attitude\", \"axes\": [\"x\", \"y\"]",
       "\"phase\": \"cruise\", \"index\": \"APE\", \"signal\": \"attitude\", \"axes\": [\"x\", \"y\"]",
       "requirements[1].phase", "unknown phase 'cruise'", TITOP_E_UNKNOWN_NAME},
      {"window longer than the phase", "\"start\": 623, \"length\": 30", "\"start\": 623, \"length\": 400",
       "requirements[0].length", "after the phase's latest end (1013 s)", TITOP_E_SPEC},
      {"window starting after the phase", "\"start\": 623, \"length\": 30", "\"start\": 1013",
       "requirements[0].start", "at or after its latest end", TITOP_E_SPEC},
      {"missing requirement", "\"requirements\": [\"APE2\", \"RPE2\"]", "\"requirements\": [\"APE2\", \"RPE9\"]",
       "phases[1].switch.requirements[1]", "no requirement 'RPE9'", TITOP_E_UNKNOWN_NAME},
      {"switch on another phase's requirement", "\"requirements\": [\"APE1\"]", "\"requirements\": [\"APE3\"]",
       "phases[0].switch.requirements[0]", "is for phase 'fine'", TITOP_E_SPEC},
      {"negative duration", "\"duration\": 2700", "\"duration\": -2700", "duration", "must be > 0", TITOP_E_RANGE},
      {"negative phase minimum", "\"min_duration\": 600", "\"min_duration\": -600", "phases[1].min_duration",
       "must be >= 0", TITOP_E_RANGE},
      {"time-out before the minimum", "\"max_duration\": 960", "\"max_duration\": 500", "phases[1].max_duration",
       "shorter than min_duration", TITOP_E_SPEC},
      {"minima beyond the timeline", "\"duration\": 2700", "\"duration\": 1000", "phases",
       "add up to 1253 s", TITOP_E_SPEC},
      {"RPE without dt", "\"index\": \"RPE\", \"rpe\": \"pooled\", \"dt\": 10,", "\"index\": \"RPE\",",
       "requirements[3]", "missing required field 'dt'", TITOP_E_SPEC},
      {"PDE separation below its window", "\"dts\": 300", "\"dts\": 5", "requirements[6].dts", "must be >= 10",
       TITOP_E_RANGE},
      {"PDE windows beyond the evaluation window", "\"dts\": 300", "\"dts\": 3000", "requirements[6].dts",
       "longer than the", TITOP_E_SPEC},
      {"probability", "\"probability\": 0.95", "\"probability\": 1.5", "requirements[0].probability",
       "must lie in (0, 1)", TITOP_E_RANGE},
      {"z axis of the LOS", "\"signal\": \"los\", \"axes\": [\"los\"], \"bound\": \"0.1/3600*deg\"",
       "\"signal\": \"los\", \"axes\": [\"z\"], \"bound\": \"0.1/3600*deg\"", "requirements[4].axes[0]",
       "no z axis", TITOP_E_SPEC},
      {"bound 0", "\"bound\": \"0.05*deg\"", "\"bound\": 0", "requirements[0].bound", "must be > 0", TITOP_E_RANGE},
      {"duplicate phase", "{\"name\": \"coarse\",", "{\"name\": \"slew\",", "phases[1].name", "defined twice",
       TITOP_E_DUPLICATE},
      {"unknown index", "\"index\": \"PDE\"", "\"index\": \"JITTER\"", "requirements[6].index", "JITTER",
       TITOP_E_SPEC},
      {"unknown field", "\"hold\": 30}", "\"hold\": 30, \"hysteresis\": 5}", "phases[0].switch.hysteresis",
       "unknown field", TITOP_E_SPEC},
      {"version", "\"titop_scenario\": 1", "\"titop_scenario\": 2", "titop_scenario", "version 2", TITOP_E_SPEC},
      {"truncated file", "\"requirements\": [\n", "\"requirements\": [", "", "JSON syntax error", TITOP_E_SPEC},
  };
  size_t len;
  char *good = load(&len);
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char *at = strstr(good, cases[i].from);
    if (!at) fail_msg("case '%s': text not found", cases[i].what);
    size_t nf = strlen(cases[i].from), nt = strlen(cases[i].to);
    /* the truncated case cuts the file after the substitution */
    int cut = strcmp(cases[i].what, "truncated file") == 0;
    size_t nlen = cut ? (size_t)(at - good) + nt : len - nf + nt;
    char *bad = malloc(len + nt + 1);
    memcpy(bad, good, (size_t)(at - good));
    memcpy(bad + (at - good), cases[i].to, nt);
    if (!cut) memcpy(bad + (at - good) + nt, at + nf, len - (size_t)(at - good) - nf);
    bad[nlen] = '\0';
    titop_scenario *sc = NULL;
    titop_status st = titop_scenario_read_string(bad, nlen, SCENARIO, &sc);
    const char *msg = titop_errmsg();
    if (st != cases[i].st || !strstr(msg, cases[i].path) || !strstr(msg, cases[i].phrase))
      fail_msg("case '%s': status %d (want %d): %s", cases[i].what, st, cases[i].st, msg);
    print_message("%-42s %s\n", cases[i].what, msg);
    assert_null(sc);
    free(bad);
  }
  free(good);
  titop_scenario *sc = NULL;
  assert_int_equal(titop_scenario_read_file("/nonexistent/scenario.json", &sc), TITOP_E_IO);
  assert_int_equal(titop_scenario_read_file(NULL, &sc), TITOP_E_NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_spcm_scenario),
      cmocka_unit_test(test_bad_scenarios),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
