"""Python API used by the workflow: sph.run(scene, config) -> xr.Dataset (probe contract)."""
from __future__ import annotations

import sys

from .config import RunConfig
from .geometry import InputError, case_from_scene
from .solver import Solver, __version__, air_isolated_policy


def load_scene(scene):
    if isinstance(scene, str):
        import sloshing.scene

        return sloshing.scene.load(scene)
    return scene


def make_solver(scene, config: RunConfig, motion=None) -> Solver:
    """`motion`: the shared sloshing.motion.MotionSeries; None derives it from the scene. A run past the end
    of the motion series is refused (InputError)."""
    scene = load_scene(scene)
    config.validate()
    end = scene.end_time_s if config.control.end_time is None else config.control.end_time
    if motion is not None and motion.end_time_s < end - 1e-9:
        raise InputError(f"the motion series ends at {motion.end_time_s:g} s, the run needs {end:g} s")
    case = case_from_scene(scene, config.dim, end_time=end, motion=motion)
    return Solver(case, config)


def to_dataset(solver: Solver, complete: bool = True):
    """The gauges' total pressure as a probe dataset; sloshing.probes subtracts the calm state (the one place
    that owns hydrodynamic pressure; with phases = 2 the calm state includes the air column and the record
    carries phases = 2 and the attribute two_phase_model). `complete` False marks a partial result (a run stopped early)."""
    import sloshing.probes

    t, p = solver.gauge_series()
    c = solver.cfg.resolved()      # the coefh / coefsound the run used (Table 6's with phases 2 unless given)
    two_phase_fields = set(c.field_group()) - {k for k, g in c.field_group().items() if g != "two_phase"}
    skip = {"dim", "dp", "end_time", "device", "progress", "check_every_s", "phases"}
    if solver.phases == 1:
        skip |= two_phase_fields          # single-phase probe files as before issue #12
    extra = {k: (int(v) if isinstance(v, bool) else v) for k, v in c.as_flat().items()
             if k not in skip and v is not None}
    if solver.phases == 2:
        extra.update(two_phase_model=solver.two_phase_model, n_water=solver.n_water, n_air=solver.n_air,
                     background_pressure_pa=solver.materials[1].background_pa,
                     sound_speed_air_m_s=solver.materials[1].c0_m_s,
                     air_isolated_policy=air_isolated_policy(c, solver.case),
                     air_isolated_events=solver.air_isolated_count())
    extra["set_aside_particles"] = solver.set_aside_count()     # stray fluid particles (sph/integrator.py)
    extra["skin_overruns"] = solver.skin_overruns                # lists rebuilt early (Solver.recover_skin_overrun)
    extra["rebuild_every_final"] = solver.rebuild_every or 0     # fixed rebuild interval at the end [steps]; 0 adaptive
    if extra["set_aside_particles"]:
        extra["set_aside_first"] = solver.set_aside_first()
    names, elevation = solver.wave_series()
    if elevation is not None:
        k = min(len(t), len(elevation))      # the gauges and the wave probes sample at the same times
        t, p, elevation = t[:k], p[:k], elevation[:k]
        extra.update(elevation=elevation, wave_probes=names)
    if solver.batch_size > 1:
        extra["batch_runs"] = solver.batch_size     # wall_time_s is then the shared device's time (sph.batch)
    ds = sloshing.probes.make_dataset(
        t, scene=solver.case.scene, total_pressure_pa=p, solver="sph-warp", solver_version=__version__,
        dim=c.dim, phases=solver.phases, resolution_m=c.dp, n_elements=solver.n, n_steps=solver.steps_done(),
        wall_time_s=solver.wall_time, device=str(solver.device), device_name=solver.device.name, complete=int(complete), scheme=solver.scheme_name,
        n_fluid=solver.n_fluid, smoothing_length_m=solver.h, sound_speed_m_s=solver.c0, **extra)
    return sloshing.probes.add_snapshots(ds, solver.snapshots, "particles", solver.dp_m)


def run(scene, config: RunConfig | None = None, motion=None):
    """Run a scene (name, path or sloshing.scene.Scene) and return the probe xr.Dataset.

    `motion` is the shared motion series (sloshing.motion.MotionSeries) both solvers read.

    Raises geometry.InputError for bad input and solver.SimulationError on a blow-up.
    """
    config = config or RunConfig()
    solver = make_solver(scene, config, motion=motion)
    solver.run()
    if config.control.progress:
        print(solver.summary(), file=sys.stderr, flush=True)
    return to_dataset(solver)
