"""CLI: ``python -m openfoam_cases run <scene> [options]`` and ``... case <scene> --case-dir DIR``.

Errors are one line on stderr with a non-zero exit (2: bad input, including an unusable
``--out`` or a ``--case-dir`` in use by another run; 3: OpenFOAM missing; 4: solver failed or
the result could not be written; 130: interrupted). Order of work: ``--out`` is checked first (``sloshing.outputs.check_target``:
a directory, a device such as ``/dev/full``, a fifo or an unwritable directory is refused
before anything runs), then every option and the scene are validated
(``case.plan_case``), then the run starts. An older ``--out`` is moved aside to
``<out>.previous`` when the run starts (``sloshing.outputs.replacing``), so a run that
fails, is interrupted or killed leaves no file at ``--out`` that looks complete and destroys
nothing; the new file replaces it atomically after success and ``.previous`` is removed.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m openfoam_cases", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("run", "case"):
        p = sub.add_parser(name, help="generate and run a case" if name == "run" else "only generate the case directory")
        p.add_argument("scene", help="scene name (data/scenes) or YAML path")
        p.add_argument("--dim", type=int, default=2, choices=(2, 3))
        p.add_argument("--cell-m", type=float, default=0.004, help="cell size (m)")
        p.add_argument("--end-time", type=float, default=None, help="end time (s); default: the scene's")
        p.add_argument("--threads", type=int, default=1, help="MPI ranks (1: serial)")
        p.add_argument("--solver", default="interFoam", choices=("interFoam", "interIsoFoam"))
        p.add_argument("--case-dir", default=None, help="case directory (default: temporary for run)")
        p.add_argument("--max-co", type=float, default=None, help="maxCo (default 0.5)")
        p.add_argument("--length-scale", type=float, default=None, help="case length unit per metre (default 1000 = mm)")
        p.add_argument("--mesh-layout", default=None, choices=("rows", "cgrid", "cgrid-fill", "hybrid"), help="mesh layout (default: CaseSettings.mesh_layout)")
        p.add_argument("--velocity-limit", type=float, default=None,
                       help="cap |U| at this speed (m/s), fvOption limitVelocity; 0: no cap (the default: "
                            "a cap also hides a real divergence, TIMINGS.md Run K)")
        p.add_argument("--settle-s", type=float, default=None, help="override the scene's settle time (s) before the motion")
        p.add_argument("--ramp-s", type=float, default=None, help="override the scene's amplitude ramp (s)")
        p.add_argument("--motion-dt", type=float, default=None,
                       help="sampling step (s) of the motion table (tabulated6DoFMotion; default: CaseSettings.motion_dt_s). "
                            "Runs that differ only in it are an ensemble of the reference's sensitivity to its input")
        p.add_argument("--quiet", action="store_true", help="no progress on stderr")
        if name == "run":
            p.add_argument("--out", required=True, help="probe NetCDF (sloshing.probes contract)")
    return ap


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    from sloshing import outputs
    from sloshing import probes as sprobes
    from sloshing import scene as sscene

    from . import case as ocase
    from . import mesh as omesh
    from . import probes as oprobes
    import importlib

    orun = importlib.import_module("openfoam_cases.run")  # the package's ``run`` attribute is the function

    extra = {}
    if args.max_co is not None:
        extra["max_co"] = args.max_co
    if args.length_scale is not None:
        extra["length_scale"] = args.length_scale
    if args.mesh_layout is not None:
        extra["mesh_layout"] = args.mesh_layout
    if args.motion_dt is not None:
        extra["motion_dt_s"] = args.motion_dt
    if args.velocity_limit is not None:
        extra["velocity_limit_m_s"] = None if args.velocity_limit == 0 else args.velocity_limit
    try:
        out = outputs.check_target(args.out) if args.cmd == "run" else None  # before any work
        if args.cmd == "case" and not args.case_dir:
            raise ocase.CaseError("case needs --case-dir")
        sc = sscene.load(args.scene)
        for opt, v in (("--settle-s", args.settle_s), ("--ramp-s", args.ramp_s)):
            if v is not None and not (math.isfinite(v) and v >= 0):
                raise ocase.CaseError(f"{opt} must be a finite number >= 0, got {v!r}")
        if args.settle_s is not None:
            sc = sc.with_overrides(settle_s=args.settle_s)
        if args.ramp_s is not None:
            sc = sc.with_overrides(motion=dataclasses.replace(sc.motion, ramp_s=args.ramp_s))
        cs = ocase.settings_with(None, dim=args.dim, cell_m=args.cell_m, end_time_s=args.end_time,
                                 threads=args.threads, solver=args.solver, **extra)
        ocase.plan_case(sc, cs)  # every input validated before anything is written or moved
        if args.cmd == "case":
            ocase.write_case(sc, args.case_dir, cs)
            print(args.case_dir)
            return 0
        with outputs.replacing(out) as tmp:
            ds = orun.run(sc, cell_m=args.cell_m, end_time_s=args.end_time, threads=args.threads,
                          case_dir=args.case_dir, dim=args.dim, solver=args.solver, progress=not args.quiet, **extra)
            sprobes.write(ds, tmp)
        print(str(out))
        return 0
    except (sscene.SceneError, ocase.CaseError, omesh.MeshError, outputs.OutputError, ValueError) as exc:
        print(f"error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except orun.OpenFOAMNotFoundError as exc:
        print(f"error: {_one_line(exc)}", file=sys.stderr)
        return 3
    except (orun.OpenFOAMError, oprobes.ProbeReadError, sprobes.ProbeContractError) as exc:
        print(f"error: {_one_line(exc)}", file=sys.stderr)
        return 4
    except OSError as exc:  # e.g. the disk filled up while the result was written
        print(f"error: {exc.filename or ''}{': ' if exc.filename else ''}{exc.strerror or _one_line(exc)}", file=sys.stderr)
        return 4
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130


def _one_line(exc: BaseException) -> str:
    s = str(exc)
    return s.splitlines()[0] if s else type(exc).__name__


if __name__ == "__main__":
    sys.exit(main())
