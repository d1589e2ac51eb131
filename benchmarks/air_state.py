"""Where a two-phase run's air pressure sits: the air particles of restart files (sph/solver.py Solver.save_restart)
by their distance from the nearest wall particle and the nearest water particle (docs/TWO_PHASE.md Sec. 6.6).

Not a test. For each file: the time, the air's stored gauge pressure (the mechanical EOS part; mokos' includes its
cohesion part a' rho^2, 771 Pa at p25) as mean and 5-95 % range, its mean in bins of nearest-wall distance, next to the
water and in the bulk (farther than 2 dp from both), and the air particles closer than half a spacing to a wall
particle (inside the wall's layer), and the air's smallest and 1st-percentile distances to water (in dp: a gap
at the interface). A pressure that is the same near walls, next to the water and in the bulk is a
level of the whole air, not a layer at a wall. Reads .npz or .npz.xz.

    python benchmarks/air_state.py results/interior/sph/sph-5mm-riemann-self/restart.npz [more.npz ...]
"""
from __future__ import annotations

import io
import json
import lzma
import sys

import numpy as np
from scipy.spatial import cKDTree

BINS_DP = ((0.0, 0.5), (0.5, 0.8), (0.8, 1.2), (1.2, 2.0), (2.0, np.inf))


def load(path: str):
    """The restart arrays of one file (.npz or .npz.xz)."""
    if path.endswith(".xz"):
        with lzma.open(path) as f:
            return np.load(io.BytesIO(f.read()), allow_pickle=False)
    return np.load(path, allow_pickle=False)


def air_state(z) -> dict:
    """The numbers of the module docstring for one restart file's arrays."""
    dp = float(json.loads(str(z["fingerprint"]))["config.dp"])
    dims = [0, 1, 2] if np.ptp(z["pos"][:, 1]) > 0 else [0, 2]
    pos, kind, mat, prs = z["pos"][:, dims], z["kind"], z["mat"], z["prs"].astype(float)
    air, wall, water = (kind == 0) & (mat == 1), kind == 1, (kind == 0) & (mat == 0)
    d_wall = cKDTree(pos[wall]).query(pos[air])[0] / dp
    d_water = cKDTree(pos[water]).query(pos[air])[0] / dp
    p = prs[air]
    out = {"time_s": float(z["time"][0]), "dp_m": dp, "air_particles": int(air.sum()),
           "p_mean_pa": float(p.mean()), "p_5_95_pa": [float(v) for v in np.percentile(p, [5, 95])],
           "inside_wall_layer": int(np.sum(d_wall < 0.5)),
           "nearest_water_dp_min_1pct": [float(d_water.min()), float(np.percentile(d_water, 1))],
           "p_next_to_water_pa": float(p[d_water < 1.2].mean()) if np.any(d_water < 1.2) else None,
           "p_bulk_pa": float(p[(d_wall > 2) & (d_water > 2)].mean())}
    out["p_by_wall_distance_dp"] = {f"{lo}-{hi}": (int(m.sum()), float(p[m].mean()))
                                    for lo, hi in BINS_DP for m in [(d_wall >= lo) & (d_wall < hi)] if m.any()}
    return out


def main(argv=None):
    paths = (argv if argv is not None else sys.argv[1:])
    if not paths:
        sys.exit("air_state: give one or more restart files (.npz or .npz.xz)")
    for path in paths:
        try:
            row = air_state(load(path))
        except (OSError, KeyError, ValueError) as e:
            sys.exit(f"air_state: {path}: not a two-phase restart file ({type(e).__name__}: {e})")
        print(json.dumps({"file": path, **row}))


if __name__ == "__main__":
    main()
