"""The 2D paper run (p25-sway-1.08hz-6.52mm, dp 0.8 mm, 35 s) within a wall-clock budget.

Runs the scene with the paper defaults and stops early if the wall budget would be exceeded (so
that a capped device session still returns data): it then writes the probes recorded so far to
`<out>.partial.nc` (attributes `complete = 0`, `sim_time_reached_s`; sloshing.probes.open refuses it
unless asked for partial data) and, with --checkpoint, a restart file that the next invocation resumes
from. The restart file carries the run's fingerprint (Solver.fingerprint): a file of another scene,
resolution or option is refused in one line naming the field. Both output paths are checked before the
run starts.

    python benchmarks/paper_run.py --device cuda --wall-budget 330 --out probes.nc
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

import warp as wp  # noqa: E402

wp.config.log_level = wp.LOG_WARNING
import sph  # noqa: E402
from overrides import parse_sets  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", default="p25-sway-1.08hz-6.52mm")
    ap.add_argument("--dim", type=int, default=2)
    ap.add_argument("--dp", type=float, default=0.8e-3)
    ap.add_argument("--device", default=None)
    ap.add_argument("--wall-budget", type=float, default=1e9)
    ap.add_argument("--lanes", type=int, default=None, help="threads per particle (default: solver's)")
    ap.add_argument("--lane-sums", default=None, choices=("tiles", "scratch"),
                    help="how lanes combine (RunConfig.lane_sums; default: the solver's)")
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                    help="any other RunConfig field, repeatable (benchmarks/overrides.py): --set skin_h=0.15")
    ap.add_argument("--checkpoint", default=None, help="npz: resume from it if present; written when the budget stops the run")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    extra = parse_sets(ap, a.set)
    import sloshing.probes
    from sloshing import outputs

    partial = os.path.splitext(a.out)[0] + ".partial.nc"
    for path in (a.out, partial) + ((a.checkpoint,) if a.checkpoint else ()):
        outputs.check_target(path)
    cfg = sph.RunConfig.flat(dim=a.dim, dp=a.dp, device=a.device, progress=True, lanes=a.lanes,
                        **({"lane_sums": a.lane_sums} if a.lane_sums else {}), **extra)
    t0 = time.perf_counter()
    s = sph.make_solver(a.scene, cfg)
    resumed = bool(a.checkpoint and os.path.exists(a.checkpoint))
    if resumed:
        s.load_checkpoint(a.checkpoint)
        print(f"[paper] resumed from {a.checkpoint} at t = {s.time_now():.4f} s", flush=True)
    print(f"[paper] {s.n} particles ({s.n_fluid} fluid), h = {s.h:.4e} m, c0 = {s.c0:.2f} m/s, "
          f"dt_nominal = {s.dt_nominal:.3e} s, setup {time.perf_counter() - t0:.1f} s", flush=True)
    t = s.time_now()
    step_s = 0.5
    t_prev = t
    while t < s.end_time - 1e-12:
        w0 = time.perf_counter()
        t = min(s.end_time, t + step_s)
        s.advance_to(t, progress=False)
        el = time.perf_counter() - t0
        rate = (s.time_now() - t_prev) / max(time.perf_counter() - w0, 1e-9)
        t_prev = s.time_now()
        print(f"[paper] t = {s.time_now():.3f} s  steps {s.steps_done()}  wall {el:.1f} s  "
              f"({rate:.3f} sim-s per wall-s, {s.n * s.steps_done() / max(s.wall_time, 1e-9):.3e} particle-steps/s)",
              flush=True)
        if el + step_s / rate > a.wall_budget:
            print(f"[paper] wall budget {a.wall_budget} s reached at t = {s.time_now():.3f} s", flush=True)
            if a.checkpoint:
                s.save_checkpoint(a.checkpoint)
                print(f"[paper] checkpoint {a.checkpoint} written; rerun to resume", flush=True)
            break
    done = s.time_now() >= s.end_time - 1e-9
    ds = sph.to_dataset(s, complete=done)
    ds.attrs["sim_time_reached_s"] = float(s.time_now())
    ds.attrs["end_time_requested_s"] = float(s.end_time)
    ds.attrs["resumed"] = int(resumed)
    out = a.out if done else partial          # never a partial file under the complete name
    sloshing.probes.write(ds, out)
    print(f"[paper] wrote {out}", flush=True)
    print(s.summary(), flush=True)


if __name__ == "__main__":
    from sph.geometry import InputError
    from sph.solver import SimulationError

    try:
        main()
    except (InputError, ValueError) as e:       # bad set-up or a foreign checkpoint: one line, exit 2, no output
        print(f"paper_run: error: {e}", file=sys.stderr)
        sys.exit(2)
    except SimulationError as e:                # blow-up: where and when, exit 1, no output
        print(f"paper_run: {e}", file=sys.stderr)
        sys.exit(1)
