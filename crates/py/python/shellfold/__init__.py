"""shellfold: origami in a thin-shell simulation.

Fold a sheet step by step and read its state as numpy arrays::

    import shellfold
    sheet = shellfold.Sheet.rectangle(0.15, 0.15, "kami", edge_length=0.01, dt=0.02)
    sheet.pin(region=((0.0, 0.0), (0.15, 0.02)))
    sheet.fold("left-mid", "right-mid", 170, duration=1.0)
    sheet.run(1.0)           # the fold's duration
    sheet.settle(2.0)        # until equilibrium, at most 2 s
    sheet.positions          # (N, 3) float64, a copy

or run fold scripts in batch with the command line's outputs::

    shellfold.run_script("assets/valley-fold-in-half.toml", "out")

or in this process, to measure the final state::

    sheet, error = shellfold.fold_script("assets/valley-fold-in-half.toml")

or over a grid of parameters, on a Dask cluster or a local process pool, into a table
(``pip install shellfold[sweep]``)::

    df = shellfold.sweep("assets/waterbomb-base.toml",
                         grid={"fold_percent": [50, 100], "paper.material": ["kami", "cardstock"]})

Every array a sheet returns is a copy (it does not change as the sheet moves on, and a fold
that cuts the mesh makes it stale: compare ``sheet.topology_version``). Bad input raises
``ValueError`` (or ``TypeError`` for a wrong type or dtype), a simulation that fails raises
``SimulationError``; messages are the command line's. Stepping releases the GIL, so sheets
in different threads run in parallel.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path
from typing import Callable, List, NamedTuple, Optional, TypedDict, Union

from ._shellfold import (
    MATERIAL_PRESETS,
    Material,
    Sheet,
    SimulationError,
    __version__,
)
from ._shellfold import fold_script as _fold_script
from ._shellfold import run_cli as _run_cli
from ._sweep import iter_sweep, measure, sweep

__all__ = [
    "MATERIAL_PRESETS",
    "Diagnostics",
    "Energies",
    "Material",
    "Sheet",
    "SimulationError",
    "ScriptRun",
    "__version__",
    "fold_script",
    "iter_sweep",
    "measure",
    "run_script",
    "sweep",
]


class Energies(TypedDict):
    """What ``Sheet.energies()`` returns, in joules."""

    stretch: float
    bend: float
    crease: float
    gravity: float
    external: float
    kinetic: float
    total: float


class Diagnostics(TypedDict):
    """What ``Sheet.diagnostics()`` returns: the last time step's work and result."""

    t: float
    dt: float
    min_substep: float
    substeps: int
    rejected: int
    newton_iterations: int
    line_search_steps: int
    cg_iterations: int
    factorizations: int
    regularized: int
    residual: float
    energy: Energies
    assembly_seconds: float
    line_search_seconds: float
    factor_seconds: float
    solve_seconds: float
    contact_pairs: int
    contact_min_gap: float
    contact_energy: float
    contact_caps: int
    broad_seconds: float
    barrier_seconds: float
    ccd_seconds: float


# Exit statuses of the command line (shellfold_cli::EXIT_*).
_EXIT_FAILED = 1
_EXIT_BAD_INPUT = 2
_EXIT_NO_IMAGES = 3
_EXIT_INTERRUPTED = 130

StrPath = Union[str, "os.PathLike[str]"]


def run_script(
    path: StrPath,
    out: StrPath,
    *,
    png: bool = True,
    frames: int = 0,
    animation: bool = False,
    fps: float = 30.0,
    fold_percent: Optional[float] = None,
    size: Optional[float] = None,
    fold_duration: Optional[float] = None,
) -> List[Path]:
    """Runs a fold script (or a FOLD crease pattern, or a directory of them) exactly as
    ``shellfold run PATH --out OUT`` does, writing the same files: ``OUT/<name>.mcap`` (the
    recording), ``.obj`` and ``.fold`` (the final state) and, unless ``png=False``,
    ``.png``; ``frames=N`` adds N stills, ``animation=True`` a GIF; ``fps`` is the recording
    rate. The GIL is released meanwhile. Returns the files written.

    Raises ``ValueError`` for bad input (a missing or malformed script) and
    ``SimulationError`` when the simulation fails (the state before the failure is still
    written), with the command line's message. Without a graphics adapter the images are
    skipped with a ``RuntimeWarning`` and everything else is written.

    FOLD patterns fold to ``fold_percent`` % of their angles (default 100) over
    ``fold_duration`` seconds (default 2) on a sheet whose longer side is ``size`` metres:
    the command line's ``--fold-percent``, ``--fold-duration`` and ``--size``.
    """
    if frames < 0:
        raise ValueError(f"frames = {frames} must be >= 0")
    args = ["run", "--out", os.fspath(out), f"--fps={float(fps)!r}"]
    if not png:
        args.append("--no-png")
    if frames:
        args += ["--frames", str(int(frames))]
    if animation:
        args.append("--animation")
    for flag, value in (
        ("--fold-percent", fold_percent),
        ("--size", size),
        ("--fold-duration", fold_duration),
    ):
        if value is not None:
            args.append(f"{flag}={float(value)!r}")
    args += ["--", os.fspath(path)]
    status, stdout, stderr = _run_cli(args)
    message = "\n".join(
        line[len("error: ") :] if line.startswith("error: ") else line
        for line in stderr.strip().splitlines()
    )
    if status == _EXIT_BAD_INPUT:
        raise ValueError(message)
    if status == _EXIT_FAILED:
        raise SimulationError(message)
    if status == _EXIT_INTERRUPTED:
        raise KeyboardInterrupt(message)
    if status == _EXIT_NO_IMAGES:
        warnings.warn(message, RuntimeWarning, stacklevel=2)
    elif status != 0:
        raise SimulationError(f"shellfold run exited with status {status}: {message}")
    written: List[Path] = []
    for line in stdout.splitlines():
        if line.startswith("  wrote "):
            written += [Path(p) for p in line[len("  wrote ") :].split(", ")]
    return written


class ScriptRun(NamedTuple):
    """What ``fold_script`` returns: the sheet in its final state (after a failure, the
    last good state) and the error that stopped the script, or None."""

    sheet: Sheet
    error: Optional[Exception]


def fold_script(
    path: StrPath,
    *,
    fold_percent: float = 100.0,
    size: Optional[float] = None,
    fold_duration: float = 2.0,
    poll: Optional[Callable[[], object]] = None,
) -> ScriptRun:
    """Runs a fold script (or a FOLD crease pattern) in this process as ``shellfold run
    PATH`` runs it, bit for bit, and returns the sheet in its final state with every
    ``Sheet`` accessor (energies, angles, positions, ``n_steps``, ``n_newton_iterations``)
    and None; nothing is written. A FOLD pattern folds as ``run_script``'s
    ``fold_percent``, ``size`` and ``fold_duration`` say.

    When a step fails the sheet is in the last good state and the error is returned, not
    raised: ``SimulationError`` when the simulation failed, ``ValueError`` when the step
    could not be carried out (the command line's messages, naming the file, step and
    time). An input that cannot be read or is malformed raises ``ValueError``. The GIL is
    released meanwhile; Ctrl-C raises ``KeyboardInterrupt``, and ``poll``, when given, is
    called about every 0.1 s: an exception it raises stops the run and propagates.
    """
    sheet, error = _fold_script(
        os.fspath(path),
        fold_percent=fold_percent,
        size=size,
        fold_duration=fold_duration,
        poll=poll,
    )
    if error is not None and not isinstance(error, Exception):
        raise error
    return ScriptRun(sheet, error)
