"""Summarise a 'bar' or 'trees' call of benchmarks/gpu_session.sh (a baseline tree against other trees, same card,
same call): steps/s of whole captured steps and the main stage times, per tree and case (2d, 3d, 2p: 2D two-phase),
and each tree's ratio to base (ratio_<tree>_over_base).

    python benchmarks/bar_summary.py benchmarks/results/redesign_bar_h200 --out benchmarks/results/redesign_bar_h200.json

Prints a markdown table; writes the numbers (JSON) for the README.
"""
import argparse
import glob
import json
import os
import statistics

STAGES = ("interact (with dt bound)", "list_rebuild")
OLD_NAMES = {"list_rebuild": ("list_rebuild (cell list + build_lists)", "list_rebuild (HashGrid.build + build_lists)")}


def stage(r: dict, name: str) -> float:
    """One stage's microseconds of a profile row, under its current or an earlier name (wp.HashGrid until
    2026-12-22, sph/cells.py since)."""
    for key in (name, *OLD_NAMES.get(name, ())):
        if key in r["stage_us"]:
            return r["stage_us"][key]
    raise KeyError(f"profile row has no stage {name!r}: {sorted(r['stage_us'])}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", help="the profile JSONs of one call: {base,new}_{2d,3d}_<rep>.json")
    ap.add_argument("--trees", default=None, help="tree order, comma-separated (default: base, then by name)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    rows = {}
    for f in sorted(glob.glob(os.path.join(a.folder, "*.json"))):
        tree, dim, _ = os.path.basename(f)[:-5].split("_")
        r = json.load(open(f))[0]
        rows.setdefault((tree, dim), []).append(r)
    if not rows:
        raise SystemExit(f"bar_summary: no profile JSONs in {a.folder}")
    out = {"device": None, "cases": {}}
    print("| case | tree | particles | steps/s (each rep) | particle-steps/s | interaction us | list build us |")
    print("|---|---|---|---|---|---|---|")
    names = sorted({t for t, _ in rows}, key=lambda t: (t != "base", t))
    if a.trees:
        names = a.trees.split(",")
    for dim in ("2d", "3d", "2p"):
        case = {}
        for tree in names:
            rs = rows.get((tree, dim), [])
            if not rs:
                continue
            out["device"] = rs[0]["device"]
            sps = [r["steps_per_s"] for r in rs]
            case[tree] = dict(particles=rs[0]["particles"], fluid=rs[0]["fluid"], steps_per_s=sps,
                              particle_steps_per_s=statistics.mean(r["particle_steps_per_s"] for r in rs),
                              stage_us={s: statistics.mean(stage(r, s) for r in rs) for s in STAGES},
                              solver_version=rs[0].get("solver_version", "0.1.0"))
            c = case[tree]
            print(f"| {dim} | {tree} | {c['particles']:,} | {' / '.join(f'{v:g}' for v in sps)} | "
                  f"{c['particle_steps_per_s']:.3e} | {c['stage_us'][STAGES[0]]:.1f} | {c['stage_us'][STAGES[1]]:.1f} |")
        for tree in names:
            if tree != "base" and "base" in case and tree in case:
                r = statistics.mean(case[tree]["steps_per_s"]) / statistics.mean(case["base"]["steps_per_s"])
                case[f"ratio_{tree}_over_base"] = r
                print(f"| {dim} | {tree} / base | | {r:.3f} | | | |")
        if case:
            out["cases"][dim] = case
    with open(a.out, "w") as f:
        json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
