"""Sweep the waterbomb base over fold percent × material and plot what it costs.

    python examples/sweep_waterbomb.py [--out DIR] [--client tcp://HOST:8786 | --local N]

Folds assets/waterbomb-base.toml at every fold percent of --percents for every material of
--materials: on the Dask cluster at --client (see README.md, "Parameter sweeps"), on a local
Dask cluster of --local worker processes (on 127.0.0.1), or, with neither, on a local
process pool of --workers processes. Writes DIR/sweep_waterbomb.parquet (one row a point:
parameters, status, timings, final energies, crease error, strain, the point's script) and,
when matplotlib is installed, DIR/sweep_waterbomb.png: final energy and largest crease angle
error against fold percent, one line per material. Prints the table and the wall time.
Needs shellfold with its sweep extra: pip install './crates/py[sweep]'.
"""

from __future__ import annotations

import argparse
import contextlib
import time
from pathlib import Path
from typing import Optional

import distributed

import shellfold

BASE = Path(__file__).resolve().parents[1] / "assets" / "waterbomb-base.toml"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out"), help="output directory")
    ap.add_argument("--percents", type=float, nargs="+", default=[25, 50, 75, 100])
    ap.add_argument(
        "--materials", nargs="+", default=["kami", "printer-paper", "cardstock", "cloth-like"]
    )
    ap.add_argument(
        "--edge-length", type=float, default=None, help="mesh edge length, m (default: the script's)"
    )
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--client", help="address of a Dask scheduler, tcp://HOST:PORT")
    where.add_argument("--local", type=int, metavar="N", help="start a local Dask cluster")
    ap.add_argument("--workers", type=int, default=None, help="local process pool size")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    grid = {"fold_percent": args.percents, "paper.material": args.materials}
    if args.edge_length is not None:
        grid["paper.mesh.edge_length"] = [args.edge_length]

    with contextlib.ExitStack() as stack:
        client: Optional[distributed.Client] = None
        if args.client:
            client = stack.enter_context(distributed.Client(args.client))
        elif args.local:
            cluster = stack.enter_context(
                distributed.LocalCluster(
                    n_workers=args.local,
                    threads_per_worker=1,
                    host="127.0.0.1",
                    dashboard_address=None,
                    worker_dashboard_address=None,
                )
            )
            client = stack.enter_context(distributed.Client(cluster))
        start = time.perf_counter()
        df = shellfold.sweep(
            BASE, grid, client=client, workers=args.workers, progress=not args.no_progress
        )
        wall = time.perf_counter() - start

    table = args.out / "sweep_waterbomb.parquet"
    df.to_parquet(table)
    shown = ["fold_percent", "paper.material", "status", "wall_s", "steps",
             "newton_iterations", "energy_total", "crease_error_max", "strain_max"]
    print(df[shown].to_string(index=False))
    print(f"{len(df)} points in {wall:.2f} s wall ({df['wall_s'].sum():.2f} s of work)")
    if not df.attrs["complete"]:
        print(f"interrupted: {len(df)} of {df.attrs['points']} points finished")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, (energy, error) = plt.subplots(1, 2, figsize=(10, 4))
    for material, rows in df[df["status"] == "ok"].groupby("paper.material"):
        rows = rows.sort_values("fold_percent")
        energy.plot(rows["fold_percent"], rows["energy_total"], "o-", label=str(material))
        error.plot(rows["fold_percent"], rows["crease_error_max"], "o-", label=str(material))
    energy.set(xlabel="fold percent", ylabel="final energy (J)", yscale="log")
    error.set(xlabel="fold percent", ylabel="largest crease angle error (°)")
    energy.legend()
    fig.suptitle("waterbomb base")
    fig.tight_layout()
    fig.savefig(args.out / "sweep_waterbomb.png", dpi=120)
    print(f"plot: {args.out / 'sweep_waterbomb.png'}")


if __name__ == "__main__":
    main()
