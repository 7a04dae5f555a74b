"""The nonlinear simulator (titop/sim.h, docs/simulator.md): runs, histories as numpy arrays,
linearisation, held commands, a controller from a shared library (titop/controller.h) or a
Python function."""
import ctypes

import numpy as np

from ._lib import CHAN_INPUT, CHAN_OUTPUT, CHAN_STATE, Error, check, lib, size_t, voidp
from .spec import Spec

RK4, CVODE, EXPRK4 = 0, 1, 2
EFFECT_GRAVITY_GRADIENT, EFFECT_SRP, EFFECT_WHEEL_LIMITS, EFFECT_WHEEL_FRICTION = 0x01, 0x02, 0x04, 0x08
EFFECT_WHEEL_IMBALANCE, EFFECT_THRUSTER_PWM, EFFECT_SENSORS, EFFECT_WHEEL_HARMONICS = 0x10, 0x20, 0x40, 0x80
EFFECT_THRUSTER_ERRORS, EFFECT_SADM, EFFECT_ALL = 0x100, 0x200, 0x3FF
_SERIES = {"t": 0, "x": 1, "states": 1, "y": 2, "outputs": 2, "u": 3, "inputs": 3}
_c_double_p = ctypes.POINTER(ctypes.c_double)
# titop_sim_controller_fn: status (void *user, double t, size_t ny, const double *y, size_t nu, double *u)
_CTL = ctypes.CFUNCTYPE(ctypes.c_int, voidp, ctypes.c_double, size_t, _c_double_p, size_t, _c_double_p)

lib.titop_sim_get_name.restype = ctypes.c_char_p
lib.titop_sim_get_name.argtypes = [voidp, ctypes.c_int, size_t]
lib.titop_sim_time.restype = ctypes.c_double
lib.titop_sim_time.argtypes = [voidp]
lib.titop_sim_free.restype = None
lib.titop_sim_free.argtypes = [voidp]
lib.titop_sim_plugin_free.restype = None
lib.titop_sim_plugin_free.argtypes = [voidp]
lib.titop_sim_set_method.argtypes = [voidp, ctypes.c_int, ctypes.c_double, ctypes.c_double, ctypes.c_double]
lib.titop_sim_set_record_interval.argtypes = [voidp, ctypes.c_double]
lib.titop_sim_set_input.argtypes = [voidp, ctypes.c_char_p, ctypes.c_double]
lib.titop_sim_run.argtypes = [voidp, ctypes.c_double]
lib.titop_sim_set_controller.argtypes = [voidp, voidp, voidp, ctypes.c_double]
lib.titop_ss_get_name.restype = ctypes.c_char_p
lib.titop_ss_get_name.argtypes = [voidp, ctypes.c_int, size_t]


class Sim:
    """A simulation of a spec's spacecraft at parameter values (the others nominal), from rest.

    sim = titop.Sim("data/spcm.json", {"sigma_SA": 0.3})   # or a titop.Spec
    sim.set_method("rk4", step=5e-4); sim.set_input("rw1.Tm", 0.01); sim.run(1.0)
    t, y = sim.history("t"), sim.history("y")              # (ns,), (ns, ny); names: sim.names("outputs")
    A, B, C, D = sim.linearize()                           # and sim.linearize_names()
    """

    def __init__(self, spec, values=None):
        self._h = voidp()
        self._plugin = voidp()
        self._cb = None
        self._spec = spec if isinstance(spec, Spec) else Spec(spec)
        values = dict(values or {})
        names = (ctypes.c_char_p * len(values))(*[k.encode() for k in values])
        vals = (ctypes.c_double * len(values))(*[float(v) for v in values.values()])
        check(lib.titop_sim_new(self._spec._h, size_t(len(values)), names, vals, ctypes.byref(self._h)))

    def __del__(self):
        if getattr(self, "_h", None):
            lib.titop_sim_free(self._h)  # first the simulation, then the controller it calls
            self._h = None
        if getattr(self, "_plugin", None):
            lib.titop_sim_plugin_free(self._plugin)
            self._plugin = None

    # ---- sizes and names ----------------------------------------------------------------------
    def dims(self):
        v = [size_t() for _ in range(3)]
        check(lib.titop_sim_dims(self._h, *(ctypes.byref(x) for x in v)))
        return dict(zip(("nx", "nu", "ny"), (x.value for x in v)))

    def names(self, kind):
        """Names of "states", "inputs" (commands) or "outputs" (sensors, then truth channels)."""
        d = self.dims()
        k, n = {"states": (CHAN_STATE, d["nx"]), "inputs": (CHAN_INPUT, d["nu"]), "outputs": (CHAN_OUTPUT, d["ny"])}[kind]
        return [lib.titop_sim_get_name(self._h, k, size_t(i)).decode() for i in range(n)]

    @property
    def time(self):
        return lib.titop_sim_time(self._h)

    # ---- settings -------------------------------------------------------------------------------
    def set_method(self, method="rk4", step=None, rtol=1e-8, atol=1e-10):
        """"rk4" or "exprk4" (fixed step; exprk4: the linearised elastic dynamics exactly, docs/simulator.md S7b) or
        "cvode" (step: the grid of records and controller); step None: the current one."""
        m = {"rk4": RK4, "cvode": CVODE, "exprk4": EXPRK4}[method] if isinstance(method, str) else int(method)
        if step is None:
            step = self.step
        check(lib.titop_sim_set_method(self._h, m, float(step), float(rtol), float(atol)))

    @property
    def step(self):
        s = ctypes.c_double()
        check(lib.titop_sim_get_method(self._h, None, ctypes.byref(s), None, None))
        return s.value

    def set_seed(self, seed):
        """The seed of every noise stream (default the spec's simulation.seed)."""
        check(lib.titop_sim_set_seed(self._h, ctypes.c_uint64(int(seed))))

    def set_effects(self, mask):
        """The non-ideal effect families (an OR of the EFFECT_* bits; 0: the LFT's ideal physics)."""
        check(lib.titop_sim_set_effects(self._h, ctypes.c_uint(int(mask))))

    def set_record_interval(self, dt):
        check(lib.titop_sim_set_record_interval(self._h, float(dt)))

    def set_input(self, name, value):
        check(lib.titop_sim_set_input(self._h, name.encode(), float(value)))

    def get_state(self):
        x = np.zeros(self.dims()["nx"])
        check(lib.titop_sim_get_state(self._h, size_t(x.size), x.ctypes.data_as(_c_double_p)))
        return x

    def set_state(self, x=None, **named):
        """The full state x (nx), or named components changed from the current state."""
        x = self.get_state() if x is None else np.array(x, dtype=float)
        names = self.names("states")
        for k, v in named.items():
            x[names.index(k)] = v
        check(lib.titop_sim_set_state(self._h, size_t(x.size), x.ctypes.data_as(_c_double_p)))

    def set_controller(self, fn, rate):
        """fn(t, y) -> u (all outputs in, all commands out; return None to keep the held commands),
        called every 1/rate s with zero-order hold. An exception ends the run with titop.Error."""
        nu = self.dims()["nu"]
        self._exc = None

        def tramp(user, t, ny, y, n, u):
            try:
                out = fn(t, np.ctypeslib.as_array(y, shape=(ny,)).copy())
                if out is not None:
                    out = np.asarray(out, dtype=float).reshape(nu)
                    for i in range(nu):
                        u[i] = out[i]
                return 0
            except Exception as e:  # noqa: BLE001 -- reported after the run
                self._exc = e
                return -2  # TITOP_E_ARG

        self._cb = _CTL(tramp)
        check(lib.titop_sim_set_controller(self._h, ctypes.cast(self._cb, voidp), None, float(rate)))

    def load_controller(self, path, args=""):
        """A controller library (titop/controller.h): it reads its sensors and writes its actuators."""
        if self._plugin:
            check(lib.titop_sim_set_controller(self._h, None, None, 0.0))
            lib.titop_sim_plugin_free(self._plugin)
            self._plugin = voidp()
        check(lib.titop_sim_plugin_new(self._h, str(path).encode(), args.encode(), ctypes.byref(self._plugin)))

    # ---- runs and results -------------------------------------------------------------------
    def run(self, duration):
        """Integrate for duration s (a whole number of steps). On failure titop.Error is raised and
        the histories recorded so far stay readable."""
        self._exc = None
        st = lib.titop_sim_run(self._h, float(duration))
        if st < 0 and getattr(self, "_exc", None) is not None:
            raise Error(st) from self._exc
        check(st)

    def history(self, series="y"):
        """"t" (ns,), "x"/"states" (ns, nx), "y"/"outputs" (ns, ny), "u"/"inputs" (ns, nu): copies."""
        data, nrow, ns = _c_double_p(), size_t(), size_t()
        check(lib.titop_sim_history(self._h, _SERIES[series], ctypes.byref(data), ctypes.byref(nrow), ctypes.byref(ns)))
        if ns.value == 0:
            return np.zeros((0,) if series == "t" else (0, nrow.value))
        a = np.ctypeslib.as_array(data, shape=(ns.value, nrow.value)).copy()
        return a[:, 0] if series == "t" else a

    def linearize(self):
        """(A, B, C, D) at the current state and commands (titop_sim_linearize); names: linearize_names()."""
        g = voidp()
        check(lib.titop_sim_linearize(self._h, ctypes.byref(g)))
        try:
            from .lft import _ss_abcd

            out = _ss_abcd(g)
            self._lin_names = {k: [lib.titop_ss_get_name(g, c, size_t(i)).decode() for i in range(n)]
                               for k, c, n in (("states", CHAN_STATE, out[0].shape[0]),
                                               ("inputs", CHAN_INPUT, out[1].shape[1]),
                                               ("outputs", CHAN_OUTPUT, out[2].shape[0]))}
            return out
        finally:
            lib.titop_ss_free(g)

    def linearize_names(self):
        """{"states", "inputs", "outputs"}: the channel names of the last linearize()."""
        return self._lin_names
