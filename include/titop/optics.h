/* titop/optics.h -- line of sight (LOS) of a Ritchey-Chretien telescope with a fast steering
 * mirror: the linear optical sensitivities of Redding & Breckenridge (1991) and the LOS channel
 * of an assembled model (docs/optics.md).
 *
 * Telescope frame T (all geometry below is in T, SI units, angles in rad): origin at the M1
 * vertex, +z the nominal line of sight (towards the object; light travels along -z). M1 is
 * concave, facing +z; M2 is convex, facing M1, its vertex at z = d; the light goes through the
 * central hole of M1 to the flat fast steering mirror (FSM) centred at z = -fsm_dist, which
 * folds it by 90 deg along the unit vector `fold` (perpendicular to z) onto the detector,
 * whose centre is at (0, 0, -fsm_dist) + (bfd - fsm_dist) fold, facing the FSM: the detector
 * lies in the focal plane, a distance bfd (back focal distance) behind the M1 vertex along the
 * unfolded axis.
 *
 * LOS (the two outputs, rad of object-space angle, docs/optics.md section 2 [optics-los]): the
 * object-space direction l whose image falls on the detector centre, written as the small
 * rotation theta = (thx, thy) about the T axes x and y that takes +z to l:
 *     l = e_z + (thx e_x + thy e_y) x e_z = (thy, -thx, 1).
 * For the unfolded telescope this is the image displacement divided by the effective focal
 * length F, with the image inversion removed. Sign check [optics-inv-rot]: turning the whole
 * telescope by a small angle phi about T's x axis gives thx = +phi (the same sign as the FGS
 * and star-tracker angles of titop/channels.h). The LOS is defined by the chief ray: the ray
 * entering along the nominal LOS (-z of the unperturbed frame) through the (displaced) M1 vertex,
 * the centroid of the M1 aperture (Redding & Breckenridge 1991).
 *
 * Element motions (small): x_e = [t_e; phi_e], the translation of the element's reference
 * point and its rotation about that point, both in T. Reference points: M1 vertex (the T
 * origin), M2 vertex, FSM centre (the point of the mirror surface on the axis), detector
 * centre; the payload frame's reference point is the T origin, and its motion moves all four
 * elements rigidly.
 *
 * Module index
 *   titop_optics_spec_defaults(&s)        the SPCM telescope (spcm-data.md 4.1)
 *   titop_optics_rc_conics(r1, r2, d, &k1, &k2)   K1 = -1 - 2 B/(d M^3),  K2 = -1 - 2 (M(2M-1) + B/d)/(M-1)^3
 *   titop_optics_new(&s, &O), titop_optics_free(O)
 *   titop_optics_sensitivity(O, S)        theta = S [x_M1; x_M2; x_FSM; x_DET; x_FRAME]   (2 x 30)
 *   titop_optics_fsm_gain(O, G)           theta = G [a_tip; a_tilt]                        (2 x 2)
 *   titop_optics_efl(O, &F), titop_optics_geometry(O, e, point, normal), titop_optics_fsm_axes(O, axes)
 *   titop_optics_los_gain(O, mounts, K, sources, &n)   theta = K [x_port1; ...] (2 x 6n), port motions
 *   titop_optics_los_channel(L, O, mounts, name, &L')  LOS outputs and FSM inputs appended to a model
 *
 * Uncertain prescriptions are not supported: every quantity is a number (the sensitivities are
 * rational functions of R1, R2, d, bfd; an uncertain prescription would be an LFT of those
 * rational entries, docs/optics.md section 6). Evaluate an uncertain spec at its nominal values.
 */
#ifndef TITOP_OPTICS_H
#define TITOP_OPTICS_H

#include <stddef.h>

#include "titop/channels.h"
#include "titop/lft.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The elements, in the column order of the sensitivity matrix (6 columns each). */
typedef enum titop_optics_elem {
  TITOP_OPTICS_M1 = 0,    /* primary mirror, about its vertex */
  TITOP_OPTICS_M2 = 1,    /* secondary mirror, about its vertex */
  TITOP_OPTICS_FSM = 2,   /* fast steering mirror, about its centre */
  TITOP_OPTICS_DET = 3,   /* detector, about its centre */
  TITOP_OPTICS_FRAME = 4, /* the whole telescope with its detector, about the T origin */
  TITOP_OPTICS_NELEM = 5
} titop_optics_elem;

/* Telescope prescription (lengths in m). */
typedef struct titop_optics_spec {
  double r1;       /* |R1|, vertex radius of curvature of the concave primary, > 0 */
  double r2;       /* |R2|, vertex radius of curvature of the convex secondary, > 0 */
  double k1, k2;   /* conic constants (RC: both hyperboloids, < -1); finite. They enter no
                      first-order quantity: the chief ray meets every surface at its vertex */
  double sep;      /* d, M1-M2 vertex separation, 0 < d < r1/2 */
  double bfd;      /* back focal distance: the focus lies bfd behind the M1 vertex, > 0, within
                      TITOP_OPTICS_FOCUS_TOL B of the paraxial focus (B: M2 to focus) */
  double fsm_dist; /* FSM centre behind the M1 vertex along the axis, 0 < fsm_dist < bfd */
  double fold[3];  /* unit vector of T, perpendicular to z: FSM centre -> detector centre */
} titop_optics_spec;

/* Where an element's motion comes from in an assembled model (titop_optics_los_gain). */
typedef struct titop_optics_mount {
  const char *port;    /* "<body>.<port>": the element moves rigidly with that port, whose motion
                          outputs "<port>.ax .. alz" exist; NULL: the element rides on the
                          TITOP_OPTICS_FRAME mount (not allowed for the frame itself) */
  const double *point; /* the port point in T (m), or NULL: the element's reference point */
  const double *rot;   /* 3 x 3 rotation port frame -> T (v_T = R v_port), column-major, or NULL
                          for the identity */
} titop_optics_mount;

/* Relative distance (to B) by which the given bfd may miss the paraxial focus. */
#define TITOP_OPTICS_FOCUS_TOL 1e-4

typedef struct titop_optics titop_optics;

/* ---- prescription ---------------------------------------------------------- */

/* titop_optics_spec_defaults -- the SPCM telescope: the Hubble RC scaled by 0.5.
 * Purpose:   r1 = 5.52, r2 = 0.679, d = 2.4530355 (Hubble 11.04 m, 1.358 m, 4.906071 m halved),
 *            bfd = 0.75 (Hubble's 1.5 m behind M1, halved), fsm_dist = bfd/2 = 0.375,
 *            fold = +x, k1, k2 from titop_optics_rc_conics (-1.0022985, -1.4968600), giving
 *            F = 28.80 m (f/24 at D = 1.2 m) (spcm-data.md 4.1).
 * Arguments: s [out]. Returns: TITOP_OK; TITOP_E_NULL.
 * Verified:  tests/elements/test_elements_optics.c (test_rc_conics, test_defaults). */
TITOP_API titop_status titop_optics_spec_defaults(titop_optics_spec *s);

/* titop_optics_rc_conics -- conic constants of the Ritchey-Chretien design.
 * Purpose:   the aplanatic two-mirror conditions (zero spherical aberration and coma):
 *            K1 = -1 - (2/M^3)(B/d),  K2 = -1 - (2/(M-1)^3)[M(2M-1) + B/d], with f1 = r1/2,
 *            f2 = r2/2, F = f1 f2/(f2 - f1 + d), M = F/f1, B = M (f1 - d) the M2-to-focus
 *            distance (spcm-data.md 4.1; docs/optics.md eq. (4.1) [optics-rc]).
 * Arguments: r1, r2, d [in] as in titop_optics_spec; k1, k2 [out].
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_NONFINITE; TITOP_E_OUTOFRANGE (r1, r2 or d <= 0,
 *            d >= r1/2); TITOP_E_SPEC (no real focus behind M2: f2 - f1 + d <= 0, or the focus
 *            not behind M1: B <= d). The message names the argument.
 * Method:    closed form: D. J. Schroeder, Astronomical Optics, 2nd ed. (2000), ch. 6 (two-mirror
 *            telescopes: the aplanatic conics), with the paraxial relations of ch. 5.
 * Cost:      O(1). Verified: tests/elements/test_elements_optics.c (test_rc_conics: Hubble's
 *            R1, R2, d give the published K1 = -1.0022985, K2 = -1.49686; scaling invariance). */
TITOP_API titop_status titop_optics_rc_conics(double r1, double r2, double d, double *k1, double *k2);

/* ---- life cycle ------------------------------------------------------------ */

/* titop_optics_new -- validate a prescription and compute its first-order optics.
 * Purpose:   the paraxial quantities (F, M, B) and the 2 x 30 LOS sensitivity matrix S of
 *            titop_optics_sensitivity.
 * Arguments: spec [in]; out [out] NULL on failure.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_NONFINITE (a NaN/Inf field, named "spec.<field>");
 *            TITOP_E_OUTOFRANGE (r1, r2, sep, bfd <= 0; sep >= r1/2; fsm_dist outside (0, bfd));
 *            TITOP_E_ARG (fold not a unit vector within 1e-9, or not perpendicular to z);
 *            TITOP_E_SPEC (no focus behind M1; "focal plane inconsistent": |bfd - bfd_paraxial|
 *            > TITOP_OPTICS_FOCUS_TOL B, the message gives both); TITOP_E_NOMEM.
 * Method:    first-order differential ray trace of the chief ray (docs/optics.md section 3).
 * Cost:      O(1) (a few hundred flops). Ownership: caller frees *out with titop_optics_free.
 * Verified:  tests/elements/test_elements_optics.c (test_errors and everything below). */
TITOP_API titop_status titop_optics_new(const titop_optics_spec *spec, titop_optics **out);

/* titop_optics_free -- release an optics object (NULL accepted). */
TITOP_API void titop_optics_free(titop_optics *o);

/* ---- operations and queries ------------------------------------------------ */

/* titop_optics_sensitivity -- the linear LOS sensitivity matrix.
 * Purpose:   theta = S x, x = [x_M1; x_M2; x_FSM; x_DET; x_FRAME] (30 x 1), each
 *            x_e = [t_e; phi_e] in T about the element's reference point (header), theta in rad
 *            (docs/optics.md eq. (3.6) [optics-sens]). The FRAME block is the rigid-body sum
 *            S_FRAME = sum_e S_e tau_{V_e O} and equals [0 0 0 1 0 0; 0 0 0 0 1 0]
 *            (rigid invariance [optics-inv-rot], [optics-inv-trans]).
 * Arguments: o [in]; s [out] 2 x 30, column-major (ld 2).
 * Returns:   TITOP_OK; TITOP_E_NULL.
 * Method:    Redding & Breckenridge (1991): first-order perturbation of the chief ray's
 *            intersection with and reflection on each surface (vertex curvature only: the
 *            paraxial approximation is exact to first order about the axial ray), the
 *            detector landing point J x, and theta = -Q G^-1 J x with G the plate-scale matrix
 *            (landing point per field angle) and Q the map from field angle to (thx, thy).
 * Cost:      O(1). Ownership: caller's storage.
 * Verified:  tests/elements/test_elements_optics.c (test_exact_trace_agreement: exact conic
 *            ray trace, central differences at 1e-7..1e-5, 1e-3 relative; test_invariances). */
TITOP_API titop_status titop_optics_sensitivity(const titop_optics *o, double s[60]);

/* titop_optics_fsm_gain -- LOS per FSM tip/tilt command.
 * Purpose:   theta = G [a_tip; a_tilt]: a_tip is the FSM rotation about axes[0..2] (normal to
 *            the fold plane: the beam turns by 2 a_tip in the fold plane), a_tilt about
 *            axes[3..5] (in the mirror and the fold plane: the beam turns by 2 cos(45 deg) a_tilt
 *            out of it); G = S_FSM,rot [a1 a2]. SPCM: |G| entries 2 L/F = 0.0260 and
 *            sqrt(2) L/F = 0.0184 rad/rad, L = bfd - fsm_dist (spcm-data.md 4.1).
 * Arguments: o [in]; g [out] 2 x 2 column-major. Returns: TITOP_OK; TITOP_E_NULL.
 *            SPCM (fold +x): G = [0 -sqrt(2) L/F; 2 L/F 0] (tip drives thy, tilt thx)
 *            [optics-fold].
 * Verified:  tests/elements/test_elements_optics.c (test_invariances: exact reflected-beam
 *            angle 2a; test_fsm: exact-trace LOS, closed form). */
TITOP_API titop_status titop_optics_fsm_gain(const titop_optics *o, double g[4]);

/* titop_optics_fsm_axes -- the FSM tip and tilt axes a1 = z x fold, a2 = n_FSM x a1 (unit, T).
 * Arguments: o [in]; axes [out] 6: a1 then a2. Returns: TITOP_OK; TITOP_E_NULL.
 * Verified:  tests/elements/test_elements_optics.c (test_invariances: y and (z - x)/sqrt(2)). */
TITOP_API titop_status titop_optics_fsm_axes(const titop_optics *o, double axes[6]);

/* titop_optics_efl -- effective focal length F = f1 f2/(f2 - f1 + d) (m, > 0), f_i = r_i/2.
 * Returns: TITOP_OK; TITOP_E_NULL. Verified: test_defaults (F = 28.80 m; |det G| = F^2). */
TITOP_API titop_status titop_optics_efl(const titop_optics *o, double *f);

/* titop_optics_geometry -- reference point and unit surface normal of an element (T).
 * Purpose:   M1 (0,0,0), +z; M2 (0,0,d), +z (the local axis of its conic: sag +c r^2/2 along
 *            it, c = 1/r2); FSM (0,0,-fsm_dist), (z + fold)/sqrt(2); detector
 *            (0,0,-fsm_dist) + (bfd - fsm_dist) fold, -fold; FRAME: the origin, +z.
 * Arguments: o [in]; e [in]; point [out] 3; normal [out] 3 (either may be NULL).
 * Returns:   TITOP_OK; TITOP_E_NULL (o); TITOP_E_ARG (e not an element).
 * Verified:  tests/elements/test_elements_optics.c (test_defaults: the SPCM points and normals). */
TITOP_API titop_status titop_optics_geometry(const titop_optics *o, titop_optics_elem e, double point[3],
                                             double normal[3]);

/* ---- channels of an assembled model ----------------------------------------- */

/* titop_optics_los_gain -- the LOS as a static map of port motions.
 * Purpose:   theta = K [x_C1; ...; x_Cn], x_Ck = [t; phi] the small displacement of port k in its
 *            own frame (the double integral of the port's motion outputs "<port>.ax .. alz"):
 *            K_k = sum over the elements e mounted on k of S_e tau_{V_e C_k} diag(R_k, R_k),
 *            tau_{VC} = [I [C - V]x; 0 I] (titop.md 1.3) (docs/optics.md section 5).
 *            Columns in the order of the mounts M1, M2, FSM, DET, FRAME that name a port;
 *            elements whose port is NULL ride on the FRAME mount.
 * Arguments: o [in]; mounts [in] TITOP_OPTICS_NELEM entries, indexed by titop_optics_elem;
 *            k [out] 2 x 6n column-major (room for 2 x 30); sources [out] the 6n source
 *            channel names "<port>.ax" .. "<port>.alz" (room for 30), or NULL; n [out] ports.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (an element with a NULL port and no FRAME
 *            port; an empty port name or one too long for TITOP_CHANNEL_NAME_MAX; a rot that
 *            is not a rotation within 1e-9, named "mounts[<elem>].rot"); TITOP_E_DUPLICATE (two
 *            mounts name one port: leave the others NULL to share the FRAME port);
 *            TITOP_E_NONFINITE (a point or rot entry).
 * Cost:      O(1). Verified: tests/elements/test_elements_optics.c (test_los_channel_rigid). */
TITOP_API titop_status titop_optics_los_gain(const titop_optics *o, const titop_optics_mount mounts[TITOP_OPTICS_NELEM],
                                             double k[60], char sources[30][TITOP_CHANNEL_NAME_MAX], size_t *n);

/* titop_optics_los_channel -- append the LOS outputs and the FSM inputs to a model.
 * Purpose:   outputs "<name>.thx", "<name>.thy" (rad) = K (1/s^2) [a_C1; ...] + G [u_tip; u_tilt]
 *            and inputs "<name>.fsm_tip", "<name>.fsm_tilt" (rad, FSM mechanical angles) appended
 *            last, with K of titop_optics_los_gain and G of titop_optics_fsm_gain. The FSM is a
 *            kinematic input: its reaction on the structure is not modelled.
 * Arguments: a [in] a model with the port motion outputs; o [in]; mounts [in]; name [in]
 *            non-empty; out [out].
 * Returns:   TITOP_OK; the errors of titop_optics_los_gain; TITOP_E_UNKNOWN_NAME (a source
 *            channel is missing); TITOP_E_DUPLICATE (an output or input of those names exists).
 * Method:    titop_lft_integrate (order 2) on the 6n port accelerations, titop_lft_gain_out K on
 *            the second integrals, the first ones dropped (titop_lft_select), the FSM inputs
 *            by titop_lft_hcat with a constant; 12n integrator states are appended (as
 *            titop_channels_sensor does: apply it after any reduction).
 * Cost:      O(N^2 n) for N = states + Delta channels. Ownership: caller frees *out.
 * Verified:  tests/elements/test_elements_optics.c (test_los_channel_rigid: a free rigid
 *            telescope with an uncertain mass, LOS = first two rows of R J^-1 M / s^2 at every
 *            frequency, forces give no LOS, FSM feedthrough G, Delta channels unchanged). */
TITOP_API titop_status titop_optics_los_channel(const titop_lft *a, const titop_optics *o,
                                                const titop_optics_mount mounts[TITOP_OPTICS_NELEM], const char *name,
                                                titop_lft **out);

#ifdef __cplusplus
}
#endif
#endif /* TITOP_OPTICS_H */
