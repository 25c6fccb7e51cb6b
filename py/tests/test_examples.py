"""Every script in py/examples runs to its end (short settings) and writes what it says;
py/benchmarks/overhead.py runs and reports both medians."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

PY = Path(__file__).resolve().parents[1]
EXAMPLES = PY / "examples"


def run(script: Path, *args: str, cwd: Path) -> str:
    proc = subprocess.run([sys.executable, str(script), *args], cwd=cwd, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout


def test_every_example_is_tested():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == ["linearize_lqr.py", "model_basics.py",
                                                            "rl_policies.py", "simulate_and_plot.py"]


def test_model_basics(tmp_path):
    out = run(EXAMPLES / "model_basics.py", cwd=tmp_path)
    assert "total mass 33.06 kg" in out and "ValueError: q:" in out


def test_simulate_and_plot(tmp_path):
    pytest.importorskip("matplotlib")
    out = run(EXAMPLES / "simulate_and_plot.py", "--duration", "1.0", "--out", str(tmp_path / "w.png"), cwd=tmp_path)
    assert "walk_pd: completed, 1 steps" in out and "read back: equal arrays" in out
    assert (tmp_path / "w.png").stat().st_size > 10_000 and (tmp_path / "w.mcap").exists()


def test_linearize_lqr(tmp_path):
    pytest.importorskip("control")
    out = run(EXAMPLES / "linearize_lqr.py", cwd=tmp_path)
    assert "python-control's dlqr agrees" in out and "stance-knee error" in out


def test_rl_policies(tmp_path):
    pytest.importorskip("gymnasium")
    out = run(EXAMPLES / "rl_policies.py", "--episodes", "2", "--max-steps", "1500", "--robots", "2", cwd=tmp_path)
    blocks = out.split("random (torque mode):")
    assert len(blocks) == 2 and "scripted on IcubWalkVectorEnv (2 robots):" in blocks[1]
    scripted = blocks[0].split("residual noise")[0]
    assert scripted.count("1500 periods (1.500 s)") == 2 and scripted.count("1 steps, truncated") == 2
    random_part = blocks[1].split("scripted on")[0]
    assert "truncated" not in random_part and random_part.count("episode") == 2


def test_overhead_benchmark(tmp_path):
    pytest.importorskip("pinocchio")
    out = run(PY / "benchmarks" / "overhead.py", "--repeats", "3", "--number", "50", "--json", cwd=tmp_path)
    res = json.loads(out.strip().splitlines()[-1])
    assert res["iw_forward_dynamics_ns"] > 0 and res["pin_aba_ns"] > 0
    assert res["ratio_iw_over_pin"] == pytest.approx(res["iw_forward_dynamics_ns"] / res["pin_aba_ns"])
