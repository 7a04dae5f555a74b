/* bench_mission.c -- wall time of a mission (issue 9, "Benchmark"; docs/mission.md), split by phase,
 * side by side with its baseline: the bare simulator of the same spacecraft, integrator and grid,
 * with no controller, over the same duration (what the mission's guidance, mode manager, laws,
 * design and requirement evaluation add).
 *
 * usage: bench_mission [SCENARIO [STEP]]   default data/scenario.json (its spec) and EXPRK4 at 5e-3 s;
 *        bench_mission --quick             tests/mission/scenario_short.json (60 s)
 * One core (OPENBLAS_NUM_THREADS=1), CPU time of this process (clock()). The phases' times come from
 * the progress reports (every 1 % of the timeline), interpolated at the hand-over times. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "titop/mission.h"
#include "titop/scenario.h"
#include "titop/sim.h"
#include "titop/spec.h"

#define MAXREP 256

typedef struct trace {
  size_t n;
  double t[MAXREP], cpu[MAXREP];
} trace;

static double cpu(void) { return (double)clock() / CLOCKS_PER_SEC; }

static void on_progress(void *user, double t, double duration) {
  trace *tr = user;
  (void)duration;
  if (tr->n < MAXREP) tr->t[tr->n] = t, tr->cpu[tr->n++] = cpu();
}

/* CPU time at mission time t, linear between the reports. */
static double cpu_at(const trace *tr, double t) {
  if (tr->n == 0) return 0.0;
  if (t <= tr->t[0]) return tr->cpu[0] * t / (tr->t[0] > 0 ? tr->t[0] : 1);
  for (size_t k = 1; k < tr->n; k++)
    if (t <= tr->t[k]) return tr->cpu[k - 1] + (tr->cpu[k] - tr->cpu[k - 1]) * (t - tr->t[k - 1]) / (tr->t[k] - tr->t[k - 1]);
  return tr->cpu[tr->n - 1];
}

static int fail(const char *what) {
  fprintf(stderr, "bench_mission: %s: %s\n", what, titop_errmsg());
  return 1;
}

int main(int argc, char **argv) {
  const char *path = TITOP_SOURCE_DIR "/data/scenario.json";
  double step = 5e-3;
  if (argc > 1 && strcmp(argv[1], "--quick") == 0) path = TITOP_SOURCE_DIR "/tests/mission/scenario_short.json";
  else if (argc > 1) path = argv[1];
  if (argc > 2) step = atof(argv[2]);
  titop_scenario *sc = NULL;
  titop_spec *spec = NULL;
  titop_mission *m = NULL;
  titop_sim *sim = NULL;
  if (titop_scenario_read_file(path, &sc) < 0) return fail(path);
  const char *sp = titop_scenario_spec_path(sc); /* resolved against the scenario's directory */
  if (titop_spec_read_file(sp, &spec) < 0) return fail(sp);
  double dur = titop_scenario_duration(sc);
  printf("# titop mission benchmark: %s (%g s), EXPRK4 at %g s, one core (OPENBLAS_NUM_THREADS=1), CPU time\n", path,
         dur, step);
  /* the mission */
  trace tr = {0};
  double c0 = cpu();
  if (titop_mission_new(spec, sc, 0, NULL, NULL, &m) < 0 || titop_mission_set_method(m, TITOP_SIM_EXPRK4, step) < 0 ||
      titop_mission_set_progress(m, on_progress, &tr) < 0)
    return fail("mission");
  double c_new = cpu() - c0;
  c0 = cpu();
  if (titop_mission_run(m) < 0) return fail("titop_mission_run");
  double c_run = cpu() - c0;
  for (size_t k = 0; k < tr.n; k++) tr.cpu[k] -= c0;
  /* the baseline: the bare simulator over the same duration */
  c0 = cpu();
  if (titop_sim_new(spec, 0, NULL, NULL, &sim) < 0 || titop_sim_set_method(sim, TITOP_SIM_EXPRK4, step, 1e-8, 1e-10) < 0 ||
      titop_sim_set_record_interval(sim, 0.1) < 0 || titop_sim_run(sim, dur) < 0)
    return fail("bare simulator");
  double c_sim = cpu() - c0;
  printf("%-10s %10s %10s %12s %12s\n", "phase", "from [s]", "to [s]", "CPU [s]", "x real time");
  for (size_t i = 0; i < titop_scenario_nphases(sc); i++) {
    titop_scenario_phase ph;
    double t0, t1;
    titop_scenario_get_phase(sc, i, &ph);
    titop_mission_phase_time(m, i, &t0, &t1);
    if (t1 > dur) t1 = dur;
    double c = cpu_at(&tr, t1) - cpu_at(&tr, t0);
    printf("%-10s %10.1f %10.1f %12.2f %12.1f\n", ph.name, t0, t1, c, c > 0 ? (t1 - t0) / c : 0.0);
  }
  printf("%-10s %10s %10.1f %12.2f %12.1f   (set-up %.3f s: simulator, design)\n", "mission", "", dur, c_run,
         dur / c_run, c_new);
  printf("%-10s %10s %10.1f %12.2f %12.1f   (baseline: no controller)\n", "bare sim", "", dur, c_sim, dur / c_sim);
  printf("mission / bare simulator: %.2f\n", c_run / c_sim);
  titop_sim_free(sim);
  titop_mission_free(m);
  titop_spec_free(spec);
  titop_scenario_free(sc);
  return 0;
}
