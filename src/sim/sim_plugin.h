/* sim_plugin.h -- the controller-library loader shared by the simulator (titop_sim_plugin_new)
 * and the mission runner (src/mission), which hands a controller more channels than the
 * simulator's outputs (the mission's reference and phase, docs/mission.md section 5). */
#ifndef TITOP_SRC_SIM_SIM_PLUGIN_H
#define TITOP_SRC_SIM_SIM_PLUGIN_H

#include <stddef.h>

#include "titop/sim.h"

/* Load the library at path, call its titop_controller_init with the host's output and command
 * names (borrowed: they must outlive the plugin) and the time grid `step`, map its sensors and
 * actuators to them. Errors as titop_sim_plugin_new's. Caller frees with titop_sim_plugin_free. */
titop_status titop__plugin_open(const char *path, const char *args, double step, size_t nout,
                                const char *const *onames, size_t nin, const char *const *inames,
                                titop_sim_plugin **out);

/* One controller call: gather the sensors from the host's outputs y, call titop_controller_step
 * with the held commands, check them (finite), scatter them into the host's commands u. */
titop_status titop__plugin_call(titop_sim_plugin *p, double t, const double *y, double *u);

#endif
