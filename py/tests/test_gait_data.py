"""A gait CSV of one's own from Python (docs/gait-data.md): the example file runs
through the human-gait pipeline from a scenario file and from a dict; its
reference equals the same numbers converted here to Winter's conventions; bad
files raise a ScenarioError naming the file, line, row and column."""

from pathlib import Path

import numpy as np
import pytest

import icub_walk as iw
from conftest import REPO

EXAMPLES = REPO / "docs" / "examples" / "gait"


def own_gait(data: Path, **gait) -> dict:
    return {
        "name": "own",
        "sim": {"duration_s": 2.2, "ground": False, "saturate_torques": False},
        "gait": {"kind": "human", "data": str(data), **gait},
        "controller": {"kind": "second_order_pd", "structure": "a", "wn_rad_s": 50.0, "zeta": 0.9},
    }


def test_the_example_scenario_file_reads_its_data_beside_it():
    r = iw.simulate(EXAMPLES / "own_gait_pd.toml")
    assert r.summary["outcome"] == "completed"
    assert r.tracking["period_s"] == pytest.approx(1.1)
    assert len(r.tracking["rms_error_rad"]) == 5


def test_own_conventions_equal_winters_after_conversion(tmp_path):
    text = (EXAMPLES / "synthetic_gait.csv").read_text()
    rows = [l for l in text.splitlines() if l and not l.startswith("#")]
    assert rows[0] == "frame,t_ms,RHipAngles_X,RKneeAngles_X,RAnkleAngles_X"
    d = np.array([[float(x) for x in l.split(",")] for l in rows[1:]])
    winter = np.column_stack([d[:, 1] / 1000.0, np.radians(d[:, 2]), np.radians(-d[:, 3]), np.radians(-d[:, 4])])
    path = tmp_path / "winter_like.csv"
    np.savetxt(path, winter, delimiter=",", header="time_s,hip_rad,knee_rad,ankle_rad", comments="", fmt="%.17g")
    a = iw.simulate(own_gait(EXAMPLES / "synthetic_gait.csv"))
    b = iw.simulate(own_gait(path, stride_first_row=12, stride_last_row=144))
    np.testing.assert_allclose(a.q_ref, b.q_ref, rtol=0, atol=1e-9)
    np.testing.assert_allclose(a.q, b.q, rtol=0, atol=1e-7)
    # The scenario's columns override the file's: the knee read flexion positive is another gait.
    c = iw.simulate(own_gait(EXAMPLES / "synthetic_gait.csv", columns={"knee_positive": "flexion"}))
    assert np.abs(c.q_ref[:, 1] - a.q_ref[:, 1]).max() > 0.5


@pytest.mark.parametrize(
    "edit, want",
    [
        (lambda rows: rows.__setitem__(40, rows[40].replace(rows[40].split(",")[3], "nan")), "line 58 (data row 40), column `RKneeAngles_X`"),
        (lambda rows: rows.__setitem__(7, "8,250.000,1,1,1"), "line 25 (data row 7), column `t_ms`: 0.25 s does not come after"),
        (lambda rows: rows.__setitem__(-1, rows[-1] + ",1"), "line 201 (data row 183): 6 fields"),
    ],
)
def test_bad_files_name_file_line_row_and_column(tmp_path, edit, want):
    lines = (EXAMPLES / "synthetic_gait.csv").read_text().splitlines()
    header = next(i for i, l in enumerate(lines) if l.startswith("frame,"))
    rows = lines[header + 1 :]
    edit(rows)
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(lines[: header + 1] + rows) + "\n")
    with pytest.raises(iw.ScenarioError, match="bad.csv") as e:
        iw.simulate(own_gait(bad))
    assert want in str(e.value), str(e.value)


def test_missing_column_stride_rows_and_file(tmp_path):
    text = (EXAMPLES / "synthetic_gait.csv").read_text()
    for edit, want in [
        (text.replace(",RKneeAngles_X,RAnkleAngles_X\n", ",RKneeAngles_X,RAnkle\n"), "the header has no `RAnkleAngles_X` column"),
        (text.replace("#! stride_last_row = 144", "#! stride_last_row = 184"), "stride_last_row = 184 do not fit"),
    ]:
        (tmp_path / "g.csv").write_text(edit)
        with pytest.raises(iw.ScenarioError, match="g.csv") as e:
            iw.simulate(own_gait(tmp_path / "g.csv"))
        assert want in str(e.value), str(e.value)
    with pytest.raises(iw.ScenarioError, match="absent.csv`: cannot read it"):
        iw.simulate(own_gait(tmp_path / "absent.csv"))
    # (serde names the `gait` table but not the key inside it: the tagged gait kinds lose the path)
    with pytest.raises(iw.ScenarioError, match="at `gait`: invalid type: integer `3`, expected a string"):
        iw.simulate(own_gait(tmp_path / "absent.csv", columns={"knee": 3}))
    with pytest.raises(iw.ScenarioError, match="unknown field `knee_sign`"):
        iw.simulate(own_gait(tmp_path / "absent.csv", columns={"knee_sign": "flexion"}))
