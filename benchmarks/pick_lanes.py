"""Print the fastest interaction set-up (steps/s) in sph_profile.py JSON files: "LANES" or, with --sums,
"LANES SUMS" (RunConfig.lane_sums). Prints 1 (tiles) if none ran.

    python benchmarks/pick_lanes.py prof_a.json [prof_b.json ...] [--sums]
"""
import json
import sys

files = [a for a in sys.argv[1:] if not a.startswith("--")]
rows = []
for f in files:
    try:
        rows += [r for r in json.load(open(f)) if "steps_per_s" in r]
    except (OSError, ValueError):
        pass
best = max(rows, key=lambda r: r["steps_per_s"]) if rows else {"lanes": 1}
sums = best.get("config_overrides", {}).get("lane_sums", "tiles")
print(f"{best['lanes']} {sums}" if "--sums" in sys.argv else best["lanes"])
