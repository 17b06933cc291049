"""The native part of the shellfold package (pyo3). Hand-written stubs, checked against the
module by ``python -m mypy.stubtest shellfold``."""

import os
from typing import Callable, Iterable, List, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

from . import Diagnostics, Energies

__all__ = [
    "__version__",
    "SimulationError",
    "Material",
    "Sheet",
    "run_cli",
    "fold_script",
    "MATERIAL_PRESETS",
]
__version__: str
MATERIAL_PRESETS: Tuple[str, ...]

# A point of the flat sheet: (x, y) in metres, or a name relative to the sheet's bounding
# box ("bottom-left", "bottom-right", "top-left", "top-right", "bottom-mid", "top-mid",
# "left-mid", "right-mid", "center").
_Point = Union[Tuple[float, float], Sequence[float], npt.NDArray[np.float64], str]
_ArrayLike = npt.ArrayLike

class SimulationError(RuntimeError):
    """The simulation failed (it diverged and smaller sub-steps did not help)."""

@final
class Material:
    def __new__(
        cls, youngs_modulus: float, poisson: float, thickness: float, density: float
    ) -> Material: ...
    @staticmethod
    def preset(name: str) -> Material: ...
    @staticmethod
    def preset_names() -> Tuple[str, ...]: ...
    @property
    def youngs_modulus(self) -> float: ...
    @property
    def poisson(self) -> float: ...
    @property
    def thickness(self) -> float: ...
    @property
    def density(self) -> float: ...
    @property
    def bending_stiffness(self) -> float: ...
    @property
    def stretching_stiffness(self) -> float: ...
    @property
    def mass_per_area(self) -> float: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...

@final
class Sheet:
    @staticmethod
    def rectangle(
        width: float,
        height: float,
        material: Union[Material, str, None] = None,
        edge_length: Optional[float] = None,
        *,
        integrator: str = "backward-euler",
        dt: float = ...,
        gravity: bool = False,
        mass_damping: float = 0.0,
        stiffness_damping: float = 0.0,
        contact: Optional[bool] = None,
        barrier_distance: Optional[float] = None,
        contact_stiffness: Optional[float] = None,
        friction: Optional[float] = None,
        bending: Optional[str] = None,
    ) -> Sheet: ...
    @staticmethod
    def from_mesh(
        uv: _ArrayLike,
        faces: _ArrayLike,
        material: Union[Material, str, None] = None,
        *,
        integrator: str = "backward-euler",
        dt: float = ...,
        gravity: bool = False,
        mass_damping: float = 0.0,
        stiffness_damping: float = 0.0,
        contact: Optional[bool] = None,
        barrier_distance: Optional[float] = None,
        contact_stiffness: Optional[float] = None,
        friction: Optional[float] = None,
        bending: Optional[str] = None,
    ) -> Sheet: ...
    @staticmethod
    def from_pattern(
        path: Union[str, os.PathLike[str]],
        material: Union[Material, str, None] = None,
        *,
        size: Optional[float] = None,
        integrator: str = "backward-euler",
        dt: float = ...,
        gravity: bool = False,
        mass_damping: float = 0.0,
        stiffness_damping: float = 0.0,
        max_angle_step: Optional[float] = None,
        contact: Optional[bool] = None,
        barrier_distance: Optional[float] = None,
        contact_stiffness: Optional[float] = None,
        friction: Optional[float] = None,
        bending: Optional[str] = None,
    ) -> Sheet: ...
    def fold_pattern(
        self,
        percent: float = 100.0,
        duration: float = 2.0,
        *,
        ramp: str = "linear",
        tan: bool = False,
    ) -> None: ...
    def fold_creases(
        self,
        folds: Sequence[int],
        angles: Optional[Sequence[float]] = None,
        *,
        angle: Optional[float] = None,
        percent: Optional[float] = None,
        duration: float = 1.0,
        ramp: str = "linear",
        tan: bool = False,
    ) -> None: ...
    def fold(
        self,
        from_: _Point,
        to: _Point,
        angle: float,
        duration: float = 1.0,
        *,
        ramp: str = "linear",
        tan: bool = False,
    ) -> None: ...
    def fold_through(
        self,
        from_: _Point,
        to: _Point,
        angle: float,
        duration: float = 1.0,
        *,
        layers: Optional[int] = None,
        ramp: str = "linear",
        tan: bool = False,
    ) -> List[Tuple[Tuple[float, float], Tuple[float, float], float]]: ...
    def fold_many(
        self,
        creases: Iterable[Tuple[_Point, _Point, float]],
        duration: float = 1.0,
        *,
        ramp: str = "linear",
        tan: bool = False,
    ) -> None: ...
    def pin(
        self,
        points: Union[_Point, Iterable[_Point], None] = None,
        *,
        segment: Optional[Tuple[_Point, _Point]] = None,
        region: Optional[Tuple[_Point, _Point]] = None,
    ) -> int: ...
    def pin_at(self, vertices: Sequence[int], positions: _ArrayLike) -> None: ...
    def unpin(
        self,
        points: Union[_Point, Iterable[_Point], None] = None,
        *,
        segment: Optional[Tuple[_Point, _Point]] = None,
        region: Optional[Tuple[_Point, _Point]] = None,
    ) -> int: ...
    def step(self, n: int = 1) -> None: ...
    def run(self, duration: float) -> None: ...
    def settle(self, duration: Optional[float] = None) -> bool: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @positions.setter
    def positions(self, value: _ArrayLike) -> None: ...
    @property
    def velocities(self) -> npt.NDArray[np.float64]: ...
    @velocities.setter
    def velocities(self, value: _ArrayLike) -> None: ...
    @property
    def material_coords(self) -> npt.NDArray[np.float64]: ...
    @property
    def faces(self) -> npt.NDArray[np.int64]: ...
    @property
    def edges(self) -> npt.NDArray[np.int64]: ...
    @property
    def edge_kinds(self) -> npt.NDArray[np.str_]: ...
    @property
    def edge_folds(self) -> npt.NDArray[np.int64]: ...
    @property
    def pinned(self) -> npt.NDArray[np.bool_]: ...
    def edge_angles(self) -> npt.NDArray[np.float64]: ...
    def rest_angles(self) -> npt.NDArray[np.float64]: ...
    def energies(self) -> Energies: ...
    def diagnostics(self) -> Optional[Diagnostics]: ...
    @property
    def time(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @dt.setter
    def dt(self, value: float) -> None: ...
    @property
    def integrator(self) -> str: ...
    @property
    def material(self) -> Material: ...
    @property
    def n_vertices(self) -> int: ...
    @property
    def n_faces(self) -> int: ...
    @property
    def n_edges(self) -> int: ...
    @property
    def topology_version(self) -> int: ...
    def is_settled(self) -> bool: ...
    @property
    def n_steps(self) -> int: ...
    @property
    def n_newton_iterations(self) -> int: ...

def run_cli(args: Sequence[str]) -> Tuple[int, str, str]: ...
def fold_script(
    path: str,
    *,
    fold_percent: float = 100.0,
    size: Optional[float] = None,
    fold_duration: float = 2.0,
    poll: Optional[Callable[[], object]] = None,
) -> Tuple[Sheet, Optional[BaseException]]: ...
