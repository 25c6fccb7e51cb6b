"""No Rust panic reaches Python: odd but well-typed input to every native entry point
raises an ordinary exception (ValueError, TypeError, IcubWalkError, OSError) or works.
A panic would surface as pyo3's PanicException, a BaseException that is not an Exception."""

import math

import numpy as np
import pytest

import icub_walk as iw
import icub_walk._native as native


def call(f, *args, **kwargs):
    try:
        return f(*args, **kwargs)
    except Exception:  # ordinary errors are fine; PanicException is not an Exception and propagates
        return None


ODD_FLOATS = [0.0, -0.0, 1e-300, -1e-300, 1e300, -1e300, math.inf, -math.inf, math.nan, 5e-324]


def test_model_functions(rng):
    m = iw.Model()
    vectors = [np.full(6, v) for v in ODD_FLOATS] + [rng.uniform(-1e6, 1e6, 6) for _ in range(20)]
    for v in vectors:
        for f in (m.mass_matrix, m.gravity, m.friction, m.com, m.swing_ankle, m.joint_positions, m.linearize):
            call(f, v)
        for f in (m.coriolis_matrix, m.energy, m.impact):
            call(f, v, v)
        call(m.forward_dynamics, v, v, v)
        call(m.inverse_dynamics, v, v, v)


def test_control_functions():
    for a in (np.zeros((0, 0)), np.zeros((1, 1)), np.full((2, 2), np.inf), np.eye(3) * 1e300, np.eye(2) * 2.0):
        n = a.shape[0]
        b = np.ones((n, 1))
        for dt in (1e-3, 0.0, -1.0, math.nan, 1e300):
            call(iw.c2d, a, b, dt)
        for q in (np.eye(n), np.zeros((n, n)), -np.eye(n)):
            for r in (np.eye(1), np.zeros((1, 1)), -np.eye(1)):
                call(iw.dlqr, a, b, q, r)
    # Finite entries whose product with dt overflows: refused at once (the exponential's
    # scaling loop would otherwise run for minutes).
    with pytest.raises(ValueError, match="overflow"):
        iw.c2d(np.eye(3) * 1e300, np.ones((3, 1)), 1e300)


def test_scenario_functions(tmp_path):
    base = iw.scenario("fast_static_pd")
    base["sim"]["duration_s"] = 0.05
    odd_sims = [
        {"dt_control_s": 1e-300}, {"dt_control_s": 10.0}, {"dt_control_s": -1.0}, {"substeps": 0},
        {"substeps": 2**40}, {"duration_s": 0.0}, {"duration_s": 1e-12}, {"friction_coefficient": -1.0},
        {"event_tolerance_s": 0.0}, {"max_steps": 2**63}, {"integrator": "nope"},
    ]
    for extra in odd_sims:
        sc = {**base, "sim": {**base["sim"], **extra}}
        call(iw.simulate, sc)
    for ctl in ({"kind": "second_order_pd", "structure": "z", "wn_rad_s": 50.0, "zeta": 0.9},
                {"kind": "second_order_pd", "structure": "a", "wn_rad_s": 1e300, "zeta": 0.9},
                {"kind": "computed_torque", "wn_rad_s": 0.0, "zeta": 1.0},
                {"kind": "pd_gravity", "kp": [1e308] * 6, "kd": [0.0] * 6},
                {"kind": "lqr", "q_weights": "x"}):
        call(iw.simulate, {**base, "controller": ctl})
    for gait in ({"kind": "hold", "q_rad": [10.0] * 6}, {"kind": "hold", "q_rad": [0.0] * 5},
                 {"kind": "static", "timing": "table", "clearance_rad": 2.0}):
        call(iw.simulate, {**base, "gait": gait})
    for arg in ("", "/", str(tmp_path), str(tmp_path / "x.toml"), "\x00", {}, {"name": 1}, [], None):
        call(iw.simulate, arg)
        call(native.scenario, arg)
    (tmp_path / "bad.toml").write_bytes(b"\xff\xfe not toml [[[")
    call(iw.simulate, tmp_path / "bad.toml")
    call(iw.simulate, "fast_static_pd", mcap=str(tmp_path))


def test_user_controllers_and_references(tmp_path):
    """Odd controllers (returning odd values, raising odd exceptions, with odd
    methods) and odd reference tables: an ordinary exception or a run, never a panic."""
    sc = iw.scenario("hold_pinned")
    sc["sim"]["duration_s"] = 0.02

    class Odd:
        def __init__(self, out, on_impact=None):
            self.out = out
            if on_impact is not None:
                self.on_impact = on_impact

        def update(self, *args):
            if isinstance(self.out, BaseException):
                raise self.out
            return self.out

    outs = [np.full(6, v) for v in ODD_FLOATS] + [None, [], {}, "x", np.zeros((6, 1)), np.zeros(7),
                                                  np.array([1j] * 6), object(), ValueError("v"), RecursionError()]
    for out in outs:
        call(iw.simulate, sc, controller=Odd(out))
        call(iw.simulate, sc, controller=Odd(np.zeros(6), on_impact=42), mcap=tmp_path / "odd.mcap")
    for update in (None, 1, "update", lambda: None, lambda *a, **k: np.zeros(6)):
        call(iw.simulate, sc, controller=type("C", (), {"update": update})())
    rows = [np.zeros((n, 6)) for n in (0, 1, 2, 3)] + [np.full((3, 6), v) for v in ODD_FLOATS]
    times = [[], [0.0], [0.0, 1.0, 2.0], [0.0, 0.0, 0.0], [math.nan] * 3, [0.0, 1e-300, 2e-300],
             [-1e300, 0.0, 1e300], [0.0, 1.0, math.inf], np.zeros((3, 1)), "abc"]
    for t in times:
        for q in rows:
            for extra in ({}, {"periodic": True}, {"qd": q}, {"qd": q, "qdd": q}, {"time": "step"}, {"periodic": 1.5}):
                call(iw.simulate, sc, reference={"t_s": t, "q": q, **extra})
                call(iw.simulate, sc, reference=[{"t_s": t, "q": q, **extra}])
    for ref in (None, 1, [None], [[]], {1: 2}, {"t_s": None, "q": None}, [{"t_s": [0, 1], "q": np.zeros((2, 6))}] * 1000):
        call(iw.simulate, sc, reference=ref)


def test_read_mcap_of_damaged_logs(tmp_path, rng):
    path = tmp_path / "ok.mcap"
    iw.simulate({**iw.scenario("fast_static_pd"), "sim": {"duration_s": 0.2, "ground": False}}, mcap=path)
    data = bytearray(path.read_bytes())
    for i in range(20):
        d = bytearray(data)
        for k in rng.integers(8, len(d), 5):
            d[k] = int(rng.integers(0, 256))
        p = tmp_path / f"bad{i}.mcap"
        p.write_bytes(bytes(d[: int(rng.integers(8, len(d)))]))
        r = call(iw.read_mcap, p)
        assert r is None or isinstance(r, iw.SimResult)


@pytest.mark.parametrize("name", [n for n, _ in iw.scenarios()])
def test_every_builtin_scenario_runs_briefly(name):
    sc = iw.scenario(name)
    sc["sim"]["duration_s"] = min(sc["sim"]["duration_s"], 0.3)
    r = iw.simulate(sc)
    assert r.n >= 1 and r.summary["scenario"] == name


# ---------------------------------------------------------------------------
# Every exported callable, enumerated: each is called with wrong types, shapes,
# dtypes, NaN and infinity, a huge array and None in every argument in turn,
# and must raise an ordinary exception (a Rust panic would be pyo3's
# PanicException, a BaseException that `pytest.raises(Exception)` lets through).
# A callable the package exports without an entry in `ENTRY_POINTS` fails
# `test_every_exported_callable_is_covered`.

HUGE = np.zeros(10**7)  # 80 MB: refused by shape, never copied into Rust


def bad_arrays(shape, optional=False, any_size=False):
    """Bad values for an array argument of `shape`; `optional`: None is valid (the
    default); `any_size`: only the number of dimensions is fixed (Markov parameters)."""
    shape = tuple(shape)
    bads = [
        None, "x", {}, 1.0, np.zeros(tuple(s + 1 for s in shape)), np.zeros(shape + (2,)),
        np.zeros(shape, dtype=complex), np.full(shape, "a"), np.full(shape, None, dtype=object),
        np.full(shape, np.nan), np.full(shape, np.inf), np.full(shape, -np.inf), HUGE,
        [[1.0, 2.0], [3.0]],
    ]
    if optional:
        bads = bads[1:]
    if any_size:
        bads = [b for b in bads if not (isinstance(b, np.ndarray) and b.ndim == len(shape) and b.dtype == float
                                        and np.isfinite(b).all())]
    return bads


INTS = [None, "x", -1, 2**70, 1.5, math.nan, np.zeros(3)]
OPTIONAL_INTS = INTS[1:]
SMALL_INTS = [None, "x", -1, 1.5, math.nan, np.zeros(3)]  # 2**70 is a valid count here
FLOATS = [None, "x", math.nan, math.inf, -math.inf, np.zeros(3), [1.0]]
STRS = [None, 1, b"\xff", np.zeros(3), ["a"], "", "{", "\x00"]
PATHS = [None, 1, "", "/", "\x00", "/nonexistent/x.json", np.zeros(3), HUGE]
BOOLS = ["x", np.zeros(3), None]

V6 = np.array([0.05, -0.2, 0.15, 0.0, 0.1, -0.3])
V4 = np.array([0.19, -0.19, 0.0, 0.05])
A2 = np.array([[0.0, 1.0], [0.0, 0.0]])
B2 = np.array([[0.0], [1.0]])
C2 = np.array([[1.0, 0.0]])
PHI2, GAMMA2 = iw.c2d(A2, B2, 1e-3)
PHI4, GAMMA4 = iw.c2d(np.block([[np.zeros((2, 2)), np.eye(2)], [np.zeros((2, 4))]]),
                      np.vstack([np.zeros((2, 2)), np.eye(2)]), 1e-3)
MARKOV = native.markov_parameters(A2, B2, C2, 5)
SPEC_JSON = native.sweep_from_toml('name = "t"\nbase = "hold_pinned"\nsamples = 2\n', "t")
SPEC_DICT = {"name": "t", "base": "hold_pinned", "samples": 2}
BAD_SPECS = STRS + [{}, {"name": "t"}, {"name": "t", "base": "no_such", "samples": 1},
                    {"name": "t", "base": "hold_pinned", "samples": 0}, "no_such_study", []]
BAD_SCENARIOS = [None, 1, "", "no_such", "\x00", "/", [], {}, {"name": 1}, np.zeros(3),
                 {**iw.scenario("hold_pinned"), "sim": {"duration_s": math.nan}}]
BAD_PARAMS = [None, 1, "x", {}, [], {**iw.Model().params, "gravity_m_s2": math.nan},
              {**iw.Model().params, "shank": {**iw.Model().params["shank"], "mass_kg": -1.0}}]
BAD_INDICES = [None, "x", [-1], [10**9], [1.5], [None], 5, [2**70]]
THREADS = ["x", -1, 2**70, 1.5]
# Robot selections of a VectorSimulator of 2 (indices 0 and 1, or a bool mask (2,)).
BAD_ROBOTS = ["x", 1, True, [2], [-1], [0, 0], [1.5], [None], [2**70], [[0]], np.zeros(2), np.ones(3, dtype=bool),
              np.array([2**63], dtype=np.uint64), np.zeros(2, dtype=complex), {}, HUGE]


def arg(valid, bads):
    return (valid, bads)


def entry_points():
    """name -> (callable, positional args, keyword args); each arg is (valid value, bad values)."""
    m, lm = iw.Model(), iw.LateralModel()
    rc = iw.RepetitiveController(MARKOV, 10)
    result = iw.simulate({**iw.scenario("hold_pinned"), "sim": {"duration_s": 0.01, "ground": False}})
    v6 = lambda: arg(V6, bad_arrays((6,)))  # noqa: E731
    v4 = lambda: arg(V4, bad_arrays((4,)))  # noqa: E731
    e = {
        "Model": (iw.Model, [], {"armature": arg(False, BOOLS)}),
        "Model.from_file": (iw.Model.from_file, [arg(None, PATHS)], {}),
        "Model.from_params": (iw.Model.from_params, [arg(m.params, BAD_PARAMS)], {}),
        "LateralModel": (iw.LateralModel, [], {}),
        "LateralModel.from_file": (iw.LateralModel.from_file, [arg(None, PATHS)], {}),
        "LateralModel.from_params": (iw.LateralModel.from_params, [arg(lm.params, BAD_PARAMS)], {}),
        "LateralModel.relabel": (iw.LateralModel.relabel, [v4()], {}),
        "RepetitiveController": (iw.RepetitiveController,
                                 [arg(MARKOV, bad_arrays(MARKOV.shape, any_size=True)), arg(10, INTS + [0, 2**40])],
                                 {"beta": arg(1.0, FLOATS), "taps": arg(None, OPTIONAL_INTS + [0, 2**40])}),
        "RepetitiveController.correction": (rc.correction, [], {}),
        "RepetitiveController.commit": (rc.commit, [arg(np.zeros(1), bad_arrays((1,))),
                                                    arg(np.zeros(1), bad_arrays((1,)))], {}),
        "RepetitiveController.step": (rc.step, [arg(np.zeros(1), bad_arrays((1,)))], {}),
        "RepetitiveController.reset": (rc.reset, [], {}),
        "c2d": (iw.c2d, [arg(A2, bad_arrays((2, 2))), arg(B2, bad_arrays((2, 1))), arg(1e-3, FLOATS + [0.0, -1.0])], {}),
        "dlqr": (iw.dlqr, [arg(PHI2, bad_arrays((2, 2))), arg(GAMMA2, bad_arrays((2, 1))),
                           arg(np.eye(2), bad_arrays((2, 2)) + [-np.eye(2)]),
                           arg(np.eye(1), bad_arrays((1, 1)) + [np.zeros((1, 1))])], {}),
        "reduced_observer": (iw.reduced_observer, [arg(PHI4, bad_arrays((4, 4))), arg(GAMMA4, bad_arrays((4, 2))),
                                                   arg(2, INTS + [0, 4])],
                             {"F": arg(None, bad_arrays((2, 2), optional=True) + [2.0 * np.eye(2)])}),
        "integral_lqr": (iw.integral_lqr, [arg(PHI4, bad_arrays((4, 4))), arg(GAMMA4, bad_arrays((4, 2))),
                                           arg(2, INTS + [0, 4])],
                         {"Qp": arg(np.ones(2), bad_arrays((2,))), "Qv": arg(np.ones(2), bad_arrays((2,))),
                          "Qi": arg(np.ones(2), bad_arrays((2,))), "R": arg(np.eye(2), bad_arrays((2, 2)))}),
        "markov_parameters": (iw.markov_parameters, [arg(A2, bad_arrays((2, 2))), arg(B2, bad_arrays((2, 1))),
                                                     arg(C2, bad_arrays((1, 2))), arg(5, INTS + [0, 2**40])], {}),
        "lifted_norm": (iw.lifted_norm, [arg(MARKOV, bad_arrays(MARKOV.shape, any_size=True)), arg(10, INTS + [0, 2**40])],
                        {}),
        "second_order_pd": (iw.second_order_pd, [arg(m, [None, "x", lm, 1])],
                            {"wn_rad_s": arg(50.0, FLOATS + [0.0, -1.0]), "zeta": arg(0.9, FLOATS + [-1.0]),
                             "q0": arg(None, bad_arrays((6,), optional=True)), "gravity_feedforward": arg(False, BOOLS)}),
        "scenario": (iw.scenario, [arg("hold_pinned", [None, 1, "", "no_such", "\x00", "/", np.zeros(3)])], {}),
        "scenarios": (iw.scenarios, [], {}),
        "builtin_sweeps": (iw.builtin_sweeps, [], {}),
        "native.builtin_sweeps": (native.builtin_sweeps, [], {}),
        "native.simulate": (native.simulate, [arg("hold_pinned", BAD_SCENARIOS)],
                            {"mcap": arg(None, [1, "/", "/nonexistent/dir/x.mcap", "\x00", np.zeros(3)])}),
        "simulate": (iw.simulate, [arg("hold_pinned", BAD_SCENARIOS)],
                     {"mcap": arg(None, [1, "/", "/nonexistent/dir/x.mcap", "\x00", np.zeros(3)])}),
        "native.sweep_count": (native.sweep_count, [arg(SPEC_JSON, STRS)], {"base_dir": arg(None, [1, np.zeros(3)])}),
        "native.sweep_run": (native.sweep_run, [arg(SPEC_JSON, STRS), arg(None, [1, np.zeros(3)]),
                                         arg([0], BAD_INDICES)], {"threads": arg(None, THREADS)}),
        "native.sweep_lost_rows": (native.sweep_lost_rows, [arg(SPEC_JSON, STRS), arg([0], BAD_INDICES),
                                                     arg("m", [None, 1, np.zeros(3)])], {}),
        "native.sweep_sample_scenario": (native.sweep_sample_scenario, [arg(SPEC_JSON, STRS), arg(None, [1, np.zeros(3)]),
                                                                 arg(0, INTS + [2])], {}),
        "native.sweep_from_toml": (native.sweep_from_toml, [arg('name = "t"\nbase = "hold_pinned"\n', STRS + ["[[["]),
                                                     arg("t", [None, 1, np.zeros(3)])], {}),
        "sweep": (iw.sweep, [arg(SPEC_DICT, BAD_SPECS)],
                  {"executor": arg(None, ["x", 1]), "chunk_size": arg(None, SMALL_INTS[1:] + [0]),
                   "retries": arg(0, SMALL_INTS), "threads": arg(1, THREADS),
                   "indices": arg(None, BAD_INDICES[1:]), "base_dir": arg(None, [1, np.zeros(3)]),
                   "progress": arg(None, ["x", 1]), "table": arg(False, ["x", np.zeros(3)])}),
        "sweep_spec": (iw.sweep_spec, [arg(SPEC_DICT, BAD_SPECS)], {}),
        "replay": (iw.replay, [arg(SPEC_DICT, BAD_SPECS), arg(0, INTS + [2])], {"base_dir": arg(None, [1, np.zeros(3)])}),
        "run_chunk": (iw.run_chunk, [arg(SPEC_JSON, STRS), arg(None, [1, np.zeros(3)]), arg([0], BAD_INDICES)],
                      {"threads": arg(1, THREADS)}),
        "read_mcap": (iw.read_mcap, [arg(None, PATHS)], {}),
        "SimResult.from_dict": (iw.SimResult.from_dict, [arg(None, [None, 1, "x", {}, [], {"t": 1}])], {}),
        "Simulator": (iw.Simulator, [arg(None, [1, "x", lm, np.zeros(3)])],
                      {"ground": arg(True, BOOLS), "dt_s": arg(1e-3, FLOATS + [0.0, -1.0, 1.0]),
                       "substeps": arg(1, INTS + [0, 2**40]), "integrator": arg("rk4", STRS),
                       "friction_coefficient": arg(0.8, FLOATS + [-1.0]),
                       "q0": arg(None, bad_arrays((6,), optional=True)),
                       "qd0": arg(None, bad_arrays((6,), optional=True))}),
        "Simulator.step": (iw.Simulator(ground=False).step, [v6()],
                           {"tau_after_impact": arg(None, bad_arrays((6,), optional=True))}),
        "Simulator.reset": (iw.Simulator(ground=False).reset, [],
                            {"q0": arg(None, bad_arrays((6,), optional=True)),
                             "qd0": arg(None, bad_arrays((6,), optional=True))}),
        "VectorSimulator": (iw.VectorSimulator, [arg(2, INTS + [0, 2**40])],
                            {"model": arg(None, [1, "x", lm]), "dt_s": arg(1e-3, FLOATS + [0.0]),
                             "q0": arg(None, bad_arrays((2, 6), optional=True)),
                             "auto_reset": arg(False, BOOLS)}),
        "VectorSimulator.step": (iw.VectorSimulator(2, ground=False).step, [arg(np.zeros((2, 6)), bad_arrays((2, 6)))],
                                 {"tau_after_impact": arg(None, bad_arrays((2, 6), optional=True))}),
        "VectorSimulator.reset": (iw.VectorSimulator(2, ground=False).reset, [],
                                  {"q0": arg(None, bad_arrays((2, 6), optional=True)),
                                   "qd0": arg(None, bad_arrays((2, 6), optional=True)),
                                   "robots": arg(None, BAD_ROBOTS)}),
        "SimResult.from_native": (iw.SimResult.from_native, [arg(None, [None, 1, "x", {}, [], {"summary": 1}])], {}),
        "SimResult.keys": (result.keys, [], {}),
        "native.record_layout": (native.record_layout, [], {}),
        "to_statespace": (iw.to_statespace, [arg((A2, B2), [None, "x", (A2,), (A2, B2.T), (np.full((2, 2), np.nan), B2)])],
                          {"dt": arg(None, FLOATS[1:] + [0.0, -1.0])}),
        "closed_loop": (iw.closed_loop, [arg((A2, B2), [None, "x", (A2,), (A2, B2.T)]),
                                         arg(np.zeros((1, 2)), bad_arrays((1, 2)))],
                        {"dt": arg(None, FLOATS[1:] + [0.0, -1.0])}),
    }
    for name, f, qn, qd in [("mass_matrix", "m", 1, False), ("gravity", "m", 1, False), ("com", "m", 1, False),
                            ("swing_ankle", "m", 1, False), ("joint_positions", "m", 1, False),
                            ("linearize", "m", 1, False), ("friction", "m", 1, False),
                            ("coriolis_matrix", "m", 2, False), ("energy", "m", 2, False), ("impact", "m", 2, False),
                            ("forward_dynamics", "m", 3, False), ("inverse_dynamics", "m", 3, False)]:
        del f, qd
        e[f"Model.{name}"] = (getattr(m, name), [v6() for _ in range(qn)], {})
        if hasattr(lm, name):
            e[f"LateralModel.{name}"] = (getattr(lm, name), [v4() for _ in range(qn)], {})
    return e


# Exported names that are not entry points taking user input, and why.
NOT_ENTRY_POINTS = {
    "SimResult": "its constructor: a frozen dataclass of arrays, built by simulate() and read_mcap()",
}


def exported_callables():
    """Every callable the package exports: iw.__all__ and the native module, with
    the public methods of their classes (exception classes excluded)."""
    names = set()
    modules = [("", iw, list(iw.__all__)), ("native.", native, [n for n in dir(native) if not n.startswith("_")])]
    for prefix, mod, public in modules:
        for n in public:
            obj = getattr(mod, n)
            if isinstance(obj, type) and issubclass(obj, BaseException):
                continue
            if not callable(obj):
                continue
            # A native function re-exported by iw is covered once, under its iw name.
            if prefix and n in iw.__all__ and getattr(iw, n) is obj:
                continue
            qual = prefix + n
            names.add(qual)
            if isinstance(obj, type):
                for attr, v in vars(obj).items():
                    if not attr.startswith("_") and callable(getattr(obj, attr, None)) and not isinstance(v, property):
                        names.add(f"{n}.{attr}")
    return names


def test_every_exported_callable_is_covered():
    covered = set(entry_points()) | set(NOT_ENTRY_POINTS)
    missing = exported_callables() - covered
    assert not missing, f"exported callables without a no-panic entry in ENTRY_POINTS: {sorted(missing)}"
    stale = set(entry_points()) - exported_callables()
    assert not stale, f"entries for names that are not exported: {sorted(stale)}"


def describe(v):
    if isinstance(v, np.ndarray):
        return f"ndarray{v.shape}/{v.dtype}" + (" nan" if v.dtype.kind == "f" and v.size and np.isnan(v).all() else "")
    return repr(v)[:60]


@pytest.mark.parametrize("name", sorted(entry_points()))
def test_bad_arguments_raise_ordinary_exceptions(name, tmp_path):
    f, args, kwargs = entry_points()[name]
    valid_args = [a for a, _ in args]
    valid_kwargs = {k: a for k, (a, _) in kwargs.items()}
    accepted = []
    for i, (_, bads) in enumerate(args):
        for bad in bads:
            call_args = list(valid_args)
            call_args[i] = bad
            try:
                f(*call_args, **valid_kwargs)
            except Exception:
                continue
            accepted.append(f"argument {i} = {describe(bad)}")
    for k, (_, bads) in kwargs.items():
        for bad in bads:
            try:
                f(*valid_args, **{**valid_kwargs, k: bad})
            except Exception:
                continue
            accepted.append(f"{k} = {describe(bad)}")
    with pytest.raises(TypeError):
        f(*valid_args, object(), **valid_kwargs) if args or not kwargs else f(object(), **valid_kwargs)
    with pytest.raises(TypeError):
        f(*valid_args, no_such_keyword=1, **valid_kwargs)
    assert not accepted, f"{name} accepted bad input: {accepted}"
