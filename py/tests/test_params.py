"""Parameter files and dicts: round trips, and every way to get them wrong."""

import json
import math
import re

import numpy as np
import pytest

import icub_walk as iw
from conftest import REPO, write_params

Q = np.array([0.05, -0.2, 0.15, 0.1, 0.3, -0.4])


def _toml(d: dict, prefix: str = "") -> str:
    """A minimal TOML writer for the parameter dict (scalars, lists, tables)."""

    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(float(v))

    lines, tables = [], []
    for k, v in d.items():
        if v is None:
            continue
        if isinstance(v, dict):
            tables.append((k, v))
        else:
            lines.append(f"{k} = {value(v)}")
    out = "\n".join(lines) + "\n"
    for k, v in tables:
        name = f"{prefix}{k}"
        out += f"\n[{name}]\n" + _toml(v, name + ".")
    return out


def _same_model(a: iw.Model, b: iw.Model):
    np.testing.assert_array_equal(a.mass_matrix(Q), b.mass_matrix(Q))
    np.testing.assert_array_equal(a.gravity(Q), b.gravity(Q))
    assert a.params == b.params


def test_json_round_trip(model, tmp_path):
    path = write_params(tmp_path, model.params)
    _same_model(iw.Model.from_file(path), model)
    _same_model(iw.Model.from_file(str(path)), model)


def test_toml_round_trip(model, tmp_path):
    path = tmp_path / "params.toml"
    path.write_text(_toml(model.params))
    _same_model(iw.Model.from_file(path), model)


def test_upper_case_extension(model, tmp_path):
    path = write_params(tmp_path, model.params, "PARAMS.JSON")
    _same_model(iw.Model.from_file(path), model)


def test_from_params(model):
    _same_model(iw.Model.from_params(model.params), model)
    arm = iw.Model(armature=True)
    _same_model(iw.Model.from_params(arm.params), arm)


def test_changed_parameter_changes_model(model, tmp_path):
    p = model.params
    p["trunk"]["mass_kg"] *= 2.0
    heavier = iw.Model.from_file(write_params(tmp_path, p))
    assert heavier.total_mass_kg == pytest.approx(model.total_mass_kg + model.params["trunk"]["mass_kg"])
    assert not np.allclose(heavier.gravity(Q), model.gravity(Q))


def _bad(model, tmp_path, edit):
    p = model.params
    edit(p)
    return write_params(tmp_path, p)


def test_negative_mass_names_field(model, tmp_path):
    path = _bad(model, tmp_path, lambda p: p["shank"].__setitem__("mass_kg", -1.0))
    with pytest.raises(iw.ParameterError, match=re.escape("shank.mass_kg")) as info:
        iw.Model.from_file(path)
    assert isinstance(info.value, ValueError)
    assert isinstance(info.value, iw.IcubWalkError)
    assert "-1" in str(info.value)


@pytest.mark.parametrize(
    "edit, field",
    [
        (lambda p: p["thigh"].__setitem__("length_m", 0.0), "thigh.length_m"),
        (lambda p: p["pelvis"].__setitem__("inertia_kgm2", -0.1), "pelvis.inertia_kgm2"),
        (lambda p: p.__setitem__("gravity_m_s2", -9.81), "gravity_m_s2"),
        (lambda p: p["joints"]["armature_kgm2"].__setitem__(2, -1.0), "joints.armature_kgm2[2]"),
        (lambda p: p["joints"]["position_min_rad"].__setitem__(1, 1.0), "stance_knee"),
        (lambda p: p["foot"].__setitem__("mass_kg", 0.0), "foot.mass_kg"),
    ],
)
def test_invalid_values(model, tmp_path, edit, field):
    with pytest.raises(iw.ParameterError, match=re.escape(field)):
        iw.Model.from_file(_bad(model, tmp_path, edit))
    p = model.params
    edit(p)
    with pytest.raises(iw.ParameterError, match=re.escape(field)):
        iw.Model.from_params(p)


def test_unknown_key(model, tmp_path):
    path = _bad(model, tmp_path, lambda p: p["shank"].__setitem__("colour", 1.0))
    with pytest.raises(iw.ParameterError, match="colour"):
        iw.Model.from_file(path)
    path = _bad(model, tmp_path, lambda p: p.__setitem__("gravity", 9.81))
    with pytest.raises(iw.ParameterError, match="gravity"):
        iw.Model.from_file(path)


def test_missing_key(model, tmp_path):
    path = _bad(model, tmp_path, lambda p: p["shank"].pop("mass_kg"))
    with pytest.raises(iw.ParameterError, match="mass_kg"):
        iw.Model.from_file(path)


def test_wrong_type(model, tmp_path):
    path = _bad(model, tmp_path, lambda p: p["shank"].__setitem__("mass_kg", "heavy"))
    with pytest.raises(iw.ParameterError, match="JSON"):
        iw.Model.from_file(path)


def test_missing_file(tmp_path):
    path = tmp_path / "nope.json"
    with pytest.raises(iw.ParameterError, match=re.escape(str(path))):
        iw.Model.from_file(path)


def test_unknown_extension(model, tmp_path):
    path = write_params(tmp_path, model.params, "params.yaml")
    with pytest.raises(iw.ParameterError, match=r"unknown format.*\.json or \.toml"):
        iw.Model.from_file(path)
    path = write_params(tmp_path, model.params, "params")
    with pytest.raises(iw.ParameterError, match="unknown format"):
        iw.Model.from_file(path)


def test_syntax_errors(tmp_path):
    bad_json = tmp_path / "bad.json"
    bad_json.write_text("{ not json")
    with pytest.raises(iw.ParameterError, match="JSON"):
        iw.Model.from_file(bad_json)
    bad_toml = tmp_path / "bad.toml"
    bad_toml.write_text("[shank\nmass_kg = ")
    with pytest.raises(iw.ParameterError, match="TOML"):
        iw.Model.from_file(bad_toml)


def test_directory_is_not_a_file(tmp_path):
    with pytest.raises(iw.ParameterError):
        iw.Model.from_file(tmp_path)


def test_from_params_rejects_non_json(model):
    p = model.params
    p["shank"]["mass_kg"] = math.nan
    with pytest.raises(iw.ParameterError, match="JSON"):
        iw.Model.from_params(p)
    p = model.params
    p["shank"]["mass_kg"] = object()
    with pytest.raises(iw.ParameterError, match="JSON"):
        iw.Model.from_params(p)
    with pytest.raises(iw.ParameterError):
        iw.Model.from_params([1, 2, 3])  # type: ignore[arg-type]


def test_wrong_path_type():
    with pytest.raises(TypeError):
        iw.Model.from_file(42)  # type: ignore[arg-type]


def test_lateral_file_is_not_sagittal():
    # The lateral model's file has another layout; loading it as sagittal must fail cleanly.
    with pytest.raises(iw.ParameterError):
        iw.Model.from_file(REPO / "data" / "icub_lateral.json")
