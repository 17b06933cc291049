"""Fold a square of kami in half and follow the fold angle over time.

    python examples/fold_in_half.py [--out DIR]

Writes DIR/fold_in_half.csv (time, rest angle and fold angle of the crease, energies) and,
when matplotlib is installed, DIR/fold_in_half.png, a plot of the fold angle against time.
Prints the final angle. Needs the shellfold package (pip install ./crates/py).
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path
from typing import List

import numpy as np
import numpy.typing as npt

import shellfold


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out"), help="output directory")
    ap.add_argument("--angle", type=float, default=170.0, help="target fold angle, degrees")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    # The sheet of assets/valley-fold-in-half.toml: 15 cm of kami, 1 cm triangles.
    sheet = shellfold.Sheet.rectangle(0.15, 0.15, "kami", edge_length=0.01, dt=0.02)
    sheet.pin(region=((0.0, 0.0), (0.15, 0.02)))  # hold the bottom strip on the table
    sheet.fold("left-mid", "right-mid", args.angle, duration=1.0)
    crease = sheet.edge_kinds == "valley"  # the crease's edges (the mesh is fixed from now on)

    rows = []
    while sheet.time < 1.0 - 1e-9:  # the fold, one step at a time...
        sheet.step()
        rows.append(sample(sheet, crease))
    for _ in range(50):  # ...then a second of settling
        sheet.step()
        rows.append(sample(sheet, crease))

    table = args.out / "fold_in_half.csv"
    with open(table, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "rest_angle_deg", "fold_angle_deg", "elastic_J", "kinetic_J"])
        w.writerows(rows)

    t, rest, angle = (np.array([r[k] for r in rows]) for k in range(3))
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        plot = None
    else:
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot(t, rest, "--", label="rest angle (the ramp)")
        ax.plot(t, angle, label="fold angle")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("angle (degrees, valley +)")
        ax.set_title("Folding a square of kami in half")
        ax.legend()
        fig.tight_layout()
        plot = args.out / "fold_in_half.png"
        fig.savefig(plot, dpi=100)
    print(f"final fold angle {angle[-1]:.2f}° (target {args.angle:g}°) at t = {t[-1]:.2f} s")
    print(f"wrote {table}" + (f" and {plot}" if plot else " (install matplotlib for a plot)"))


def sample(sheet: shellfold.Sheet, crease: npt.NDArray[np.bool_]) -> List[float]:
    e = sheet.energies()
    return [
        sheet.time,
        float(sheet.rest_angles()[crease].mean()),
        float(sheet.edge_angles()[crease].mean()),
        e["total"] - e["kinetic"],
        e["kinetic"],
    ]


if __name__ == "__main__":
    main()
