"""Shapes and dtypes of every array, copies, setters, and the exceptions bad input raises."""

from __future__ import annotations

import math

import numpy as np
import pytest

import shellfold
from shellfold import Material, Sheet, SimulationError


def small(**kw: object) -> Sheet:
    return Sheet.rectangle(0.1, 0.05, "kami", edge_length=0.02, dt=0.02, **kw)  # type: ignore[arg-type]


# --- Material -------------------------------------------------------------------------------


def test_material_constructor_and_presets() -> None:
    m = Material(3.5e9, 0.3, 7e-5, 857.0)
    assert (m.youngs_modulus, m.poisson, m.thickness, m.density) == (3.5e9, 0.3, 7e-5, 857.0)
    assert m.bending_stiffness == pytest.approx(3.5e9 * 7e-5**3 / (12 * (1 - 0.09)))
    assert m.mass_per_area == pytest.approx(857.0 * 7e-5)
    for name in shellfold.MATERIAL_PRESETS:
        assert isinstance(Material.preset(name), Material)
    assert Material.preset_names() == shellfold.MATERIAL_PRESETS
    assert "kami" in shellfold.MATERIAL_PRESETS
    assert Material.preset("kami") == Material.preset("kami")
    assert Material.preset("kami") != Material.preset("cardstock")
    assert "youngs_modulus=" in repr(m)


def test_material_errors() -> None:
    with pytest.raises(ValueError, match="unknown material preset \"vellum\"; known presets: kami"):
        Material.preset("vellum")
    with pytest.raises(ValueError, match="Poisson ratio"):
        Material(1e9, 0.7, 1e-4, 800.0)
    with pytest.raises(ValueError, match="thickness"):
        Material(1e9, 0.3, -1e-4, 800.0)
    with pytest.raises(ValueError, match="Young's modulus"):
        Material(math.nan, 0.3, 1e-4, 800.0)
    with pytest.raises(TypeError):
        Material("stiff", 0.3, 1e-4, 800.0)  # type: ignore[arg-type]


# --- Construction ---------------------------------------------------------------------------


def test_rectangle_arrays_shapes_and_dtypes() -> None:
    s = small()
    n, m, e = s.n_vertices, s.n_faces, s.n_edges
    assert n > 4 and m > 2 and e > 5
    expected = {
        "positions": ((n, 3), np.float64),
        "velocities": ((n, 3), np.float64),
        "material_coords": ((n, 2), np.float64),
        "faces": ((m, 3), np.int64),
        "edges": ((e, 2), np.int64),
        "pinned": ((n,), np.bool_),
        "edge_kinds": ((e,), np.str_),
    }
    for name, (shape, dtype) in expected.items():
        a = getattr(s, name)
        assert isinstance(a, np.ndarray), name
        assert a.shape == shape, name
        assert a.dtype.type is dtype, (name, a.dtype)
        assert a.flags.c_contiguous and a.flags.writeable, name
    for a in (s.edge_angles(), s.rest_angles()):
        assert a.shape == (e,) and a.dtype == np.float64
    # Flat at rest at z = 0, on the material coordinates.
    np.testing.assert_array_equal(s.positions[:, :2], s.material_coords)
    assert not s.positions[:, 2].any() and not s.velocities.any()
    uv = s.material_coords
    assert uv.min(axis=0) == pytest.approx([0, 0]) and uv.max(axis=0) == pytest.approx([0.1, 0.05])
    assert s.faces.min() == 0 and s.faces.max() == n - 1
    assert s.edges.min() == 0 and s.edges.max() == n - 1
    # Counter-clockwise faces of positive area that tile the sheet.
    a, b, c = (uv[s.faces[:, k]] for k in range(3))
    cross = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
    assert (cross > 0).all()
    assert 0.5 * cross.sum() == pytest.approx(0.1 * 0.05)
    kinds = s.edge_kinds
    assert set(kinds) == {"boundary", "plain"}
    angles = s.edge_angles()
    np.testing.assert_array_equal(np.isnan(angles), kinds == "boundary")
    assert not np.nan_to_num(angles).any()
    np.testing.assert_array_equal(np.isnan(s.rest_angles()), kinds == "boundary")
    assert not s.pinned.any()
    assert s.time == 0.0 and s.dt == 0.02 and s.integrator == "backward-euler"
    assert s.material == Material.preset("kami")
    assert s.diagnostics() is None and not s.is_settled()
    assert "Sheet" in repr(s)


def test_minimal_rectangle_is_two_triangles() -> None:
    s = Sheet.rectangle(0.2, 0.1)
    assert (s.n_vertices, s.n_faces, s.n_edges) == (4, 2, 5)
    assert s.material == Material.preset("kami")
    assert s.dt == pytest.approx(1 / 30)


def test_arrays_are_copies() -> None:
    s = small()
    x = s.positions
    x[:] = 7.0
    assert not (s.positions == 7.0).any()
    f = s.faces
    f[:] = 0
    assert s.faces.max() > 0
    before = s.positions
    version = s.topology_version
    s.fold((0.0123, 0.0), (0.0123, 0.05), 90, 0.1)  # off the vertices: the cut adds some
    assert s.topology_version > version
    # An array read before the cut keeps the old vertex count; new reads see the new mesh.
    assert s.positions.shape == (s.n_vertices, 3)
    assert s.n_vertices > before.shape[0]


def test_from_mesh_any_shape() -> None:
    # An L-shaped sheet from six triangles (ints allowed for faces, of any integer type).
    uv = np.array(
        [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2], [1, 0], [0, 1]], dtype=np.float64
    ) * 0.05
    faces = np.array(
        [[0, 6, 7], [6, 3, 7], [6, 1, 2], [6, 2, 3], [7, 3, 4], [7, 4, 5]], dtype=np.uint16
    )
    s = Sheet.from_mesh(uv, faces, Material.preset("printer-paper"), integrator="quasi-static", dt=0.05)
    np.testing.assert_array_equal(s.material_coords, uv)
    np.testing.assert_array_equal(s.faces, faces.astype(np.int64))
    assert s.integrator == "quasi-static"
    # Lists work too.
    t = Sheet.from_mesh(uv.tolist(), faces.tolist())
    assert t.n_faces == 6
    # Named points refer to the bounding box, whose top-right corner is off the L...
    with pytest.raises(ValueError, match=r"crease 0: point \(0.1, 0.1\) lies outside the sheet"):
        t.fold("bottom-left", "top-right", 30, 0.1)
    # ...but its top-mid is the L's inner corner.
    t.fold("bottom-left", "top-mid", 30, 0.1)
    assert (t.edge_kinds == "valley").sum() >= 2


def test_from_mesh_errors() -> None:
    uv = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    with pytest.raises(ValueError, match=r"uv must have shape \(N, 2\), got \(3, 3\)"):
        Sheet.from_mesh(np.zeros((3, 3)), [[0, 1, 2]])
    with pytest.raises(ValueError, match=r"faces must have shape \(N, 3\), got \(3,\)"):
        Sheet.from_mesh(uv, [0, 1, 2])
    with pytest.raises(TypeError, match="uv must be a float64 array, got dtype float32"):
        Sheet.from_mesh(uv.astype(np.float32), [[0, 1, 2]])
    with pytest.raises(TypeError, match="faces must be an integer array"):
        Sheet.from_mesh(uv, np.array([[0.0, 1.0, 2.0]]))
    with pytest.raises(ValueError, match="clockwise"):
        Sheet.from_mesh(uv, [[0, 2, 1]])
    with pytest.raises(ValueError, match="only 3 vertices"):
        Sheet.from_mesh(uv, [[0, 1, 3]])
    with pytest.raises(ValueError, match=r"faces\[0, 2\] = -1 is not a valid vertex index"):
        Sheet.from_mesh(uv, [[0, 1, -1]])
    with pytest.raises(ValueError, match=r"uv\[1, 0\] = NaN is not finite"):
        Sheet.from_mesh(np.array([[0.0, 0.0], [np.nan, 0.0], [0.0, 1.0]]), [[0, 1, 2]])
    with pytest.raises(ValueError, match="no triangles"):
        Sheet.from_mesh(uv, np.zeros((0, 3), dtype=np.int64))
    with pytest.raises(TypeError, match="not convertible to an array"):
        Sheet.from_mesh([[0.0, 0.0], [1.0]], [[0, 1, 2]])
    with pytest.raises(TypeError, match="material must be a shellfold.Material or a preset name"):
        Sheet.from_mesh(uv, [[0, 1, 2]], material=3)  # type: ignore[arg-type]


def test_constructor_errors() -> None:
    with pytest.raises(ValueError, match="rectangle size -1 × 1 must be positive"):
        Sheet.rectangle(-1, 1)
    with pytest.raises(ValueError, match="edge length 0 must be positive"):
        Sheet.rectangle(1, 1, edge_length=0)
    with pytest.raises(ValueError, match='unknown integrator "leapfrog"; known: backward-euler'):
        Sheet.rectangle(1, 1, integrator="leapfrog")
    with pytest.raises(ValueError, match="dt = 0 s must be positive"):
        Sheet.rectangle(1, 1, dt=0.0)
    with pytest.raises(ValueError, match="damping must be finite and non-negative"):
        Sheet.rectangle(1, 1, mass_damping=-1.0)
    with pytest.raises(ValueError, match="unknown material preset"):
        Sheet.rectangle(1, 1, "vellum")
    with pytest.raises(TypeError):
        Sheet()
    s = Sheet.rectangle(1, 1)
    with pytest.raises(ValueError, match="dt = -1 s must be positive"):
        s.dt = -1.0
    s.dt = 0.5
    assert s.dt == 0.5


# --- State ----------------------------------------------------------------------------------


def test_set_positions_and_velocities() -> None:
    s = small()
    n = s.n_vertices
    x = s.positions
    x[:, 2] = 0.001 * x[:, 0]
    s.positions = x
    np.testing.assert_array_equal(s.positions, x)
    assert s.edge_angles()[s.edge_kinds == "plain"] == pytest.approx(0.0, abs=1e-9)
    v = np.zeros((n, 3))
    v[:, 2] = 0.5
    s.velocities = v
    np.testing.assert_array_equal(s.velocities, v)
    np.testing.assert_array_equal(s.positions, x)  # positions stay
    e = s.energies()
    # ½ M v² with the sheet's mass (lumped masses sum to ρ t × area).
    mass = s.material.mass_per_area * 0.1 * 0.05
    assert e["kinetic"] == pytest.approx(0.5 * mass * 0.25, rel=1e-9)
    # Non-contiguous views are read correctly.
    big = np.zeros((n, 6))
    big[:, ::2] = x
    s.positions = big[:, ::2]
    np.testing.assert_array_equal(s.positions, x)


@pytest.mark.parametrize("attr", ["positions", "velocities"])
def test_setter_errors(attr: str) -> None:
    s = small()
    n = s.n_vertices
    with pytest.raises(ValueError, match=rf"{attr} must have shape \({n}, 3\), got \({n - 1}, 3\)"):
        setattr(s, attr, np.zeros((n - 1, 3)))
    with pytest.raises(ValueError, match=rf"{attr} must have shape \({n}, 3\), got \({n}, 2\)"):
        setattr(s, attr, np.zeros((n, 2)))
    with pytest.raises(ValueError, match="must have shape"):
        setattr(s, attr, np.zeros(3 * n))
    with pytest.raises(TypeError, match=f"{attr} must be a float64 array, got dtype float32"):
        setattr(s, attr, np.zeros((n, 3), dtype=np.float32))
    with pytest.raises(TypeError, match="float64"):
        setattr(s, attr, np.zeros((n, 3), dtype=np.int64))
    bad = np.zeros((n, 3))
    bad[2, 1] = np.inf
    with pytest.raises(ValueError, match=rf"{attr}\[2, 1\] = inf is not finite"):
        setattr(s, attr, bad)
    with pytest.raises(TypeError, match=f"{attr} must be a float64 array, got dtype <U4"):
        setattr(s, attr, "flat")
    # Nothing changed.
    assert not s.velocities.any()
    np.testing.assert_array_equal(s.positions[:, :2], s.material_coords)


def test_energies() -> None:
    s = small(gravity=True)
    e = s.energies()
    assert set(e) == {"stretch", "bend", "crease", "gravity", "external", "kinetic", "total"}
    assert all(isinstance(v, float) for v in e.values())
    # Flat at rest at z = 0: nothing but rounding.
    for k in ("stretch", "bend", "crease", "gravity", "kinetic"):
        assert abs(e[k]) < 1e-20, k
    s.fold("bottom-mid", "top-mid", 60, 0.2)
    s.run(0.1)
    e = s.energies()
    parts = sum(e[k] for k in ("stretch", "bend", "crease", "gravity", "external", "kinetic"))
    assert e["total"] == pytest.approx(parts, rel=1e-12)
    assert e["crease"] > 0 and e["kinetic"] > 0 and e["gravity"] != 0.0
    d = s.diagnostics()
    assert d is not None
    assert d["t"] == pytest.approx(0.1) and d["dt"] > 0 and d["substeps"] >= 1
    assert d["energy"]["total"] == pytest.approx(e["total"], rel=1e-12)


# --- Folding --------------------------------------------------------------------------------


def test_fold_ramps_and_reaches_the_target() -> None:
    s = Sheet.rectangle(0.1, 0.1, "kami", edge_length=0.02, dt=0.02)
    s.pin(region=((0.0, 0.0), (0.1, 0.02)))
    s.fold("left-mid", "right-mid", 120, duration=0.4)
    kinds = s.edge_kinds
    valley = kinds == "valley"
    assert valley.sum() >= 3 and "mountain" not in set(kinds)
    assert s.time == 0.0  # no time passes until stepping
    s.step(10)
    assert s.time == pytest.approx(0.2)
    assert s.rest_angles()[valley] == pytest.approx(60.0)  # halfway along the linear ramp
    s.run(0.2)
    assert s.time == pytest.approx(0.4)
    assert s.rest_angles()[valley] == pytest.approx(120.0)
    settled = s.settle()
    assert settled and s.is_settled()
    assert s.edge_angles()[valley] == pytest.approx(120.0, abs=1.0)
    # The pinned band has not moved.
    pinned = s.pinned
    assert pinned.sum() > 0
    np.testing.assert_allclose(s.positions[pinned][:, :2], s.material_coords[pinned], atol=1e-12)
    assert not s.positions[pinned][:, 2].any()


def test_fold_many_mountain_and_valley() -> None:
    s = Sheet.rectangle(0.1, 0.1, "kami", edge_length=0.025)
    s.fold_many([("bottom-left", "top-right", -90), ((0.0, 0.1), (0.1, 0.0), 90)], 0.5)
    kinds = set(s.edge_kinds)
    assert {"mountain", "valley"} <= kinds


def test_fold_errors() -> None:
    s = small()
    with pytest.raises(ValueError, match=r"crease 0: angle 200° is outside \[−180°, 180°\]"):
        s.fold("left-mid", "right-mid", 200)
    with pytest.raises(ValueError, match="outside the 0.1 × 0.05 m paper"):
        s.fold((0.0, 0.0), (0.3, 0.05), 90)
    with pytest.raises(ValueError, match='unknown point "middle"; named points: bottom-left'):
        s.fold("middle", "top-mid", 90)
    with pytest.raises(ValueError, match="fold duration -1 s must be finite"):
        s.fold("left-mid", "right-mid", 90, -1.0)
    with pytest.raises(ValueError, match='unknown ramp "cubic"'):
        s.fold("left-mid", "right-mid", 90, ramp="cubic")
    with pytest.raises(ValueError, match="tan"):
        s.fold("left-mid", "right-mid", 180, tan=True)
    with pytest.raises(ValueError, match="zero length"):
        s.fold((0.05, 0.02), (0.05, 0.02), 90)
    with pytest.raises(TypeError, match="from_ must be a point"):
        s.fold(3, "top-mid", 90)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"creases\[0\] must be \(from_, to, angle\)"):
        s.fold_many([("left-mid", "right-mid")], 1.0)  # type: ignore[list-item]
    with pytest.raises(ValueError, match="at least one crease"):
        s.fold_many([], 1.0)
    with pytest.raises(ValueError, match="duration = -1 s must be finite"):
        s.run(-1.0)
    with pytest.raises(ValueError, match="n = -1 steps"):
        s.step(-1)
    with pytest.raises(ValueError, match="duration = NaN s must be finite"):
        s.settle(math.nan)
    # A failed fold cut nothing.
    assert set(s.edge_kinds) == {"boundary", "plain"}


def test_points_off_the_sheet() -> None:
    # A triangle with its bounding box at the origin: points are checked as scripts do...
    uv = np.array([[0.0, 0.0], [0.1, 0.0], [0.0, 0.1]])
    s = Sheet.from_mesh(uv, [[0, 1, 2]])
    with pytest.raises(ValueError, match=r"point \(0.2, 0.05\) is outside the 0.1 × 0.1 m paper"):
        s.fold((0.0, 0.05), (0.2, 0.05), 90)
    # ...and inside the box but off the sheet, the mesh says so.
    with pytest.raises(ValueError, match=r"crease 0: point \(0.09, 0.09\) lies outside the sheet"):
        s.fold((0.0, 0.05), (0.09, 0.09), 90)
    # Elsewhere (here centred on the origin) the mesh checks every point.
    t = Sheet.from_mesh(uv - 0.05, [[0, 1, 2]])
    with pytest.raises(ValueError, match=r"crease 0: point \(0.15, 0\) lies outside the sheet"):
        t.fold((-0.05, 0.0), (0.15, 0.0), 90)
    with pytest.raises(ValueError, match=r"points\[0\]: point \(0.15, 0\) lies outside the sheet"):
        t.pin((0.15, 0.0))
    assert t.pin("bottom-left") == 1 and t.pinned.sum() == 1


def test_pin_and_unpin() -> None:
    s = small()
    n0 = s.n_vertices
    assert s.pin([(0.0, 0.0), (0.1, 0.05)]) == 2
    assert s.pinned.sum() == 2
    # A point that is not a vertex becomes one.
    assert s.pin((0.0123, 0.0234)) == 1
    assert s.n_vertices == n0 + 1
    assert s.pinned.sum() == 3
    assert s.unpin("bottom-left") == 1
    assert s.pinned.sum() == 2
    k = s.pin(segment=("bottom-left", "bottom-right"))
    assert k >= 6 and s.pinned.sum() >= 7
    pinned = int(s.pinned.sum())
    # Unpinning counts the vertices it released.
    assert s.unpin(region=((0.0, 0.0), (0.1, 0.05))) == pinned
    assert not s.pinned.any()
    with pytest.raises(ValueError, match=r"points\[1\]: point \(0.2, 0.0\) is outside|outside"):
        s.pin([(0.0, 0.0), (0.2, 0.0)])
    with pytest.raises(ValueError, match="needs points, segment= or region="):
        s.pin()
    with pytest.raises(TypeError, match="region must be a pair of points"):
        s.pin(region=(0.0, 0.0, 1.0))  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="points must be"):
        s.pin(5)  # type: ignore[arg-type]


def test_pins_hold_under_gravity() -> None:
    s = small(gravity=True)
    s.pin(segment=("bottom-left", "bottom-right"))
    s.step(5)
    x, p = s.positions, s.pinned
    assert not x[p][:, 2].any()
    assert (x[~p][:, 2] < 0).all()


# --- Failure --------------------------------------------------------------------------------


def test_divergence_raises_simulation_error() -> None:
    # The explicit baseline far above its critical step diverges.
    s = Sheet.rectangle(0.1, 0.1, "kami", edge_length=0.02, integrator="explicit-euler", dt=0.01)
    s.fold("left-mid", "right-mid", 90, 0.1)
    with pytest.raises(SimulationError, match="diverged") as info:
        s.step(50)
    assert isinstance(info.value, RuntimeError)
    assert shellfold.SimulationError is shellfold._shellfold.SimulationError
    # The sheet keeps the last good state.
    assert np.isfinite(s.positions).all()
    assert s.time < 0.5


def test_simulation_error_is_importable_and_documented() -> None:
    assert issubclass(SimulationError, RuntimeError)
    assert "diverged" in (SimulationError.__doc__ or "")
