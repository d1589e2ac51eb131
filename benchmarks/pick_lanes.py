"""Print the lane width with the most steps/s in a sph_profile.py JSON file (1 if none ran)."""
import json
import sys

rows = [r for r in json.load(open(sys.argv[1])) if "steps_per_s" in r]
print(max(rows, key=lambda r: r["steps_per_s"])["lanes"] if rows else 1)
