"""Per-stage cost of one SPH step on the current device, and the interaction kernel's lane width.

Not a test. For each `--lanes` value it builds the solver on the scene, runs a warm-up chunk, then
times (a) whole steps as the solver issues them (CUDA graphs) and (b) each stage alone: the stage
is launched `--reps` times inside one CUDA graph (eager launches on the CPU), so that the figure
is the stage's device time plus its graph-node overhead, not Python launch latency (Solver.profile).
Writes JSON.

    python benchmarks/sph_profile.py --device cuda --dim 2 --dp 0.8e-3 --lanes 1,4,8,16,32 --out prof2d.json
"""
from __future__ import annotations

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

import warp as wp  # noqa: E402

wp.config.log_level = wp.LOG_WARNING
import sph  # noqa: E402
from overrides import parse_sets  # noqa: E402


def device_memory(dev, n: int) -> dict:
    """The CUDA memory pool's high-water mark over the process (bytes) and per particle (bytes); {} on the CPU or
    where the device has no memory pool (warp.get_mempool_used_mem_high)."""
    if not dev.is_cuda:
        return {}
    try:
        high = int(wp.get_mempool_used_mem_high(dev))
    except (RuntimeError, ValueError):
        return {}
    return {"device_memory_high_bytes": high, "device_bytes_per_particle": round(high / n, 1)}


def kernel_times(s, steps: int) -> dict:
    """Device time of each kernel, memset and copy of `steps` eager steps, per step [us], largest first: CUDA
    events around every activity (wp.timing_begin, Warp 1.19), so a stage's kernels show one by one (the whole-step
    figure above is a graph's; launch latency is not in these). Runs whole rebuild periods, so that the list
    rebuild's share is per step as in a run. {} on the CPU."""
    if not s.device.is_cuda:
        return {}
    every = s.rebuild_every or 10
    steps = max(every, steps - steps % every)
    s._step(0)                          # eager module use before timing
    wp.synchronize_device(s.device)
    wp.timing_begin(cuda_filter=wp.TIMING_ALL)
    for k in range(steps):
        s._step(k)
    results = wp.timing_end()
    per = {}
    for r in results:
        name = r.name.split("kernel ")[-1]
        per[name] = per.get(name, 0.0) + r.elapsed * 1e3 / steps     # elapsed [ms]
    return {k: round(v, 3) for k, v in sorted(per.items(), key=lambda kv: -kv[1])}


def profile(scene, dim, dp, lanes, device, steps, reps, coefh, boundary="dbc", skin_h=None, rebuild=None, extra=None,
            kernel_steps=0):
    extra = dict(extra or {})
    extra.update({k: v for k, v in (("skin_h", skin_h), ("rebuild", rebuild)) if v is not None})
    cfg = sph.RunConfig.flat(dim=dim, dp=dp, coefh=coefh, device=device, progress=False, lanes=lanes,
                             boundary=boundary, **extra)
    s = sph.make_solver(scene, cfg)
    s.run_steps(1)
    s.run_steps(steps // 5)            # warm-up: graph capture, sort
    before = s.steps_done()
    wall = s.run_steps(steps)
    done = s.steps_done() - before
    dev = s.device
    stage_us = s.profile(reps)         # the solver's public hook; the state moves a little, s is discarded after
    kernel_us = kernel_times(s, kernel_steps) if kernel_steps else {}
    return dict(**device_memory(dev, s.n), scene=scene, dim=dim, dp_m=dp, coefh=cfg.resolved().physics.coefh,
                boundary=boundary, lanes=s.lanes,
                lane_sums=cfg.tuning.lane_sums, skin_h=s.skin_h,
                nbr_layout="columns" if s.model.params.nbr_transposed else "rows", config_overrides=extra,
                rebuild_every=s.rebuild_every, particles=s.n, fluid=s.n_fluid,
                max_neighbours=s.max_nbr, device=dev.name if dev.is_cuda else "cpu", warp_version=wp.__version__,
                solver_version=sph.__version__, steps=done, wall_s=round(wall, 4), steps_per_s=round(done / wall, 1),
                us_per_step=round(wall / done * 1e6, 2), particle_steps_per_s=s.n * done / wall,
                fluid_particle_steps_per_s=s.n_fluid * done / wall, stage_us=stage_us,
                **({"kernel_us_per_step": kernel_us} if kernel_us else {}))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", default="p25-sway-1.08hz-6.52mm")
    ap.add_argument("--dim", type=int, default=2)
    ap.add_argument("--dp", type=float, default=0.8e-3)
    ap.add_argument("--coefh", type=float, default=None, help="default: the config's (Table 3's 1.2; 0.95 with phases=2)")
    ap.add_argument("--lanes", default="1,4,8,16,32", help="lane widths to profile (4 is the CUDA default)")
    ap.add_argument("--device", default=None)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--reps", type=int, default=50)
    ap.add_argument("--boundary", default="dbc", choices=("dbc", "mdbc"))
    ap.add_argument("--skin-h", type=float, default=None, help="Verlet skin in h (default: solver's)")
    ap.add_argument("--rebuild", default=None, help="list rebuild interval (default: solver's)")
    ap.add_argument("--layout", default=None, choices=("auto", "rows", "columns"), help="neighbour-list layout")
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                    help="any other RunConfig field (number or word), repeatable: --set grid_cell_factor=0.5")
    ap.add_argument("--kernel-steps", type=int, default=0,
                    help="also time each kernel over this many eager steps (CUDA events; kernel_us_per_step)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    extra = {"nbr_layout": a.layout} if a.layout else {}
    extra.update(parse_sets(ap, a.set))
    rows = []
    for ln in [int(x) for x in a.lanes.split(",") if x]:
        try:
            row = profile(a.scene, a.dim, a.dp, ln, a.device, a.steps, a.reps, a.coefh, a.boundary, a.skin_h, a.rebuild,
                          extra, a.kernel_steps)
        except Exception as e:          # record and go on: one failing variant must not lose the others
            row = dict(dim=a.dim, dp_m=a.dp, lanes=ln, error=f"{type(e).__name__}: {str(e)[:300]}")
        rows.append(row)
        print(json.dumps(row), flush=True)
        with open(a.out, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
