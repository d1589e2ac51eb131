"""``python -m sph batch <batch.yaml>``: the runs of a batch file side by side on one device (sph/batch.py).

Exit codes as ``python -m sph run``: 0 every run written; 1 a run blew up or a write failed (one line per
run: where and when; the other runs' files are written); 2 bad input (one line, before any run starts);
75 stopped at a run's wall limit with the restart files written (the same command again resumes); 130 interrupted (no file of an unfinished run). Every output path is checked before the batch starts; an
older file there is set aside as ``<out>.previous`` until its run's new file is written (sloshing.outputs).
"""
from __future__ import annotations

import contextlib
import io
import math
import sys
from pathlib import Path

from .batch import BatchJob, BatchResult, run_batch
from .solver import WallLimitReached
from .config import RunConfig

RUN_KEYS = ("scene", "out", "motion")


def _one_line(e: BaseException) -> str:
    return str(e).splitlines()[0] if str(e) else type(e).__name__


def load_batch(path: str, device: str | None = None) -> list[tuple[BatchJob, str]]:
    """(job, output path) for every run of a batch file; ValueError (one line, naming the run) on bad input."""
    import yaml

    from . import api

    try:
        text = Path(path).read_text()
    except OSError as e:
        raise ValueError(f"cannot read batch file {path}: {e.strerror or e}") from None
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise ValueError(f"batch file {path} is not YAML: {_one_line(e)}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("runs"), dict) or not doc["runs"]:
        raise ValueError(f"batch file {path}: needs a mapping 'runs:' of run name -> options")
    unknown = sorted(set(doc) - {"defaults", "runs"})
    if unknown:
        raise ValueError(f"batch file {path}: unknown key(s) {', '.join(unknown)} (allowed: defaults, runs)")
    defaults = doc.get("defaults") or {}
    if not isinstance(defaults, dict):
        raise ValueError(f"batch file {path}: 'defaults' must be a mapping of options")
    out, outs = [], {}
    for name, opts in doc["runs"].items():
        if not isinstance(opts, dict):
            raise ValueError(f"batch file {path}: run {name!r} must be a mapping of options")
        o = {**defaults, **opts}
        if device is not None:
            o["device"] = device
        for k in ("scene", "out"):
            if not o.get(k):
                raise ValueError(f"batch file {path}: run {name!r} has no {k!r}")
        options = {k: v for k, v in o.items() if k not in RUN_KEYS}
        for k, v in options.items():
            if isinstance(v, float) and not math.isfinite(v):
                raise ValueError(f"batch file {path}: run {name!r}: {k} must be a finite number, got {v}")
        try:
            cfg = RunConfig.flat(**options)
            cfg.validate()
        except (ValueError, TypeError) as e:
            raise ValueError(f"batch file {path}: run {name!r}: {_one_line(e)}") from None
        target = str(Path(o["out"]).resolve())
        if target in outs:
            raise ValueError(f"batch file {path}: runs {outs[target]!r} and {name!r} write the same file {o['out']}")
        outs[target] = name
        try:
            scene = api.load_scene(str(o["scene"]))
        except Exception as e:
            raise ValueError(f"batch file {path}: run {name!r}: cannot load scene {o['scene']!r}: {_one_line(e)}") \
                from None
        motion = None
        if o.get("motion"):
            from sloshing import motion as _motion

            try:
                motion = _motion.read_csv(o["motion"])
            except Exception as e:
                raise ValueError(f"batch file {path}: run {name!r}: {_one_line(e)}") from None
        out.append((BatchJob(name=str(name), scene=scene, config=cfg, motion=motion), str(o["out"])))
    return out


def execute(pairs: list[tuple[BatchJob, str]], progress: bool = True,
            on_written=None, stale_restart: str = "refuse", on_failed=None) -> list[BatchResult]:
    """Run the jobs and write each finished run's probe file through sloshing.outputs.replacing (an older file
    is set aside as <out>.previous at the start and removed once the new one is in place; a run that blows up
    writes nothing and its older file stays as <out>.previous). ``on_written(result, out)`` after each write,
    ``on_failed(result, out)`` as a run blows up (``result.partial``: its probes so far).
    Raises geometry.InputError / ValueError for bad input before any run starts."""
    from sloshing import outputs, probes

    for _, o in pairs:
        outputs.check_target(o)
    jobs = [j for j, _ in pairs]
    where = {j.name: o for j, o in pairs}
    targets = {}

    def done(r: BatchResult):
        target = targets.pop(r.job.name)
        if r.ok:
            try:
                probes.write(r.dataset, tmps[r.job.name])
            except OSError as e:
                r.error = f"writing {where[r.job.name]} failed after the run ({e.strerror or e})"
                with contextlib.redirect_stderr(io.StringIO()):
                    target.__exit__(type(e), e, e.__traceback__)
                return
            with contextlib.redirect_stderr(io.StringIO()):
                target.__exit__(None, None, None)
            if on_written is not None:
                on_written(r, where[r.job.name])
        else:
            note = io.StringIO()
            with contextlib.redirect_stderr(note):
                err = SystemError(r.error)
                target.__exit__(type(err), err, None)
            if note.getvalue():
                r.error += f"; the earlier file is kept as {outputs.previous_path(where[r.job.name])}"
            if on_failed is not None:
                on_failed(r, where[r.job.name])

    tmps = {}
    try:
        for j, o in pairs:
            t = outputs.replacing(o)
            tmps[j.name] = t.__enter__()
            targets[j.name] = t
        return run_batch(jobs, on_done=done, progress=progress, stale_restart=stale_restart)
    except BaseException as e:
        with contextlib.redirect_stderr(io.StringIO()):
            for t in list(targets.values()):
                t.__exit__(type(e), e, e.__traceback__)
        targets.clear()
        raise


def main_batch(args) -> int:
    import warp as wp

    from .cli import _NO_DRIVER, _native_stderr

    wp.config.log_level = wp.LOG_WARNING
    with _native_stderr(lambda line: line.strip() and not line.startswith(_NO_DRIVER)):
        wp.init()     # the no-driver note of Warp's CUDA probe is dropped; a batch on CUDA fails later if it matters
    from .geometry import InputError

    progress = not args.quiet
    try:
        pairs = load_batch(args.file, device=args.device)
        if args.quiet:      # otherwise each run keeps its own progress option (a batch file's progress: false)
            pairs = [(BatchJob(j.name, j.scene, j.config.replace(progress=False), j.motion), o) for j, o in pairs]
    except (InputError, ValueError) as e:
        print(f"sph: error: {_one_line(e)}", file=sys.stderr)
        return 2

    def written(r: BatchResult, o: str):
        print(r.solver.summary() + f", wrote {o}", file=sys.stderr, flush=True)

    try:
        results = execute(pairs, progress=progress, on_written=written)
    except (InputError, ValueError) as e:
        print(f"sph: error: {_one_line(e)}", file=sys.stderr)
        return 2
    except WallLimitReached as e:
        print(f"sph: {e}; no file written for the runs still going", file=sys.stderr)
        return 75
    except KeyboardInterrupt:
        print("sph: batch interrupted; no file written for the runs still going", file=sys.stderr)
        return 130
    bad = [r for r in results if not r.ok]
    where = {j.name: o for j, o in pairs}
    for r in bad:
        print(f"sph: run {r.job.name}: {r.error}; nothing written to {where[r.job.name]}", file=sys.stderr)
    print(f"sph: batch of {len(results)} run(s): {len(results) - len(bad)} written, {len(bad)} failed",
          file=sys.stderr)
    return 1 if bad else 0
