"""Crease patterns as sheets: ``Sheet.from_pattern`` for FOLD and SVG, ``fold_pattern``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from shellfold import Sheet

ONE_VALLEY = """<svg xmlns="http://www.w3.org/2000/svg">
<rect x="0" y="0" width="200" height="100" fill="none" stroke="#000"/>
<line x1="100" y1="0" x2="100" y2="100" stroke="blue" opacity="0.5"/>
</svg>
"""


def test_svg_and_fold_of_one_pattern_give_the_same_sheet(repo: Path) -> None:
    patterns = repo / "assets" / "patterns" / "origami-simulator"
    svg = Sheet.from_pattern(patterns / "bird-base.svg", "kami", size=0.2)
    fold = Sheet.from_pattern(str(patterns / "bird-base.fold"), "kami", size=0.2)
    assert svg.n_vertices == fold.n_vertices == 13
    for s in (svg, fold):
        uv = s.material_coords
        assert uv.min(axis=0) == pytest.approx([0.0, 0.0], abs=1e-12)
        assert (uv.max(axis=0) - uv.min(axis=0)).max() == pytest.approx(0.2)
        kinds = list(s.edge_kinds)
        assert kinds.count("mountain") == 12 and kinds.count("valley") == 8, kinds
        # Cut, not folded: flat, and no rest angle moved yet.
        assert np.all(s.positions[:, 2] == 0.0)
        rest = s.rest_angles()
        assert np.all(rest[~np.isnan(rest)] == 0.0)


def test_fold_pattern_folds_every_crease_to_its_percentage(tmp_path: Path) -> None:
    path = tmp_path / "one-valley.svg"
    path.write_text(ONE_VALLEY)
    sheet = Sheet.from_pattern(path, "kami", size=0.2)
    sheet.fold_pattern(100.0, duration=1.0)
    sheet.run(1.0)
    assert sheet.settle(3.0)
    creases = np.array([k == "valley" for k in sheet.edge_kinds])
    angles = sheet.edge_angles()[creases]
    assert angles.size > 0
    np.testing.assert_allclose(angles, 90.0, atol=0.1)


def test_fold_creases_folds_a_sequence_by_fold_id() -> None:
    sheet = Sheet.rectangle(0.1, 0.1, "kami", 0.01, integrator="quasi-static", dt=0.1)
    sheet.pin(region=((0.0, 0.0), (0.1, 0.02)))
    sheet.fold("left-mid", "right-mid", 90.0, duration=0.5)
    sheet.run(0.5)
    folds = sheet.edge_folds
    assert set(folds[folds >= 0].tolist()) == {0}
    # Fold 0 reverses to a mountain.
    sheet.fold_creases([0], angle=-60.0, duration=0.5)
    sheet.run(0.5)
    assert sheet.settle(3.0)
    angles = sheet.edge_angles()[folds == 0]
    np.testing.assert_allclose(angles, -60.0, atol=0.5)
    with pytest.raises(ValueError, match="fold 4 has no crease"):
        sheet.fold_creases([4], angle=10.0)
    with pytest.raises(ValueError, match="one of angles, angle, percent"):
        sheet.fold_creases([0], [10.0], angle=10.0)


def test_fold_through_creases_both_layers_of_a_folded_strip() -> None:
    sheet = Sheet.rectangle(0.2, 0.04, "kami", 0.005)
    sheet.pin(region=((0.06, 0.0), (0.09, 0.04)))
    sheet.fold((0.1, 0.0), (0.1, 0.04), 180.0, duration=1.0)
    sheet.run(1.5)
    creases = sheet.fold_through((0.15, 0.0), (0.15, 0.04), 180.0, duration=0.5)
    # One crease in each layer: on the top layer where the line was given, valley; under it
    # on the bottom layer (facing the other way), mountain.
    by_u = sorted(creases, key=lambda c: c[0][0])
    assert len(by_u) == 2
    (b0, b1, bottom), (t0, t1, top) = by_u
    assert (top, bottom) == (180.0, -180.0)
    assert t0[0] == pytest.approx(0.15) and t1[0] == pytest.approx(0.15)
    assert b0[0] == pytest.approx(0.05, abs=5e-4) and b1[0] == pytest.approx(0.05, abs=5e-4)
    folds = sheet.edge_folds
    assert set(folds[folds >= 0].tolist()) == {0, 1, 2}
    with pytest.raises(ValueError, match="outside the 0.2 × 0.04 m paper"):
        sheet.fold_through((0.15, 0.0), (0.25, 0.04), 90.0)


def test_pins_move_to_their_targets_over_the_next_step() -> None:
    sheet = Sheet.rectangle(0.1, 0.05, "kami", 0.01, integrator="quasi-static", dt=0.1)
    sheet.pin(region=((0.0, 0.0), (0.0, 0.05)))
    right = np.flatnonzero(sheet.material_coords[:, 0] > 0.1 - 1e-9)
    target = sheet.positions[right] + np.array([0.0, 0.0, 0.01])
    sheet.pin_at(right.tolist(), target)
    sheet.step()
    np.testing.assert_array_equal(sheet.positions[right], target)
    assert sheet.pinned[right].all()
    with pytest.raises(ValueError, match="out of range"):
        sheet.pin_at([10_000], np.zeros((1, 3)))
    with pytest.raises(ValueError, match="positions"):
        sheet.pin_at([0, 1], np.zeros((1, 3)))


def test_midedge_bending_is_an_option_of_the_sheet() -> None:
    hinge = Sheet.rectangle(0.05, 0.03, "kami", 0.01)
    midedge = Sheet.rectangle(0.05, 0.03, "kami", 0.01, bending="midedge")
    for s in (hinge, midedge):
        s.fold("bottom-mid", "top-mid", 90.0, duration=0.5)
        s.run(1.0)
        creases = np.array([k == "valley" for k in s.edge_kinds])
        np.testing.assert_allclose(s.edge_angles()[creases], 90.0, atol=1.0)
    with pytest.raises(ValueError, match="unknown bending model \"plate\"; choices: hinge, midedge"):
        Sheet.rectangle(0.05, 0.03, "kami", 0.01, bending="plate")


def test_bad_patterns_raise_value_errors_naming_the_place(tmp_path: Path) -> None:
    bad = tmp_path / "bad.svg"
    bad.write_text(ONE_VALLEY.replace('stroke="blue"', 'stroke="orange"'))
    with pytest.raises(ValueError, match=r"bad\.svg: line 3, <line>: .*outside the conventions"):
        Sheet.from_pattern(bad)
    script = tmp_path / "x.toml"
    script.write_text("")
    with pytest.raises(ValueError, match=r"must be a \.fold or \.svg file"):
        Sheet.from_pattern(script)
    with pytest.raises(ValueError, match="missing.fold"):
        Sheet.from_pattern(tmp_path / "missing.fold")


def test_quasi_static_path_following_folds_the_bird_base(repo: Path) -> None:
    bird = repo / "assets" / "patterns" / "origami-simulator" / "bird-base.svg"
    # Path following of the contact-free model: with contact the stacked flaps stop short of
    # 180° by what their thickness needs, which says nothing about the folding path.
    sheet = Sheet.from_pattern(
        bird, "kami", integrator="quasi-static", max_angle_step=1.0, contact=False
    )
    sheet.fold_pattern(100.0, duration=2.0)
    sheet.run(2.0)
    sheet.settle(3.0)
    kinds = sheet.edge_kinds
    creases = np.array([k in ("mountain", "valley") for k in kinds])
    error = np.abs(sheet.edge_angles()[creases] - sheet.rest_angles()[creases])
    assert creases.sum() == 20
    assert error.max() < 0.5, error


def test_contact_is_on_by_default_and_reported(repo: Path) -> None:
    sheet = Sheet.rectangle(0.1, 0.05, "kami", 0.005)
    sheet.fold((0.05, 0.0), (0.05, 0.05), 180.0, duration=0.5)
    sheet.run(0.8)
    d = sheet.diagnostics()
    assert d is not None
    thickness = 0.07e-3
    # The two halves touch: pairs within reach, the smallest gap inside the barrier's range.
    assert d["contact_pairs"] > 0
    assert 0.0 < d["contact_min_gap"] <= 0.5 * thickness
    assert d["contact_energy"] > 0.0
    off = Sheet.rectangle(0.1, 0.05, "kami", 0.005, contact=False)
    off.fold((0.05, 0.0), (0.05, 0.05), 180.0, duration=0.5)
    off.run(0.8)
    d_off = off.diagnostics()
    assert d_off is not None
    assert d_off["contact_pairs"] == 0 and d_off["contact_min_gap"] == float("inf")


def test_bad_contact_options_are_value_errors() -> None:
    with pytest.raises(ValueError, match="barrier_distance 1.5"):
        Sheet.rectangle(0.1, 0.05, "kami", 0.01, barrier_distance=1.5)
    with pytest.raises(ValueError, match="friction -0.1"):
        Sheet.rectangle(0.1, 0.05, "kami", 0.01, friction=-0.1)
    with pytest.raises(ValueError, match="contact needs an implicit integrator"):
        Sheet.rectangle(0.1, 0.05, "kami", 0.01, integrator="explicit-euler", contact=True)
