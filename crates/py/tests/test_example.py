"""The example in examples/ runs and folds the sheet to its target."""

from __future__ import annotations

import csv
import importlib.util
import subprocess
import sys
from pathlib import Path

import numpy as np


def test_fold_in_half_example(repo: Path, tmp_path: Path) -> None:
    example = repo / "examples" / "fold_in_half.py"
    r = subprocess.run(
        [sys.executable, str(example), "--out", str(tmp_path), "--angle", "150"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr
    assert "final fold angle" in r.stdout
    with open(tmp_path / "fold_in_half.csv", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["time_s"]) for r in rows])
    rest = np.array([float(r["rest_angle_deg"]) for r in rows])
    angle = np.array([float(r["fold_angle_deg"]) for r in rows])
    assert len(rows) == 100 and (np.diff(t) > 0).all()
    assert t[-1] == np.float64(2.0) or abs(t[-1] - 2.0) < 1e-9
    # The rest angle ramps linearly to the target over the first second, and the paper
    # follows it: rising, and ending near the target.
    np.testing.assert_allclose(rest[t <= 1.0 + 1e-9], 150 * t[t <= 1.0 + 1e-9], atol=1e-6)
    during = [angle[np.argmin(abs(t - when))] for when in (0.25, 0.5, 0.75)]
    assert during[0] < during[1] < during[2]
    assert abs(angle[-1] - 150) < 3
    has_mpl = importlib.util.find_spec("matplotlib") is not None
    assert (tmp_path / "fold_in_half.png").is_file() == has_mpl


def test_sweep_waterbomb_example(repo: Path, tmp_path: Path) -> None:
    import pandas

    example = repo / "examples" / "sweep_waterbomb.py"
    r = subprocess.run(
        [sys.executable, str(example), "--out", str(tmp_path), "--local", "2",
         "--edge-length", "0.05", "--percents", "50", "100", "--materials", "kami",
         "cardstock", "--no-progress"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr
    assert "4 points in" in r.stdout
    df = pandas.read_parquet(tmp_path / "sweep_waterbomb.parquet")
    assert list(df["fold_percent"]) == [50.0, 50.0, 100.0, 100.0]
    assert list(df["paper.material"]) == ["kami", "cardstock"] * 2
    assert list(df["status"]) == ["ok"] * 4
    # At 100 % the waterbomb base folds flat: its creases stop short of 180° where contact
    # holds the layers a thickness apart, farther for cardstock (0.3 mm) than for kami
    # (0.07 mm).
    full = df[df["fold_percent"] == 100].set_index("paper.material")["crease_error_max"]
    assert full["kami"] < 1.0
    assert full["kami"] < full["cardstock"] < 5.0
    has_mpl = importlib.util.find_spec("matplotlib") is not None
    assert (tmp_path / "sweep_waterbomb.png").is_file() == has_mpl
