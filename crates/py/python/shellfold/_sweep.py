"""Parameter sweeps: one fold over a grid of parameters, each point a task on a Dask
distributed cluster (or, without one, on a local process pool), the results a table.

A point of a fold script is the base script with the point's keys set (written out as TOML,
so ``shellfold run`` reruns it alone), run in-process by ``fold_script``; a point of a FOLD
crease pattern is the pattern with the point's ``shellfold run`` options; a point of a
callable is a call with the point's keyword arguments. The row of a point holds its
parameters, how it ended, the work it took and what the final state measures.

pandas (for the table), ``distributed`` (for a cluster) and tqdm (for the progress bar) are
imported only when used: ``pip install ./crates/py[sweep]`` brings them.
"""

from __future__ import annotations

import contextlib
import itertools
import json
import math
import multiprocessing
import numbers
import os
import pickle
import re
import shlex
import signal
import sys
import tempfile
import time
import uuid
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import (
    TYPE_CHECKING,
    Any,
    Callable,
    Dict,
    Generator,
    List,
    Mapping,
    Optional,
    Sequence,
    Tuple,
    Union,
)

import numpy as np

from ._shellfold import Material, Sheet, SimulationError
from ._shellfold import fold_script as _fold_script

if TYPE_CHECKING:
    import distributed
    import pandas

__all__ = ["OUTPUTS", "RESULT_COLUMNS", "iter_sweep", "measure", "sweep", "to_toml"]

StrPath = Union[str, "os.PathLike[str]"]
#: A sweep's base: a fold script (.toml, .json) or FOLD crease pattern (.fold) path, or a
#: callable that takes a point's parameters as keyword arguments and returns the folded
#: ``Sheet``.
Base = Union[StrPath, Callable[..., Sheet]]
#: Parameter names to the values each takes (every combination is a point, the last name
#: varying fastest), or an explicit sequence of points.
Grid = Union[Mapping[str, Sequence[Any]], Sequence[Mapping[str, Any]]]
#: One point's result: column name to value.
Row = Dict[str, Any]

#: The files a point can write (``outputs=``), by ``shellfold run``: the MCAP recording, the
#: final state as OBJ and FOLD, the PNG image.
OUTPUTS = ("mcap", "obj", "fold", "png")

#: Energies of the final state by kind, as ``Sheet.energies()`` names them.
ENERGY_KINDS = ("stretch", "bend", "crease", "gravity", "external", "kinetic", "total")

#: The columns of a row after the parameters (the output paths follow, one per requested
#: kind): how the point ended, what it cost, what the final state measures and how to rerun
#: it.
RESULT_COLUMNS = (
    "status",
    "message",
    "wall_s",
    "steps",
    "newton_iterations",
    "time",
    *(f"energy_{k}" for k in ENERGY_KINDS),
    "crease_error_max",
    "crease_error_mean",
    "strain_max",
    "strain_mean",
    "n_vertices",
    "n_faces",
    "base",
    "input",
    "command",
    "script",
)

# Options of `shellfold run` for FOLD patterns, by grid name.
_PATTERN_OPTIONS = {
    "fold_percent": "--fold-percent",
    "size": "--size",
    "fold_duration": "--fold-duration",
}

# The material keys that `paper.<key>` sets on the paper's material table.
_MATERIAL_KEYS = ("youngs_modulus", "poisson", "thickness", "density")

# How often a running point asks whether its sweep was cancelled (s).
_STOP_POLL = 0.5


# --- the grid ---------------------------------------------------------------------------


def grid_points(grid: Grid) -> List[Dict[str, Any]]:
    """The points of ``grid`` in order: every combination of a mapping's values (the last
    name varying fastest), or a sequence of points as given."""
    if isinstance(grid, Mapping):
        names = list(grid)
        values: List[List[Any]] = []
        for name in names:
            v = grid[name]
            if isinstance(v, (str, bytes)) or not isinstance(v, (Sequence, np.ndarray)):
                raise TypeError(
                    f"grid[{name!r}] must be a sequence of values, got {type(v).__name__}"
                )
            if len(v) == 0:
                raise ValueError(f"grid[{name!r}] has no values")
            values.append(list(v))
        return [dict(zip(names, combo)) for combo in itertools.product(*values)]
    points = []
    for i, p in enumerate(grid):
        if not isinstance(p, Mapping):
            raise TypeError(f"grid[{i}] must be a mapping of parameters, got {type(p).__name__}")
        points.append(dict(p))
    if not points:
        raise ValueError("the grid has no points")
    return points


# --- scripts as TOML --------------------------------------------------------------------

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def _key(k: str) -> str:
    return k if _BARE_KEY.match(k) else json.dumps(k, ensure_ascii=False)


def _value(v: Any) -> str:
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        f = float(v)
        if math.isnan(f):
            return "nan"
        if math.isinf(f):
            return "inf" if f > 0 else "-inf"
        return repr(f)
    if isinstance(v, str):
        # JSON's escapes (\", \\, \n, \uXXXX, ...) are TOML's basic-string escapes.
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, Mapping):
        if not v:
            return "{}"
        return "{ " + ", ".join(f"{_key(str(k))} = {_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} {v!r} in a fold script")


def _is_table_array(v: Any) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, Mapping) for x in v)


def to_toml(doc: Mapping[str, Any]) -> str:
    """A fold script (the document ``tomllib`` reads) as TOML text: top-level tables as
    ``[name]`` sections, arrays of tables (``step``) as ``[[name]]``, anything deeper
    inline. Floats are written with round-trip precision, so reading the text back gives
    the same numbers bit for bit."""
    lines: List[str] = []
    for k, v in doc.items():
        if not isinstance(v, Mapping) and not _is_table_array(v):
            lines.append(f"{_key(k)} = {_value(v)}")
    for k, v in doc.items():
        if isinstance(v, Mapping):
            lines += ["", f"[{_key(k)}]"]
            lines += [f"{_key(str(kk))} = {_value(x)}" for kk, x in v.items()]
        elif _is_table_array(v):
            for item in v:
                lines += ["", f"[[{_key(k)}]]"]
                lines += [f"{_key(str(kk))} = {_value(x)}" for kk, x in item.items()]
    return "\n".join(lines).lstrip("\n") + "\n"


def _load_script(text: str, name: str) -> Dict[str, Any]:
    """The document of a fold script's text: JSON for ``.json`` files, else TOML."""
    if name.lower().endswith(".json"):
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as e:
            raise ValueError(f"{name}: {e}") from None
    else:
        if sys.version_info >= (3, 11):
            import tomllib
        else:
            import tomli as tomllib
        try:
            doc = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ValueError(f"{name}: {e}") from None
    if not isinstance(doc, dict):
        raise ValueError(f"{name}: a fold script is a table")
    return doc


def _plain(v: Any) -> Any:
    """A parameter value as the script document holds it (numpy scalars and arrays as
    Python numbers and lists, tuples as lists)."""
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, (tuple, np.ndarray)):
        return [_plain(x) for x in v]
    if isinstance(v, list):
        return [_plain(x) for x in v]
    if isinstance(v, Mapping):
        return {str(k): _plain(x) for k, x in v.items()}
    return v


def _set_key(doc: Dict[str, Any], key: str, value: Any) -> None:
    """Sets the dotted script key ``key`` (``solver.dt``, ``paper.mesh.edge_length``,
    ``step.2.duration``: arrays are indexed from 1, as error messages number steps),
    making tables where they are missing or are not tables."""
    parts = key.split(".")
    if not all(parts):
        raise ValueError(f"{key!r} is not a script key")
    node: Any = doc
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        where = ".".join(parts[: depth + 1])
        if isinstance(node, list):
            if not part.isdigit() or not 1 <= int(part) <= len(node):
                raise ValueError(
                    f"{key}: {where} does not exist ({'.'.join(parts[:depth])} has "
                    f"{len(node)} entries, numbered from 1)"
                )
            i = int(part) - 1
            if last:
                node[i] = value
            else:
                if not isinstance(node[i], (dict, list)):
                    node[i] = {}
                node = node[i]
        else:
            if last:
                node[part] = value
            else:
                child = node.get(part)
                if not isinstance(child, (dict, list)):
                    child = node[part] = {}
                node = child


def _set_material(doc: Dict[str, Any], field: str, value: Any) -> None:
    """Sets one property of the paper's material, writing a preset out as its table."""
    paper = doc.get("paper")
    if not isinstance(paper, dict):
        paper = doc["paper"] = {}
    mat = paper.get("material", "kami")
    if isinstance(mat, str):
        m = Material.preset(mat)
        mat = {k: getattr(m, k) for k in _MATERIAL_KEYS}
    elif isinstance(mat, dict):
        mat = dict(mat)
    else:
        raise ValueError(f"paper.{field}: paper.material is neither a preset nor a table")
    mat[field] = value
    paper["material"] = mat


def _scale_folds(doc: Dict[str, Any], percent: Any) -> None:
    """Folds every fold step's creases to ``percent`` % of their angles, and every fold-all
    step to ``percent`` % of its share."""
    if isinstance(percent, bool) or not isinstance(percent, numbers.Real):
        raise ValueError(f"fold_percent = {percent!r} is not a number")
    p = float(percent)
    if not (math.isfinite(p) and 0.0 <= p <= 100.0):
        raise ValueError(f"fold_percent = {p} is outside [0, 100]")
    steps = doc.get("step", [])
    if not isinstance(steps, list):
        return
    for st in steps:
        if not isinstance(st, dict):
            continue
        if st.get("op") == "fold":
            if isinstance(st.get("angle"), (int, float)):
                st["angle"] = st["angle"] * p / 100.0
            for c in st.get("creases", []) if isinstance(st.get("creases"), list) else []:
                if isinstance(c, dict) and isinstance(c.get("angle"), (int, float)):
                    c["angle"] = c["angle"] * p / 100.0
        elif st.get("op") == "fold-all":
            share = st.get("percent", 100.0)
            if isinstance(share, (int, float)):
                st["percent"] = share * p / 100.0


def point_script(doc: Mapping[str, Any], params: Mapping[str, Any]) -> Dict[str, Any]:
    """A copy of the script document ``doc`` with a point's parameters set: script keys
    (``paper.material``, ``solver.dt``, ``paper.mesh.edge_length``, ``step.2.duration``,
    …), the material shorthands ``paper.thickness``, ``paper.youngs_modulus``,
    ``paper.poisson`` and ``paper.density`` (set on the material, a preset written out as
    its table), and ``fold_percent`` (every fold to that share of its angle). The material
    is set first and ``fold_percent`` last, whatever the order of the parameters."""
    out: Dict[str, Any] = json.loads(json.dumps(doc))

    def rank(key: str) -> int:
        if key == "paper.material":
            return 0
        if key in {f"paper.{k}" for k in _MATERIAL_KEYS}:
            return 1
        return 3 if key == "fold_percent" else 2

    for key in sorted(params, key=rank):
        value = _plain(params[key])
        if key == "fold_percent":
            _scale_folds(out, value)
        elif key in {f"paper.{k}" for k in _MATERIAL_KEYS}:
            _set_material(out, key[len("paper.") :], value)
        else:
            _set_key(out, key, value)
    return out


# --- measuring a sheet ------------------------------------------------------------------


def measure(sheet: Sheet) -> Dict[str, float]:
    """What a sweep's row reports of a sheet's state: its energies (``energy_stretch``, …,
    ``energy_total``, J), the angle error of its mountain and valley creases against their
    rest angles (``crease_error_max``, ``crease_error_mean``, degrees; NaN without
    creases), its strain (``strain_max``: the largest principal Green strain in magnitude
    of any triangle, ``strain_mean``: its mean weighted by the triangles' flat areas), the
    work done so far (``steps``, ``newton_iterations``), the time and the mesh size."""
    row: Dict[str, float] = {}
    e = sheet.energies()
    for k in ENERGY_KINDS:
        row[f"energy_{k}"] = float(e[k])  # type: ignore[literal-required]
    kinds = sheet.edge_kinds
    crease = (kinds == "mountain") | (kinds == "valley")
    if crease.any():
        err = np.abs(sheet.edge_angles()[crease] - sheet.rest_angles()[crease])
        row["crease_error_max"] = float(err.max())
        row["crease_error_mean"] = float(err.mean())
    else:
        row["crease_error_max"] = row["crease_error_mean"] = math.nan
    uv, x, f = sheet.material_coords, sheet.positions, sheet.faces
    rest = np.stack([uv[f[:, 1]] - uv[f[:, 0]], uv[f[:, 2]] - uv[f[:, 0]]], axis=2)
    now = np.stack([x[f[:, 1]] - x[f[:, 0]], x[f[:, 2]] - x[f[:, 0]]], axis=2)
    grad = now @ np.linalg.inv(rest)  # (M, 3, 2) deformation gradients
    green = 0.5 * (np.swapaxes(grad, 1, 2) @ grad - np.eye(2))
    a, b, d = green[:, 0, 0], green[:, 0, 1], green[:, 1, 1]
    principal = np.abs(0.5 * (a + d)) + np.hypot(0.5 * (a - d), b)
    area = 0.5 * np.abs(np.linalg.det(rest))
    row["strain_max"] = float(principal.max())
    row["strain_mean"] = float((principal * area).sum() / area.sum())
    row["steps"] = sheet.n_steps
    row["newton_iterations"] = sheet.n_newton_iterations
    row["time"] = sheet.time
    row["n_vertices"] = sheet.n_vertices
    row["n_faces"] = sheet.n_faces
    return row


# --- one point --------------------------------------------------------------------------


class _Stopped(Exception):
    """The sweep was cancelled while this point ran."""


@dataclass(frozen=True)
class _Task:
    """Everything a worker needs to run one point (the base travels as text, so workers on
    other machines need none of the client's files)."""

    index: int
    params: Dict[str, Any]
    kind: str  # "script", "pattern" or "callable"
    base: str  # the base's path as given, or the callable's name
    text: str  # the script or pattern text ("" for a callable)
    builder: Optional[bytes]  # the pickled callable
    out_dir: Optional[str]
    outputs: Tuple[str, ...]


def _status_of(e: BaseException) -> str:
    if isinstance(e, SimulationError):
        return "diverged"
    if isinstance(e, (ValueError, TypeError)):
        return "bad input"
    return "error"


def _message_of(e: BaseException) -> str:
    if _status_of(e) == "error":
        return f"{type(e).__name__}: {e}"
    return str(e)


def _blank_row(task: _Task) -> Row:
    row: Row = {"point": task.index, **task.params}
    row.update({c: math.nan for c in RESULT_COLUMNS})
    row.update(
        status="ok",
        message=None,
        steps=0,
        newton_iterations=0,
        n_vertices=0,
        n_faces=0,
        base=task.base,
        input=None,
        command=None,
        script=None,
    )
    for kind in task.outputs:
        row[kind] = None
    return row


def _loads_builder(data: bytes) -> Callable[..., Sheet]:
    try:
        import cloudpickle  # type: ignore[import-untyped]

        f: Callable[..., Sheet] = cloudpickle.loads(data)
    except ImportError:
        f = pickle.loads(data)
    return f


def _dumps_builder(f: Callable[..., Sheet]) -> bytes:
    try:
        import cloudpickle

        data: bytes = cloudpickle.dumps(f)
    except ImportError:
        data = pickle.dumps(f)
    return data


def _write_outputs(task: _Task, row: Row, input_path: Path, options: Dict[str, float]) -> None:
    """Runs the point's input through ``shellfold run`` (with a pattern's ``options``) into
    the output directory and puts the paths of the requested files into the row."""
    from . import run_script

    assert task.out_dir is not None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            written = run_script(
                input_path,
                task.out_dir,
                png="png" in task.outputs,
                fold_percent=options.get("fold_percent"),
                size=options.get("size"),
                fold_duration=options.get("fold_duration"),
            )
        except (SimulationError, ValueError):
            # The state before a failure is written all the same, under the usual names.
            stem = input_path.stem
            written = [Path(task.out_dir, f"{stem}.{k}") for k in ("mcap", "obj", "fold")]
    for w in caught:
        if issubclass(w.category, RuntimeWarning) and row["message"] is None:
            row["message"] = str(w.message)
    for path in written:
        kind = path.suffix.lstrip(".")
        if kind in task.outputs and path.exists():
            row[kind] = str(path)


def _run_point(task: _Task, stopped: Callable[[], bool]) -> Row:
    """Runs one point and returns its row; every failure of the point is in the row."""
    start = time.perf_counter()
    row = _blank_row(task)

    def poll() -> None:
        if stopped():
            raise _Stopped()

    try:
        with contextlib.ExitStack() as stack:
            if task.out_dir is not None:
                where = Path(task.out_dir)
            else:
                where = Path(stack.enter_context(tempfile.TemporaryDirectory()))
            if task.kind == "callable":
                assert task.builder is not None
                sheet = _loads_builder(task.builder)(**task.params)
                if not isinstance(sheet, Sheet):
                    raise TypeError(
                        f"{task.base} returned {type(sheet).__name__}, not a shellfold.Sheet"
                    )
                row.update(measure(sheet))
            else:
                _run_file(task, row, where, poll)
    except _Stopped:
        row["status"], row["message"] = "cancelled", "the sweep was cancelled"
    except Exception as e:
        row["status"], row["message"] = _status_of(e), _message_of(e)
    row["wall_s"] = time.perf_counter() - start
    return row


def _run_file(task: _Task, row: Row, where: Path, poll: Callable[[], None]) -> None:
    """Runs a script or pattern point: writes its input under ``where/inputs``, runs it in
    this process and, when outputs are asked for, through ``shellfold run``."""
    name = f"point-{task.index:04d}"
    # A pattern's `shellfold run` options, as keyword arguments and as flags.
    kwargs: Dict[str, float] = {}
    options: List[str] = []
    if task.kind == "script":
        text = to_toml(point_script(_load_script(task.text, task.base), task.params))
        row["script"] = text
        file_name = f"{name}.toml"
    else:
        for key, value in task.params.items():
            if key not in _PATTERN_OPTIONS:
                raise ValueError(
                    f"{key}: a FOLD pattern takes only {', '.join(_PATTERN_OPTIONS)} "
                    f"(the options of `shellfold run`)"
                )
            v = _plain(value)
            if isinstance(v, bool) or not isinstance(v, numbers.Real):
                raise ValueError(f"{key} = {v!r} is not a number")
            kwargs[key] = float(v)
            options += [_PATTERN_OPTIONS[key], repr(float(v))]
        text = task.text
        file_name = f"{name}.fold"
    inputs = where / "inputs"
    inputs.mkdir(parents=True, exist_ok=True)
    path = inputs / file_name
    path.write_text(text, encoding="utf-8")
    if task.out_dir is not None:
        row["input"] = str(path)
        shown, out = str(path), task.out_dir
    else:
        shown = file_name if task.kind == "script" else task.base
        out = "OUT"
    row["command"] = shlex.join(["shellfold", "run", shown, *options, "--out", out])
    try:
        sheet, error = _fold_script(str(path), poll=poll, **kwargs)
    except ValueError as e:
        # Messages name the input as the row shows it (not a temporary directory).
        raise ValueError(str(e).replace(str(path), shown)) from None
    row.update(measure(sheet))
    if error is not None:
        row["status"] = _status_of(error)
        row["message"] = _message_of(error).replace(str(path), shown)
    if task.outputs and row["status"] != "bad input":
        _write_outputs(task, row, path, kwargs)


# --- running the points -----------------------------------------------------------------


class _DaskStop:
    """Whether a sweep on a cluster was cancelled: its ``distributed.Event``, looked at by
    a running point at most every half second."""

    def __init__(self, name: str) -> None:
        self.name = name
        self._event: Optional[distributed.Event] = None
        self._next = 0.0

    def __getstate__(self) -> Dict[str, Any]:
        return {"name": self.name}

    def __setstate__(self, state: Dict[str, Any]) -> None:
        self.name = state["name"]
        self._event = None
        self._next = 0.0

    def __call__(self) -> bool:
        now = time.monotonic()
        if now < self._next:
            return False
        self._next = now + _STOP_POLL
        try:
            if self._event is None:
                from distributed import Event

                self._event = Event(self.name)
            return bool(self._event.is_set())
        except Exception:
            # No scheduler to ask (a point run outside a cluster): nothing cancels it.
            return False


def _never() -> bool:
    return False


def _run_local(task: _Task) -> Row:
    return _run_point(task, _never)


def _ignore_sigint() -> None:
    # Ctrl-C is the sweep's to handle (it terminates the pool), not each worker's.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _iter_local(tasks: List[_Task], workers: Optional[int]) -> Generator[Row, None, None]:
    n = min(len(tasks), workers or os.cpu_count() or 1)
    # Spawned, not forked: the client may be running threads (a Dask client, a progress
    # bar) that a fork would copy in whatever state they are in.
    pool = multiprocessing.get_context("spawn").Pool(n, initializer=_ignore_sigint)
    finished = False
    try:
        yield from pool.imap_unordered(_run_local, tasks, chunksize=1)
        finished = True
    finally:
        if finished:
            pool.close()
        else:
            # Cancelled: the running points are killed with their processes.
            pool.terminate()
        pool.join()


def _iter_dask(client: distributed.Client, tasks: List[_Task]) -> Generator[Row, None, None]:
    from distributed import Event, as_completed

    name = f"shellfold-sweep-{uuid.uuid4().hex}"
    stop = _DaskStop(name)
    futures = {
        client.submit(_run_point, t, stop, key=f"{name}-{t.index}", pure=False): t
        for t in tasks
    }
    try:
        for future in as_completed(list(futures)):
            task = futures[future]
            if future.status == "finished":
                yield future.result()
                continue
            # The task itself failed (its worker died, it could not be unpickled, it was
            # cancelled by someone else): the point's row says so.
            row = _blank_row(task)
            try:
                e = future.exception()
                row["message"] = f"{type(e).__name__}: {e}"
            except BaseException as cancelled:
                row["message"] = f"{type(cancelled).__name__}: the task was cancelled"
            row["status"] = "error"
            yield row
    finally:
        pending = [f for f in futures if not f.done()]
        if pending:
            # Queued points never start; running script points stop at their next look
            # at the event (callable points run to their end).
            Event(name, client=client).set()
            client.cancel(pending)


def _tasks(
    base: Base,
    points: List[Dict[str, Any]],
    out_dir: Optional[StrPath],
    outputs: Tuple[str, ...],
) -> List[_Task]:
    out = None if out_dir is None else os.path.abspath(os.fspath(out_dir))
    builder = None
    if callable(base):
        kind, name, text = "callable", getattr(base, "__qualname__", repr(base)), ""
        module = getattr(base, "__module__", None)
        if module:
            name = f"{module}.{name}"
        builder = _dumps_builder(base)
        if outputs:
            raise ValueError("outputs= needs a fold script or FOLD pattern as the base")
    else:
        name = os.fspath(base)
        kind = "pattern" if name.lower().endswith(".fold") else "script"
        try:
            text = Path(name).read_text(encoding="utf-8")
        except OSError as e:
            raise ValueError(f"{name}: {e.strerror or e}") from None
    if outputs and out is None:
        raise ValueError("outputs= needs out_dir= (where the workers write the files)")
    return [
        _Task(i, p, kind, name, text, builder, out, outputs) for i, p in enumerate(points)
    ]


def iter_sweep(
    base: Base,
    grid: Grid,
    *,
    client: Optional[distributed.Client] = None,
    outputs: Sequence[str] = (),
    out_dir: Optional[StrPath] = None,
    workers: Optional[int] = None,
) -> Generator[Row, None, None]:
    """The rows of a sweep as its points finish (in the order they finish), as ``sweep``
    runs them (see there), as dicts: neither pandas nor tqdm is needed. Closing the
    generator before the end (``close()``, or a ``contextlib.closing`` block left early)
    cancels the points that have not finished; so does Ctrl-C while it waits."""
    outputs = tuple(outputs)
    for kind in outputs:
        if kind not in OUTPUTS:
            raise ValueError(f"unknown output {kind!r}: choose from {', '.join(OUTPUTS)}")
    if workers is not None and workers < 1:
        raise ValueError(f"workers = {workers} must be at least 1")
    points = grid_points(grid)
    taken = {"point", *RESULT_COLUMNS, *outputs}
    for p in points:
        for key in p:
            if key in taken:
                raise ValueError(f"parameter {key!r} has the name of a result column")
    tasks = _tasks(base, points, out_dir, outputs)
    if client is None:
        return _iter_local(tasks, workers)
    return _iter_dask(client, tasks)


def sweep(
    base: Base,
    grid: Grid,
    *,
    client: Optional[distributed.Client] = None,
    outputs: Sequence[str] = (),
    out_dir: Optional[StrPath] = None,
    workers: Optional[int] = None,
    progress: bool = True,
    on_row: Optional[Callable[[Row], object]] = None,
) -> pandas.DataFrame:
    """Runs ``base`` at every point of ``grid``, each point a task on ``client``'s workers
    (a ``distributed.Client``, local or remote) or, without one, on a local pool of
    ``workers`` processes (default: one per core), and returns one row per point, in grid
    order, as a pandas DataFrame.

    ``base`` is a fold script or FOLD crease pattern path, or a callable that takes a
    point's parameters as keyword arguments and returns the folded ``Sheet``. ``grid`` maps
    parameter names to the values each takes (every combination is a point) or lists the
    points. Script parameters are script keys (``paper.material``, ``solver.dt``,
    ``paper.mesh.edge_length``, ``step.2.duration``), the material shorthands
    ``paper.thickness``, ``paper.youngs_modulus``, ``paper.poisson``, ``paper.density``
    and ``fold_percent``; a pattern's are ``fold_percent``, ``size`` and
    ``fold_duration``.

    Each row holds the point's parameters, ``status`` (``ok``, ``diverged``, ``bad input``
    or ``error``) and ``message``, ``wall_s``, ``steps``, ``newton_iterations``, ``time``,
    the final energies (``energy_<kind>``), crease angle error and strain (see
    ``measure``), ``base``, ``input``, ``command`` (the ``shellfold run`` command that
    reruns the point alone) and ``script`` (the point's script text). ``outputs`` (of
    ``"mcap"``, ``"obj"``, ``"fold"``, ``"png"``) writes those files by ``shellfold run``
    into ``out_dir`` on the workers and adds their paths as columns.

    A failing point is a row, never an exception. Rows stream in as points finish:
    ``on_row`` is called with each, and ``progress`` shows a progress bar (tqdm, when
    installed). Ctrl-C cancels the points still queued or running and returns the rows
    that finished (``df.attrs["complete"]`` is then False).
    """
    try:
        import pandas
    except ImportError:
        raise ImportError(
            "shellfold.sweep needs pandas: pip install 'shellfold[sweep]'"
        ) from None
    outputs = tuple(outputs)
    points = grid_points(grid)
    n_points = len(points)
    rows: List[Row] = []
    bar: Any = None
    if progress:
        try:
            from tqdm.auto import tqdm  # type: ignore[import-untyped]

            bar = tqdm(total=n_points, unit="point", desc="sweep")
        except ImportError:
            bar = None
    complete = False
    try:
        with contextlib.closing(
            iter_sweep(
                base, points, client=client, outputs=outputs, out_dir=out_dir, workers=workers
            )
        ) as stream:
            for row in stream:
                rows.append(row)
                if bar is not None:
                    bar.update(1)
                if on_row is not None:
                    on_row(row)
        complete = True
    except KeyboardInterrupt:
        pass
    finally:
        if bar is not None:
            bar.close()
    rows.sort(key=lambda r: int(r["point"]))
    params: List[str] = []
    for p in points:
        params += [k for k in p if k not in params]
    columns = ["point", *params, *RESULT_COLUMNS, *outputs]
    frame = pandas.DataFrame(rows, columns=columns)
    frame.attrs["complete"] = complete
    frame.attrs["points"] = n_points
    return frame
