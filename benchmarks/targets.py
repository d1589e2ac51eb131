"""The headline performance figures of issue #15, gathered from results files into benchmarks/results/targets.json.

Nothing here is measured or typed in: every number is read from a results file that a benchmark script wrote
(the throughput rows of sph_throughput.py / sph_profile.py, the probe file of paper_run.py, the JSON of
batch_speed.py), and the file each came from is recorded beside it.

    python benchmarks/targets.py --throughput benchmarks/results/sph_gpu_h100.json \
        --paper-run benchmarks/results/paper_run_h100_dp0.8mm_probes.nc \
        --batch benchmarks/results/batch_speed_h100.json --out benchmarks/results/targets.json \\
        [--paper-3d benchmarks/results/sph_profile_3d_dp0.8mm_h200.json]
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

TARGET_3D_PARTICLE_STEPS_PER_S = 3.5e8      # issue #15 item 1, at >= 5 M particles
TARGET_3D_MIN_PARTICLES = 5_000_000
TARGET_2D_PAPER_WALL_S = 300.0              # issue #15 item 2: 35 s of the 2D paper run in <= 5 min, one go


def result_rows(path: str) -> list[dict]:
    """The rows of a benchmark results JSON: a list of rows, or a dict with them under "runs"."""
    data = json.loads(Path(path).read_text())
    return data.get("runs", []) if isinstance(data, dict) else data


def best_3d(paths: list[str]) -> dict | None:
    from sloshing import throughput

    if not paths:
        return None
    t = throughput.load(paths)
    t = t[(t["dim"] == 3) & (t["particles"] >= TARGET_3D_MIN_PARTICLES)]
    if not len(t):
        return None
    r = t.loc[t["particle_steps_per_s"].astype(float).idxmax()]
    raw = {}
    for p in paths:
        for row in result_rows(p):
            if Path(p).name == r["source"] and row.get("particles") == r["particles"] and \
                    row.get("particle_steps_per_s") == r["particle_steps_per_s"]:
                raw = row
    pss = float(r["particle_steps_per_s"])
    return {"device": r["device"], "particles": int(r["particles"]), "fluid": raw.get("fluid"),
            "particle_steps_per_s": pss, "after_sim_s": raw.get("sim_time_s"),
            "case": r["case"] if isinstance(r["case"], str) else raw.get("case", "box at rest"),
            "target_particle_steps_per_s": TARGET_3D_PARTICLE_STEPS_PER_S,
            "met": bool(pss >= TARGET_3D_PARTICLE_STEPS_PER_S), "source": r["source"]}


def paper_run(path: str | None) -> dict | None:
    import xarray as xr

    if not path:
        return None
    with xr.open_dataset(path) as ds:
        a = dict(ds.attrs)
    one_go = (not int(a["resumed"])) if "resumed" in a else None     # unknown for files before the attribute
    wall = float(a["wall_time_s"])
    return {"device": a.get("device_name", a["device"]), "sim_time_s": float(a.get("sim_time_reached_s", a.get("end_time_requested_s", 0))),
            "wall_s": round(wall, 1), "one_go": one_go, "steps": int(a["n_steps"]), "particles": int(a["n_elements"]),
            "complete": int(a.get("complete", 1)), "target_wall_s": TARGET_2D_PAPER_WALL_S,
            "met": bool(one_go is True and int(a.get("complete", 1)) and wall <= TARGET_2D_PAPER_WALL_S),
            "source": Path(path).name}


def batch(path: str | None) -> dict | None:
    """The batch row under issue #15's key names: wall_s_serial (the runs one after the other), wall_s_batched."""
    if not path:
        return None
    b = json.loads(Path(path).read_text())
    return {"card": b["card"], "runs": b["runs"], "sim_s_each": b["sim_s_each"],
            "wall_s_serial": b["one_after_the_other_s"], "wall_s_batched": b["batched_s"], "speedup": b["speedup"],
            "identical_answers": sum(bool(r["identical"]) for r in b["rows"]), "source": Path(path).name}


PAPER_3D_HOURS_30S = 347.0                  # T19 Sec. 5.1 (particles: Table 4): 3D single-phase, 10.5 M, 30 s, one GPU


def paper_3d(profile_path: str | None, run: dict | None) -> dict | None:
    """Issue #15 item 4: the paper's 3D case (p25 sway, dp 0.8 mm) from one sph_profile.py row, and the hours a 35 s
    run would take, projected as (steps of the 2D paper run at the same dp for 35 s) x sqrt(2/3) / (3D steps/s).
    sqrt(2/3) is the ratio of the smoothing lengths, h = coefh dp sqrt(2) in 2D and coefh dp sqrt(3) in 3D (T19
    Sec. 4), which the Courant-viscous bound dt_cv of eq. 18 is proportional to (the force bound goes as sqrt(h));
    measured on the p25 sway at dp 5 mm for 2.5 s, 3D took 51,992 steps and 2D 63,611 (ratio 0.817 against
    sqrt(2/3) = 0.816: dt_cv binds; docs/results/two-phase-short). A projection, not a run. ``run``: the
    2D paper run's row (:func:`paper_run`), None without one."""
    if not profile_path:
        return None
    rows = [r for r in result_rows(profile_path) if r.get("dim") == 3]
    if not rows:
        raise SystemExit(f"targets.py: {profile_path} has no 3D row")
    r = max(rows, key=lambda x: x["particle_steps_per_s"])
    out = {"device": r["device"], "dp_m": r["dp_m"], "particles": int(r["particles"]), "fluid": r.get("fluid"),
           "steps_per_s": r["steps_per_s"], "particle_steps_per_s": r["particle_steps_per_s"],
           "device_memory_high_bytes": r.get("device_memory_high_bytes"),
           "device_bytes_per_particle": r.get("device_bytes_per_particle"),
           "case": "p25 sway, first steps from rest", "source": Path(profile_path).name}
    if run and run["sim_time_s"] >= 35.0 - 1e-6:
        steps = run["steps"] * math.sqrt(2.0 / 3.0)
        hours = steps / r["steps_per_s"] / 3600.0
        out.update({"projected_steps_35s": int(round(steps)), "projected_wall_h_35s": round(hours, 1),
                    "paper_wall_h_30s": PAPER_3D_HOURS_30S,
                    "projected_wall_h_30s": round(hours * 30.0 / 35.0, 1), "steps_from": run["source"]})
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--throughput", nargs="*", default=[], help="throughput results JSON files (3D rows)")
    ap.add_argument("--paper-run", default=None, help="probe NetCDF written by benchmarks/paper_run.py")
    ap.add_argument("--batch", default=None, help="JSON written by benchmarks/batch_speed.py")
    ap.add_argument("--paper-3d", default=None, help="sph_profile.py JSON of the 3D paper case (dp 0.8 mm)")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "targets.json"))
    a = ap.parse_args(argv)
    for p in [*a.throughput, a.paper_run, a.batch, a.paper_3d]:
        if p is not None and not Path(p).is_file():
            ap.error(f"no results file {p}")
    try:
        run = paper_run(a.paper_run)
        out = {"3d": best_3d(a.throughput), "2d_paper_run": run, "batch": batch(a.batch),
               "3d_paper_case": paper_3d(a.paper_3d, run)}
    except (OSError, ValueError, KeyError, TypeError) as e:     # a file that is not the results file it should be
        sys.exit(f"targets.py: error: {type(e).__name__}: {e}")
    cards = sorted({v.get("device") or v.get("card") for v in out.values() if v})
    out = {"card": cards[0] if len(cards) == 1 else cards,
           "command": "python benchmarks/targets.py " + " ".join(argv if argv is not None else sys.argv[1:]), **out}
    from sloshing import outputs

    with outputs.replacing(a.out) as tmp:
        Path(tmp).write_text(json.dumps(out, indent=1) + "\n")
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
