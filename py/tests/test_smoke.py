"""Import, version, exception tree, and the public names of docs/conventions.md, "Python names"."""

import re

import icub_walk as iw
import icub_walk._native as native


def test_version():
    assert isinstance(iw.__version__, str)
    assert re.fullmatch(r"\d+\.\d+\.\d+.*", iw.__version__)
    assert iw.__version__ == native.__version__


def test_exception_tree():
    assert issubclass(iw.IcubWalkError, Exception)
    assert issubclass(iw.ParameterError, iw.IcubWalkError)
    assert issubclass(iw.ParameterError, ValueError)
    assert issubclass(iw.DynamicsError, iw.IcubWalkError)
    assert not issubclass(iw.DynamicsError, ValueError)
    for cls in (iw.ControlError, iw.ScenarioError, iw.LogError):
        assert issubclass(cls, iw.IcubWalkError) and issubclass(cls, ValueError), cls
    # a user's controller that raised is not bad input to icub_walk
    assert issubclass(iw.ControllerError, iw.IcubWalkError)
    assert not issubclass(iw.ControllerError, ValueError)
    errors = [v for v in vars(iw).values() if isinstance(v, type) and issubclass(v, BaseException)]
    assert sorted(c.__name__ for c in errors) == sorted(
        [
            "IcubWalkError",
            "ParameterError",
            "DynamicsError",
            "ControlError",
            "ScenarioError",
            "LogError",
            "ControllerError",
        ]
    )
    for cls in errors:
        assert cls.__module__ == "icub_walk"
        assert cls.__name__ in iw.__all__


def test_public_names():
    for name in iw.__all__:
        assert hasattr(iw, name), name
    assert iw.Model.__module__ == "icub_walk"
    assert iw.JOINT_NAMES == (
        "stance_ankle",
        "stance_knee",
        "stance_hip",
        "trunk",
        "swing_hip",
        "swing_knee",
    )
    for method in (
        "mass_matrix",
        "coriolis_matrix",
        "gravity",
        "friction",
        "forward_dynamics",
        "inverse_dynamics",
        "energy",
        "com",
        "swing_ankle",
        "joint_positions",
    ):
        doc = getattr(iw.Model, method).__doc__
        assert doc and "shape" in doc, method


def test_repr():
    r = repr(iw.Model())
    assert r.startswith("icub_walk.Model(") and "armature=False" in r
    assert "armature=True" in repr(iw.Model(armature=True))


def test_model_is_immutable():
    m = iw.Model()
    try:
        m.params = {}
    except AttributeError:
        pass
    else:  # pragma: no cover
        raise AssertionError("Model.params must be read-only")


def test_every_public_name_is_tested():
    """Each name of icub_walk.__all__ appears as ``iw.<name>`` in some test file."""
    from pathlib import Path

    text = "\n".join(p.read_text() for p in Path(__file__).resolve().parent.glob("test_*.py"))
    missing = [name for name in iw.__all__ if f"iw.{name}" not in text]
    assert not missing, f"public names without a test: {missing}"
