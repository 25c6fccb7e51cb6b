"""python -m icub_walk.figures: every figure whose scenario is built in is written
(non-empty PNGs, a multi-frame GIF); figures of missing scenarios are reported, not crashed on."""

import subprocess
import sys

import pytest

import icub_walk as iw

pytest.importorskip("matplotlib")
figures = pytest.importorskip("icub_walk.figures")


def test_every_figure_or_a_clear_skip(tmp_path):
    out = tmp_path / "figs"
    proc = subprocess.run([sys.executable, "-m", "icub_walk.figures", "--out", str(out), "--max-frames", "3"],
                          capture_output=True, text=True, timeout=600)
    builtin = {name for name, _ in iw.scenarios()}
    missing = {fid for fid, (_, needs) in figures.FIGURES.items() if not set(needs) <= builtin}
    assert proc.returncode == (3 if missing else 0), proc.stdout + proc.stderr
    for fid in figures.FIGURES:
        line = next(ln for ln in proc.stdout.splitlines() if ln.startswith(f"figure {fid:>4}:"))
        if fid in missing:
            assert "SKIPPED" in line and "not available" in line, line
        else:
            assert "wrote" in line, line
    pngs = sorted(out.glob("*.png"))
    per_figure = {fid: 2 if fid in ("7", "20", "planes") else 0 if fid == "walk" else 1 for fid in figures.FIGURES}  # 7b, 20b, planes x2
    expected = sum(k for fid, k in per_figure.items() if fid not in missing)
    assert len(pngs) == expected, [p.name for p in pngs]
    assert all(p.stat().st_size > 20_000 for p in pngs), "a PNG with axes, labels and curves"
    gif = out / "walk_pd.gif"
    from PIL import Image

    with Image.open(gif) as im:
        assert im.n_frames == 3 and im.size[0] > 300


def test_unknown_figure_id_is_an_error(tmp_path):
    with pytest.raises(ValueError, match="unknown figure"):
        figures.make_figures(tmp_path, ["99"])
    with pytest.raises(SystemExit) as e:
        figures.main(["--out", str(tmp_path), "--only", "99"])
    assert e.value.code == 2


def test_missing_scenario_is_reported(tmp_path, monkeypatch):
    """A figure's scenario that is not built in is skipped with its name, the rest still written."""
    monkeypatch.setitem(figures.FIGURES, "x", (lambda runs, out: [runs("no_such_scenario")], ("no_such_scenario",)))
    lines = []
    written, skipped = figures.make_figures(tmp_path, ["12", "x"], log=lines.append)
    assert [p.name for p in written] == ["fig12_fast_static_gait.png"]
    assert set(skipped) == {"x"} and "no_such_scenario" in skipped["x"]
    assert any("SKIPPED" in ln and "no_such_scenario" in ln for ln in lines)
