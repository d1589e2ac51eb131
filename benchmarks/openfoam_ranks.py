"""interFoam wall time per simulated second against MPI ranks (issue #13 item 5), one results file per call.

Runs the same scene and motion at each (dim, cell size, ranks) of the grid, one after the other on this
machine, through ``openfoam_cases.run`` (the workflow's own case generator and runner), and records the
solver's wall time, its steps and the machine's load before and after each run (``os.getloadavg``: other
users' work shows up here, and a rank that must share its core waits at every halo exchange, so a number
taken on a loaded box says little about ranks). The motion starts at once (settle 0 s, ramp 1 s) so that the
sampled seconds are sloshing, not a tank at rest.

    python benchmarks/openfoam_ranks.py --scene p25-sway-1.08hz-6.52mm --end-time 3 \\
        --grid 2:0.004 --grid 3:0.010 --ranks 1 2 --out benchmarks/results/openfoam_ranks_cpu2.json
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def parse_grid(text: str) -> tuple[int, float]:
    """'DIM:CELL_M' -> (dim, cell_m); argparse error in one line otherwise."""
    try:
        d, c = text.split(":")
        dim, cell = int(d), float(c)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--grid wants DIM:CELL_M (e.g. 2:0.004), got {text!r}") from None
    if dim not in (2, 3) or not cell > 0:
        raise argparse.ArgumentTypeError(f"--grid: dim must be 2 or 3 and the cell size > 0, got {text!r}")
    return dim, cell


def measure(scene, dim: int, cell_m: float, ranks: int, end_time_s: float) -> dict:
    import openfoam_cases

    load0 = os.getloadavg()[0]
    t0 = time.perf_counter()
    ds = openfoam_cases.run(scene, cell_m=cell_m, end_time_s=end_time_s, threads=ranks, dim=dim, progress=False)
    elapsed = time.perf_counter() - t0
    a = ds.attrs
    sim = float(ds["time"].values[-1])
    return {"dim": dim, "cell_m": cell_m, "ranks": ranks, "cells": int(a["n_elements"]), "steps": int(a["n_steps"]),
            "sim_s": sim, "solver_wall_s": float(a["wall_time_s"]), "elapsed_s": round(elapsed, 2),
            "wall_s_per_sim_s": float(a["wall_time_s"]) / sim, "load1_before": load0,
            "load1_after": os.getloadavg()[0], "complete": int(a.get("complete", 1))}


def moving_now(scene):
    """The scene with its motion from t = 0 (settle 0 s) and a 1 s amplitude ramp."""
    import dataclasses

    return scene.with_overrides(settle_s=0.0).with_overrides(motion=dataclasses.replace(scene.motion, ramp_s=1.0))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="p25-sway-1.08hz-6.52mm")
    ap.add_argument("--end-time", type=float, default=3.0, help="simulated seconds per run [s]")
    ap.add_argument("--grid", type=parse_grid, action="append", required=True, help="DIM:CELL_M, repeatable")
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--out", required=True, help="results JSON")
    a = ap.parse_args(argv)
    if a.end_time <= 0 or any(r < 1 for r in a.ranks):
        ap.error("--end-time must be > 0 and every rank count >= 1")
    import sloshing.scene
    from sloshing.outputs import check_target, replacing

    try:
        check_target(a.out)
        scene = moving_now(sloshing.scene.load(a.scene))
    except Exception as e:
        print(f"openfoam_ranks: {e}", file=sys.stderr)
        return 2
    rows = []
    for dim, cell in a.grid:
        for r in a.ranks:
            row = measure(scene, dim, cell, r, a.end_time)
            rows.append(row)
            print(f"[openfoam_ranks] {dim}D {cell * 1e3:g} mm, {r} rank(s): {row['cells']} cells, {row['steps']} steps, "
                  f"{row['wall_s_per_sim_s']:.1f} wall s per simulated s (load {row['load1_before']:.2f} -> "
                  f"{row['load1_after']:.2f})", file=sys.stderr, flush=True)
    for dim, cell in a.grid:
        base = next((x for x in rows if x["dim"] == dim and x["cell_m"] == cell and x["ranks"] == 1), None)
        for x in rows:
            if base and x["dim"] == dim and x["cell_m"] == cell:
                x["speedup_vs_1_rank"] = base["wall_s_per_sim_s"] / x["wall_s_per_sim_s"]
    out = {"command": "python benchmarks/openfoam_ranks.py " + " ".join(argv if argv is not None else sys.argv[1:]),
           "scene": a.scene, "settle_s": 0.0, "ramp_s": 1.0, "cpu_count": os.cpu_count(),
           "machine": platform.processor() or platform.machine(), "utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
           "runs": rows}
    with replacing(a.out) as tmp:
        tmp.write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
