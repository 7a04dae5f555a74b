/* spec_internal.h -- private structures of the spacecraft spec reader (docs/spec.md).
 *
 * A spec is read in three passes, each reporting the JSON path of what it rejects:
 *   1. syntax (cJSON) and duplicate keys, with the line and column of the fault;
 *   2. the schema (spec_schema.c): every object against its table of known fields, so that
 *      an unknown field, a missing required field or a wrong type is named;
 *   3. semantics (spec_params.c, spec_refs.c): constants, parameters and expressions,
 *      references between bodies, sensors and thrusters, cycles, data files.
 * Building (spec_bodies.c, spec_build.c) walks the validated tree again and turns each body
 * into a TITOP element, the tree into one LFT and the sensors and actuators into channels.
 */
#ifndef TITOP_SRC_IO_SPEC_INTERNAL_H
#define TITOP_SRC_IO_SPEC_INTERNAL_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "titop/channels.h"
#include "titop/elements.h"
#include "titop/fem.h"
#include "titop/optics.h"
#include "titop/spec.h"

/* ---- JSON paths --------------------------------------------------------------------- */

enum { SPEC_PATH_CAP = 512 };

/* A JSON path being walked, "bodies[4].modes.freq[2]"; push and pop in step. */
typedef struct spec_path {
  char buf[SPEC_PATH_CAP];
  size_t len;
} spec_path;

void spec__path_init(spec_path *p, const char *root);
/* Append ".key" (or "key" at the root) / "[i]"; return the length to restore with pop. */
size_t spec__path_key(spec_path *p, const char *key);
size_t spec__path_index(spec_path *p, size_t i);
void spec__path_pop(spec_path *p, size_t len);

/* ---- the parsed spec ------------------------------------------------------------------- */

/* A named constant (constants section, or a built-in such as pi). */
typedef struct spec_const {
  char *name;
  double value;
} spec_const;

/* A sensor or a thruster, resolved against the bodies. */
typedef struct spec_mount {
  char *name;
  int thruster;          /* 1: thruster, 0: sensor */
  titop_sensor_kind kind; /* sensors */
  size_t body;           /* index in bodies (the wheel for a tachometer) */
  char *port;            /* the port of that body it uses (declared, or created at position) */
  int created;           /* 1: the port was created for this mount (its channels are hidden) */
  double rot[9];         /* sensor frame -> body frame (column-major) */
  double dir[3];         /* thruster direction, body frame, unit */
  long optics;           /* an FGS measuring a telescope's line of sight: its index in optics
                            (body and port unused); -1 otherwise */
} spec_mount;

/* A telescope's line of sight (spec "optics", spec_optics.c): the prescription and, per
 * element (titop_optics_elem order), the body and port it moves with (port NULL: it rides on
 * the frame mount), the port point in the telescope frame T and the rotation port -> T. */
typedef struct spec_optics {
  char *name;
  titop_optics *optics;
  size_t body[TITOP_OPTICS_NELEM];
  char *port[TITOP_OPTICS_NELEM];
  char *channel[TITOP_OPTICS_NELEM]; /* "<body>.<port>" */
  int created[TITOP_OPTICS_NELEM];   /* 1: the port was created for the element (hidden) */
  double point[3 * TITOP_OPTICS_NELEM], rot[9 * TITOP_OPTICS_NELEM];
} spec_optics;

/* Storage owned by a body's description: the LFTs of its expression quantities and the
 * arrays its element spec points into. */
typedef struct spec_store {
  titop_lft **lft;
  size_t nlft, caplft;
  void **buf;
  size_t nbuf, capbuf;
} spec_store;

typedef enum spec_elem_kind {
  SPEC_RIGID, SPEC_POINT_MASS, SPEC_MASSLESS, SPEC_FLEXIBLE, SPEC_BEAM, SPEC_ISOLATOR, SPEC_PMA, SPEC_WHEEL, SPEC_TANK,
  SPEC_FEM /* modal data in elem.modal, as SPEC_BEAM */
} spec_elem_kind;

/* A body's physical description, exactly what its element constructor was given (quantities:
 * numbers, parameters of the spec, or expression LFTs), kept for the simulator, which
 * evaluates the quantities at a parameter set (spec__qty_eval) and so sees the same data as
 * the LFT. The member of the kind is set; ports point into the spec_body. */
typedef struct spec_elem {
  spec_elem_kind kind;
  titop_rigid_spec rigid;                  /* SPEC_RIGID */
  titop_qty point_mass;                    /* SPEC_POINT_MASS: mass at point_pos */
  double point_pos[3], parent[3];          /* SPEC_POINT_MASS, SPEC_MASSLESS: parent port */
  titop_flex_spec flex;                    /* SPEC_FLEXIBLE (omega, xi: its arrays) */
  titop_beam_spec beam;                    /* SPEC_BEAM: the FE data ... */
  titop_modal *modal;                      /* ... its modal data (after "select") */
  titop_qty *omega, *xi;                   /* ... and the frequency and damping quantities */
  titop_isolator_spec iso;                 /* SPEC_ISOLATOR */
  titop_pma_spec pma;                      /* SPEC_PMA */
  titop_wheel_spec wheel;                  /* SPEC_WHEEL */
  titop_slosh_spec tank;                   /* SPEC_TANK */
  int has_joint;
  titop_joint_spec joint;                  /* when has_joint: mount = the body's rotation */
  spec_store store;
} spec_elem;

/* A body of the tree. */
typedef struct spec_body {
  char *name;
  const cJSON *node;
  size_t parent;       /* index of the parent body; SIZE_MAX for the root */
  const char *port;    /* parent's port (borrowed from the JSON) */
  double rot[9];       /* body frame -> parent frame, column-major */
  size_t nports;       /* declared ports then ports created for sensors and thrusters */
  char **port_names;
  double *port_points; /* 3 per port */
  titop_body *body;    /* the constructed element */
  spec_elem elem;      /* what it was constructed from */
} spec_body;

struct titop_spec {
  char *origin;        /* file name used in messages ("<string>" for text) */
  char *dir;           /* directory that relative data-file paths start from */
  char *text;          /* the source text, NUL-terminated (for line numbers) */
  size_t text_len;
  cJSON *root;
  char *name;          /* spacecraft name */
  size_t nconst;
  spec_const *consts;
  size_t nparam, param_cap;
  titop_param **params; /* each allocated once (stable addresses: elements borrow them while
                           later bodies add parameters); names and units owned by the spec */
  size_t nbody;
  spec_body *bodies;
  size_t root_body;
  size_t nmount;
  spec_mount *mounts;
  size_t noptics;
  spec_optics *optics;
};

/* ---- body descriptions (spec_qty.c, spec_bodies.c, spec_modal.c) ---------------------- */

/* Keep a malloc'd array / an LFT with the body (freed with the spec). */
titop_status spec__store_keep(const titop_spec *s, spec_path *p, spec_store *a, void *ptr);
titop_status spec__keep_lft(const titop_spec *s, spec_path *p, spec_store *a, titop_lft *l);
/* Keep the n arrays ptrs (NULLs skipped); after a failure the others are freed. */
titop_status spec__store_keep_all(const titop_spec *s, spec_path *p, spec_store *a, size_t n, void *const *ptrs);
const cJSON *spec__field(const cJSON *o, const char *key);
/* A quantity from a JSON value (number, parameter name, expression); the LFT kept in a. */
titop_status spec__qty_of(const titop_spec *s, const cJSON *n, spec_path *p, spec_store *a, titop_qty *q);
/* Field `key` of o as a quantity; def when absent (NULL def: required). */
titop_status spec__qty_field(const titop_spec *s, const cJSON *o, const char *key, const titop_qty *def,
                             spec_path *p, spec_store *a, titop_qty *q);
/* The extreme values of a quantity over the parameter box. */
titop_status spec__qty_bounds(const titop_qty *q, double *lo, double *hi);
/* A quantity > 0 (strict) or >= 0 over the whole parameter box (key: the field, or NULL). */
titop_status spec__sign_check(const titop_spec *s, const titop_qty *q, int strict, spec_path *p, const char *key);
/* Quantities from an array or a file of numbers (lengths a1 or a2; 0: any up to cap). */
titop_status spec__qvec_field(const titop_spec *s, const cJSON *o, const char *key, size_t a1, size_t a2, size_t cap,
                              spec_path *p, spec_store *a, titop_qty *q, size_t *count);
titop_status spec__qvec3_field(const titop_spec *s, const cJSON *o, const char *key, spec_path *p, spec_store *a,
                               titop_qty q[3]);
/* Inertia [3] or [6]: nominal positive definite (or all zero when allow_zero). */
titop_status spec__inertia_field(const titop_spec *s, const cJSON *o, const char *key, int allow_zero, spec_path *p,
                                 spec_store *a, titop_qty j[6]);
titop_ports spec__ports_of(const spec_body *b);
/* Construct body i (its element, the joint, the description kept in elem). */
titop_status spec__construct_body(titop_spec *s, size_t i, spec_path *p);
/* Flexible bodies (spec_modal.c). */
titop_status spec__make_flexible(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_body **out);
titop_status spec__make_beam(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_body **out);
titop_status spec__make_fem(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_body **out);

/* The description of body i (NULL if i is out of range). */
const spec_elem *spec__elem(const titop_spec *s, size_t i);
/* The value of a quantity at the named parameter values (the others nominal). */
titop_status spec__qty_eval(const titop_qty *q, size_t n, const char *const *names, const double *values, double *out);
void spec__elem_free(spec_elem *e);

/* Add a parameter (name and unit copied); an existing one of that name must be identical. */
titop_status spec__add_param(titop_spec *s, const titop_param *p, spec_path *path);

/* Record "origin:line: path: message" (line found from the path) and return code. */
titop_status spec__fail(const titop_spec *s, const spec_path *p, titop_status code, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* Prefix the current library message with "origin:line: path: " (a nested call failed). */
titop_status spec__wrap(const titop_spec *s, const spec_path *p, titop_status code);
/* Read a whole file (NUL-terminated copy, *len bytes of text). */
titop_status spec__load_text(const char *path, char **text, size_t *len);
/* Parse s->text into s->root (syntax errors with line and column). */
titop_status spec__parse(titop_spec *s);
/* Line (1-based) of the value at path p in the source text, 0 when not found. */
size_t spec__locate(const char *text, size_t len, const char *path);

/* ---- schema (spec_schema.c) ------------------------------------------------------------ */

typedef enum spec_kind {
  SK_NUMBER,  /* a number or a constant expression (no parameter) */
  SK_QTY,     /* a number or an expression that may involve parameters */
  SK_INT,     /* an integer >= 0 */
  SK_BOOL,
  SK_STRING,
  SK_NAME,    /* an identifier [A-Za-z_][A-Za-z0-9_]* (a parameter, body, port or channel name) */
  SK_ENUM,    /* one string of a fixed list */
  SK_VEC,     /* an array of SK_NUMBER of length len (or len2 when non-zero; 0: any) */
  SK_QVEC,    /* an array of SK_QTY likewise, or {"file": ...} of numbers */
  SK_QTYS,    /* one SK_QTY, or an array of them, or {"file": ...} */
  SK_NUMS,    /* one number or an array of numbers (simulator settings) */
  SK_MATRIX,  /* an array of rows of numbers, or {"file": ..., "format": ...} */
  SK_OBJECT,  /* an object with the fields of the table (others rejected) */
  SK_ARRAY,   /* an array of items */
  SK_MAP,     /* an object whose keys are names and whose values are items */
  SK_VARIANT, /* an object whose "type" selects its table of fields */
  SK_STRINGS  /* an array of strings */
} spec_kind;

typedef struct spec_type spec_type;

enum { SF_REQUIRED = 1 };

typedef struct spec_field {
  const char *name;
  const spec_type *type;
  unsigned flags;
  const char *doc;
} spec_field;

typedef struct spec_variant {
  const char *tag;
  const spec_field *fields; /* terminated by a field with name NULL */
  const char *doc;
} spec_variant;

struct spec_type {
  spec_kind kind;
  size_t len, len2;
  const spec_field *fields;       /* SK_OBJECT; SK_VARIANT: fields common to every variant */
  const spec_type *items;         /* SK_ARRAY, SK_MAP */
  const char *const *values;      /* SK_ENUM, NULL-terminated */
  const spec_variant *variants;   /* SK_VARIANT, terminated by tag NULL */
  const char *doc;
};

/* The schema of a whole spec document. */
extern const spec_type spec__schema_root;

/* The schema of a scenario document (scenario.c). */
extern const spec_type spec__schema_scenario;

/* A JSON document (the file `path`, or text/len named origin) parsed and checked against
 * `schema` with the spec's messages (origin:line: JSON path), its built-in constants (pi, deg,
 * rpm) and "constants" read: the holder of a scenario. Free with titop_spec_free. */
titop_status spec__read_doc(const char *path, const char *text, size_t len, const char *origin, const spec_type *schema,
                           titop_spec **out);

/* Validate node against type (pass 2). */
titop_status spec__validate(const titop_spec *s, const cJSON *node, const spec_type *type, spec_path *p);

/* ---- values (spec_values.c) ------------------------------------------------------------- */

/* An expression value: a number, or a 1 x 1 static LFT (owned) when it involves parameters. */
typedef struct spec_value {
  double num;
  titop_lft *lft;
} spec_value;

void spec__value_free(spec_value *v);

/* Parse and evaluate an expression; allow_params 0 makes a parameter an error. */
titop_status spec__expr(const titop_spec *s, const char *text, int allow_params, spec_path *p, spec_value *out);
/* A number field (number or constant expression). */
titop_status spec__num(const titop_spec *s, const cJSON *node, spec_path *p, double *out);
/* An optional number field of obj: def when absent. */
titop_status spec__num_field(const titop_spec *s, const cJSON *obj, const char *key, double def, spec_path *p,
                             double *out);
/* A vector of n numbers (field of obj; def when absent, NULL def: required). */
titop_status spec__vec_field(const titop_spec *s, const cJSON *obj, const char *key, size_t n, const double *def,
                             spec_path *p, double *out);
/* Smallest and largest value of a 1 x 1 static LFT over the vertices and the centre of its
 * parameter box (exact for functions monotone in each parameter; the centre only beyond
 * 12 parameters). */
titop_status spec__box_min(const titop_lft *l, double *vmin, double *vmax);
/* An orientation object (NULL: identity) to a rotation, column-major, v_parent = R v_child. */
titop_status spec__rotation(const titop_spec *s, const cJSON *o, spec_path *p, double r[9]);
/* A direction field of obj, non-zero, normalised. */
titop_status spec__unit_field(const titop_spec *s, const cJSON *obj, const char *key, spec_path *p, double u[3]);
/* Find a parameter by name (index), -1 when absent. */
long spec__find_param(const titop_spec *s, const char *name);

/* ---- data files ------------------------------------------------------------------------- */

/* A matrix field: inline rows, or {"file": path, "format": "csv"|"mtx"}; *rows x *cols,
 * column-major, caller frees *out. want_rows / want_cols 0 mean any. */
titop_status spec__matrix(const titop_spec *s, const cJSON *node, size_t want_rows, size_t want_cols, spec_path *p,
                          double **out, size_t *rows, size_t *cols);

/* ---- mounts (spec_read.c) and telescopes (spec_optics.c) --------------------------------- */

/* The port a mount object o uses: "body" and exactly one of "port" (declared, carrying no
 * body) and "position" (a port named `create` is made there; rigidly moving bodies only);
 * with `at` (field at_key of o), "port" is optional and the port is otherwise created at `at`.
 * who: "a sensor or thruster", ... for messages. *port_name is malloc'ed. */
titop_status spec__mount_port(titop_spec *s, const cJSON *o, const char *create, const char *who, const double *at,
                              const char *at_key, spec_path *p, size_t *body, char **port_name, int *created);
/* Read "optics": the telescopes, their mounts (creating ports) and their geometry. */
titop_status spec__read_optics(titop_spec *s, spec_path *p);
void spec__optics_free(titop_spec *s);
/* 1 if channel `name` belongs to a port created for an optical element. */
int spec__optics_hidden(const titop_spec *s, const char *name);
/* The LOS outputs (2), FSM inputs (2) and source channels (6 per port, *nsrc) of telescope k. */
void spec__optics_names(const titop_spec *s, size_t k, char out[2][TITOP_CHANNEL_NAME_MAX],
                        char in[2][TITOP_CHANNEL_NAME_MAX], char src[30][TITOP_CHANNEL_NAME_MAX], size_t *nsrc);
/* Append telescope k's LOS channel to l (titop_optics_los_channel). */
titop_status spec__optics_apply(const titop_spec *s, size_t k, const titop_lft *l, titop_lft **out);

/* Path of a data file named in the spec: relative to the spec's directory. */
void spec__data_path(const titop_spec *s, const char *name, char *buf, size_t cap);

/* A sparse FE matrix field {"file", "format", "matrix"} (Matrix Market, Harwell-Boeing, OUTPUT4,
 * DMIG punch); real. Caller frees *out. */
titop_status spec__fe_matrix(const titop_spec *s, const cJSON *node, spec_path *p, titop_spmat **out);

#endif
