"""The two-plane static walk from Python: the lateral arrays of SimResult, the
margins and torques they hold, and the lateral topics of its MCAP log read by
the official ``mcap`` reader."""

import json

import numpy as np
import pytest

import icub_walk as iw


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    path = tmp_path_factory.mktemp("planes") / "both.mcap"
    return iw.simulate("static_walk_both_planes", mcap=path), path


def test_lateral_arrays_and_totals(run):
    r, _ = run
    lat = r.lateral
    assert lat is not None and r.summary["completed"] and r.summary["steps"] == 3
    n = r.n
    for key, shape in [("phi", (n, 4)), ("phi_ref", (n, 4)), ("tau", (n, 4)), ("com", (n, 3)),
                       ("feet", (n, 2, 2)), ("margin", (n,)), ("ankle_torque", (n, 2)), ("leg_shortening", (n, 2))]:
        assert lat[key].shape == shape, key
    np.testing.assert_array_equal(lat["t"], r.t)
    sm = lat["summary"]
    # The COG stays inside the support polygon at every sample, in both planes.
    assert lat["margin"].min() > 0 and lat["margin_x"].min() > 0 and lat["margin_y"].min() > 0
    assert lat["margin"].min() == pytest.approx(sm["min_margin_m"])
    limits = sm["torque_limit_nm"]
    ok = np.isnan(limits) | (np.abs(lat["tau"]).max(axis=0) < limits)
    assert ok.all(), (np.abs(lat["tau"]).max(axis=0), limits)
    # The sagittal COM x equals the lateral record's x (one clock, one robot), up to the feet offsets.
    assert np.abs(lat["com"][:, 0] - r.com[:, 0]).max() < 0.01
    # Feet 0.14 m apart laterally whenever both are down.
    ds = lat["double_support"]
    gap = np.abs(lat["feet"][ds, 0, 1] - lat["feet"][ds, 1, 1])
    assert np.abs(gap - 0.1402).max() < 0.01


def test_the_log_holds_both_planes(run):
    r, path = run
    reader = pytest.importorskip("mcap.reader")
    jsonschema = pytest.importorskip("jsonschema")
    counts: dict[str, int] = {}
    validators: dict[str, object] = {}
    last_support = None
    summary = None
    with open(path, "rb") as f:
        for schema, channel, message in reader.make_reader(f).iter_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            if channel.topic.startswith(("/lateral", "/support", "/swing_foot")):
                # Every lateral message against its JSON Schema, 1 in 100 samples (jsonschema is slow).
                if channel.topic not in validators:
                    assert schema.encoding == "jsonschema" and channel.message_encoding == "json"
                    js = json.loads(schema.data)
                    jsonschema.Draft202012Validator.check_schema(js)
                    validators[channel.topic] = jsonschema.Draft202012Validator(js)
                if message.sequence % 100 == 0 or channel.topic == "/lateral/summary":
                    validators[channel.topic].validate(json.loads(message.data))
            if channel.topic == "/support":
                last_support = json.loads(message.data)
            if channel.topic == "/lateral/summary":
                summary = json.loads(message.data)
    for topic in ("/lateral/joint_state", "/lateral/reference", "/lateral/torque", "/support", "/swing_foot"):
        assert counts[topic] == r.n, topic
    assert counts["/lateral/summary"] == 1 and counts["/summary"] == 1
    assert last_support["margin_m"] == pytest.approx(r.lateral["margin"][-1])
    assert summary["min_margin_m"] == pytest.approx(r.lateral["summary"]["min_margin_m"])
    # A one-plane run's log has no lateral topics.
    assert iw.simulate("static_step_lqr").lateral is None


def test_read_mcap_gives_the_lateral_arrays_back(run):
    r, path = run
    back = iw.read_mcap(path)
    assert back.lateral is not None and back.problem is None
    for key in ("phi", "phi_ref", "tau", "com", "feet", "margin", "margin_x", "margin_y", "foot_pitch",
                "leg_shortening", "double_support", "step"):
        np.testing.assert_array_equal(back.lateral[key], r.lateral[key], err_msg=key)
    assert back.lateral["summary"]["min_margin_m"] == r.lateral["summary"]["min_margin_m"]
    np.testing.assert_array_equal(back.lateral["summary"]["peak_torque_nm"], r.lateral["summary"]["peak_torque_nm"])
