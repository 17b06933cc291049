"""The same fold from Python and from a fold script run by the CLI library gives the same
state, bit for bit (the FOLD file's folded frame is written with round-trip precision)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import shellfold
from conftest import read_json

SCRIPT = """
[paper]
width = 0.1
height = 0.08
material = "printer-paper"
mesh = {{ edge_length = 0.02 }}
gravity = {gravity}

[solver]
integrator = "{integrator}"
dt = 0.03
mass_damping = {mass_damping}

[[step]]
op = "pin"
region = {{ min = [0.0, 0.0], max = [0.1, 0.015] }}

[[step]]
op = "fold"
from = "left-mid"
to = "right-mid"
angle = 150
duration = 0.25

[[step]]
op = "pin"
at = [[0.05, 0.08]]

[[step]]
op = "unpin"
at = [[0.05, 0.08]]

[[step]]
op = "fold"
creases = [
  {{ from = [0.0, 0.06], to = [0.02, 0.08], angle = -60 }},
  {{ from = [0.08, 0.08], to = [0.1, 0.06], angle = 45 }},
]
duration = 0.1
ramp = "smoothstep"

[[step]]
op = "settle"
duration = 0.2

[[step]]
op = "settle"
duration = 0.05
until_rest = false
"""


def python_fold(
    integrator: str, gravity: bool, mass_damping: float, whole_steps: bool = False
) -> shellfold.Sheet:
    """The script above, call by call; `whole_steps` steps whole dt's through each fold
    instead of exactly its duration (to show that the comparison can fail)."""
    s = shellfold.Sheet.rectangle(
        0.1,
        0.08,
        "printer-paper",
        edge_length=0.02,
        integrator=integrator,
        dt=0.03,
        gravity=gravity,
        mass_damping=mass_damping,
    )

    def advance(duration: float) -> None:
        if whole_steps:
            s.step(math.ceil(duration / s.dt))
        else:
            s.run(duration)

    s.pin(region=((0.0, 0.0), (0.1, 0.015)))
    s.fold("left-mid", "right-mid", 150, 0.25)
    advance(0.25)
    s.pin([(0.05, 0.08)])
    s.unpin([(0.05, 0.08)])
    s.fold_many(
        [((0.0, 0.06), (0.02, 0.08), -60), ((0.08, 0.08), (0.1, 0.06), 45)],
        0.1,
        ramp="smoothstep",
    )
    advance(0.1)
    s.settle(0.2)
    s.run(0.05)
    return s


@pytest.mark.parametrize(
    "integrator,gravity,mass_damping",
    [("backward-euler", False, 0.0), ("newmark-damped", True, 0.5)],
)
def test_python_and_cli_agree_bitwise(
    tmp_path: Path, integrator: str, gravity: bool, mass_damping: float
) -> None:
    script = tmp_path / "fold.toml"
    script.write_text(
        SCRIPT.format(
            integrator=integrator,
            gravity="true" if gravity else "false",
            mass_damping=mass_damping,
        ),
        encoding="utf-8",
    )
    out = tmp_path / "out"
    written = shellfold.run_script(script, out, png=False)
    assert sorted(p.name for p in written) == ["fold.fold", "fold.mcap", "fold.obj"]
    assert all(p.is_file() and p.parent == out for p in written)
    fold = read_json(out / "fold.fold")
    frame = fold["file_frames"][0]
    cli_x = np.array(frame["vertices_coords"], dtype=np.float64)

    sheet = python_fold(integrator, gravity, mass_damping)
    x = sheet.positions
    # The run moved the paper (so the comparison is not of two flat sheets)...
    assert np.ptp(x[:, 2]) > 0.01
    # ...and both got there through the same cuts and the same steps.
    assert x.shape == cli_x.shape
    np.testing.assert_array_equal(sheet.material_coords, np.array(fold["vertices_coords"]))
    np.testing.assert_array_equal(sheet.edges, np.array(fold["edges_vertices"]))
    np.testing.assert_array_equal(sheet.faces, np.array(fold["faces_vertices"]))
    assert x.tobytes() == cli_x.tobytes(), np.abs(x - cli_x).max()
    angles = np.nan_to_num(sheet.edge_angles(), nan=0.0)
    assert angles.tobytes() == np.array(frame["edges_foldAngle"], dtype=np.float64).tobytes()
    letters = {"boundary": "B", "plain": "F", "mountain": "M", "valley": "V", "flat": "F"}
    assert [letters[k] for k in sheet.edge_kinds] == fold["edges_assignment"]

    # The comparison can fail: stepping whole dt's through the folds (0.27 s instead of
    # 0.25 s, 0.12 s instead of 0.1 s) ends elsewhere.
    other = python_fold(integrator, gravity, mass_damping, whole_steps=True)
    assert other.positions.shape != x.shape or other.positions.tobytes() != cli_x.tobytes()


def test_runs_are_deterministic() -> None:
    a = python_fold("backward-euler", False, 0.0)
    b = python_fold("backward-euler", False, 0.0)
    assert a.positions.tobytes() == b.positions.tobytes()
    assert a.velocities.tobytes() == b.velocities.tobytes()
