/* main.c -- the `titop` command: dispatch to a verb (titop <verb> [options]). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cblas.h>

#include "cli.h"

/* ---- the verb table: one line per verb (cmd_<verb>.c) ---------------------------- */
static const cli_verb verbs[] = {
    {"build", cmd_build, "assemble a spec into an uncertain model, reduce it and export it",
     "usage: titop build SPEC [-o model.mat] [--csv DIR] [--reduce TOL | --no-reduce] [--clamped] [--quiet]\n"
     "  Read SPEC (JSON, docs/spec.md), assemble the spacecraft free-floating (--clamped: the\n"
     "  direct model at the root), reduce it exactly (tolerance TOL, default N^2 eps) and print a\n"
     "  summary: states, channels, parameters with occurrences, lowest flexible frequencies.\n"
     "  -o model.mat   write the model (docs/io.md: A B C D, Ap Bp Cp Dp, blk, names, meta)\n"
     "  --csv DIR      write one CSV file per matrix into the existing directory DIR\n"
     "  Files are written atomically: on any error nothing is written.\n"},
    {"info", cmd_info, "describe a spec or a model file",
     "usage: titop info SPEC|model.mat [--reduce TOL | --no-reduce] [--clamped]\n"
     "  States, channels, parameters with their occurrences (before and after the reduction\n"
     "  for a spec), every flexible frequency of the nominal model.\n"},
    {"eval", cmd_eval, "close some or all parameters at given values",
     "usage: titop eval SPEC|model.mat --set NAME=VALUE [--set ...] -o model.mat [--reduce TOL | --no-reduce]\n"
     "  Close the named parameters at VALUE (physical units; a value outside the range is\n"
     "  allowed with a warning) and write the result (the remaining parameters stay). States the\n"
     "  closing decoupled are removed exactly (structural pass); --reduce TOL asks for the\n"
     "  numerical reduction, --no-reduce for neither. A spec is built first (reduced as by build).\n"},
    {"sample", cmd_sample, "a batch of models evaluated at sampled parameter values",
     "usage: titop sample SPEC|model.mat -n N [--seed S] -o samples.mat [--quiet]\n"
     "  Draw N parameter vectors (each parameter from its distribution; Philox streams keyed\n"
     "  by S and the sample index, so sample k is the same in any batch) and write the\n"
     "  evaluated models as 3-D arrays A B C D with the values (docs/io.md). Progress on stderr.\n"},
    {"freq", cmd_freq, "singular values (or magnitude and phase) of the frequency response",
     "usage: titop freq MODEL [--from IN] [--to OUT] --w WMIN:WMAX:N [--log] [--mag] [--phase]\n"
     "                  [-o out.csv] [--png plot.png] [--reduce TOL | --no-reduce] [--clamped]\n"
     "  MODEL: a spec (JSON, built as by `titop build`), a titop .mat export or any .mat with\n"
     "  A B C D; an uncertain model is taken at its nominal parameter values.\n"
     "  --from, --to   inputs, outputs: comma lists of names, globs (rw*.Tm) or 1-based indices\n"
     "                 (default: all)\n"
     "  --w WMIN:WMAX:N  N >= 2 frequencies in rad/s, linear (--log: logarithmic) spacing\n"
     "  -o out.csv     columns w_rad_s,sigma1..sigmaR (R = min(inputs, outputs), descending);\n"
     "                 --mag, --phase: instead mag:IN->OUT (factor), phase_deg:IN->OUT (degrees,\n"
     "                 in (-180, 180]) per pair. Without -o the CSV goes to stdout.\n"
     "  --png plot.png the magnitudes in dB against rad/s (/usr/bin/python3, matplotlib)\n"},
    {"norm", cmd_norm, "H2, H-infinity or L-infinity norm of the nominal model",
     "usage: titop norm MODEL --h2|--hinf|--linf [...] [--from IN] [--to OUT] [--reduce TOL | --no-reduce]\n"
     "                  [--clamped]\n"
     "  --h2    H2 norm (stable, D = 0); --hinf  H-infinity norm (stable) with the peak frequency;\n"
     "  --linf  L-infinity norm (no pole on the imaginary axis) with the peak frequency.\n"
     "  One line per norm: NAME VALUE [w_peak_rad_s W] (W = inf: the peak is the feedthrough D).\n"},
    {"margins", cmd_margins, "gain, phase and delay margins; disk margins",
     "usage: titop margins MODEL [--loop IN,OUT] [--disk [--skew S]] [--from IN --to OUT] [...]\n"
     "  MODEL (its nominal value) is the loop transfer L, in negative feedback u = r - y.\n"
     "  --loop IN,OUT  the SISO loop from input IN to output OUT (names or 1-based indices);\n"
     "                 without it the model must have one input and one output. Prints every\n"
     "                 phase and gain crossing and the gain, phase and delay margins.\n"
     "  --disk         disk margins of the square L (the --loop pair, the --from/--to\n"
     "                 selection, or the whole model): each loop alone and all loops at once;\n"
     "                 --skew S (default 0: balanced disk, Seiler et al. 2020).\n"},
    {"reduce", cmd_reduce, "a smaller state-space model (balanced, modal, minimal)",
     "usage: titop reduce MODEL --order N | --tol T | --wmax W [--method bt|modal|minreal]\n"
     "                  [--balfree] [--dc] [--from IN] [--to OUT] [-o small.mat] [...]\n"
     "  The nominal model is reduced and written as plain A B C D (docs/io.md section 2).\n"
     "  bt (default): balanced truncation of a stable model to N states, or of the Hankel\n"
     "    singular values > T; prints them and the bound ||G - Gr||_inf <= 2 (tail sum);\n"
     "    --balfree: balancing-free square-root variant (same transfer function).\n"
     "  modal: the N slowest states (|lambda| ascending, complex pairs kept whole) or the modes\n"
     "    with |lambda| <= W rad/s; --dc adds the discarded modes' static gain.\n"
     "  minreal: a minimal realisation (T: relative rank tolerance, default nx^2 eps).\n"},
    {"mu", cmd_mu, "mu bounds and the robust stability margin of an uncertain model",
     "usage: titop mu MODEL --w WMIN:WMAX:N [--log] [-o mu.csv] [--png mu.png] [--reduce TOL | ...]\n"
     "  Upper and lower bounds of mu over the parameter box (normalised, docs/modules/\n"
     "  analysis_robust.md) at each frequency, their peaks, the robust stability margin\n"
     "  (> 1: stable over the declared ranges) and the destabilising parameter values.\n"
     "  -o mu.csv      columns w_rad_s,mu_upper,mu_lower (stdout without -o and --png)\n"},
    {"fem", cmd_fem, "reduce an FE model by Craig-Bampton, or make it a flexible TITOP body",
     "usage: titop fem cb --K FILE --M FILE [--boundary DOFS] [--port NAME=GROUPS ...] [--modes N]\n"
     "                    [--method auto|dense|sparse] [--format FMT] -o cb.mat\n"
     "       titop fem titop --K FILE --M FILE --parent GROUPS [--child NAME=GROUPS ...] [--modes N]\n"
     "                    [--keep K] [--damping XI] [--method ...] [--format FMT] -o body.mat\n"
     "                    [--spec body.json [--name NAME]]\n"
     "  FILE: Matrix Market, Harwell-Boeing (RSA), NASTRAN OUTPUT4 (text or binary) or DMIG punch,\n"
     "  from the extension or the content (--format mtx|hb|op4|dmig to force); FILE:NAME picks\n"
     "  the matrix NAME of an OUTPUT4 or punch file.\n"
     "  DOFS: comma list of 1-based DOFs i, ranges i-j, or GRID:123456 (matrices with labels).\n"
     "  GROUPS: DOFS@x,y,z[;DOFS@x,y,z...]: DOFs of grids at (x, y, z) (m) tied rigidly to the\n"
     "  port (RBE2); the port point is the first group's. Without labels DOF i is component\n"
     "  (i - 1) mod 6 + 1 of its grid.\n"
     "  cb: K_cb and M_cb (boundary coordinates first, then --modes N fixed-interface modes,\n"
     "  default 20), omega (rad/s), dofmap [kind (0 DOF, 1 port, 2 mode), index, component].\n"
     "  titop: clamped at the parent port P, children released: D_P, L_P, omega, Phi_<child>\n"
     "  (row k = mode k at the port), points; --keep K the lowest K cantilever modes; --spec\n"
     "  writes a \"flexible\" body (docs/spec.md) holding the same data with damping XI.\n"},
    {"sim", cmd_sim, "time histories of the nonlinear simulator (optionally with a controller library)",
     "usage: titop sim SPEC [--set NAME=VALUE ...] [--duration T] [--seed S] [--method rk4|exprk4|cvode]\n"
     "                 [--step DT] [--rtol R --atol A] [--record DT] [--input NAME=VALUE ...]\n"
     "                 [--state NAME=VALUE ...] [--controller lib.so [--controller-args STR]]\n"
     "                 [--ideal] [-o run.mat] [--csv DIR] [--quiet]\n"
     "       titop sim SPEC --scenario FILE [--set ...] [--seed S] [--method M --step DT]\n"
     "                 [--controller lib.so] -o run.mat [--csv DIR]\n"
     "  Simulate the spacecraft of SPEC (docs/simulator.md) at the --set parameter values (the\n"
     "  others nominal) from rest for T s (default 10): states, sensor and truth outputs and the\n"
     "  commands, every --record DT s (default every step; with CVODE every controller period).\n"
     "  --method rk4 (fixed step DT, default the spec's simulation.step; must be below RK4's\n"
     "  stability limit, named in the error) or cvode (DT the grid of the records and controller).\n"
     "  --input NAME=VALUE holds a command (N, N m); --state NAME=VALUE sets an initial state\n"
     "  (the quaternion is normalised). --controller: a shared library with the C ABI of\n"
     "  titop/controller.h (docs/controller.md), called at its rate with zero-order hold.\n"
     "  --seed S: the seed of every noise stream (default the spec's simulation.seed).\n"
     "  --ideal: no environment, wheel limits, friction, imbalance, PWM or sensor models (the\n"
     "  LFT's physics); by default every effect the spec gives acts (docs/simulator.md).\n"
     "  -o run.mat: t (ns x 1), x, y, u (ns x channels), state_names, output_names,\n"
     "  input_names (comma-separated), settings [T DT record seed], method, status.\n"
     "  --csv DIR: states.csv, outputs.csv, inputs.csv (header t,<names>). Progress on stderr.\n"
     "  A run that fails part-way writes what it recorded (status names the error) and exits 1.\n"
     "  --scenario FILE: fly the scenario's timeline (docs/mission.md) with the spec's controllers\n"
     "  (or --controller) and write its histories, recorded every controller period; the\n"
     "  compliance report is `titop mission`'s.\n"},
    {"linearize", cmd_linearize, "the simulator's numerical Jacobian about rest (A B C D)",
     "usage: titop linearize SPEC [--set NAME=VALUE ...] [--input NAME=VALUE ...] [--state NAME=VALUE ...]\n"
     "                       [--with-effects] -o lin.mat\n"
     "  Linearise the nonlinear simulator by central differences (titop_sim_linearize) about rest\n"
     "  at the --set parameter values (array angles, wheel speeds; the others nominal): plain\n"
     "  A B C D with InputName, OutputName, StateName (docs/io.md), the channel names of the\n"
     "  LFT where they exist (inputs; the root acceleration <root>.P.ax..alz; modal states).\n"
     "  The model is the ideal one, the LFT's physics (--with-effects: the spec's environment,\n"
     "  friction, ... included where they are differentiable).\n"},
    {"mission", cmd_mission, "fly a scenario's timeline and write its pointing report",
     "usage: titop mission SPEC --scenario FILE [--set NAME=VALUE ...] [--seed S]\n"
     "                     [--controller lib.so [--controller-args STR]] [--margins N] [--budget N] [--no-report]\n"
     "                     [--method rk4|exprk4|cvode] [--step DT]\n"
     "                     [--quiet] -o DIR\n"
     "  Fly the scenario (docs/mission.md): slew, coarse and fine pointing on the nonlinear simulator\n"
     "  with the baseline laws of the spec's simulation.controllers, or a user controller library\n"
     "  (titop/controller.h; it also reads mission.qref0..3, mission.wref_*, mission.aref_*,\n"
     "  mission.phase). The mode manager switches phase; every requirement is then judged on the\n"
     "  true errors. DIR receives run.mat (t, y, u), mission.mat (t and the mission channels att.*,\n"
     "  los.*, att_meas.*, los_meas.*, mission.*), results.json (phases, compliance table, science\n"
     "  time) and, unless --no-report, report.md, index.html and PNG plots drawn by\n"
     "  scripts/mission_report.py (python3-matplotlib). --margins N: the baseline laws' disk and\n"
     "  classical margins on the LFT at the nominal and N sampled spacecraft (default 20; -1: none).\n"
     "  --budget N: the frequency-domain pointing budget of the attitude and LOS requirements from the\n"
     "  sensor noise, at the nominal and N sampled spacecraft (default 0; -1: none). --method, --step:\n"
     "  the simulator's integrator and grid (default the spec's; exprk4 takes steps far beyond RK4's\n"
     "  stability limit, docs/simulator.md (S7b)).\n"
     "  Exit 0 when the mission ran (whether or not\n"
     "  the requirements pass: see results.json all_pass), 1 when it failed (what it recorded is written).\n"},
    {"campaign", cmd_campaign, "Monte Carlo campaigns of missions or linear analyses (threads, MPI, shards)",
     "usage: titop campaign SPEC --scenario FILE -n N [--seed S] -o DIR [--linear] [-j W] [--shard K/M]\n"
     "                      [--method rk4|exprk4|cvode --step DT] [--controller lib.so [--controller-args STR]]\n"
     "                      [--no-report] [--quiet]\n"
     "       titop campaign rerun DIR --run K [--report OUT] [--quiet]\n"
     "       titop campaign merge -o OUT DIR... [--no-report] [--quiet]\n"
     "  Run N missions (--linear: N analyses of the baseline laws on the LFT, no simulation), run k\n"
     "  on the spacecraft drawn from the spec's uncertain parameters with seed (S, k) and its own\n"
     "  noise seed (docs/campaign.md). DIR receives campaign.json (the settings), runs/run_<k>.json\n"
     "  (one row per run, written as it ends), results.csv and results.mat (run, seed, status,\n"
     "  parameters, every metric, message), summary.json (statistics, worst cases with their\n"
     "  parameters, quantile statements with the runs they rest on) and, unless --no-report,\n"
     "  summary.md, index.html and PNGs (scripts/campaign_report.py). Running it again on DIR\n"
     "  resumes: the runs already recorded are skipped. A run that fails is recorded with its error.\n"
     "  -j W: W worker processes (default: the cores). Under mpirun (built with MPI): rank 0 hands\n"
     "  runs to the other ranks. --shard K/M: the runs k with k mod M = K - 1 (Slurm job arrays);\n"
     "  `merge` joins the shards' directories. `rerun` repeats run K and checks it bit-identical;\n"
     "  --report OUT also writes its `titop mission` report (the worst case's plots).\n"},
    {"metrics", cmd_metrics, "ESA pointing error indices of recorded time histories",
     "usage: titop metrics RUN --signal NAME[,NAME] [--signal ...] --index APE|MPE|RPE|PDE [--dt S] [--dts S]\n"
     "                     [--rpe pooled|end|centre] [--p P] [--interpretation temporal] [--from T0] [--to T1]\n"
     "                     [--bound B] [--series y|x|u]\n"
     "  RUN: a titop sim run file (t, y, output_names; --series x or u for the states or inputs) or\n"
     "  a CSV whose first column is the time (s) and whose header names the channels. Each\n"
     "  --signal is one channel, or two for the 2-axis angle; the samples with T0 <= t <= T1 are\n"
     "  used (uniformly sampled). Prints the index (its window convention stated), its P-quantile\n"
     "  (default 0.95) over time, its rms and max, and PASS/FAIL against --bound (docs/metrics.md).\n"},
    {"validate", cmd_validate, "check a spacecraft spec without building it",
     "usage: titop validate SPEC\n"
     "  Read SPEC (JSON, docs/spec.md): syntax, schema, parameters, expressions, references,\n"
     "  data files, and the construction of every body. Exit 0 if valid, 1 with the JSON path\n"
     "  and line of the first fault on stderr.\n"},
    {"schema", cmd_schema, "print the JSON Schema of the spec format",
     "usage: titop schema\n"
     "  Print the JSON Schema (draft 2020-12) generated from the reader's own tables\n"
     "  (data/titop-spec.schema.json is this output).\n"},
    {"version", cmd_version, "print the library version", "usage: titop version\n"},
};

static const size_t nverbs = sizeof verbs / sizeof verbs[0];

const cli_verb *cli_find_verb(const char *name) {
  for (size_t i = 0; i < nverbs; i++)
    if (strcmp(verbs[i].name, name) == 0) return &verbs[i];
  return NULL;
}

int cli_fail(const char *verb, titop_status st) {
  fprintf(stderr, "titop %s: %s (%s)\n", verb, titop_errmsg()[0] ? titop_errmsg() : titop_status_str(st),
          titop_status_name(st));
  return CLI_BAD_INPUT;
}

int cli_usage(const cli_verb *v, const char *fmt, ...) {
  va_list ap;
  fprintf(stderr, "titop %s: ", v->name);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fprintf(stderr, "\n%s", v->usage);
  return CLI_USAGE;
}

int cli_wants_help(int argc, char **argv) {
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) return 1;
  return 0;
}

int cmd_version(int argc, char **argv) {
  (void)argc;
  (void)argv;
  printf("titop %s\n", titop_version());
  return CLI_OK;
}

static void help(FILE *f) {
  fprintf(f, "usage: titop <verb> [options]    (titop <verb> --help for details)\n\nverbs:\n");
  for (size_t i = 0; i < nverbs; i++) fprintf(f, "  %-10s %s\n", verbs[i].name, verbs[i].summary);
}

int main(int argc, char **argv) {
  /* One BLAS thread unless the user chooses: the same bits on every machine (a threaded
   * product sums in another order) and, for models of a few hundred states, faster. */
  if (!getenv("OPENBLAS_NUM_THREADS")) openblas_set_num_threads(1);
  if (argc < 2) {
    help(stderr);
    return CLI_USAGE;
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    help(stdout);
    return CLI_OK;
  }
  const cli_verb *v = cli_find_verb(argv[1]);
  if (!v) {
    fprintf(stderr, "titop: unknown verb '%s'\n", argv[1]);
    help(stderr);
    return CLI_USAGE;
  }
  if (cli_wants_help(argc - 1, argv + 1)) {
    fputs(v->usage, stdout);
    return CLI_OK;
  }
  return v->run(argc - 1, argv + 1);
}
