"""Solver throughput records (particle-steps per second) from the benchmark results files.

The benchmark scripts (`benchmarks/sph_throughput.py`, `benchmarks/paper_run.py`, the GPU session)
write JSON files under `benchmarks/results/`: either a list of rows, or an object whose "runs" list
holds them. Each row names its device, dimension, particle count and particle-steps/s; this module
gathers them into one table for the report, with the file each came from.

Published figures of other codes (``benchmarks/published/*.json``, each row with ``published: true``, the
``code`` and the card it ran on) load the same way; the table marks them (column ``published``) and the
figure draws them apart, labelled with their code and source, never as our measurements.
"""
from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

REQUIRED = ("device", "dim", "particles", "particle_steps_per_s")
COLUMNS = ["source", "device", "dim", "particles", "particle_steps_per_s", "steps_per_s", "lanes", "setup", "case", "dp_m",
           "code", "published"]


class ThroughputFileError(ValueError):
    """A benchmark results file that is not a list of throughput rows."""


def _read_json(path: Path):
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise ThroughputFileError(f"{path}: not readable JSON ({e})") from e


def _rows(path: Path) -> list[dict]:
    data = _read_json(path)
    rows = data.get("runs") if isinstance(data, dict) else data
    if not isinstance(rows, list):
        raise ThroughputFileError(f"{path}: expected a list of rows or an object with a 'runs' list")
    out = []
    for k, row in enumerate(rows):
        if not isinstance(row, dict) or "error" in row:
            continue                      # a variant that failed on the device: recorded, not a throughput
        missing = [c for c in REQUIRED if c not in row]
        if missing:
            raise ThroughputFileError(f"{path}: row {k} lacks {', '.join(missing)}")
        if not float(row["particle_steps_per_s"]) > 0 or int(row["particles"]) <= 0:
            raise ThroughputFileError(f"{path}: row {k} has a non-positive particle count or throughput")
        out.append({"source": path.name, **row})
    return out


def load(paths: list[str | Path]) -> pd.DataFrame:
    """All throughput rows of `paths` (files without one are an error), the columns of COLUMNS first."""
    rows = [r for p in paths for r in _rows(Path(p))]
    table = pd.DataFrame(rows)
    for c in COLUMNS:
        if c not in table.columns:
            table[c] = pd.NA
    table["published"] = table["published"].fillna(False).astype(bool)
    table["code"] = table["code"].where(table["published"], "this solver (sph-warp)")
    table["dim"] = table["dim"].astype(int)
    table["particles"] = table["particles"].astype(int)
    table = table.sort_values(["device", "dim", "particles", "source"], kind="stable").reset_index(drop=True)
    return table[COLUMNS]


OPENFOAM_REQUIRED = ("dim", "cell_m", "cells", "ranks", "steps", "sim_s", "wall_s_per_sim_s")
OPENFOAM_COLUMNS = ["source", "machine", "cpu_count", "utc", "dim", "cell_m", "cells", "ranks", "steps", "sim_s",
                    "wall_s_per_sim_s", "speedup_vs_1_rank", "load1_before", "load1_after"]


def load_openfoam_cost(paths: list[str | Path]) -> pd.DataFrame:
    """interFoam wall time per simulated second against MPI ranks, one row per run of the results files that
    ``benchmarks/openfoam_ranks.py`` writes (an object with the machine and a "runs" list), with the file each came
    from; ThroughputFileError (one line) for a file that is not one."""
    rows = []
    for p in map(Path, paths):
        data = _read_json(p)
        if not isinstance(data, dict) or not isinstance(data.get("runs"), list):
            raise ThroughputFileError(f"{p}: expected an object with a 'runs' list (benchmarks/openfoam_ranks.py)")
        for k, row in enumerate(data["runs"]):
            missing = [c for c in OPENFOAM_REQUIRED if not isinstance(row, dict) or c not in row]
            if missing:
                raise ThroughputFileError(f"{p}: row {k} lacks {', '.join(missing)}")
            if not float(row["wall_s_per_sim_s"]) > 0 or int(row["ranks"]) < 1:
                raise ThroughputFileError(f"{p}: row {k} has a non-positive cost or rank count")
            rows.append({"source": p.name, "machine": data.get("machine"), "cpu_count": data.get("cpu_count"),
                         "utc": data.get("utc"), **row})
    table = pd.DataFrame(rows, columns=OPENFOAM_COLUMNS) if rows else pd.DataFrame(columns=OPENFOAM_COLUMNS)
    return table.reindex(columns=OPENFOAM_COLUMNS)
