"""Run status records and the stability table (issue #13 item 4).

Every solver adapter writes a small JSON record, ``status.json`` beside its ``probes.nc``
(:func:`status_path`), when a run starts (state ``running``), when it ends (``complete``) and
when it stops early (``diverged``, ``failed``, ``interrupted``): the case, the solver, the
resolution, whether it reached its end time, steps, wall time, device, and for a stop the
one-line error with the simulated time and step where it happened. The record is not a
Snakemake output, so it survives a failed job. :func:`gather` turns the records of a
campaign's runs into the stability table (``results/<campaign>/stability.csv``),
:func:`check` fails when any run did not reach its end.

Use around a solver call::

    with status.recording(status_path(out), run=name, solver="openfoam", scene=s.name, dim=2,
                          resolution_m=0.004, end_time_s=s.end_time_s, record_divergence=True,
                          is_divergence=lambda e: isinstance(e, MyDivergedError)) as rec:
        ds = solve(...)
        rec.from_dataset(ds)          # steps, wall time, device, time reached, set-aside particles
    if rec.diverged:                  # only with record_divergence: the error was recorded, not raised
        ...write the partial probes (complete = 0) so that the job succeeds...

Without ``record_divergence`` (or for an error that is not a divergence) the error is recorded
and re-raised: the job fails as before.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import re
import time
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Callable

import jsonschema
import pandas as pd

from sloshing import outputs

__all__ = ["STATUS_NAME", "RunStatus", "StatusError", "StabilityError", "status_path", "write_status", "read_status",
           "recording", "record_outcome", "gather", "stability_table", "check", "variant_of", "where_when", "stop_of"]

STATUS_NAME = "status.json"
STATES = ("running", "complete", "diverged", "failed", "interrupted")


class StatusError(ValueError):
    """A status record that is missing, unreadable or inconsistent with its probe file (one line)."""


class StabilityError(RuntimeError):
    """At least one run of a campaign did not reach its end time (one line naming them)."""


@dataclass
class RunStatus:
    """One run's status record. Times in s (simulated unless ``wall``), lengths in m."""

    run: str
    solver: str  # openfoam | sph (the workflow's engine)
    scene: str
    dim: int
    resolution_m: float  # cell size (openfoam) or particle spacing dp (sph)
    end_time_s: float  # the end time the run was asked for
    variant: str = ""  # what else sets the run apart (e.g. "boundary=mdbc", "mesh_layout=cgrid")
    state: str = "running"
    reached_end: bool = False
    t_reached_s: float | None = None  # last simulated time with a probe sample (or named in the error)
    n_steps: int | None = None  # time steps taken (up to the stop)
    wall_time_s: float | None = None  # solver wall time (the probe file's, else the adapter's clock)
    device: str = ""
    n_elements: int | None = None  # cells or particles
    set_aside_particles: int | None = None  # SPH: stray particles set aside (probe attribute), else None
    set_aside_first: str = ""  # SPH: where, when and why the first was set aside (probe attribute)
    skin_overruns: int | None = None  # SPH: neighbour lists rebuilt early after a skin overrun (probe attribute)
    # interFoam with a velocity cap (openfoam_cases: CaseSettings.velocity_limit_m_s; probe attributes): the share
    # of time steps the cap acted in, and its longest unbroken hold (simulated s)
    velocity_cap_step_share: float | None = None
    velocity_cap_longest_hold_s: float | None = None
    error: str = ""  # one line: why it stopped (with where and when, as the solver said it)
    t_stop_s: float | None = None  # simulated time of the stop named in the error
    step_stop: int | None = None  # step of the stop named in the error
    started_utc: str = ""
    finished_utc: str = ""
    extra: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        return asdict(self)


_NUM = {"type": ["number", "null"]}
_INT = {"type": ["integer", "null"], "minimum": 0}
SCHEMA = {
    "type": "object",
    "required": ["run", "solver", "scene", "dim", "resolution_m", "end_time_s", "state", "reached_end"],
    "additionalProperties": False,
    "properties": {
        "run": {"type": "string", "minLength": 1}, "solver": {"type": "string", "minLength": 1},
        "scene": {"type": "string"}, "dim": {"enum": [2, 3]},
        "resolution_m": {"type": "number", "exclusiveMinimum": 0}, "end_time_s": {"type": "number", "exclusiveMinimum": 0},
        "variant": {"type": "string"}, "state": {"enum": list(STATES)}, "reached_end": {"type": "boolean"},
        "t_reached_s": _NUM, "n_steps": _INT, "wall_time_s": _NUM, "device": {"type": "string"}, "n_elements": _INT,
        "set_aside_particles": _INT, "set_aside_first": {"type": "string"}, "skin_overruns": _INT,
        "velocity_cap_step_share": _NUM, "velocity_cap_longest_hold_s": _NUM, "error": {"type": "string"}, "t_stop_s": _NUM, "step_stop": _INT,
        "started_utc": {"type": "string"}, "finished_utc": {"type": "string"}, "extra": {"type": "object"},
    },
}


def status_path(probes_path: str | Path) -> Path:
    """The status record of a run: ``status.json`` in the directory of its ``probes.nc``."""
    return Path(probes_path).with_name(STATUS_NAME)


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def _finite_or_none(v):
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else None


def write_status(path: str | Path, status: RunStatus | None = None, **fields_) -> Path:
    """Write a record atomically (``sloshing.outputs.replacing``): ``status`` or the fields of a
    :class:`RunStatus`. It is checked against :data:`SCHEMA` first (``StatusError``, one line)."""
    st = status if status is not None else RunStatus(**fields_)
    doc = st.as_dict()
    for k in ("t_reached_s", "wall_time_s", "t_stop_s"):
        doc[k] = _finite_or_none(doc[k])
    try:
        jsonschema.validate(doc, SCHEMA)
    except jsonschema.ValidationError as exc:
        raise StatusError(f"status record for {path}: {exc.message}") from None
    outputs.check_target(path)
    with outputs.replacing(path) as tmp:
        tmp.write_text(json.dumps(doc, indent=1) + "\n")
    return Path(path)


def read_status(path: str | Path) -> RunStatus:
    """Read and check a record; ``StatusError`` (one line naming the file) when missing or malformed."""
    p = Path(path)
    if not p.is_file():
        raise StatusError(f"no status record {p} (the run was made before status records, or by hand): rerun it")
    try:
        doc = json.loads(p.read_text())
        jsonschema.validate(doc, SCHEMA)
    except (json.JSONDecodeError, jsonschema.ValidationError) as exc:
        msg = exc.message if isinstance(exc, jsonschema.ValidationError) else str(exc)
        raise StatusError(f"status record {p} is malformed: {msg}") from None
    return RunStatus(**{f.name: doc[f.name] for f in fields(RunStatus) if f.name in doc})


_T_RE = re.compile(r"\bt = ([-+0-9.eE]+) s")
_STEP_RE = re.compile(r"\b(?:time )?step (\d+)")


def variant_of(options: dict | None) -> str:
    """A run's solver options as one short label, ``"k=v, ..."`` sorted by name ("" without any)."""
    return ", ".join(f"{k}={v}" for k, v in sorted((options or {}).items()))


def where_when(message: str) -> tuple[float | None, int | None]:
    """The simulated time and step a solver's one-line error names ("at t = 10.2 s, step 123",
    "at t = 22.03 s (time step 12891)"), each None where it names none."""
    t = _T_RE.search(message)
    s = _STEP_RE.search(message)
    try:
        tv = float(t.group(1)) if t else None
    except ValueError:
        tv = None
    return tv, (int(s.group(1)) if s else None)


def stop_of(error: BaseException | str) -> tuple[float | None, int | None]:
    """The simulated time and step at which a run stopped: the error's own ``t_s`` / ``step`` attributes where it
    has them (sph.SimulationError, openfoam_cases' run errors), else what its message names (:func:`where_when`)."""
    t, s = getattr(error, "t_s", None), getattr(error, "step", None)
    if t is None or s is None:
        tm, sm = where_when(str(error).splitlines()[0] if str(error) else "")
        t, s = (tm if t is None else t), (sm if s is None else s)
    return (None if t is None else float(t)), (None if s is None else int(s))


def guard_counts(attrs) -> dict:
    """The guards' counts a probe file carries, as RunStatus fields: SPH's set-aside particles (and the first
    one) and skin overruns, interFoam's velocity-cap share and longest hold; none for a file without them."""
    out = {k: float(attrs[k]) for k in ("velocity_cap_step_share", "velocity_cap_longest_hold_s") if k in attrs}
    if "set_aside_particles" in attrs:
        out.update(set_aside_particles=int(attrs["set_aside_particles"]),
                   set_aside_first=str(attrs.get("set_aside_first", "")))
    if "skin_overruns" in attrs:
        out["skin_overruns"] = int(attrs["skin_overruns"])
    return out


class recording:
    """Context manager: write ``running`` on entry, ``complete`` on a normal exit (``failed`` if the
    dataset given to :meth:`from_dataset` is marked ``complete = 0``), ``diverged`` / ``failed`` / ``interrupted`` on
    an exception, with its one-line message and the time and step it names.

    ``is_divergence(exc)``: which errors are the solver stopping (blow-up, watchdog); default: none.
    ``is_interrupt(exc)``: errors that mean a signal stopped the run (besides KeyboardInterrupt).
    ``record_divergence``: swallow such an error after recording it (``self.diverged`` is then True,
    the caller writes its partial result); other errors, and all errors without it, re-raise.
    KeyboardInterrupt / SystemExit are recorded as ``interrupted`` and always re-raised.
    """

    def __init__(self, path: str | Path, *, record_divergence: bool = False,
                 is_divergence: Callable[[BaseException], bool] | None = None,
                 is_interrupt: Callable[[BaseException], bool] | None = None, **fields_):
        self.path = Path(path)
        self.status = RunStatus(**fields_)
        self.record_divergence = bool(record_divergence)
        self.is_divergence = is_divergence or (lambda exc: False)
        self.is_interrupt = is_interrupt or (lambda exc: False)
        self.partial = None  # the caller may keep the partial dataset of a recorded divergence here
        self.diverged = False
        self.error: BaseException | None = None
        self._complete: bool | None = None  # the probe dataset's own complete flag, when given

    @classmethod
    def for_run(cls, probes_out: str | Path, *, run: str, solver: str, spec: dict, scene, **kw) -> "recording":
        """The record of a workflow run: ``status.json`` beside ``probes_out``, its fields from the run's
        config ``spec`` (dim, resolution_m, options as ``variant``; ``on_divergence: record`` turns on
        ``record_divergence``) and its resolved ``scene`` (name, end time). ``kw``: :class:`recording`'s
        keywords (``is_divergence``, ``is_interrupt``) and further :class:`RunStatus` fields (``device``)."""
        kw.setdefault("record_divergence", spec.get("on_divergence") == "record")
        return cls(status_path(probes_out), run=run, solver=solver, scene=scene.name, dim=int(spec["dim"]),
                   resolution_m=float(spec["resolution_m"]), end_time_s=float(scene.end_time_s),
                   variant=variant_of(spec.get("options")), **kw)

    def update(self, **kw) -> None:
        for k, v in kw.items():
            if not hasattr(self.status, k):
                raise StatusError(f"status record has no field {k!r}")
            setattr(self.status, k, v)

    def from_dataset(self, ds) -> None:
        """Steps, wall time, device, elements, last sample time and set-aside particles from a probe dataset."""
        a = ds.attrs
        self.update(n_steps=int(a["n_steps"]), wall_time_s=float(a["wall_time_s"]), device=str(a["device"]),
                    n_elements=int(a["n_elements"]),
                    t_reached_s=float(ds["time"].values[-1]) if ds.sizes.get("time", 0) else None)
        self.update(**guard_counts(a))
        self._complete = bool(int(a.get("complete", 1)))

    def __enter__(self) -> "recording":
        self._t0 = time.perf_counter()
        self.status.started_utc = _now()
        write_status(self.path, self.status)
        return self

    def __exit__(self, exc_type, exc, tb) -> bool:
        st = self.status
        st.finished_utc = _now()
        if exc is None:
            # both solvers raise when they stop early, so a normal return reached the end, unless the
            # probe dataset handed over says it is partial
            st.reached_end = self._complete is not False
            st.state = "complete" if st.reached_end else "failed"
            if not st.reached_end and not st.error:
                st.error = f"the solver returned a partial result (complete = 0) at t = {st.t_reached_s} s"
            write_status(self.path, st)
            return False
        self.error = exc
        if not st.wall_time_s:  # nothing from the solver (it logged no clock yet): the adapter's own clock
            st.wall_time_s = time.perf_counter() - self._t0
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        st.error = msg
        st.reached_end = False
        st.t_stop_s, st.step_stop = stop_of(exc)
        interrupted = isinstance(exc, (KeyboardInterrupt, SystemExit)) or bool(self.is_interrupt(exc))
        diverged = not interrupted and bool(self.is_divergence(exc))
        st.state = "interrupted" if interrupted else "diverged" if diverged else "failed"
        if st.t_reached_s is None and st.t_stop_s is not None:
            st.t_reached_s = st.t_stop_s
        if st.n_steps is None and st.step_stop is not None:
            st.n_steps = st.step_stop
        write_status(self.path, st)
        if diverged and self.record_divergence:
            self.diverged = True
            return True
        return False


def record_outcome(probes_out: str | Path, *, run: str, solver: str, spec: dict, scene, ds=None,
                   error: BaseException | str | None = None, diverged: bool = True, started_utc: str = "",
                   wall_time_s: float | None = None) -> RunStatus:
    """Write the final record of a run whose solver call is already over (e.g. one run of an SPH batch):
    ``ds`` its probe dataset (complete, or partial with ``error``), ``error`` why it stopped (None: it
    completed), ``diverged`` whether that error is a divergence (else ``failed``). Returns the record."""
    st = RunStatus(run=run, solver=solver, scene=scene.name, dim=int(spec["dim"]), resolution_m=float(spec["resolution_m"]),
                   end_time_s=float(scene.end_time_s), variant=variant_of(spec.get("options")),
                   started_utc=started_utc, finished_utc=_now(), wall_time_s=wall_time_s)
    if ds is not None:
        a = ds.attrs
        st.n_steps, st.wall_time_s, st.device = int(a["n_steps"]), float(a["wall_time_s"]), str(a["device"])
        st.n_elements = int(a["n_elements"])
        st.t_reached_s = float(ds["time"].values[-1]) if ds.sizes.get("time", 0) else None
        for k, v in guard_counts(a).items():
            setattr(st, k, v)
    if error is None:
        st.state, st.reached_end = "complete", ds is None or bool(int(ds.attrs.get("complete", 1)))
        if not st.reached_end:
            st.state, st.error = "failed", "the solver returned a partial result (complete = 0)"
    else:
        msg = str(error).splitlines()[0] if str(error) else type(error).__name__
        st.state, st.reached_end, st.error = ("diverged" if diverged else "failed"), False, msg
        st.t_stop_s, st.step_stop = stop_of(error)
        if st.t_reached_s is None:
            st.t_reached_s = st.t_stop_s
        if st.n_steps is None:
            st.n_steps = st.step_stop
    write_status(status_path(probes_out), st)
    return st


COLUMNS = ["run", "scene", "solver", "dim", "resolution_m", "variant", "state", "reached_end", "end_time_s",
           "t_reached_s", "n_steps", "wall_time_s", "device", "n_elements", "set_aside_particles", "set_aside_first", "skin_overruns",
           "velocity_cap_step_share", "velocity_cap_longest_hold_s", "error"]


def stability_table(records: list[RunStatus]) -> pd.DataFrame:
    """The stability table, one row per run (case x solver x resolution x variant), in the order given.
    ``set_aside_particles`` / ``set_aside_first``, ``skin_overruns`` and the velocity-cap columns are kept only
    when some record has them."""
    df = pd.DataFrame([r.as_dict() for r in records], columns=[f.name for f in fields(RunStatus)])
    df = df.reindex(columns=COLUMNS)
    if df["set_aside_particles"].isna().all():
        df = df.drop(columns=["set_aside_particles", "set_aside_first"])
    for c in ("skin_overruns", "velocity_cap_step_share", "velocity_cap_longest_hold_s"):
        if df[c].isna().all():
            df = df.drop(columns=[c])
    return df


def gather(probe_paths: list[str], run_names: list[str]) -> pd.DataFrame:
    """The stability table from the records beside the given probe files (one per run, same order).

    Refused in one line (``StatusError``): a missing or malformed record, one of another run, one
    still ``running`` (the job was killed), or one that disagrees with its probe file (a record
    saying ``complete`` beside a file marked ``complete = 0``, or the reverse: a stale record).
    """
    from sloshing import probes

    if len(probe_paths) != len(run_names):
        raise StatusError(f"stability: {len(probe_paths)} probe files but {len(run_names)} run names")
    recs = []
    for p, name in zip(probe_paths, run_names):
        st = read_status(status_path(p))
        where = status_path(p)
        if st.run != name:
            raise StatusError(f"status record {where} is of run {st.run!r}, not {name!r}")
        if st.state == "running":
            raise StatusError(f"status record {where} says run {name} is still running (started {st.started_utc}): "
                              "its job was killed; rerun it")
        ds = probes.open(p, allow_partial=True)
        if probes.is_complete(ds) != (st.state == "complete"):
            raise StatusError(f"status record {where} says {st.state} but {p} is marked complete = "
                              f"{int(probes.is_complete(ds))}: the record is stale; rerun the run")
        recs.append(st)
    return stability_table(recs)


def check(table: pd.DataFrame, campaign: str = "") -> None:
    """Raise :class:`StabilityError` (one line) when any run of the table did not reach its end time."""
    bad = table[~table["reached_end"].astype(bool)]
    if len(bad):
        what = "; ".join(f"{r['run']} ({r['state']}: {r['error'] or 'no message'})" for _, r in bad.iterrows())
        raise StabilityError(f"{campaign + ': ' if campaign else ''}{len(bad)} of {len(table)} run(s) did not reach "
                             f"their end time: {what}")
