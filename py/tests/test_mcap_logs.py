"""MCAP run logs written by the Rust simulator (crates/icub-sim/examples/log_walk.rs),
read with the official `mcap` Python reader: topics, JSON schemas, message counts,
simulation-time stamps, and recovery of a log whose writer was killed with SIGKILL."""

import json
import shutil
import subprocess
import time
from pathlib import Path

import jsonschema
import pytest
from mcap.exceptions import McapError
from mcap.reader import NonSeekingReader, make_reader

REPO = Path(__file__).resolve().parents[2]
PER_SAMPLE = ("/joint_state", "/reference", "/torque", "/com", "/ground_reaction")
TOPICS = PER_SAMPLE + ("/events", "/summary")
MS = 1_000_000  # one control period (1 ms) in ns of log time


@pytest.fixture(scope="session")
def log_walk() -> Path:
    """The `log_walk` example, built in release mode (cargo reuses the build)."""
    cargo = shutil.which("cargo")
    assert cargo, "cargo is needed to build the log_walk example"
    out = subprocess.run(
        [cargo, "build", "--release", "-p", "icub-sim", "--example", "log_walk",
         "--message-format=json-render-diagnostics"],
        cwd=REPO, check=True, stdout=subprocess.PIPE, text=True,
    ).stdout
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg["target"]["name"] == "log_walk":
            return Path(msg["executable"])
    raise AssertionError("cargo did not report the log_walk executable")


def run_walk(exe: Path, path: Path, duration_s: float, *extra: str) -> dict:
    out = subprocess.run([str(exe), str(path), str(duration_s), *extra],
                         check=True, stdout=subprocess.PIPE, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def walk_log(log_walk: Path, tmp_path_factory) -> tuple:
    path = tmp_path_factory.mktemp("mcap") / "walk.mcap"
    result = run_walk(log_walk, path, 3.0)
    assert result["outcome"] == "completed", result
    return path, result


def test_topics_schemas_and_counts(walk_log):
    path, result = walk_log
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        header = reader.get_header()
        assert header.library.startswith("icub-sim ")
        assert header.profile == ""
        summary = reader.get_summary()
        assert summary is not None, "a finished log has its summary section"
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    assert meta["icub_walk"]["log_format_version"] == "1"
    assert meta["icub_walk"]["joint_names"].split(",")[1] == "stance_knee"

    by_topic = {c.topic: c for c in summary.channels.values()}
    assert sorted(by_topic) == sorted(TOPICS)
    counts = summary.statistics.channel_message_counts
    for topic, channel in by_topic.items():
        assert channel.message_encoding == "json"
        schema = summary.schemas[channel.schema_id]
        assert schema.encoding == "jsonschema"
        assert schema.name.startswith("icub_walk.")
        js = json.loads(schema.data)
        jsonschema.Draft202012Validator.check_schema(js)
        assert js["type"] == "object" and js["required"], topic
        expected = {"/events": result["steps"], "/summary": 1}.get(topic, result["samples"])
        assert counts[channel.id] == expected, topic
    assert result["samples"] == 3000
    # One chunk per simulated second (plus the first, holding the schemas and channels).
    assert len(summary.chunk_indexes) >= 3


def test_every_message_is_schema_valid_json_stamped_with_simulation_time(walk_log):
    path, result = walk_log
    validators = {}
    seen = {t: [] for t in TOPICS}
    with open(path, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages():
            if channel.topic not in validators:
                validators[channel.topic] = jsonschema.Draft202012Validator(json.loads(schema.data))
            body = json.loads(message.data)
            assert message.publish_time == message.log_time
            assert message.log_time == round(body["t_s"] * 1e9)
            n = len(seen[channel.topic])
            # Validate every event and summary, and every 50th sample (jsonschema is slow).
            if channel.topic not in PER_SAMPLE or n % 50 == 0:
                validators[channel.topic].validate(body)
            if channel.topic in PER_SAMPLE:
                assert message.log_time == n * MS, "samples every 1 ms from t = 0"
                assert message.sequence == n
            seen[channel.topic].append(body)

    for topic in PER_SAMPLE:
        assert len(seen[topic]) == result["samples"], topic
    js = seen["/joint_state"]
    assert all(len(m["q_rad"]) == 6 and len(m["qd_rad_s"]) == 6 for m in js)
    assert js[-1]["step"] == result["steps"]
    (summary,) = seen["/summary"]
    assert summary["outcome"]["name"] == "completed"
    assert summary["completed"] is True
    assert summary["samples"] == result["samples"]
    assert summary["steps"] == result["steps"] == len(seen["/events"])
    assert summary["impact_times_s"] == [e["t_s"] for e in seen["/events"]]
    assert all(e["valid"] and e["validity"] == "valid" for e in seen["/events"])
    assert summary["torque_limit_nm"][3] is None, "the trunk has no torque limit in the iCub file"
    assert not any(summary["over_limit"])


def test_streaming_reader_sees_the_same_messages(walk_log):
    path, result = walk_log
    with open(path, "rb") as f:
        n = sum(1 for _ in NonSeekingReader(f, validate_crcs=True).iter_messages(log_time_order=False))
    assert n == 5 * result["samples"] + result["steps"] + 1


def test_named_joints_option(log_walk, tmp_path):
    path = tmp_path / "named.mcap"
    run_walk(log_walk, path, 0.5, "--named-joints")
    with open(path, "rb") as f:
        for _, _, message in make_reader(f).iter_messages(topics=["/joint_state"]):
            body = json.loads(message.data)
            assert body["joints"]["swing_knee"]["q_rad"] == body["q_rad"][5]


def test_sigkill_leaves_a_log_readable_up_to_the_last_flush(log_walk, tmp_path):
    """A long run, paced at 5 simulated seconds per wall second, killed with
    SIGKILL after 2 s: the streaming reader recovers whole simulated seconds of
    samples, consecutive from t = 0, then reports the unfinished chunk."""
    path = tmp_path / "killed.mcap"
    proc = subprocess.Popen([str(log_walk), str(path), "80000", "--pace", "5"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(2.0)
    running = proc.poll() is None
    proc.kill()  # SIGKILL
    _, stderr = proc.communicate()
    assert running, f"the run must still be going when it is killed: {stderr}"
    assert proc.returncode == -9

    seen = {t: [] for t in TOPICS}
    error = None
    with open(path, "rb") as f:
        try:
            # log_time_order=False: yield as read, so an error at the cut keeps what came before.
            for _, channel, message in NonSeekingReader(f).iter_messages(log_time_order=False):
                seen[channel.topic].append((message.log_time, json.loads(message.data)))
        except McapError as e:
            error = e
    assert error is not None, "the file has no end: the reader reports where it stops"
    assert not seen["/summary"]
    n = len(seen["/joint_state"])
    assert n >= 1000, f"only {n} samples recovered"
    assert n % 1000 == 0, f"{n} samples: chunks end at whole simulated seconds"
    for topic in PER_SAMPLE:
        times = [t for t, _ in seen[topic]]
        assert times == [k * MS for k in range(n)], topic
    assert [m["t_s"] for _, m in seen["/joint_state"]] == [k * 1e-3 for k in range(n)]
    assert all(t <= n * MS for t, _ in seen["/events"])


@pytest.fixture(scope="session")
def icub_sim_cli() -> Path:
    """The `icub-sim` binary, release build (cargo reuses the build of `cargo test --release`)."""
    cargo = shutil.which("cargo")
    assert cargo, "cargo is needed to build icub-sim"
    out = subprocess.run(
        [cargo, "build", "--release", "-p", "icub-sim-cli", "--bin", "icub-sim", "--message-format=json-render-diagnostics"],
        cwd=REPO, check=True, stdout=subprocess.PIPE, text=True,
    ).stdout
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg["target"]["name"] == "icub-sim" and msg.get("executable"):
            return Path(msg["executable"])
    raise AssertionError("cargo did not report the icub-sim executable")


def test_sigkill_of_a_cli_run_leaves_whole_simulated_seconds(icub_sim_cli, tmp_path):
    """`icub-sim run` unpaced (about 200x real time), killed with SIGKILL once more
    than 3 MB are on disk: the official reader recovers every sample of the flushed
    simulated seconds, consecutive from t = 0, and stops at the unfinished chunk."""
    scenario = tmp_path / "long_hold.toml"
    sc = (REPO / "crates/icub-sim/scenarios/hold_pinned.toml").read_text()
    scenario.write_text(sc.replace('name = "hold_pinned"', 'name = "long_hold"')
                        .replace("duration_s = 2.0", "duration_s = 72000.0"))
    path = tmp_path / "killed.mcap"
    proc = subprocess.Popen([str(icub_sim_cli), "run", str(scenario), "-q", "--out", str(path)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300
    while not path.exists() or path.stat().st_size < 3_500_000:
        assert proc.poll() is None, f"the run ended before it was killed: {proc.stderr.read()}"
        assert time.monotonic() < deadline, "the log did not grow"
        time.sleep(0.002)
    proc.kill()  # SIGKILL
    proc.communicate()
    assert proc.returncode == -9

    seen = {t: [] for t in TOPICS}
    error = None
    with open(path, "rb") as f:
        try:
            for _, channel, message in NonSeekingReader(f).iter_messages(log_time_order=False):
                seen[channel.topic].append(message.log_time)
        except McapError as e:
            error = e
    assert error is not None, "a killed log has no end"
    assert not seen["/summary"]
    n = len(seen["/joint_state"])
    assert n >= 3000 and n % 1000 == 0, f"{n} samples: whole simulated seconds, flushed at each"
    for topic in PER_SAMPLE:
        assert seen[topic] == [k * MS for k in range(n)], topic


def test_a_log_start_gives_dated_log_times(tmp_path):
    """``log_start``: every message's log time is the start plus the simulated time
    (so Foxglove shows real dates); the messages and the run read back are unchanged."""
    import icub_walk as iw

    sc = iw.scenario("walk_pd")
    sc["sim"]["duration_s"] = 0.5
    start_s = 1766620800.25  # 2025-12-25 00:00:00.25 UTC
    iw.simulate(sc, mcap=tmp_path / "plain.mcap")
    iw.simulate(sc, mcap=tmp_path / "dated.mcap", log_start=start_s)

    def messages(p):
        with open(p, "rb") as f:
            return [(c.topic, m.log_time, m.publish_time, m.data) for _, c, m in make_reader(f).iter_messages()]

    plain, dated = messages(tmp_path / "plain.mcap"), messages(tmp_path / "dated.mcap")
    assert len(plain) == len(dated) > 2500
    start_ns = round(start_s * 1e9)
    for (tp, lp, _, dp), (td, ld, pd, dd) in zip(plain, dated):
        assert (tp, dp) == (td, dd) and ld == pd == start_ns + lp
    a, b = iw.read_mcap(tmp_path / "plain.mcap"), iw.read_mcap(tmp_path / "dated.mcap")
    assert (a.t == b.t).all() and (a.q == b.q).all()
    # "now": the wall clock at the run's start.
    before = time.time()
    iw.simulate(sc, mcap=tmp_path / "now.mcap", log_start="now")
    first = messages(tmp_path / "now.mcap")[0][1] / 1e9
    assert before - 1.0 < first < time.time() + 1.0
    for bad in ("yesterday", -1.0, float("nan"), True):
        with pytest.raises(ValueError, match="log_start"):
            iw.simulate(sc, mcap=tmp_path / "bad.mcap", log_start=bad)
    with pytest.raises(ValueError, match="log_start: given without mcap"):
        iw.simulate(sc, log_start="now")
