"""`shellfold.run_script`: the command line's run, its files and its errors as exceptions."""

from __future__ import annotations

import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

import shellfold
from conftest import read_json


def test_asset_runs_with_the_cli_outputs(repo: Path, tmp_path: Path) -> None:
    script = tmp_path / "valley-fold-in-half.toml"
    shutil.copy(repo / "assets" / "valley-fold-in-half.toml", script)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        written = shellfold.run_script(str(script), str(tmp_path / "out"))
    names = sorted(p.name for p in written)
    stem = "valley-fold-in-half"
    assert {f"{stem}.mcap", f"{stem}.obj", f"{stem}.fold"} <= set(names)
    if f"{stem}.png" in names:
        assert (tmp_path / "out" / f"{stem}.png").stat().st_size > 0
    else:  # no graphics adapter: everything but the image, and a warning saying so
        assert any(
            issubclass(w.category, RuntimeWarning) and "cannot render images" in str(w.message)
            for w in caught
        )
    fold = read_json(tmp_path / "out" / f"{stem}.fold")
    x = np.array(fold["file_frames"][0]["vertices_coords"])
    # Folded in half: the top edge (y = 0.15 m on the flat sheet) came down to the crease.
    assert x.shape[1] == 3 and x[:, 1].max() < 0.09


def test_missing_script_is_a_value_error(tmp_path: Path) -> None:
    missing = tmp_path / "nope.toml"
    with pytest.raises(ValueError, match="no such file or directory") as info:
        shellfold.run_script(missing, tmp_path / "out")
    assert str(missing) in str(info.value)
    assert not str(info.value).startswith("error:")


def test_malformed_script_names_the_line(tmp_path: Path) -> None:
    script = tmp_path / "bad.toml"
    script.write_text('[paper]\nwidth = 0.1\nheight = 0.1\ncolour = "red"\n', encoding="utf-8")
    with pytest.raises(ValueError, match="colour") as info:
        shellfold.run_script(script, tmp_path / "out")
    # file:line:column, as the command line prints it.
    assert str(info.value).startswith(f"{script}:4:1: unknown field `colour`")
    assert not (tmp_path / "out" / "bad.obj").exists()


def test_divergence_is_a_simulation_error_and_keeps_the_state(tmp_path: Path) -> None:
    script = tmp_path / "explodes.toml"
    script.write_text(
        """
[paper]
width = 0.1
height = 0.1
mesh = { edge_length = 0.02 }

[solver]
integrator = "explicit-euler"
dt = 0.01

[[step]]
op = "pin"
region = { min = [0.0, 0.0], max = [0.1, 0.01] }

[[step]]
op = "fold"
from = "left-mid"
to = "right-mid"
angle = 90
duration = 0.5
""",
        encoding="utf-8",
    )
    with pytest.raises(shellfold.SimulationError, match="step 2: simulation diverged") as info:
        shellfold.run_script(script, tmp_path / "out", png=False)
    assert "explodes" in str(info.value)
    # As the CLI does, the state before the failure is written.
    fold = read_json(tmp_path / "out" / "explodes.fold")
    assert np.isfinite(np.array(fold["file_frames"][0]["vertices_coords"])).all()


def test_bad_arguments(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="--fps -1 must be positive"):
        shellfold.run_script(tmp_path / "x.toml", tmp_path, fps=-1)
    with pytest.raises(ValueError, match="frames = -2"):
        shellfold.run_script(tmp_path / "x.toml", tmp_path, frames=-2)
