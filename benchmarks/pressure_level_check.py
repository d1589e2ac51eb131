"""How much a wet pRefPoint moved an interFoam run's gauges (openfoam_cases/case.py, "Pressure reference").

For a finished case whose controlDict had extra ``probes`` (``p``, ``alpha.water``) at pRefPoint and other points
of the top cell row (a case written since 2026-12-22 has them as ``pressureLevel``; an older one can be given
them by hand before its run, as the 2026-12-22 p50 diagnosis did with ``refPoint``): reads the run's probe file,
applies ``openfoam_cases.probes.level_offset_pa`` and writes the corrected probe file and a JSON summary
(how often pRefPoint was wet, the largest offset and when, each gauge's extremes before and after).

    python benchmarks/pressure_level_check.py --case-dir CASE --probes raw.nc --function-object refPoint \\
        --out corrected.nc --json summary.json
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))


def main(argv=None):
    from openfoam_cases import case as ocase
    from openfoam_cases import probes as oprobes
    from sloshing import outputs, probes

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case-dir", required=True)
    ap.add_argument("--probes", required=True, help="the run's probe file (as run.to_dataset wrote it)")
    ap.add_argument("--function-object", default="pressureLevel", help="the probes function object, pRefPoint first")
    ap.add_argument("--out", required=True, help="corrected probe file")
    ap.add_argument("--json", required=True, help="summary")
    a = ap.parse_args(argv)
    for target in (a.out, a.json):
        outputs.check_target(target)
    meta = ocase.load_meta(a.case_dir)
    ds = probes.open(a.probes)
    if "pressure_level_offset_pa" in ds:
        sys.exit(f"pressure_level_check: {a.probes} is corrected already (pressure_level_offset_pa)")
    t = ds["time"].values
    off, src, n_points = oprobes.case_level_offset_pa(a.case_dir, meta, t, name=a.function_object)
    out = ds.copy()
    out["pressure"] = ds["pressure"] + off[:, None]
    out["pressure_level_offset_pa"] = ("time", off, {"units": "Pa", "long_name": "added to every gauge "
                                       "(openfoam_cases.probes.level_offset_pa; benchmarks/pressure_level_check.py)"})
    out.attrs["pressure_level"] = (f"corrected by benchmarks/pressure_level_check.py from function object "
                                   f"{a.function_object} ({n_points} points, pRefPoint first)")
    probes.write(out, a.out)
    i = int(np.argmax(np.abs(off)))
    summary = {
        "case_dir": str(Path(a.case_dir).resolve()), "probes": a.probes, "function_object": a.function_object,
        "points": n_points, "dry_alpha": oprobes.LEVEL_DRY_ALPHA, "samples": int(len(t)),
        "pref_wet_fraction": float(np.mean(src != 0)),
        "max_abs_offset_pa": float(abs(off[i])), "max_abs_offset_at_s": float(t[i]),
        "gauges": {str(g): {"raw_min_pa": float(ds["pressure"].sel(probe=g).min()),
                            "raw_max_pa": float(ds["pressure"].sel(probe=g).max()),
                            "corrected_min_pa": float(out["pressure"].sel(probe=g).min()),
                            "corrected_max_pa": float(out["pressure"].sel(probe=g).max())}
                   for g in ds["probe"].values},
        "command": "python benchmarks/pressure_level_check.py " + " ".join(argv if argv is not None else sys.argv[1:]),
    }
    with outputs.replacing(a.json) as tmp:
        Path(tmp).write_text(json.dumps(summary, indent=1) + "\n")
    print(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
