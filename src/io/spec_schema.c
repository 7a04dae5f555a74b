/* spec_schema.c -- the spec format as tables, the check of a document against them
 * (pass 2 of docs/spec.md "Reading"), and the JSON Schema generated from the same tables.
 *
 * One table per object kind lists its fields with their type, whether they are required
 * and a one-line description. The reader rejects any field a table does not list, so a
 * misspelt key never passes silently; the simulator's settings (friction, noise,
 * saturations) are listed like the others and ignored by the linear builder. Units are SI
 * (docs/spec.md), angles in radians.
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "spec_internal.h"

/* ---- scalar and vector types ------------------------------------------------------- */

static const spec_type T_NUMBER = {SK_NUMBER, 0, 0, NULL, NULL, NULL, NULL, "a number or a constant expression"};
static const spec_type T_QTY = {SK_QTY, 0, 0, NULL, NULL, NULL, NULL,
                                "a number, a parameter name or an expression of parameters and constants"};
static const spec_type T_INT = {SK_INT, 0, 0, NULL, NULL, NULL, NULL, "a non-negative integer"};
static const spec_type T_BOOL = {SK_BOOL, 0, 0, NULL, NULL, NULL, NULL, "true or false"};
static const spec_type T_STRING = {SK_STRING, 0, 0, NULL, NULL, NULL, NULL, "a string"};
static const spec_type T_NAME = {SK_NAME, 0, 0, NULL, NULL, NULL, NULL, "a name [A-Za-z_][A-Za-z0-9_]*"};
static const spec_type T_STRINGS = {SK_STRINGS, 0, 0, NULL, NULL, NULL, NULL, "an array of strings"};
static const spec_type T_VEC2 = {SK_VEC, 2, 0, NULL, NULL, NULL, NULL, "2 numbers"};
static const spec_type T_VEC3 = {SK_VEC, 3, 0, NULL, NULL, NULL, NULL, "3 numbers [x, y, z]"};
static const spec_type T_VEC6 = {SK_VEC, 6, 0, NULL, NULL, NULL, NULL, "6 numbers"};
static const spec_type T_VEC = {SK_VEC, 0, 0, NULL, NULL, NULL, NULL, "an array of numbers"};
static const spec_type T_VEC36 = {SK_VEC, 3, 6, NULL, NULL, NULL, NULL,
                                  "3 numbers [xx, yy, zz] or 6 [xx, yy, zz, xy, xz, yz]"};
static const spec_type T_QVEC3 = {SK_QVEC, 3, 0, NULL, NULL, NULL, NULL, "3 values [x, y, z]"};
static const spec_type T_QVEC6 = {SK_QVEC, 6, 0, NULL, NULL, NULL, NULL, "6 values [x, y, z, rx, ry, rz]"};
static const spec_type T_QVEC36 = {SK_QVEC, 3, 6, NULL, NULL, NULL, NULL,
                                   "3 values [xx, yy, zz] or 6 [xx, yy, zz, xy, xz, yz]"};
static const spec_type T_QVEC = {SK_QVEC, 0, 0, NULL, NULL, NULL, NULL, "an array of values, or {\"file\": ...}"};
static const spec_type T_QTYS = {SK_QTYS, 0, 0, NULL, NULL, NULL, NULL,
                                 "one value for all, an array of values, or {\"file\": ...}"};
static const spec_type T_NUMS = {SK_NUMS, 0, 0, NULL, NULL, NULL, NULL, "a number or an array of numbers (constant expressions allowed)"};
static const spec_type T_MATRIX = {SK_MATRIX, 0, 0, NULL, NULL, NULL, NULL,
                                   "rows of numbers [[...], ...], or {\"file\": path, \"format\": \"csv\"|\"mtx\"}"};

static const char *const E_KIND[] = {"uncertain", "varying", NULL};
static const char *const E_DIST[] = {"uniform", "normal", NULL};
static const char *const E_JOINT[] = {"locked", "free", "torque", "driven", NULL};
static const spec_type T_KIND = {SK_ENUM, 0, 0, NULL, NULL, E_KIND, NULL, "parameter kind"};
static const spec_type T_DIST = {SK_ENUM, 0, 0, NULL, NULL, E_DIST, NULL, "Monte Carlo distribution"};
static const spec_type T_JOINT_MODE = {SK_ENUM, 0, 0, NULL, NULL, E_JOINT, NULL, "joint mode"};

#define END_FIELDS {NULL, NULL, 0, NULL}
#define OBJECT(fields, doc) {SK_OBJECT, 0, 0, fields, NULL, NULL, NULL, doc}
#define ARRAY(items, doc) {SK_ARRAY, 0, 0, NULL, items, NULL, NULL, doc}
#define MAP(items, doc) {SK_MAP, 0, 0, NULL, items, NULL, NULL, doc}
#define REQ SF_REQUIRED

/* ---- parameters and constants --------------------------------------------------------- */

static const spec_field F_PARAM[] = {
    {"nominal", &T_NUMBER, REQ, "nominal value (SI unit)"},
    {"range", &T_VEC2, 0, "[lo, hi], lo < hi, containing the nominal"},
    {"percent", &T_NUMBER, 0, "range nominal -+ percent/100 |nominal| (instead of range)"},
    {"delta", &T_NUMBER, 0, "range nominal -+ delta (instead of range)"},
    {"kind", &T_KIND, 0, "uncertain (default) or varying"},
    {"unit", &T_STRING, 0, "SI unit, for the record"},
    {"distribution", &T_DIST, 0, "uniform (default) on the range, or normal truncated to it"},
    {"sigma", &T_NUMBER, 0, "standard deviation of the normal distribution"},
    {"description", &T_STRING, 0, "free text"},
    END_FIELDS};
static const spec_type T_PARAM = OBJECT(F_PARAM, "a parameter");
static const spec_type T_PARAMS = MAP(&T_PARAM, "parameters by name");
static const spec_type T_CONSTS = MAP(&T_NUMBER, "named constants, each a number or an expression of earlier ones");

/* ---- geometry ------------------------------------------------------------------------ */

static const spec_field F_AXIS_ANGLE[] = {
    {"axis", &T_VEC3, REQ, "rotation axis (normalised)"},
    {"angle", &T_NUMBER, REQ, "angle, rad (right-hand rule)"},
    END_FIELDS};
static const spec_type T_AXIS_ANGLE = OBJECT(F_AXIS_ANGLE, "a rotation about an axis");
static const spec_type T_SEQUENCE = ARRAY(&T_AXIS_ANGLE, "rotations R = R_1 R_2 ... (about successive axes)");
static const spec_field F_ROTATION[] = {
    {"dcm", &T_MATRIX, 0, "3 x 3 rotation, rows: v_parent = R v_child"},
    {"axis", &T_VEC3, 0, "rotation axis"},
    {"angle", &T_NUMBER, 0, "rotation angle, rad"},
    {"sequence", &T_SEQUENCE, 0, "product of axis-angle rotations"},
    END_FIELDS};
static const spec_type T_ROTATION = OBJECT(F_ROTATION, "orientation of a child frame in its parent frame: one of "
                                                       "dcm, axis+angle, sequence");
static const spec_type T_PORTS = MAP(&T_VEC3, "child ports by name: their points in the body frame, m");

/* ---- joints ---------------------------------------------------------------------------- */

static const spec_type T_PROFILE = ARRAY(&T_VEC2, "[time, rate] pairs, s and rad/s");
static const spec_field F_JOINT[] = {
    {"axis", &T_VEC3, REQ, "joint axis in the body frame (normalised)"},
    {"mode", &T_JOINT_MODE, REQ, "locked, free, torque (motor torque input) or driven (angle profile input)"},
    {"angle", &T_NUMBER, 0, "configuration angle, rad (default 0)"},
    {"sigma", &T_NAME, 0, "parameter sigma = tan(theta/4) in [-1, 1] giving the angle (instead of angle)"},
    {"stiffness", &T_QTY, 0, "joint (gear) stiffness, N m/rad"},
    {"damping", &T_QTY, 0, "joint damping, N m s/rad"},
    {"inertia", &T_QTY, 0, "local joint inertia about the axis on the body side, kg m^2"},
    {"motor_inertia", &T_QTY, 0, "motor rotor inertia J_m, kg m^2 (reflected as N^2 J_m)"},
    {"gear_ratio", &T_NUMBER, 0, "gear ratio N (default 1)"},
    {"disturbance", &T_BOOL, 0, "a disturbance-torque input on the axis (microstepping harmonics)"},
    {"rate", &T_NUMBER, 0, "simulator: commanded rate, rad/s"},
    {"profile", &T_PROFILE, 0, "simulator: commanded rate r_i from time t_i on, [[t_i, r_i], ...]"},
    {"step_angle", &T_NUMBER, 0, "simulator: output step of the stepper drive, rad"},
    {"microsteps", &T_INT, 0, "simulator: microsteps per step"},
    {"disturbance_amplitude", &T_NUMBER, 0, "simulator: harmonic torque amplitude, N m"},
    {"harmonics", &T_NUMS, 0, "simulator: harmonic orders of the microstep frequency rate microsteps / step_angle"},
    {"description", &T_STRING, 0, "free text"},
    END_FIELDS};
static const spec_type T_JOINT = OBJECT(F_JOINT, "a revolute joint between the body and its parent");

/* ---- modal data -------------------------------------------------------------------------- */

static const spec_type T_SHAPES = MAP(&T_MATRIX, "mode shapes at each child port: n_modes x 6 (row k: mode k)");
static const spec_field F_MODES[] = {
    {"omega", &T_QVEC, 0, "circular frequencies, rad/s (or freq)"},
    {"freq", &T_QVEC, 0, "frequencies, Hz (instead of omega)"},
    {"damping", &T_QTYS, REQ, "modal damping ratios (one for all modes, or one per mode)"},
    {"participation", &T_MATRIX, REQ, "participation factors L_P at the parent port, n_modes x 6"},
    {"shapes", &T_SHAPES, 0, "mode shapes at the child ports"},
    {"keep", &T_INT, 0, "keep the first n modes (default all)"},
    END_FIELDS};
static const spec_type T_MODES = OBJECT(F_MODES, "modal data of a body cantilevered at its parent port");

static const spec_field F_FREQ_UNC[] = {
    {"name", &T_NAME, REQ, "parameter names <name>1, <name>2, ... (shared by bodies using the same name)"},
    {"percent", &T_NUMBER, REQ, "half-width in percent of each nominal frequency"},
    {"modes", &T_INT, 0, "the first n modes (default all kept)"},
    END_FIELDS};
static const spec_type T_FREQ_UNC = OBJECT(F_FREQ_UNC, "uncertain frequencies made parameters (rad/s)");

static const spec_field F_LUMPED[] = {
    {"position", &T_NUMBER, REQ, "abscissa along the beam (a mesh node), m"},
    {"mass", &T_NUMBER, REQ, "mass, kg"},
    {"offset", &T_VEC3, 0, "centre of mass relative to the node, m"},
    {"inertia", &T_VEC36, 0, "inertia about the centre of mass, kg m^2"},
    {"description", &T_STRING, 0, "free text"},
    END_FIELDS};
static const spec_type T_LUMPED = OBJECT(F_LUMPED, "a rigid mass fixed to a beam node");
static const spec_type T_LUMPEDS = ARRAY(&T_LUMPED, "rigid masses on the beam");

/* ---- isolators, tanks, wheels ----------------------------------------------------------- */

static const spec_field F_STRUT[] = {
    {"point", &T_VEC3, REQ, "attachment on the moving side, m"},
    {"direction", &T_VEC3, REQ, "strut axis (normalised)"},
    {"stiffness", &T_QTY, REQ, "axial stiffness, N/m"},
    {"damping", &T_QTY, 0, "axial damping, N s/m"},
    END_FIELDS};
static const spec_type T_STRUT = OBJECT(F_STRUT, "an isolator strut");
static const spec_type T_STRUTS = ARRAY(&T_STRUT, "struts");
static const spec_field F_HEXAPOD[] = {
    {"base_radius", &T_NUMBER, REQ, "radius of the base joints (parent side, plane z = 0), m"},
    {"top_radius", &T_NUMBER, REQ, "radius of the top joints (moving side, plane z = height), m"},
    {"height", &T_NUMBER, REQ, "distance between the planes, m"},
    {"base_angles", &T_VEC6, REQ, "azimuth of each strut's base joint, rad"},
    {"top_angles", &T_VEC6, REQ, "azimuth of each strut's top joint, rad"},
    {"stiffness", &T_QTY, REQ, "axial stiffness of every strut, N/m"},
    {"damping", &T_QTY, 0, "axial damping of every strut, N s/m"},
    END_FIELDS};
static const spec_type T_HEXAPOD = OBJECT(F_HEXAPOD, "six struts between two circles");

static const spec_field F_SLOSH[] = {
    {"point", &T_VEC3, REQ, "rest position of the sloshing mass, m"},
    {"direction", &T_VEC3, REQ, "its direction of motion (normalised)"},
    {"mass", &T_QTY, REQ, "sloshing mass, kg"},
    {"stiffness", &T_QTY, 0, "spring stiffness, N/m (or omega)"},
    {"omega", &T_QTY, 0, "natural frequency, rad/s: stiffness = mass omega^2"},
    {"damping", &T_QTY, 0, "damping, N s/m (or xi)"},
    {"xi", &T_QTY, 0, "damping ratio: damping = 2 xi mass omega (needs omega)"},
    {"pendulum_length", &T_NUMBER, 0, "pendulum model of this length, m (instead of a spring)"},
    END_FIELDS};
static const spec_type T_SLOSH = OBJECT(F_SLOSH, "a sloshing mode");
static const spec_type T_SLOSHES = ARRAY(&T_SLOSH, "sloshing modes");

static const spec_field F_SPIKE[] = {
    {"amplitude", &T_NUMBER, REQ, "friction torque during the pulse, N m"},
    {"width", &T_NUMBER, REQ, "pulse width, fraction of a revolution in (0, 1]"},
    {"angle", &T_NUMBER, 0, "rotor angle where the pulse starts, rad (default 0)"},
    END_FIELDS};
static const spec_type T_SPIKE = OBJECT(F_SPIKE, "a friction spike");
static const spec_type T_SPIKES = ARRAY(&T_SPIKE, "simulator: friction spikes");
static const spec_field F_HARMONIC[] = {
    {"order", &T_NUMBER, REQ, "harmonic number h_i (frequency h_i Omega), > 0"},
    {"force", &T_NUMBER, 0, "radial force coefficient C_i, N s^2/rad^2 (amplitude C_i Omega^2)"},
    {"torque", &T_NUMBER, 0, "rocking torque coefficient, N m s^2/rad^2"},
    {"phase", &T_NUMBER, 0, "phase at phi = 0, rad (default 0)"},
    END_FIELDS};
static const spec_type T_HARMONIC = OBJECT(F_HARMONIC, "a harmonic of the wheel disturbance");
static const spec_type T_HARMONICS = ARRAY(&T_HARMONIC, "simulator: harmonic disturbances (Masterson's empirical model)");
static const spec_field F_FRICTION[] = {
    {"coulomb", &T_NUMBER, 0, "Coulomb friction torque, N m"},
    {"viscous", &T_NUMBER, 0, "viscous friction, N m s/rad"},
    {"stribeck_speed", &T_NUMBER, 0, "Stribeck speed, rad/s"},
    {"breakaway", &T_NUMBER, 0, "breakaway torque, N m"},
    {"spikes", &T_SPIKES, 0, "torque pulses once per revolution (bearing or cage defects)"},
    END_FIELDS};
static const spec_type T_FRICTION = OBJECT(F_FRICTION, "simulator: wheel friction");
static const spec_field F_IMBALANCE[] = {
    {"static", &T_NUMBER, 0, "static imbalance U_s, kg m"},
    {"dynamic", &T_NUMBER, 0, "dynamic imbalance U_d, kg m^2"},
    {"harmonics", &T_HARMONICS, 0, "harmonic forces and torques C_i Omega^2 at h_i Omega"},
    END_FIELDS};
static const spec_type T_IMBALANCE = OBJECT(F_IMBALANCE, "simulator: wheel imbalance");

/* ---- bodies ------------------------------------------------------------------------------ */

static const spec_field F_BODY[] = {
    {"name", &T_NAME, REQ, "body name, unique"},
    {"type", &T_STRING, REQ, "element type"},
    {"parent", &T_NAME, 0, "parent body (absent for the root)"},
    {"port", &T_NAME, 0, "child port of the parent this body's parent port sits on"},
    {"orientation", &T_ROTATION, 0, "body frame in the parent frame (identity by default)"},
    {"joint", &T_JOINT, 0, "a revolute joint at the parent port"},
    {"ports", &T_PORTS, 0, "child ports"},
    {"description", &T_STRING, 0, "free text"},
    END_FIELDS};

#define PARENT_POINT {"parent_point", &T_VEC3, 0, "the parent port P in the body frame, m (default origin)"}
static const spec_field F_RIGID[] = {
    PARENT_POINT,
    {"mass", &T_QTY, REQ, "mass, kg"},
    {"cog", &T_QVEC3, 0, "centre of mass, m"},
    {"inertia", &T_QVEC36, REQ, "inertia about the centre of mass, kg m^2 (J_xy = J(1,2) of the tensor)"},
    END_FIELDS};
static const spec_field F_POINT_MASS[] = {
    PARENT_POINT,
    {"mass", &T_QTY, REQ, "mass, kg"},
    {"position", &T_VEC3, 0, "position of the mass, m"},
    END_FIELDS};
static const spec_field F_MASSLESS[] = {PARENT_POINT, END_FIELDS};
static const spec_field F_FLEXIBLE[] = {
    PARENT_POINT,
    {"mass", &T_QTY, 0, "rigid mass, kg (or mass_matrix)"},
    {"cog", &T_QVEC3, 0, "centre of mass, m"},
    {"inertia", &T_QVEC36, 0, "inertia about the centre of mass, kg m^2"},
    {"mass_matrix", &T_MATRIX, 0, "6 x 6 rigid mass matrix D_P at the parent port"},
    {"modes", &T_MODES, REQ, "modal data"},
    {"frequency_uncertainty", &T_FREQ_UNC, 0, "uncertain frequencies"},
    END_FIELDS};
static const spec_field F_BEAM[] = {
    {"length", &T_NUMBER, REQ, "length along the body x axis from the parent port, m"},
    {"elements", &T_INT, REQ, "number of finite elements"},
    {"young", &T_NUMBER, REQ, "Young's modulus E, Pa"},
    {"shear", &T_NUMBER, REQ, "shear modulus G, Pa"},
    {"density", &T_NUMBER, REQ, "density, kg/m^3"},
    {"area", &T_NUMBER, REQ, "section area, m^2"},
    {"iy", &T_NUMBER, REQ, "second moment about y (bending in x-z), m^4"},
    {"iz", &T_NUMBER, REQ, "second moment about z (bending in x-y), m^4"},
    {"torsion", &T_NUMBER, REQ, "torsion constant J, m^4"},
    {"polar", &T_NUMBER, 0, "polar moment for the rotary inertia of torsion, m^4 (default iy + iz)"},
    {"damping", &T_QTY, 0, "modal damping ratio of every mode (default 0)"},
    {"keep", &T_INT, 0, "modes kept, lowest first (default all)"},
    {"select", &T_VEC, 0, "modes kept by number, 1 = lowest (instead of keep), ascending"},
    {"lumped", &T_LUMPEDS, 0, "rigid masses fixed to nodes"},
    {"frequency_uncertainty", &T_FREQ_UNC, 0, "uncertain frequencies"},
    END_FIELDS};
static const spec_field F_ISOLATOR[] = {
    PARENT_POINT,
    {"center", &T_VEC3, 0, "point C of the moving side where stiffness and damping act, m"},
    {"stiffness", &T_QVEC6, 0, "diagonal stiffness at C [x y z (N/m), rx ry rz (N m/rad)]"},
    {"damping", &T_QVEC6, 0, "diagonal damping at C"},
    {"stiffness_matrix", &T_MATRIX, 0, "6 x 6 stiffness at C (instead of stiffness)"},
    {"damping_matrix", &T_MATRIX, 0, "6 x 6 damping at C"},
    {"struts", &T_STRUTS, 0, "struts (instead of stiffness)"},
    {"hexapod", &T_HEXAPOD, 0, "six struts on two circles (instead of stiffness)"},
    {"mass", &T_QTY, REQ, "moving mass, kg"},
    {"cog", &T_QVEC3, 0, "its centre of mass, m"},
    {"inertia", &T_QVEC36, REQ, "its inertia about its centre of mass, kg m^2"},
    END_FIELDS};
static const spec_field F_PMA[] = {
    PARENT_POINT,
    {"point", &T_VEC3, REQ, "rest position of the proof mass, m"},
    {"axis", &T_VEC3, REQ, "direction of travel (normalised)"},
    {"mass", &T_QTY, REQ, "proof mass, kg"},
    {"stiffness", &T_QTY, REQ, "suspension stiffness, N/m"},
    {"damping", &T_QTY, 0, "suspension damping, N s/m"},
    {"force_max", &T_NUMBER, 0, "simulator: force limit, N"},
    END_FIELDS};
static const spec_field F_WHEEL[] = {
    PARENT_POINT,
    {"center", &T_VEC3, 0, "wheel centre on the spin axis, m"},
    {"axis", &T_VEC3, REQ, "spin axis (normalised)"},
    {"mass", &T_QTY, REQ, "wheel mass (rotor and housing), kg"},
    {"axial_inertia", &T_QTY, REQ, "rotor axial inertia I_w, kg m^2"},
    {"transverse_inertia", &T_QTY, 0, "transverse inertia about the centre, kg m^2"},
    {"speed", &T_QTY, REQ, "rotor speed relative to the housing, rad/s"},
    {"torque_max", &T_NUMBER, 0, "simulator: motor torque limit, N m"},
    {"speed_max", &T_NUMBER, 0, "simulator: speed limit, rad/s"},
    {"torque_noise", &T_NUMBER, 0, "simulator: motor torque noise density, N m/sqrt(Hz)"},
    {"friction", &T_FRICTION, 0, "simulator: friction"},
    {"imbalance", &T_IMBALANCE, 0, "simulator: imbalance (the linear model has the imbalance inputs)"},
    END_FIELDS};
static const spec_field F_TANK[] = {
    PARENT_POINT,
    {"fixed_mass", &T_QTY, REQ, "non-sloshing liquid (and tank) mass, kg"},
    {"fixed_point", &T_VEC3, 0, "its centre of mass, m"},
    {"fixed_inertia", &T_QVEC36, 0, "its inertia, kg m^2 (default 0: a point mass)"},
    {"acceleration", &T_NUMBER, 0, "steady acceleration for pendulum modes, m/s^2"},
    {"modes", &T_SLOSHES, 0, "sloshing modes"},
    END_FIELDS};

static const char *const E_FEM_FMT[] = {"mtx", "hb", "op4", "dmig", NULL};
static const spec_type T_FEM_FMT = {SK_ENUM, 0, 0, NULL, NULL, E_FEM_FMT, NULL, "FE matrix file format"};
static const char *const E_CB_METHOD[] = {"auto", "dense", "sparse", NULL};
static const spec_type T_CB_METHOD = {SK_ENUM, 0, 0, NULL, NULL, E_CB_METHOD, NULL, "Craig-Bampton path"};
static const spec_field F_FEM_MAT[] = {
    {"file", &T_STRING, REQ, "path relative to the spec"},
    {"format", &T_FEM_FMT, 0, "mtx, hb (Harwell-Boeing), op4 (NASTRAN OUTPUT4), dmig (punch); default from the extension"},
    {"matrix", &T_STRING, 0, "the matrix's name in an op4 or dmig file (e.g. KAA)"},
    END_FIELDS};
static const spec_type T_FEM_MAT = OBJECT(F_FEM_MAT, "a sparse FE matrix file");
static const spec_field F_FEM_TIE[] = {
    {"dof", &T_INT, REQ, "1-based DOF: the first of a grid's six (u_x u_y u_z theta_x theta_y theta_z), or one DOF"},
    {"component", &T_INT, 0, "1..6: tie this single DOF (absent: the whole grid of 6)"},
    {"position", &T_VEC3, REQ, "position of the grid, m (body frame)"},
    END_FIELDS};
static const spec_type T_FEM_TIE = OBJECT(F_FEM_TIE, "a grid (or one DOF) tied rigidly to a port (RBE2)");
static const spec_type T_FEM_TIES = ARRAY(&T_FEM_TIE, "the DOFs tied to a port");
static const spec_type T_FEM_TIEMAP = MAP(&T_FEM_TIES, "ties by port: P (the parent port) and every child port");
static const spec_field F_FEM[] = {
    PARENT_POINT,
    {"stiffness", &T_FEM_MAT, REQ, "stiffness matrix K (free structure)"},
    {"mass", &T_FEM_MAT, REQ, "mass matrix M"},
    {"ties", &T_FEM_TIEMAP, REQ, "interface DOFs of each port"},
    {"fem_modes", &T_INT, 0, "fixed-interface modes of the Craig-Bampton reduction (default 20)"},
    {"method", &T_CB_METHOD, 0, "auto (default), dense or sparse (CHOLMOD + ARPACK)"},
    {"damping", &T_QTY, 0, "modal damping ratio of every mode (default 0)"},
    {"keep", &T_INT, 0, "cantilever modes kept, lowest first (default all)"},
    {"select", &T_VEC, 0, "modes kept by number, 1 = lowest (instead of keep)"},
    {"frequency_uncertainty", &T_FREQ_UNC, 0, "uncertain frequencies"},
    END_FIELDS};

static const spec_variant V_BODY[] = {
    {"rigid", F_RIGID, "rigid body with child ports"},
    {"point_mass", F_POINT_MASS, "point mass"},
    {"massless", F_MASSLESS, "massless branching body (pure kinematics)"},
    {"flexible", F_FLEXIBLE, "flexible body from modal data"},
    {"beam", F_BEAM, "3-D Euler-Bernoulli finite-element beam (flexible body)"},
    {"fem", F_FEM, "flexible body from an FE model (K, M files) reduced by Craig-Bampton"},
    {"isolator", F_ISOLATOR, "6-DOF isolator carrying a moving mass"},
    {"pma", F_PMA, "proof-mass actuator"},
    {"wheel", F_WHEEL, "reaction wheel"},
    {"tank", F_TANK, "propellant tank with sloshing modes"},
    {NULL, NULL, NULL}};
static const spec_type T_BODY = {SK_VARIANT, 0, 0, F_BODY, NULL, NULL, V_BODY, "a body of the tree"};
static const spec_type T_BODIES = ARRAY(&T_BODY, "the bodies of the spacecraft tree");

/* ---- sensors and thrusters -------------------------------------------------------------- */

static const spec_field F_NOISE[] = {
    {"nea", &T_NUMS, 0, "noise-equivalent angle (1 sigma), rad"},
    {"arw", &T_NUMS, 0, "angle random walk, rad/sqrt(s)"},
    {"rrw", &T_NUMS, 0, "rate random walk, rad/s^(3/2)"},
    {"bias", &T_NUMS, 0, "constant bias"},
    {"bias_instability", &T_NUMS, 0, "bias instability"},
    {"scale_factor", &T_NUMS, 0, "scale-factor error, relative"},
    {"lfe", &T_NUMS, 0, "low-frequency error, rad"},
    {"density", &T_NUMS, 0, "white-noise density, unit/sqrt(Hz)"},
    {"quantization", &T_NUMS, 0, "quantisation step"},
    END_FIELDS};
static const spec_type T_NOISE = OBJECT(F_NOISE, "simulator: sensor noise model");
static const spec_field F_SENSOR[] = {
    {"name", &T_NAME, REQ, "sensor name, unique among channels"},
    {"type", &T_STRING, REQ, "sensor type"},
    {"body", &T_NAME, 0, "body it is mounted on"},
    {"port", &T_NAME, 0, "an unconnected child port of that body (or position)"},
    {"position", &T_VEC3, 0, "mounting point in the body frame, m (a port is created)"},
    {"orientation", &T_ROTATION, 0, "sensor frame in the body frame"},
    {"telescope", &T_NAME, 0, "fgs only: the telescope (optics) whose line of sight it measures, instead of a body"},
    {"rate", &T_NUMBER, 0, "simulator: sampling rate, Hz"},
    {"delay", &T_NUMBER, 0, "simulator: latency, s (the sample at t measures the state at t - delay)"},
    {"noise", &T_NOISE, 0, "simulator: noise"},
    {"fov", &T_NUMBER, 0, "simulator, fgs: half-width of the square field of view, rad (absent: unlimited)"},
    {"exposure", &T_NUMBER, 0, "simulator, fgs: exposure time ending at each sample, s (default 1/rate)"},
    {"description", &T_STRING, 0, "free text"},
    END_FIELDS};
static const spec_field F_NONE[] = {END_FIELDS};
static const spec_field F_TACHO[] = {{"wheel", &T_NAME, REQ, "the wheel body it measures"}, END_FIELDS};
static const spec_variant V_SENSOR[] = {
    {"gyro", F_NONE, "angular rate of the mount in the sensor frame, rad/s"},
    {"star_tracker", F_NONE, "small attitude angles of the mount in the sensor frame, rad"},
    {"accelerometer", F_NONE, "linear acceleration of the mount in the sensor frame, m/s^2"},
    {"fgs", F_NONE, "fine guidance sensor: the two angles about the sensor x and y axes, rad"},
    {"tachometer", F_TACHO, "speed of a wheel relative to its housing, rad/s"},
    {NULL, NULL, NULL}};
static const spec_type T_SENSOR = {SK_VARIANT, 0, 0, F_SENSOR, NULL, NULL, V_SENSOR, "a sensor (output channels)"};
static const spec_type T_SENSORS = ARRAY(&T_SENSOR, "sensors");

static const spec_field F_THRUSTER[] = {
    {"name", &T_NAME, REQ, "thruster name: the input channel, N"},
    {"body", &T_NAME, REQ, "body it is mounted on"},
    {"port", &T_NAME, 0, "an unconnected child port of that body (or position)"},
    {"position", &T_VEC3, 0, "point of application in the body frame, m"},
    {"direction", &T_VEC3, REQ, "direction of the force on the spacecraft (normalised)"},
    {"group", &T_STRING, 0, "thruster set (e.g. \"RCS\", \"MPS\")"},
    {"thrust_max", &T_NUMBER, 0, "simulator: maximum thrust, N"},
    {"min_on_time", &T_NUMBER, 0, "simulator: minimum on-time, s"},
    {"min_impulse_bit", &T_NUMBER, 0, "simulator: minimum impulse bit, N s"},
    {"misalignment", &T_VEC3, 0, "simulator: rotation vector turning the direction, rad (body frame)"},
    {"delay", &T_NUMBER, 0, "simulator: command-to-valve delay, s (a whole number of steps)"},
    {"isp", &T_NUMBER, 0, "simulator: specific impulse, s"},
    {"resolution", &T_NUMBER, 0, "simulator: thrust resolution, N"},
    {"noise", &T_NUMBER, 0, "simulator: thrust noise density, N/sqrt(Hz)"},
    {"description", &T_STRING, 0, "free text"},
    END_FIELDS};
static const spec_type T_THRUSTER = OBJECT(F_THRUSTER, "a thruster (an input channel)");
static const spec_type T_THRUSTERS = ARRAY(&T_THRUSTER, "thrusters");

/* ---- telescopes (line of sight) ---------------------------------------------------------- */

static const spec_field F_PRESCRIPTION[] = {
    {"r1", &T_NUMBER, REQ, "vertex radius of curvature of the concave primary M1, m"},
    {"r2", &T_NUMBER, REQ, "vertex radius of curvature of the convex secondary M2, m"},
    {"separation", &T_NUMBER, REQ, "M1-M2 vertex separation, m"},
    {"back_focal_distance", &T_NUMBER, REQ, "focus behind the M1 vertex, m"},
    {"fsm_distance", &T_NUMBER, 0, "fast steering mirror behind the M1 vertex, m (default half the back focal distance)"},
    {"fold", &T_VEC3, 0, "unit vector of T: FSM centre to detector centre (default [1, 0, 0])"},
    {"k1", &T_NUMBER, 0, "conic constant of M1 (default: the Ritchey-Chretien value)"},
    {"k2", &T_NUMBER, 0, "conic constant of M2 (default: the Ritchey-Chretien value)"},
    END_FIELDS};
static const spec_type T_PRESCRIPTION = OBJECT(F_PRESCRIPTION, "Ritchey-Chretien prescription (docs/optics.md)");
static const spec_field F_OPT_FRAME[] = {
    {"body", &T_NAME, REQ, "the body carrying the telescope frame T (the optical bench)"},
    {"origin", &T_VEC3, REQ, "T's origin, the M1 vertex, in the body frame, m"},
    {"orientation", &T_ROTATION, 0, "T in the body frame (+z of T: the nominal line of sight)"},
    {"port", &T_NAME, 0, "a free port of the body whose motion is the frame's (default: one created at origin)"},
    END_FIELDS};
static const spec_type T_OPT_FRAME = OBJECT(F_OPT_FRAME, "where the telescope frame T is");
static const spec_field F_OPT_MOUNT[] = {
    {"body", &T_NAME, REQ, "the body the element moves with"},
    {"port", &T_NAME, 0, "a free port of that body (or position)"},
    {"position", &T_VEC3, 0, "the element's point in the body frame, m (a port is created)"},
    END_FIELDS};
static const spec_type T_OPT_MOUNT = OBJECT(F_OPT_MOUNT, "where an optical element is mounted (absent: on the frame)");
static const spec_field F_FSM_DYN[] = {
    {"frequency", &T_NUMBER, REQ, "natural frequency of each axis, Hz"},
    {"damping", &T_NUMBER, REQ, "damping ratio of each axis"},
    {"range", &T_NUMS, 0, "mechanical angle limit, rad: one value, or [tip, tilt] (absent: unlimited)"},
    END_FIELDS};
static const spec_type T_FSM_DYN = OBJECT(F_FSM_DYN, "simulator: the FSM as a second-order system per axis (docs/simulator.md 11)");
static const spec_field F_OPTICS[] = {
    {"name", &T_NAME, REQ, "the LOS channels: <name>.thx, <name>.thy (outputs), <name>.fsm_tip, <name>.fsm_tilt (inputs)"},
    {"telescope", &T_PRESCRIPTION, REQ, "the optical prescription"},
    {"frame", &T_OPT_FRAME, REQ, "the telescope frame T"},
    {"m1", &T_OPT_MOUNT, 0, "primary mirror mount"},
    {"m2", &T_OPT_MOUNT, 0, "secondary mirror mount"},
    {"fsm", &T_OPT_MOUNT, 0, "fast steering mirror mount"},
    {"detector", &T_OPT_MOUNT, 0, "detector mount"},
    {"fsm_dynamics", &T_FSM_DYN, 0, "simulator: FSM dynamics and limits (absent: a static FSM, as in the LFT)"},
    {"description", &T_STRING, 0, "free text"},
    END_FIELDS};
static const spec_type T_OPTIC = OBJECT(F_OPTICS, "a telescope: its line of sight as two output channels");
static const spec_type T_OPTICS = ARRAY(&T_OPTIC, "telescopes");

/* ---- simulator settings ------------------------------------------------------------------ */

static const spec_field F_ORBIT[] = {
    {"altitude", &T_NUMBER, 0, "circular orbit altitude, m"},
    {"inclination", &T_NUMBER, 0, "inclination, rad"},
    {"raan", &T_NUMBER, 0, "right ascension of the ascending node, rad"},
    END_FIELDS};
static const spec_type T_ORBIT = OBJECT(F_ORBIT, "simulator: orbit");
static const spec_field F_SRP[] = {
    {"area", &T_NUMBER, 0, "illuminated area, m^2"},
    {"reflectivity", &T_NUMBER, 0, "C_r"},
    {"cp_offset", &T_VEC3, 0, "centre of pressure relative to the centre of mass, m"},
    END_FIELDS};
static const spec_type T_SRP = OBJECT(F_SRP, "simulator: solar radiation pressure");
static const spec_field F_ENV[] = {
    {"gravity_gradient", &T_BOOL, 0, "gravity-gradient torque on"},
    {"srp", &T_SRP, 0, "solar radiation pressure"},
    END_FIELDS};
static const spec_type T_ENV = OBJECT(F_ENV, "simulator: environment");
static const spec_field F_CONTROLLER[] = {
    {"type", &T_STRING, 0, "law (e.g. \"pid\", \"pd\", \"library\")"},
    {"rate", &T_NUMBER, 0, "sampling rate, Hz (zero-order hold)"},
    {"sensors", &T_STRINGS, 0, "the sensors it reads (names)"},
    {"actuators", &T_STRINGS, 0, "the actuators it drives (channel names or patterns)"},
    {"bandwidth", &T_NUMBER, 0, "closed-loop bandwidth, rad/s"},
    {"damping", &T_NUMBER, 0, "closed-loop damping ratio"},
    {"integrator_time", &T_NUMBER, 0, "integral action time constant, s (0: none)"},
    {"gains", &T_NUMS, 0, "explicit gains (law-specific order)"},
    {"notches", &T_NUMS, 0, "notch-filter frequencies, rad/s"},
    {"rolloff", &T_NUMBER, 0, "roll-off filter frequency, rad/s"},
    {"wheel_speed", &T_NUMBER, 0, "wheels' operating speed the null-space loop sets, rad/s (0: the initial speeds)"},
    {"library", &T_STRING, 0, "shared library of a user controller"},
    {"description", &T_STRING, 0, "free text"},
    END_FIELDS};
static const spec_type T_CONTROLLER = OBJECT(F_CONTROLLER, "simulator: a discrete controller");
static const spec_type T_CONTROLLERS = MAP(&T_CONTROLLER, "simulator: controllers by name");
static const spec_field F_SIM[] = {
    {"orbit", &T_ORBIT, 0, "orbit"},
    {"environment", &T_ENV, 0, "environment"},
    {"controllers", &T_CONTROLLERS, 0, "controllers"},
    {"step", &T_NUMBER, 0, "integration step, s"},
    {"seed", &T_INT, 0, "noise seed"},
    END_FIELDS};
static const spec_type T_SIM = OBJECT(F_SIM, "settings of the nonlinear simulator (ignored by the linear builder)");

/* ---- the document ---------------------------------------------------------------------- */

static const spec_field F_ROOT[] = {
    {"titop", &T_INT, REQ, "format version: 1"},
    {"name", &T_STRING, 0, "spacecraft name"},
    {"description", &T_STRING, 0, "free text"},
    {"constants", &T_CONSTS, 0, "named constants (built-ins: pi, deg, rpm)"},
    {"parameters", &T_PARAMS, 0, "uncertain and varying parameters"},
    {"root", &T_NAME, 0, "the root body (checked against the tree)"},
    {"bodies", &T_BODIES, REQ, "the bodies"},
    {"sensors", &T_SENSORS, 0, "sensors"},
    {"thrusters", &T_THRUSTERS, 0, "thrusters"},
    {"optics", &T_OPTICS, 0, "telescopes whose line of sight is an output (docs/optics.md)"},
    {"inputs", &T_STRINGS, 0, "input channels to keep (glob patterns, in order; default all)"},
    {"outputs", &T_STRINGS, 0, "output channels to keep (glob patterns, in order; default all)"},
    {"simulation", &T_SIM, 0, "simulator settings"},
    END_FIELDS};
const spec_type spec__schema_root = OBJECT(F_ROOT, "a titop spacecraft spec");

/* ---- the scenario document (scenario.c, docs/mission.md) ------------------------------------- */

static const spec_field F_SLEW[] = {
    {"axis", &T_VEC3, REQ, "slew axis in the spacecraft frame (normalised)"},
    {"angle", &T_NUMBER, REQ, "slew angle, rad"},
    {"omega", &T_NUMBER, 0, "bandwidth of the critically damped reference, rad/s"},
    {"description", &T_STRING, 0, "free text"},
    END_FIELDS};
static const spec_type T_SLEW = OBJECT(F_SLEW, "the attitude change of the slew");
static const spec_field F_SWITCH[] = {
    {"requirements", &T_STRINGS, REQ, "the requirements that must hold to leave the phase"},
    {"hold", &T_NUMBER, 0, "for this long, s (default 0)"},
    END_FIELDS};
static const spec_type T_SWITCH = OBJECT(F_SWITCH, "when the phase hands over to the next");
static const spec_field F_PHASE[] = {
    {"name", &T_NAME, REQ, "phase name"},
    {"controller", &T_STRING, 0, "the controller (simulation.controllers of the spec)"},
    {"sensors", &T_STRINGS, 0, "sensors the phase uses"},
    {"actuators", &T_STRINGS, 0, "actuator channels (glob patterns)"},
    {"min_duration", &T_NUMBER, 0, "earliest hand-over after the phase start, s (default 0)"},
    {"max_duration", &T_NUMBER, 0, "latest hand-over (a time-out), s (default: the end of the timeline)"},
    {"switch", &T_SWITCH, 0, "hand-over condition (default: at max_duration)"},
    {"description", &T_STRING, 0, "free text"},
    END_FIELDS};
static const spec_type T_PHASE = OBJECT(F_PHASE, "a phase of the timeline");
static const spec_type T_PHASES = ARRAY(&T_PHASE, "the phases, in order");
static const char *const E_INDEX[] = {"APE", "MPE", "RPE", "PDE", "PRE", NULL};
static const spec_type T_INDEX = {SK_ENUM, 0, 0, NULL, NULL, E_INDEX, NULL, "ESA pointing error index"};
static const char *const E_RPE[] = {"pooled", "end", "centre", NULL};
static const spec_type T_RPE = {SK_ENUM, 0, 0, NULL, NULL, E_RPE, NULL, "RPE window convention"};
static const char *const E_SIGNAL[] = {"attitude", "los", NULL};
static const spec_type T_SIGNAL = {SK_ENUM, 0, 0, NULL, NULL, E_SIGNAL, NULL, "the error signal"};
static const char *const E_INTERP[] = {"temporal", "ensemble", "mixed", NULL};
static const spec_type T_INTERP = {SK_ENUM, 0, 0, NULL, NULL, E_INTERP, NULL, "statistical interpretation"};
static const spec_field F_REQ[] = {
    {"name", &T_NAME, REQ, "requirement name"},
    {"phase", &T_NAME, REQ, "the phase whose window it applies to"},
    {"index", &T_INDEX, REQ, "APE, MPE, RPE, PDE or PRE"},
    {"rpe", &T_RPE, 0, "RPE convention: pooled (default), end or centre"},
    {"dt", &T_NUMBER, 0, "averaging window Delta t, s (MPE, RPE, PDE, PRE)"},
    {"dts", &T_NUMBER, 0, "start-to-start separation of the two windows, s (PDE, PRE)"},
    {"signal", &T_SIGNAL, REQ, "attitude (x, y, z of the LOS frame) or los (thx, thy)"},
    {"axes", &T_STRINGS, REQ, "x, y, z (each axis) or los (the 2-axis angle)"},
    {"bound", &T_NUMBER, REQ, "the requirement, rad"},
    {"probability", &T_NUMBER, 0, "probability level P_C (default 0.95)"},
    {"interpretation", &T_INTERP, 0, "temporal (default), ensemble or mixed"},
    {"start", &T_NUMBER, 0, "evaluation window start after the phase start, s (default 0)"},
    {"length", &T_NUMBER, 0, "evaluation window length, s (default: to the phase end)"},
    {"description", &T_STRING, 0, "free text"},
    END_FIELDS};
static const spec_type T_REQ = OBJECT(F_REQ, "a pointing requirement");
static const spec_type T_REQS = ARRAY(&T_REQ, "the requirements");
static const spec_field F_SCENARIO[] = {
    {"titop_scenario", &T_INT, REQ, "format version: 1"},
    {"name", &T_STRING, 0, "scenario name"},
    {"description", &T_STRING, 0, "free text"},
    {"spec", &T_STRING, 0, "the spacecraft spec, relative to this file"},
    {"constants", &T_CONSTS, 0, "named constants (built-ins: pi, deg, rpm)"},
    {"duration", &T_NUMBER, REQ, "length of the timeline, s"},
    {"slew", &T_SLEW, 0, "the slew"},
    {"phases", &T_PHASES, REQ, "the phases"},
    {"requirements", &T_REQS, REQ, "the requirements"},
    END_FIELDS};
const spec_type spec__schema_scenario = OBJECT(F_SCENARIO, "a titop mission scenario");

/* ---- validation --------------------------------------------------------------------------- */

static titop_status check_object(const titop_spec *s, const cJSON *node, const spec_field *common,
                                 const spec_field *extra, spec_path *p);

static const char *json_type_name(const cJSON *n) {
  if (cJSON_IsNumber(n)) return "a number";
  if (cJSON_IsString(n)) return "a string";
  if (cJSON_IsBool(n)) return "a boolean";
  if (cJSON_IsNull(n)) return "null";
  if (cJSON_IsArray(n)) return "an array";
  if (cJSON_IsObject(n)) return "an object";
  return "invalid";
}

static int is_name(const char *t) {
  if (!t || !(isalpha((unsigned char)*t) || *t == '_')) return 0;
  for (t++; *t; t++)
    if (!(isalnum((unsigned char)*t) || *t == '_')) return 0;
  return 1;
}

static const spec_field *find_field(const spec_field *f, const char *key) {
  for (; f && f->name; f++)
    if (strcmp(f->name, key) == 0) return f;
  return NULL;
}

/* The names of the fields as "a, b, c" for messages. */
static void field_list(const spec_field *a, const spec_field *b, char *buf, size_t cap) {
  size_t n = 0;
  buf[0] = '\0';
  const spec_field *lists[2] = {a, b};
  for (int l = 0; l < 2; l++)
    for (const spec_field *f = lists[l]; f && f->name; f++) {
      int k = snprintf(buf + n, cap - n, "%s%s", n ? ", " : "", f->name);
      if (k < 0 || (size_t)k >= cap - n) return;
      n += (size_t)k;
    }
}

static titop_status check_number_like(const titop_spec *s, const cJSON *node, spec_path *p) {
  if (cJSON_IsNumber(node)) {
    if (!isfinite(node->valuedouble)) return spec__fail(s, p, TITOP_E_NONFINITE, "number is not finite");
    return TITOP_OK;
  }
  if (cJSON_IsString(node)) return TITOP_OK; /* an expression: parsed in pass 3 */
  return spec__fail(s, p, TITOP_E_SPEC, "expected a number or an expression, found %s", json_type_name(node));
}

static titop_status check_file_ref(const titop_spec *s, const cJSON *node, spec_path *p) {
  static const char *const fmts[] = {"csv", "mtx", NULL};
  static const spec_type t_fmt = {SK_ENUM, 0, 0, NULL, NULL, fmts, NULL, "file format"};
  static const spec_field f[] = {{"file", &T_STRING, REQ, "path relative to the spec"},
                                 {"format", &t_fmt, 0, "csv (default from the extension) or mtx"},
                                 END_FIELDS};
  return check_object(s, node, f, NULL, p);
}

static titop_status check_array_of_numbers(const titop_spec *s, const cJSON *node, int allow_qty, size_t len,
                                           size_t len2, spec_path *p) {
  if (!cJSON_IsArray(node)) return spec__fail(s, p, TITOP_E_SPEC, "expected an array, found %s", json_type_name(node));
  size_t n = (size_t)cJSON_GetArraySize(node);
  if (len && n != len && !(len2 && n == len2)) {
    if (len2) return spec__fail(s, p, TITOP_E_DIM, "expected %zu or %zu values, found %zu", len, len2, n);
    return spec__fail(s, p, TITOP_E_DIM, "expected %zu values, found %zu", len, n);
  }
  size_t i = 0;
  for (const cJSON *c = node->child; c; c = c->next, i++) {
    size_t l = spec__path_index(p, i);
    titop_status st = allow_qty ? check_number_like(s, c, p)
                                : (cJSON_IsNumber(c) ? check_number_like(s, c, p)
                                                     : spec__fail(s, p, TITOP_E_SPEC, "expected a number, found %s",
                                                                  json_type_name(c)));
    spec__path_pop(p, l);
    if (st < 0) return st;
  }
  return TITOP_OK;
}

static titop_status check_value(const titop_spec *s, const cJSON *node, const spec_type *t, spec_path *p) {
  switch (t->kind) {
    case SK_NUMBER:
    case SK_QTY:
      return check_number_like(s, node, p);
    case SK_INT:
      if (!cJSON_IsNumber(node) || node->valuedouble < 0 || node->valuedouble > 1e9 ||
          node->valuedouble != floor(node->valuedouble))
        return spec__fail(s, p, TITOP_E_SPEC, "expected a non-negative integer, found %s",
                          cJSON_IsNumber(node) ? "a non-integral or negative number" : json_type_name(node));
      return TITOP_OK;
    case SK_BOOL:
      if (!cJSON_IsBool(node)) return spec__fail(s, p, TITOP_E_SPEC, "expected true or false, found %s", json_type_name(node));
      return TITOP_OK;
    case SK_STRING:
      if (!cJSON_IsString(node)) return spec__fail(s, p, TITOP_E_SPEC, "expected a string, found %s", json_type_name(node));
      return TITOP_OK;
    case SK_NAME:
      if (!cJSON_IsString(node)) return spec__fail(s, p, TITOP_E_SPEC, "expected a name, found %s", json_type_name(node));
      if (!is_name(node->valuestring))
        return spec__fail(s, p, TITOP_E_SPEC, "'%s' is not a name (letters, digits and '_', not starting with a digit)",
                          node->valuestring);
      return TITOP_OK;
    case SK_ENUM: {
      if (!cJSON_IsString(node)) return spec__fail(s, p, TITOP_E_SPEC, "expected a string, found %s", json_type_name(node));
      char list[256];
      size_t n = 0;
      list[0] = '\0';
      for (const char *const *v = t->values; *v; v++) {
        if (strcmp(*v, node->valuestring) == 0) return TITOP_OK;
        int k = snprintf(list + n, sizeof list - n, "%s%s", n ? ", " : "", *v);
        if (k > 0 && (size_t)k < sizeof list - n) n += (size_t)k;
      }
      return spec__fail(s, p, TITOP_E_SPEC, "'%s' is not one of: %s", node->valuestring, list);
    }
    case SK_VEC:
      return check_array_of_numbers(s, node, 1, t->len, t->len2, p);
    case SK_QVEC:
      if (cJSON_IsObject(node)) return check_file_ref(s, node, p);
      return check_array_of_numbers(s, node, 1, t->len, t->len2, p);
    case SK_QTYS:
      if (cJSON_IsObject(node)) return check_file_ref(s, node, p);
      if (cJSON_IsArray(node)) return check_array_of_numbers(s, node, 1, 0, 0, p);
      return check_number_like(s, node, p);
    case SK_NUMS:
      if (cJSON_IsArray(node)) return check_array_of_numbers(s, node, 1, 0, 0, p);
      return check_number_like(s, node, p);
    case SK_MATRIX: {
      if (cJSON_IsObject(node)) return check_file_ref(s, node, p);
      if (!cJSON_IsArray(node))
        return spec__fail(s, p, TITOP_E_SPEC, "expected rows of numbers or {\"file\": ...}, found %s", json_type_name(node));
      size_t i = 0, cols = 0;
      for (const cJSON *r = node->child; r; r = r->next, i++) {
        size_t l = spec__path_index(p, i);
        titop_status st = check_array_of_numbers(s, r, 0, 0, 0, p);
        size_t n = st == TITOP_OK ? (size_t)cJSON_GetArraySize(r) : 0;
        if (st == TITOP_OK && i > 0 && n != cols)
          st = spec__fail(s, p, TITOP_E_DIM, "row has %zu values, the first row %zu", n, cols);
        cols = i ? cols : n;
        spec__path_pop(p, l);
        if (st < 0) return st;
      }
      return TITOP_OK;
    }
    case SK_STRINGS: {
      if (!cJSON_IsArray(node)) return spec__fail(s, p, TITOP_E_SPEC, "expected an array of strings, found %s", json_type_name(node));
      size_t i = 0;
      for (const cJSON *c = node->child; c; c = c->next, i++)
        if (!cJSON_IsString(c)) {
          size_t l = spec__path_index(p, i);
          titop_status st = spec__fail(s, p, TITOP_E_SPEC, "expected a string, found %s", json_type_name(c));
          spec__path_pop(p, l);
          return st;
        }
      return TITOP_OK;
    }
    case SK_OBJECT:
      return check_object(s, node, t->fields, NULL, p);
    case SK_ARRAY: {
      if (!cJSON_IsArray(node)) return spec__fail(s, p, TITOP_E_SPEC, "expected an array, found %s", json_type_name(node));
      size_t i = 0;
      for (const cJSON *c = node->child; c; c = c->next, i++) {
        size_t l = spec__path_index(p, i);
        titop_status st = check_value(s, c, t->items, p);
        spec__path_pop(p, l);
        if (st < 0) return st;
      }
      return TITOP_OK;
    }
    case SK_MAP: {
      if (!cJSON_IsObject(node)) return spec__fail(s, p, TITOP_E_SPEC, "expected an object, found %s", json_type_name(node));
      for (const cJSON *c = node->child; c; c = c->next) {
        size_t l = spec__path_key(p, c->string);
        titop_status st = TITOP_OK;
        if (!is_name(c->string))
          st = spec__fail(s, p, TITOP_E_SPEC, "'%s' is not a name (letters, digits and '_', not starting with a digit)",
                          c->string);
        for (const cJSON *d = node->child; st == TITOP_OK && d != c; d = d->next)
          if (strcmp(d->string, c->string) == 0) st = spec__fail(s, p, TITOP_E_DUPLICATE, "'%s' is defined twice", c->string);
        if (st == TITOP_OK) st = check_value(s, c, t->items, p);
        spec__path_pop(p, l);
        if (st < 0) return st;
      }
      return TITOP_OK;
    }
    case SK_VARIANT: {
      if (!cJSON_IsObject(node)) return spec__fail(s, p, TITOP_E_SPEC, "expected an object, found %s", json_type_name(node));
      const cJSON *tag = cJSON_GetObjectItemCaseSensitive(node, "type");
      if (!tag) return spec__fail(s, p, TITOP_E_SPEC, "missing required field 'type'");
      char list[256];
      size_t n = 0;
      list[0] = '\0';
      for (const spec_variant *v = t->variants; v->tag; v++) {
        if (cJSON_IsString(tag) && strcmp(v->tag, tag->valuestring) == 0) return check_object(s, node, t->fields, v->fields, p);
        int k = snprintf(list + n, sizeof list - n, "%s%s", n ? ", " : "", v->tag);
        if (k > 0 && (size_t)k < sizeof list - n) n += (size_t)k;
      }
      size_t l = spec__path_key(p, "type");
      titop_status st = cJSON_IsString(tag)
                            ? spec__fail(s, p, TITOP_E_SPEC, "unknown type '%s' (one of: %s)", tag->valuestring, list)
                            : spec__fail(s, p, TITOP_E_SPEC, "expected a string, found %s", json_type_name(tag));
      spec__path_pop(p, l);
      return st;
    }
  }
  return spec__fail(s, p, TITOP_E_SPEC, "internal: unknown schema kind");
}

static titop_status check_object(const titop_spec *s, const cJSON *node, const spec_field *common,
                                 const spec_field *extra, spec_path *p) {
  if (!cJSON_IsObject(node)) return spec__fail(s, p, TITOP_E_SPEC, "expected an object, found %s", json_type_name(node));
  for (const cJSON *c = node->child; c; c = c->next) {
    size_t l = spec__path_key(p, c->string);
    titop_status st = TITOP_OK;
    const spec_field *f = find_field(common, c->string);
    if (!f) f = find_field(extra, c->string);
    for (const cJSON *d = node->child; d != c; d = d->next)
      if (strcmp(d->string, c->string) == 0) {
        st = spec__fail(s, p, TITOP_E_DUPLICATE, "field '%s' appears twice", c->string);
        break;
      }
    if (st == TITOP_OK && !f) {
      char list[1024];
      field_list(common, extra, list, sizeof list);
      st = spec__fail(s, p, TITOP_E_SPEC, "unknown field '%s' (known: %s)", c->string, list);
    }
    if (st == TITOP_OK) st = check_value(s, c, f->type, p);
    spec__path_pop(p, l);
    if (st < 0) return st;
  }
  const spec_field *lists[2] = {common, extra};
  for (int k = 0; k < 2; k++)
    for (const spec_field *f = lists[k]; f && f->name; f++)
      if ((f->flags & SF_REQUIRED) && !cJSON_GetObjectItemCaseSensitive(node, f->name))
        return spec__fail(s, p, TITOP_E_SPEC, "missing required field '%s' (%s)", f->name, f->doc);
  return TITOP_OK;
}

titop_status spec__validate(const titop_spec *s, const cJSON *node, const spec_type *type, spec_path *p) {
  return check_value(s, node, type, p);
}

/* ---- the JSON Schema ------------------------------------------------------------------------ */

static cJSON *schema_of(const spec_type *t, const char *doc);

static cJSON *typed(const char *type, const char *doc) {
  cJSON *o = cJSON_CreateObject();
  if (type) cJSON_AddStringToObject(o, "type", type);
  if (doc) cJSON_AddStringToObject(o, "description", doc);
  return o;
}

static cJSON *number_or_expr(void) {
  cJSON *o = cJSON_CreateObject();
  const char *ty[2] = {"number", "string"};
  cJSON_AddItemToObject(o, "type", cJSON_CreateStringArray(ty, 2));
  return o;
}

static cJSON *array_of(cJSON *items, size_t minn, size_t maxn, const char *doc) {
  cJSON *o = typed("array", doc);
  cJSON_AddItemToObject(o, "items", items);
  if (minn) cJSON_AddNumberToObject(o, "minItems", (double)minn);
  if (maxn) cJSON_AddNumberToObject(o, "maxItems", (double)maxn);
  return o;
}

static cJSON *file_ref(void) {
  cJSON *o = typed("object", "a data file relative to the spec");
  cJSON *pr = cJSON_AddObjectToObject(o, "properties");
  cJSON_AddItemToObject(pr, "file", typed("string", NULL));
  cJSON *f = cJSON_AddObjectToObject(pr, "format");
  const char *fm[2] = {"csv", "mtx"};
  cJSON_AddItemToObject(f, "enum", cJSON_CreateStringArray(fm, 2));
  const char *req[1] = {"file"};
  cJSON_AddItemToObject(o, "required", cJSON_CreateStringArray(req, 1));
  cJSON_AddFalseToObject(o, "additionalProperties");
  return o;
}

static cJSON *any_of(cJSON *a, cJSON *b, cJSON *c, const char *doc) {
  cJSON *o = typed(NULL, doc), *l = cJSON_AddArrayToObject(o, "anyOf");
  cJSON_AddItemToArray(l, a);
  cJSON_AddItemToArray(l, b);
  if (c) cJSON_AddItemToArray(l, c);
  return o;
}

/* Every vector entry may be an expression (a constant one for SK_VEC: checked by the reader). */
static cJSON *vec_schema(const spec_type *t, const char *doc) {
  if (t->len2) {
    cJSON *a = array_of(number_or_expr(), t->len, t->len, NULL), *b = array_of(number_or_expr(), t->len2, t->len2, NULL);
    return any_of(a, b, NULL, doc);
  }
  return array_of(number_or_expr(), t->len, t->len, doc);
}

static void add_fields(cJSON *props, cJSON *req, const spec_field *f) {
  for (; f && f->name; f++) {
    cJSON_AddItemToObject(props, f->name, schema_of(f->type, f->doc));
    if (f->flags & SF_REQUIRED) cJSON_AddItemToArray(req, cJSON_CreateString(f->name));
  }
}

static cJSON *object_schema(const spec_field *common, const spec_field *extra, const char *tag, const char *doc) {
  cJSON *o = typed("object", doc), *props = cJSON_AddObjectToObject(o, "properties");
  cJSON *req = cJSON_CreateArray();
  add_fields(props, req, common);
  add_fields(props, req, extra);
  if (tag) {
    cJSON *ty = cJSON_GetObjectItemCaseSensitive(props, "type");
    cJSON_DeleteItemFromObjectCaseSensitive(ty, "type");
    cJSON_AddStringToObject(ty, "const", tag);
  }
  if (cJSON_GetArraySize(req) > 0)
    cJSON_AddItemToObject(o, "required", req);
  else
    cJSON_Delete(req);
  cJSON_AddFalseToObject(o, "additionalProperties");
  return o;
}

static cJSON *schema_of(const spec_type *t, const char *doc) {
  if (!doc) doc = t->doc;
  switch (t->kind) {
    case SK_NUMBER:
    case SK_QTY: {
      cJSON *o = number_or_expr();
      cJSON_AddStringToObject(o, "description", doc);
      return o;
    }
    case SK_INT: {
      cJSON *o = typed("integer", doc);
      cJSON_AddNumberToObject(o, "minimum", 0);
      return o;
    }
    case SK_BOOL:
      return typed("boolean", doc);
    case SK_STRING:
      return typed("string", doc);
    case SK_NAME: {
      cJSON *o = typed("string", doc);
      cJSON_AddStringToObject(o, "pattern", "^[A-Za-z_][A-Za-z0-9_]*$");
      return o;
    }
    case SK_ENUM: {
      cJSON *o = typed("string", doc), *e = cJSON_AddArrayToObject(o, "enum");
      for (const char *const *v = t->values; *v; v++) cJSON_AddItemToArray(e, cJSON_CreateString(*v));
      return o;
    }
    case SK_VEC:
      return vec_schema(t, doc);
    case SK_QVEC:
      return any_of(vec_schema(t, NULL), file_ref(), NULL, doc);
    case SK_QTYS:
      return any_of(number_or_expr(), array_of(number_or_expr(), 0, 0, NULL), file_ref(), doc);
    case SK_NUMS:
      return any_of(number_or_expr(), array_of(number_or_expr(), 0, 0, NULL), NULL, doc);
    case SK_MATRIX:
      return any_of(array_of(array_of(typed("number", NULL), 0, 0, NULL), 0, 0, NULL), file_ref(), NULL, doc);
    case SK_STRINGS:
      return array_of(typed("string", NULL), 0, 0, doc);
    case SK_OBJECT:
      return object_schema(t->fields, NULL, NULL, doc);
    case SK_ARRAY:
      return array_of(schema_of(t->items, NULL), 0, 0, doc);
    case SK_MAP: {
      cJSON *o = typed("object", doc), *pn = cJSON_AddObjectToObject(o, "propertyNames");
      cJSON_AddStringToObject(pn, "pattern", "^[A-Za-z_][A-Za-z0-9_]*$");
      cJSON_AddItemToObject(o, "additionalProperties", schema_of(t->items, NULL));
      return o;
    }
    case SK_VARIANT: {
      cJSON *o = typed("object", doc), *l = cJSON_AddArrayToObject(o, "oneOf");
      const char *req[1] = {"type"};
      cJSON_AddItemToObject(o, "required", cJSON_CreateStringArray(req, 1));
      for (const spec_variant *v = t->variants; v->tag; v++)
        cJSON_AddItemToArray(l, object_schema(t->fields, v->fields, v->tag, v->doc));
      return o;
    }
  }
  return typed(NULL, doc);
}

titop_status titop_spec_schema_json(char **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  cJSON *doc = schema_of(&spec__schema_root, NULL);
  if (!doc) TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  /* the header keys first: $schema and $id, then the generated body */
  cJSON *top = cJSON_CreateObject();
  cJSON_AddStringToObject(top, "$schema", "https://json-schema.org/draft/2020-12/schema");
  cJSON_AddStringToObject(top, "$id", "https://titop.invalid/titop-spec-1.schema.json");
  cJSON_AddStringToObject(top, "title", "titop spacecraft spec, format 1");
  for (cJSON *c = doc->child; c;) {
    cJSON *next = c->next;
    cJSON_AddItemToObject(top, c->string, cJSON_DetachItemViaPointer(doc, c));
    c = next;
  }
  cJSON_Delete(doc);
  char *text = cJSON_Print(top);
  cJSON_Delete(top);
  if (!text) TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  *out = text;
  return TITOP_OK;
}

void titop_spec_string_free(char *text) { cJSON_free(text); }
