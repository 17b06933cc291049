"""shellfold.sweep: a grid of points on a Dask cluster (two worker processes on loopback) and
on the local process pool gives one row per point, the same rows either way, equal bit for
bit to each point run alone; failures are rows; cancelling keeps the finished rows and
leaves no worker busy."""

from __future__ import annotations

import json
import math
import multiprocessing
import re
import signal
import sys
import time
from pathlib import Path
from typing import Any, Dict, Iterator, List

import numpy as np
import pandas
import pytest
from distributed import Client, LocalCluster

import shellfold
from conftest import REPO, read_json
from shellfold._shellfold import run_cli
from shellfold._sweep import grid_points, point_script, to_toml

if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib

# A small quick fold: a square of 11 vertices folded in half and settled (a few ms).
BASE = """
[paper]
width = 0.1
height = 0.1
material = "kami"
mesh = { edge_length = 0.05 }

[solver]
integrator = "backward-euler"
dt = 0.05

[[step]]
op = "pin"
at = ["center"]

[[step]]
op = "fold"
from = "left-mid"
to = "right-mid"
angle = 120
duration = 0.5

[[step]]
op = "settle"
duration = 0.5
"""

GRID: Dict[str, List[Any]] = {"fold_percent": [50, 100], "paper.material": ["kami", "printer-paper", "cardstock"]}

# A point of BASE that would take about two minutes: three million steps of 0.1 ms.
LONG: Dict[str, Any] = {"solver.dt": 1e-4, "step.2.duration": 300.0}

# How long cancelled points may take to stop (seconds): a liveness bound, far below the
# minutes a LONG point would run.
STOP_LIMIT = 60.0

ENERGIES = [f"energy_{k}" for k in shellfold._sweep.ENERGY_KINDS]


@pytest.fixture(scope="module")
def client() -> Iterator[Client]:
    """Two worker processes of one thread each, everything on 127.0.0.1."""
    with LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
        worker_dashboard_address=None,
    ) as cluster, Client(cluster) as c:
        yield c


@pytest.fixture
def base(tmp_path: Path) -> Path:
    path = tmp_path / "base.toml"
    path.write_text(BASE, encoding="utf-8")
    return path


def busy(client: Client) -> int:
    """How many tasks the cluster's workers are running (cancelled ones included)."""
    counts: Dict[str, int] = client.run(lambda dask_worker: len(dask_worker.state.executing))
    return sum(counts.values())


def test_the_cluster_is_on_loopback(client: Client) -> None:
    info = client.scheduler_info()
    addresses = [info["address"], *info["workers"]]
    assert len(info["workers"]) == 2
    assert all(a.startswith("tcp://127.0.0.1:") for a in addresses), addresses


def test_grid_points_and_scripts() -> None:
    assert grid_points({"a": [1, 2], "b": ["x", "y", "z"]}) == [
        {"a": 1, "b": "x"},
        {"a": 1, "b": "y"},
        {"a": 1, "b": "z"},
        {"a": 2, "b": "x"},
        {"a": 2, "b": "y"},
        {"a": 2, "b": "z"},
    ]
    assert grid_points([{"a": 1}, {}]) == [{"a": 1}, {}]
    with pytest.raises(TypeError):
        grid_points({"a": "kami"})
    with pytest.raises(ValueError):
        grid_points({"a": []})

    doc = tomllib.loads(BASE)
    point = point_script(
        doc,
        {
            "fold_percent": np.float64(25.0),
            "paper.thickness": 2e-4,
            "paper.material": "cardstock",
            "paper.mesh.edge_length": 0.025,
            "step.3.duration": 0.25,
        },
    )
    cardstock = shellfold.Material.preset("cardstock")
    assert point["paper"]["material"] == {
        "youngs_modulus": cardstock.youngs_modulus,
        "poisson": cardstock.poisson,
        "thickness": 2e-4,
        "density": cardstock.density,
    }
    assert point["paper"]["mesh"] == {"edge_length": 0.025}
    assert point["step"][1]["angle"] == 30.0
    assert point["step"][2]["duration"] == 0.25
    assert doc == tomllib.loads(BASE), "the base document is left as it was"
    minimal = point_script({"paper": {"mesh": "minimal"}}, {"paper.mesh.edge_length": 0.01})
    assert minimal == {"paper": {"mesh": {"edge_length": 0.01}}}
    with pytest.raises(ValueError, match="numbered from 1"):
        point_script(doc, {"step.4.duration": 1.0})
    with pytest.raises(ValueError, match="outside"):
        point_script(doc, {"fold_percent": 150})


def test_to_toml_round_trips_every_model() -> None:
    for path in sorted((REPO / "assets").glob("*.toml")):
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
        assert tomllib.loads(to_toml(doc)) == doc, path.name
    awkward = {"a b": "quote \" and \\ and\nnewline", "x": [1.5e-300, -0.0, 3], "t": {}}
    assert tomllib.loads(to_toml(awkward)) == awkward


def cli_steps(stdout: str) -> int:
    m = re.search(r": ok, (\d+) steps,", stdout)
    assert m, stdout
    return int(m.group(1))


def test_cluster_rows_equal_each_point_alone(
    client: Client, base: Path, tmp_path: Path
) -> None:
    out = tmp_path / "out"
    df = shellfold.sweep(base, GRID, client=client, outputs=["fold"], out_dir=out, progress=False)
    assert len(df) == 6 and df.attrs["complete"]
    assert list(df["point"]) == list(range(6))
    assert [dict(fold_percent=r.fold_percent, **{"paper.material": r["paper.material"]})
            for _, r in df.iterrows()] == grid_points(GRID)
    assert list(df["status"]) == ["ok"] * 6, list(df["message"])
    assert df["energy_total"].nunique() == 6
    alone = tmp_path / "alone"
    alone.mkdir()
    for _, row in df.iterrows():
        # The row records the point's script: run alone, in this process and by the CLI.
        script = alone / Path(row["input"]).name
        script.write_text(row["script"], encoding="utf-8")
        assert row["command"] == f"shellfold run {row['input']} --out {out}"
        sheet, error = shellfold.fold_script(script)
        assert error is None
        energies = sheet.energies()
        for k in shellfold._sweep.ENERGY_KINDS:
            assert row[f"energy_{k}"] == energies[k], k  # type: ignore[literal-required]
        assert row["steps"] == sheet.n_steps
        assert row["newton_iterations"] == sheet.n_newton_iterations
        assert row["crease_error_max"] == shellfold.measure(sheet)["crease_error_max"]
        status, stdout, stderr = run_cli(["run", "--no-png", "--out", str(alone), str(script)])
        assert status == 0, stderr
        assert cli_steps(stdout) == row["steps"]
        cli_fold = alone / f"{script.stem}.fold"
        folded = np.array(read_json(cli_fold)["file_frames"][0]["vertices_coords"])
        assert np.array_equal(folded, sheet.positions)
        # The sweep's FOLD output on the worker is the CLI's, byte for byte.
        assert Path(row["fold"]).read_bytes() == cli_fold.read_bytes()


def test_a_bad_point_and_a_diverging_one_are_rows(client: Client, base: Path) -> None:
    grid: List[Dict[str, Any]] = [
        {},
        {"paper.material": "unobtainium"},
        {"solver.integrator": "explicit-euler"},
        {"fold_percent": 50},
    ]
    df = shellfold.sweep(base, grid, client=client, progress=False)
    assert list(df["status"]) == ["ok", "bad input", "diverged", "ok"]
    assert 'unknown material preset "unobtainium"' in df["message"][1]
    assert df["message"][1].startswith("point-0001.toml:")
    assert "diverged" in df["message"][2] and "step 2" in df["message"][2]
    assert df["steps"][1] == 0 and math.isnan(df["energy_total"][1])
    assert pandas.isna(df["message"][0]) and df["steps"][0] > 0
    # The script of every point is in its row, the bad one's too.
    assert 'material = "unobtainium"' in df["script"][1]
    assert 'integrator = "explicit-euler"' in df["script"][2]


def test_the_local_pool_gives_the_same_rows(client: Client, base: Path) -> None:
    grid: List[Dict[str, Any]] = [*grid_points(GRID), {"paper.material": "unobtainium"}]
    on_cluster = shellfold.sweep(base, grid, client=client, progress=False)
    local = shellfold.sweep(base, grid, workers=2, progress=False)
    one = shellfold.sweep(base, grid, workers=1, progress=False)
    assert local["wall_s"].gt(0).all()
    pandas.testing.assert_frame_equal(
        on_cluster.drop(columns="wall_s"), local.drop(columns="wall_s")
    )
    pandas.testing.assert_frame_equal(local.drop(columns="wall_s"), one.drop(columns="wall_s"))
    path = Path(base).with_suffix(".parquet")
    local.to_parquet(path)
    pandas.testing.assert_frame_equal(pandas.read_parquet(path), local, check_dtype=False)


def build_sheet(angle: float, edge_length: float) -> shellfold.Sheet:
    """A callable base: the same fold as BASE, built through the Python API."""
    sheet = shellfold.Sheet.rectangle(0.1, 0.1, "kami", edge_length, dt=0.05)
    sheet.pin("center")
    sheet.fold("left-mid", "right-mid", angle, duration=0.5)
    sheet.run(0.5)
    sheet.settle(0.5)
    return sheet


def test_a_callable_base(client: Client, base: Path) -> None:
    grid = {"angle": [60.0, 120.0], "edge_length": [0.05]}
    df = shellfold.sweep(build_sheet, grid, client=client, progress=False)
    assert list(df["status"]) == ["ok", "ok"]
    assert df["base"][0] == f"{__name__}.build_sheet"
    scripts = shellfold.sweep(base, {"fold_percent": [50, 100]}, workers=1, progress=False)
    # The API and the script give the same state: the same energies, bit for bit.
    for col in [*ENERGIES, "steps", "newton_iterations", "crease_error_max", "strain_max"]:
        assert list(df[col]) == list(scripts[col]), col
    bad = shellfold.sweep(build_sheet, [{"angle": 200.0, "edge_length": 0.05}], workers=1,
                          progress=False)
    assert bad["status"][0] == "bad input" and "angle" in bad["message"][0]


def test_cancelling_on_the_cluster_keeps_the_finished_rows_and_frees_the_workers(
    client: Client, base: Path
) -> None:
    grid: List[Dict[str, Any]] = [
        {},
        {"fold_percent": 50},
        *[dict(LONG, fold_percent=p) for p in range(6)],
    ]
    start = time.monotonic()
    rows = []
    stream = shellfold.iter_sweep(base, grid, client=client)
    for row in stream:
        rows.append(row)
        if len(rows) == 2:
            break
    # The long points are running now (they would for minutes) ...
    deadline = time.monotonic() + 10
    while busy(client) == 0 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert busy(client) > 0
    stream.close()
    # ... and stop once cancelled (they look every half second). The bound is for liveness,
    # not speed: under the full suite's load a stop once took more than 5 s.
    deadline = time.monotonic() + STOP_LIMIT
    while busy(client) > 0 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert busy(client) == 0
    assert sorted(r["point"] for r in rows) == [0, 1]
    assert all(r["status"] == "ok" for r in rows)
    assert time.monotonic() - start < 20 + STOP_LIMIT

    # Ctrl-C while sweep() waits: the finished rows come back as the table.
    def interrupt(row: Dict[str, Any]) -> None:
        signal.raise_signal(signal.SIGINT)

    df = shellfold.sweep(base, grid, client=client, on_row=interrupt, progress=False)
    assert not df.attrs["complete"] and df.attrs["points"] == len(grid)
    assert len(df) == 1 and df["status"][0] == "ok" and df["point"][0] in (0, 1)
    deadline = time.monotonic() + STOP_LIMIT
    while busy(client) > 0 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert busy(client) == 0


def test_cancelling_the_local_pool(base: Path) -> None:
    grid: List[Dict[str, Any]] = [{}, *[LONG for _ in range(4)]]
    seen: List[int] = []

    def interrupt(row: Dict[str, Any]) -> None:
        seen.append(row["point"])
        signal.raise_signal(signal.SIGINT)

    start = time.monotonic()
    df = shellfold.sweep(base, grid, workers=2, on_row=interrupt, progress=False)
    assert time.monotonic() - start < 20
    assert seen == [0] and list(df["point"]) == [0] and not df.attrs["complete"]
    assert list(df.columns[:3]) == ["point", "solver.dt", "step.2.duration"]
    # The pool's processes are gone (the cluster's workers are children of this process
    # too).
    assert [p for p in multiprocessing.active_children() if "PoolWorker" in p.name] == []


def test_bad_arguments_raise(base: Path) -> None:
    with pytest.raises(ValueError, match="unknown output"):
        shellfold.sweep(base, GRID, outputs=["gif"])
    with pytest.raises(ValueError, match="out_dir"):
        shellfold.sweep(base, GRID, outputs=["fold"])
    with pytest.raises(ValueError, match="result column"):
        shellfold.sweep(base, {"status": [1]})
    with pytest.raises(ValueError, match="missing.toml"):
        shellfold.sweep(base.with_name("missing.toml"), GRID)
    with pytest.raises(ValueError, match="workers"):
        shellfold.sweep(base, GRID, workers=0)


def test_a_fold_pattern_base(tmp_path: Path) -> None:
    pattern = tmp_path / "square.fold"
    # A unit square with one valley diagonal.
    pattern.write_text(
        json.dumps(
            {
                "vertices_coords": [[0, 0], [1, 0], [1, 1], [0, 1]],
                "faces_vertices": [[0, 1, 2], [0, 2, 3]],
                "edges_vertices": [[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]],
                "edges_assignment": ["B", "B", "B", "B", "V"],
                "edges_foldAngle": [0, 0, 0, 0, 90],
            }
        ),
        encoding="utf-8",
    )
    grid = {"fold_percent": [50.0, 100.0], "fold_duration": [0.5]}
    df = shellfold.sweep(pattern, grid, workers=1, progress=False)
    assert list(df["status"]) == ["ok", "ok"], list(df["message"])
    assert df["command"][0] == (
        f"shellfold run {pattern} --fold-percent 50.0 --fold-duration 0.5 --out OUT"
    )
    assert df["energy_total"][0] != df["energy_total"][1]
    # With outputs the point also runs through `shellfold run`, its options included.
    out = tmp_path / "sweep"
    written = shellfold.sweep(
        pattern, grid, workers=1, outputs=["fold", "mcap"], out_dir=out, progress=False
    )
    pandas.testing.assert_frame_equal(
        written.drop(columns=["wall_s", "input", "command", "fold", "mcap"]),
        df.drop(columns=["wall_s", "input", "command"]),
    )
    point = out / "inputs" / "point-0000.fold"
    assert written["command"][0] == (
        f"shellfold run {point} --fold-percent 50.0 --fold-duration 0.5 --out {out}"
    )
    assert Path(written["mcap"][0]).is_file()
    cli = tmp_path / "cli"
    status, stdout, stderr = run_cli(
        ["run", "--no-png", "--fold-percent", "50", "--fold-duration", "0.5", "--out", str(cli),
         str(pattern)]
    )
    assert status == 0, stderr
    assert cli_steps(stdout) == df["steps"][0]
    frame = read_json(cli / "square.fold")["file_frames"][0]
    assert read_json(Path(written["fold"][0]))["file_frames"][0] == frame
    bad = shellfold.sweep(pattern, {"paper.material": ["kami"]}, workers=1, progress=False)
    assert bad["status"][0] == "bad input" and "takes only" in bad["message"][0]
