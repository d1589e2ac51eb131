"""Print the fastest interaction set-up (steps/s) in sph_profile.py JSON files: "LANES" or, with --sums,
"LANES SUMS" (RunConfig.lane_sums), or, with --throughput-args D, the sph_throughput.py options for
dimension D ("--lanesD LANES --setD FIELD=VALUE ..."), or, with --sets, the fastest run's options as
paper_run.py / sph_profile.py arguments ("--lanes LANES --set FIELD=VALUE ..."). Prints lanes 1 (tiles) if
none ran.

    python benchmarks/pick_lanes.py prof_a.json [prof_b.json ...] [--sums | --sets | --throughput-args 3]
"""
import json
import sys

args = sys.argv[1:]
dim = None
if "--throughput-args" in args:
    i = args.index("--throughput-args")
    dim = args[i + 1]
    del args[i:i + 2]
files = [a for a in args if not a.startswith("--")]
rows = []
for f in files:
    try:
        rows += [r for r in json.load(open(f)) if "steps_per_s" in r]
    except (OSError, ValueError):
        pass
best = max(rows, key=lambda r: r["steps_per_s"]) if rows else {"lanes": 1}
over = dict(best.get("config_overrides", {}))
if dim is not None:
    if "nbr_layout" in best:
        over["nbr_layout"] = best["nbr_layout"]
    print(" ".join([f"--lanes{dim}d {best['lanes']}"] + [f"--set{dim}d {k}={v}" for k, v in over.items()]))
elif "--sets" in args:
    print(" ".join([f"--lanes {best['lanes']}"] + [f"--set {k}={v}" for k, v in over.items()]))
elif "--sums" in args:
    print(f"{best['lanes']} {over.get('lane_sums', best.get('lane_sums', 'tiles'))}")   # files before 2026-12-15: tiles
else:
    print(best["lanes"])
