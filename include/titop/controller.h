/* titop/controller.h -- the C ABI of a user controller loaded at run time (docs/controller.md).
 *
 * A controller is a shared library (`titop sim --controller libmyctl.so`, titop_sim_plugin_new,
 * titop.Sim(..., controller="libmyctl.so")) that exports, with C linkage:
 *
 *   int  titop_controller_init(titop_controller_desc *desc);          required
 *   int  titop_controller_step(double t, size_t ny, const double *y,
 *                              size_t nu, double *u, void *state);    required
 *   void titop_controller_free(void *state);                           optional
 *
 * This header is the whole contract: it needs nothing else from titop (a controller does not link
 * with libtitop) and depends only on <stddef.h>. The ABI is versioned by
 * TITOP_CONTROLLER_ABI_VERSION; fields are only ever appended to titop_controller_desc, and its
 * `size` field tells the controller how much of it the host knows.
 *
 * Sequence (one simulation):
 *  1. titop fills the "host" fields of desc and calls titop_controller_init(desc) once, before
 *     the run. The controller fills the "controller" fields: its rate (Hz, required), the names
 *     of the simulator outputs it reads (`sensors`, the order of y) and of the commands it writes
 *     (`actuators`, the order of u), and its state pointer. It returns 0, or non-zero on failure
 *     (writing a reason into desc->message). The name arrays must stay valid until
 *     titop_controller_free (static arrays are the usual choice).
 *  2. Every 1/rate s of simulated time (first call at t = 0 of the run), titop calls
 *     titop_controller_step(t, ny, y, nu, u, state) with y the named outputs (ideal or noisy
 *     sensors, SI units, the frames of docs/simulator.md section 4) and u, on entry, the commands
 *     held until now. The controller writes u (N, N m) and returns 0; the commands are held until
 *     the next call (zero-order hold). A non-zero return, or a u that is NaN or infinite, ends
 *     the run with an error naming the library, the time and the channel; the histories recorded
 *     so far are kept. A reason may be written into desc->message (desc stays at the same
 *     address from init to free, so the controller may keep the pointer).
 *  3. titop_controller_free(state), if exported, once at the end (also after a failed init).
 *
 * Threads: the calls for one simulation come from one thread, never concurrently; a library
 * loaded for two simulations gets two init calls and must keep its data in `state`.
 * Verified:  examples/c/pd_controller.c (a PD attitude law), tests/cli/test_cli_sim.py (the closed
 *            loop against the closed-form second-order response; a library that does not load, a
 *            missing symbol, NaN commands, a failing step), tests/python/test_sim.py.
 */
#ifndef TITOP_CONTROLLER_H
#define TITOP_CONTROLLER_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TITOP_CONTROLLER_ABI_VERSION 1
#define TITOP_CONTROLLER_MESSAGE_CAP 256

/* Put before the exported functions of a controller built with -fvisibility=hidden. */
#if defined(__GNUC__)
#define TITOP_CONTROLLER_EXPORT __attribute__((visibility("default")))
#else
#define TITOP_CONTROLLER_EXPORT
#endif

typedef struct titop_controller_desc {
  /* ---- host fields: filled by titop before init, read-only for the controller ---- */
  size_t size;                      /* sizeof(titop_controller_desc) as titop knows it */
  unsigned abi_version;             /* TITOP_CONTROLLER_ABI_VERSION of titop */
  const char *args;                 /* the user's argument string (--controller-args), "" if none */
  double step;                      /* the simulator's time grid (s): the period must be a multiple */
  size_t n_outputs;                 /* every output the simulator offers ... */
  const char *const *output_names;  /* ... by name (sensors first, then truth channels) */
  size_t n_inputs;                  /* every command ... */
  const char *const *input_names;   /* ... by name (wheel torques "rw1.Tm", thrusters, wrenches) */
  /* ---- controller fields: filled by init ---- */
  double rate;                      /* Hz, > 0, 1/rate a whole number of steps */
  size_t ny;                        /* number of sensors; 0 with sensors NULL: all outputs */
  const char *const *sensors;       /* names of the outputs read, the order of y */
  size_t nu;                        /* number of actuators; 0 with actuators NULL: all commands */
  const char *const *actuators;     /* names of the commands written, the order of u */
  void *state;                      /* passed back to step and free; titop never dereferences it */
  char message[TITOP_CONTROLLER_MESSAGE_CAP]; /* a reason on failure (init or step), NUL-terminated */
} titop_controller_desc;

/* The exported functions (the names titop looks up with dlsym). */
typedef int (*titop_controller_init_fn)(titop_controller_desc *desc);
typedef int (*titop_controller_step_fn)(double t, size_t ny, const double *y, size_t nu, double *u, void *state);
typedef void (*titop_controller_free_fn)(void *state);

#ifdef TITOP_CONTROLLER_IMPLEMENTATION
/* Prototypes for the controller's own translation unit: define TITOP_CONTROLLER_IMPLEMENTATION
 * before including this header to have the compiler check the signatures. */
TITOP_CONTROLLER_EXPORT int titop_controller_init(titop_controller_desc *desc);
TITOP_CONTROLLER_EXPORT int titop_controller_step(double t, size_t ny, const double *y, size_t nu, double *u,
                                                  void *state);
TITOP_CONTROLLER_EXPORT void titop_controller_free(void *state);
#endif

#ifdef __cplusplus
}
#endif
#endif /* TITOP_CONTROLLER_H */
