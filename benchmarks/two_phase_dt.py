"""Time step of the two-phase models against single phase on one scene (issue #12, docs/TWO_PHASE.md Sec. 4.3).

    python benchmarks/two_phase_dt.py [--scene p25-sway-1.08hz-6.52mm] [--dim 2] [--dp 0.005] [--end 1.0]
        [--mokos-end 0.05] [--device cpu] [--models single,riemann,mokos] [--out two_phase_dt.json]

Runs the scene from rest with single phase (coefh 0.95, coefsound 65: the Table 6 values, so that h and c_W are
the same in all three runs), riemann and mokos (air_isolated = "count"), and prints for each: particles, steps, simulated time, mean dt =
t / steps, the last step's dt, wall time, particle-steps/s and isolated-air events. mokos runs a shorter end time (its dt is ~7x
smaller). Numbers are per machine; compare them only within one invocation. The rate is measured after a warm-up
of the first 10 % of each run's simulated time (compilation, CUDA graph capture and the ramp's first steps left out);
`--out` writes every row as JSON with the device's name and the commit.
"""
from __future__ import annotations

import argparse
import json
import sys
import time

import warp as wp

import sph
from sloshing.probes import git_commit

WARMUP_FRACTION = 0.1


def one(scene: str, dim: int, dp: float, end: float, device: str, **kw) -> dict:
    """One run from rest to `end` [s]; rates over the part after the warm-up."""
    cfg = sph.RunConfig.flat(dim=dim, dp=dp, device=device, progress=False, end_time=end, **kw)
    s = sph.make_solver(scene, cfg)
    t0 = time.perf_counter()
    s.advance_to(WARMUP_FRACTION * end)
    wp.synchronize_device(s.device)
    t1, steps1 = time.perf_counter(), s.steps_done()
    s.advance_to(end)
    wp.synchronize_device(s.device)
    t2, steps = time.perf_counter(), s.steps_done()
    timed_steps, timed_wall = steps - steps1, max(t2 - t1, 1e-9)
    last_dt = float(s.state.dt.numpy()[0])     # 0 on CUDA: the graph's steps past the end time have dt = 0
    return dict(particles=s.n, fluid_particles=s.n_fluid, steps=steps, t=s.time_now(),
                mean_dt_us=1e6 * s.time_now() / max(steps, 1), last_dt_us=1e6 * last_dt if last_dt > 0 else None,
                wall_s=t2 - t0, timed_steps=timed_steps, timed_wall_s=timed_wall,
                wall_per_sim_s=timed_wall / max(s.time_now() - WARMUP_FRACTION * end, 1e-12),
                rate=s.n * timed_steps / timed_wall, fluid_rate=s.n_fluid * timed_steps / timed_wall,
                isolated=s.air_isolated_count())


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="p25-sway-1.08hz-6.52mm")
    ap.add_argument("--dp", type=float, default=0.005)
    ap.add_argument("--end", type=float, default=1.0)
    ap.add_argument("--mokos-end", type=float, default=0.05)
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--dim", type=int, choices=(2, 3), default=2)
    ap.add_argument("--models", default="single,riemann,mokos", help="comma-separated subset of single,riemann,mokos")
    ap.add_argument("--out", default="", help="results JSON (optional)")
    a = ap.parse_args(argv)
    if not (a.dp > 0 and a.end > 0 and a.mokos_end > 0):
        print("two_phase_dt: dp, end and mokos-end must be > 0", file=sys.stderr)
        return 2
    models = {"single": ("single phase (coefh 0.95, coefsound 65)", dict(coefh=0.95, coefsound=65.0, end=a.end)),
              "riemann": ("riemann", dict(phases=2, two_phase="riemann", air_isolated="count", end=a.end)),
              "mokos": ("mokos", dict(phases=2, two_phase="mokos", air_isolated="count", end=a.mokos_end))}
    chosen = [m.strip() for m in a.models.split(",") if m.strip()]
    unknown = [m for m in chosen if m not in models]
    if unknown or not chosen:
        print(f"two_phase_dt: unknown model(s) {unknown or a.models!r}; choose from {', '.join(models)}", file=sys.stderr)
        return 2
    card = wp.get_device(a.device).name
    print(f"{a.scene}, {a.dim}D, dp {a.dp} m, device {a.device} ({card})")
    rows = []
    for key in chosen:
        name, kw = models[key]
        kw = dict(kw)
        end = kw.pop("end")
        r = one(a.scene, a.dim, a.dp, end, a.device, **kw)
        rows.append(dict(model=key, label=name, **r))
        print(f"  {name:40s} {r['particles']:8d} particles ({r['fluid_particles']} fluid) {r['steps']:8d} steps "
              f"t {r['t']:.4f} s  mean dt {r['mean_dt_us']:8.3f} us  last dt {r['last_dt_us']:8.3f} us  "
              f"wall {r['wall_s']:7.1f} s  {r['rate']:.3e} particle-steps/s ({r['fluid_rate']:.3e} fluid)  "
              f"{r['wall_per_sim_s']:.1f} s wall per simulated s  isolated-air events {r['isolated']}", flush=True)
        if a.out:   # rewritten after each model, so a run cut short keeps what it measured
            with open(a.out, "w") as f:
                json.dump(dict(benchmark="two_phase_dt", scene=a.scene, dim=a.dim, dp_m=a.dp, device=a.device,
                               card=card, commit=git_commit(), warmup_fraction=WARMUP_FRACTION,
                               complete=len(rows) == len(chosen), runs=rows), f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
