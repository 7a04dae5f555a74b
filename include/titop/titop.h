/* titop/titop.h -- umbrella header of libtitop.
 *
 * titop builds linear uncertain models of flexible multi-body spacecraft in
 * the TITOP (Two-Input Two-Output Port) formalism as LFTs with the minimum
 * number of parameter occurrences (see docs/ and DESIGN).
 *
 * Conventions that hold for every public function (STYLE C1-C4):
 *  - Names: titop_<module>_<verb>[_<variant>]; opaque types titop_<noun>;
 *    constants TITOP_<MODULE>_<NAME>; status codes TITOP_OK, TITOP_E_*, TITOP_W_*.
 *  - Arguments: the object operated on first, then inputs (const), then
 *    in/out, then outputs. Constructors return their object through a final
 *    `titop_x **out`, set to NULL on failure.
 *  - Every function returns titop_status, except pure queries that cannot fail
 *    (sizes, borrowed names, random draws), which return their value.
 *    0 = success; < 0 = failure, outputs untouched; > 0 = warning, result
 *    valid with the documented consequence. titop_errmsg() says why.
 *  - The caller owns what *_new and *_copy return and frees it with *_free,
 *    which accepts NULL. Borrowed pointers (views, names) are valid until the
 *    owner is freed or the borrowed item is set again.
 *  - Matrices are dense, column-major, double precision. SI units; angles in
 *    radians; 6-vectors translation first.
 *  - The library never prints, exits or aborts; it has no global mutable
 *    state except the thread-local error message. Distinct objects may be
 *    used from distinct threads concurrently.
 */
#ifndef TITOP_TITOP_H
#define TITOP_TITOP_H

#include "titop/status.h"
#include "titop/version.h"
#include "titop/mat.h"
#include "titop/la.h"
#include "titop/rng.h"
#include "titop/param.h"
#include "titop/ss.h"
#include "titop/lft.h"
#include "titop/freq.h"
#include "titop/margins.h"
#include "titop/mu.h"
#include "titop/lyap.h"
#include "titop/norms.h"
#include "titop/modred.h"
#include "titop/geom.h"
#include "titop/elements.h"
#include "titop/tree.h"
#include "titop/channels.h"
#include "titop/optics.h"
#include "titop/spec.h"
#include "titop/sim.h"
#include "titop/controller.h"
#include "titop/metrics.h"
#include "titop/scenario.h"
#include "titop/mission.h"
#include "titop/campaign.h"
#include "titop/io.h"
#include "titop/fem.h"
#include "titop/fem_cb.h"

#endif
