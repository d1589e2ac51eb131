"""Command line: python -m sph run <scene> --dim 2|3 --dp <m> --end-time <s> [--device cpu|cuda] [--out probes.nc]

Exit codes: 0 ok; 1 blow-up (one line: time, step, where; no output file); 2 bad input.
"""
from __future__ import annotations

import argparse
import dataclasses
import os
import sys


def _parser():
    from .config import RunConfig

    d = RunConfig()
    ap = argparse.ArgumentParser(prog="python -m sph", description="Warp WCSPH sloshing solver")
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a scene and write the probe NetCDF")
    r.add_argument("scene", help="scene name in data/scenes/ or a path")
    r.add_argument("--dim", type=int, default=2, choices=(2, 3))
    r.add_argument("--dp", type=float, default=d.dp, help="particle spacing [m] (default 0.8e-3)")
    r.add_argument("--end-time", type=float, default=None, help="[s] (default: scene end time)")
    r.add_argument("--device", default=None, help="cpu | cuda | cuda:N")
    r.add_argument("--out", default="probes.nc")
    for f in dataclasses.fields(RunConfig):
        if f.name in ("dim", "dp", "end_time", "device", "progress"):
            continue
        flag = "--" + f.name.replace("_", "-")
        default = getattr(d, f.name)
        if isinstance(default, bool):
            r.add_argument(flag, type=lambda s: s.lower() in ("1", "true", "yes", "on"), default=default,
                           help=f"(default {default})")
        elif isinstance(default, (int, float)) and not isinstance(default, bool):
            r.add_argument(flag, type=type(default), default=default, help=f"(default {default})")
        else:
            r.add_argument(flag, default=default, help=f"(default {default})")
    r.add_argument("--quiet", action="store_true", help="no progress output")
    return ap


def main(argv=None) -> int:
    ap = _parser()
    try:
        args = ap.parse_args(argv)
    except SystemExit as e:
        return int(e.code) if e.code is not None else 2
    import warp as wp

    wp.config.log_level = wp.LOG_WARNING
    from . import api
    from .config import RunConfig
    from .geometry import InputError
    from .solver import SimulationError

    kw = {f.name: getattr(args, f.name) for f in dataclasses.fields(RunConfig)
          if f.name not in ("progress",) and hasattr(args, f.name)}
    kw["progress"] = not args.quiet
    try:
        for f in dataclasses.fields(RunConfig):          # optional numbers (default None) come as text
            num = {"int | None": int, "float | None": float}.get(str(f.type))
            v = kw.get(f.name)
            if num is not None and isinstance(v, str):
                try:
                    kw[f.name] = None if v.lower() == "none" else num(v)
                except ValueError:
                    raise ValueError(f"--{f.name.replace('_', '-')} expects a number or 'none', got {v!r}") from None
        cfg = RunConfig(**kw)
        cfg.validate()
        if args.end_time is not None and args.end_time < 0:
            raise InputError(f"negative end time {args.end_time}")
        try:
            scene = api.load_scene(args.scene)
        except Exception as e:
            raise InputError(f"cannot load scene {args.scene!r}: {e}") from e
        solver = api.make_solver(scene, cfg)
    except (InputError, ValueError) as e:
        print(f"sph: error: {e}", file=sys.stderr)
        return 2
    try:
        solver.run()
    except SimulationError as e:
        print(f"sph: {e}", file=sys.stderr)
        return 1
    import sloshing.probes

    ds = api.to_dataset(solver)
    out = os.path.abspath(args.out)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    sloshing.probes.write(ds, out)
    print(solver.summary() + f", wrote {args.out}", file=sys.stderr)
    return 0
