"""The headline performance figures of issue #15, gathered from results files into benchmarks/results/targets.json.

Nothing here is measured or typed in: every number is read from a results file that a benchmark script wrote
(the throughput rows of sph_throughput.py / sph_profile.py, the probe file of paper_run.py, the JSON of
batch_speed.py), and the file each came from is recorded beside it.

    python benchmarks/targets.py --throughput benchmarks/results/sph_gpu_h100.json \
        --paper-run benchmarks/results/paper_run_h100_dp0.8mm_probes.nc \
        --batch benchmarks/results/batch_speed_h100.json --out benchmarks/results/targets.json
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

TARGET_3D_PARTICLE_STEPS_PER_S = 3.5e8      # issue #15 item 1, at >= 5 M particles
TARGET_3D_MIN_PARTICLES = 5_000_000
TARGET_2D_PAPER_WALL_S = 300.0              # issue #15 item 2: 35 s of the 2D paper run in <= 5 min, one go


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
        data = json.loads(Path(p).read_text())
        for row in (data.get("runs", []) if isinstance(data, dict) else data):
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


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--throughput", nargs="*", default=[], help="throughput results JSON files (3D rows)")
    ap.add_argument("--paper-run", default=None, help="probe NetCDF written by benchmarks/paper_run.py")
    ap.add_argument("--batch", default=None, help="JSON written by benchmarks/batch_speed.py")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "targets.json"))
    a = ap.parse_args(argv)
    out = {"3d": best_3d(a.throughput), "2d_paper_run": paper_run(a.paper_run), "batch": batch(a.batch)}
    cards = sorted({v.get("device") or v.get("card") for v in out.values() if v})
    out = {"card": cards[0] if len(cards) == 1 else cards,
           "command": "python benchmarks/targets.py " + " ".join(argv if argv is not None else sys.argv[1:]), **out}
    from sloshing import outputs

    with outputs.replacing(a.out) as tmp:
        Path(tmp).write_text(json.dumps(out, indent=1) + "\n")
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
