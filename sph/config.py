"""Run configuration of the SPH solver, in groups: physics, numerics, gauges, device tuning, run control.

Defaults follow Trimulyono, Hashimoto & Matsuda (2019), J. Mar. Sci. Eng. 7(8):247,
doi:10.3390/jmse7080247, Table 3 (single-phase DualSPHysics settings) and Sec. 2. Every field is a
flag of ``python -m sph run`` (sph/cli.py builds the parser from these dataclasses with tyro; the
field docstrings are the help texts). Field names are unique across groups, so a flat mapping of
options (the workflow's ``options:``) maps onto the groups with :meth:`RunConfig.flat`.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Literal


@dataclass
class Physics:
    """Model equations and their constants (paper Sec. 2, Table 3)."""

    coefh: float | None = None
    """h = coefh sqrt(dim) dp (paper eq. 8) [-] (None: Table 3's 1.2, or coefh_two_phase, Table 6's 0.95, with phases 2;
    a value given here holds in both; RunConfig.resolved)"""
    coefsound: float | None = None
    """c0 = coefsound sqrt(g d_swl) (paper eq. 12, Sec. 4) [-] (None: Table 3's 60, or coefsound_two_phase, Table 6's 65,
    with phases 2; a value given here holds in both)"""
    gamma: float = 7.0
    """Tait polytropic index (eq. 12) [-]"""
    sound_speed: float | None = None
    """c0 override [m/s] (None: from coefsound)"""
    visc_alpha: float = 0.07
    """Monaghan artificial viscosity alpha (eq. 9, Table 3) [-]"""
    delta: float = 0.1
    """delta-SPH coefficient (eq. 11, Table 3) [-]"""
    density_diffusion: Literal["molteni", "fourtakas", "none"] = "molteni"
    """delta-SPH form: Molteni & Colagrossi 2009 or Fourtakas et al. 2019"""
    delta_near_boundary: bool = False
    """False = DualSPHysics DELTA_Dynamic (no delta term for fluid with wall neighbours)"""
    boundary: Literal["dbc", "mdbc"] = "dbc"
    """walls: DBC (Crespo et al. 2007) or mDBC (English et al. 2022, sph/boundary.py)"""
    mdbc_det_min: float = 1e-3
    """mDBC: |det A| below this -> zeroth-order (Shepard) boundary density [-]"""
    mdbc_corrector: bool = False
    """mDBC: also refit at the half step (DualSPHysics MdbcCorrector)"""
    mdbc_density_floor: Literal["band", "rho0"] = "band"
    """mDBC: lowest wall density: the fluid's band, (1 - rho_band) rho0, or rho0 itself (DualSPHysics' max(rho, rho0)
    for walls, 'to prevent absorption of fluid particles by boundaries': no suction from a wall; sph/boundary.py)"""
    boundary_layers: int | None = None
    """wall particle layers (None: ceil(2h/dp), the kernel support)"""
    shifting: bool = False
    """particle shifting (Lind et al. 2012, doi:10.1016/j.jcp.2011.10.027)"""
    shift_coef: float = 2.0
    """A in dr = -A h |v| dt grad C (DualSPHysics form) [-]"""
    shift_fs_threshold: float | None = None
    """div r below which a particle counts as free surface (None: 1.5 in 2D, 2.5 in 3D) [-]"""


@dataclass
class Numerics:
    """Time stepping, neighbour lists and the blow-up guard."""

    cfl: float = 0.2
    """CFL number of eqs. 18-20 (Table 6; paper: 0.1 <= CFL <= 0.3) [-]"""
    integrator: Literal["symplectic", "verlet"] = "symplectic"
    """time integration: 'symplectic' (the paper's predictor-corrector, eqs. 14-17: two interaction passes per step)
    or 'verlet' (DualSPHysics' Verlet, Crespo et al. 2015 doi:10.1016/j.cpc.2014.10.004: one pass per step;
    sph/integrator.py)"""
    verlet_steps: int = 40
    """verlet: an Euler step every this many steps, the first included (DualSPHysics VerletSteps, default 40) [steps]"""
    dt_collapse: float = 1e-3
    """stop when dt < dt_collapse CFL h / c0 [-]"""
    rho_band: float = 0.2
    """a fluid density outside [(1 - band), (1 + band)] rho0 is a stray particle (see stray) [-]"""
    stray: Literal["set_aside", "abort"] = "set_aside"
    """a fluid particle that leaves its density band or the tank: 'set_aside' (parked, out of the run, counted in
    the probe file's set_aside_particles; DualSPHysics excludes such particles the same way) or 'abort' (stop)"""
    stray_max_fraction: float = 1.0e-3
    """more set-aside particles than this fraction of the fluid (at least 1) is a blow-up: the run stops [-]"""
    skin_h: float | None = None
    """Verlet skin: list radius = 2h + skin_h h (None: NBR_CUDA[dim] on CUDA, NBR_CPU on the CPU) [h]"""
    rebuild: str = "auto"
    """list rebuild: 'auto' (CPU adaptive, CUDA fixed interval + skin guard), 'conditional', or an interval"""
    fallback_rebuild_every: int | None = None
    """CUDA graphs' fixed rebuild interval (None: NBR_CUDA[dim]) [steps]"""
    skin_overrun: Literal["rebuild", "abort"] = "rebuild"
    """fixed-interval rebuilds, a particle past 0.4 of the skin before its rebuild while none has moved half of it
    (no pair missing yet): 'rebuild' (rebuild now, halve the interval, go on; counted in the probe file's
    skin_overruns) or 'abort' (stop). Past half the skin the run always stops [-]"""
    skin_relax_steps: int = 50000
    """after skin overruns shortened the fixed rebuild interval: the configured interval again once this many steps
    have passed without another (an impact's fast jet need not keep the whole run rebuilding every 2 steps); 0:
    keep the shortened interval to the end [steps]"""
    max_neighbours: int | None = None
    """list capacity per particle (None: from the lattice density)"""
    sort_every: int = 2000
    """reorder particles by cell every N steps (locality; 0 = never) [steps]"""


@dataclass
class Gauges:
    """Pressure gauges (paper Sec. 4: 1.5 h off the wall, 1 kHz)."""

    gauge_offset_h: float = 1.5
    """gauge point gauge_offset_h h from the wall along scene.gauge_normal [h]"""
    gauge_rate_hz: float = 1000.0
    """sampling rate (>= 1 kHz) [Hz]"""
    gauge_min_kernel_sum: float = 0.5
    """Shepard sum below this: no fluid at the gauge (dry) [-]"""
    sample_waves: bool = True
    """sample the scene's wave probes (free-surface elevation, elevation_m in the probe file)"""


@dataclass
class Tuning:
    """GPU tuning; answers change only by float round-off (the order of the neighbour sums)."""

    lanes: int | None = None
    """threads per particle in the interaction pass (None: 1 on the CPU, LANES_CUDA[dim] on CUDA)"""
    lane_sums: Literal["scratch", "tiles"] = "scratch"
    """lanes > 1: 'scratch' = n x lanes threads + an ordered combine; 'tiles' = one block per particle"""
    nbr_layout: Literal["auto", "rows", "columns"] = "auto"
    """list layout: 'columns' = entry k of i at [k, i], 'rows' = [i, k]; auto: columns for one lane"""
    grid_cell_factor: float = 1.0
    """cell-list cell = factor x list radius [-]"""
    steps_per_graph: int = 100
    """CUDA: steps captured per graph launch"""
    fuse_corrector: bool = True
    """lanes > 1 with 'scratch' sums: the second pass's combine and the corrector in one kernel (the same
    arithmetic, one launch less per step; sph/interaction.py combine_correct)"""


@dataclass
class Control:
    """What to run and how to report it."""

    end_time: float | None = None
    """end of the run [s] (None: the scene's end time)"""
    device: str | None = None
    """'cpu', 'cuda', 'cuda:N' (None: Warp's default)"""
    check_every_s: float = 0.5
    """wall seconds between host reads of the error and progress flags [s]"""
    progress: bool = True
    """progress lines on stderr"""
    preset: str = "paper"
    """named option set to start from (sph/presets.py; paper = Table 3); other options win over the preset's"""
    restart_file: str | None = None
    """restart file (npz): resumed from when it exists (this run's only: Solver.fingerprint), written every
    restart_every_s of wall time, at the wall limit and at the end (sph/solver.py Solver.resume)"""
    restart_every_s: float = 600.0
    """wall seconds between restart files, with restart_file [s]"""
    wall_limit_s: float | None = None
    """stop after this many wall seconds of the solver's process with restart_file written (a job's time
    limit: the next call resumes; ``python -m sph run`` exits 75) [s]"""


@dataclass
class TwoPhase:
    """Air-water runs (issue #12, docs/TWO_PHASE.md): the paper's two-phase model (Table 6, eqs. 10-13; Mokos et
    al. 2015) or the cheap Riemann variant (Rezavand, Zhang & Hu 2020). Fluid densities from the scene (water,
    air blocks). With phases = 2 the Table 6 values below stand for coefh and coefsound where those are not given
    (RunConfig.resolved); cfl (0.2), visc_alpha
    (0.07) and delta (0.1, within a phase only) keep their fields."""

    phases: Literal[1, 2] = 1
    """1 = water only (Table 3); 2 = water and air filling the tank above it (Table 6)"""
    two_phase: Literal["mokos", "riemann"] = "riemann"
    """phases 2: 'mokos' = the paper's model (per-phase sound speed, air cohesion eq. 13), 'riemann' = one
    artificial sound speed for both phases and an acoustic Riemann interface (cheap: single-phase dt)"""
    coefh_two_phase: float | None = 0.95
    """phases 2, where coefh is not given: h = coefh sqrt(dim) dp (eq. 8, Table 6) [-] (None: Table 3's 1.2)"""
    coefsound_two_phase: float | None = 65.0
    """phases 2, where coefsound is not given: water c_W = coefsound sqrt(g d) (eq. 12, Table 6) [-] (None: Table 3's
    60)"""
    coefsound_air: float = 478.0
    """mokos: air c_A = coefsound_air sqrt(g d) (eq. 13, Table 6) [-]"""
    sound_speed_air: float | None = None
    """air sound speed override [m/s] (None: mokos from coefsound_air, riemann = the water's)"""
    gamma_air: float = 1.4
    """polytropic index of the air EOS (eq. 13, Table 6) [-]"""
    background_pressure: float | None = None
    """X of eq. 13, added to both phases' EOS [Pa] (None: 0 for both models; T19 gives none. mokos with
    rho_water g H_tank = 2056 Pa did not slosh at dp 5 mm, riemann's air blew up: docs/TWO_PHASE.md Sec. 6.5, 6.1)"""
    air_wall_pressure: Literal["air", "wall", "self", "self-linear"] | None = None
    """pressure an air particle reads from a DBC wall particle: 'air' = air EOS at the wall's compression, 'wall' =
    the wall's own (water) pressure, 'self' = the air particle's own pressure and density carried to the wall
    particle by the hydrostatic head (pairwise Adami et al. 2012, doi:10.1016/j.jcp.2012.05.005, as in the
    Riemann-SPH wall of Zhang, Hu & Adams 2017, doi:10.1016/j.jcp.2017.02.016), and walls compressed by water only
    (None: 'wall' for both models. riemann at rest: 'wall' leaves the closed air at a spurious 20-24 Pa, 'self'
    0.5-1.4 Pa; but in the p25 sway 'self' raised its air gauge to 18 Pa at dp 5 mm ('wall' 2 Pa) and let air out
    through the side wall at dp 0.8 mm (stopped at 8.26 s). 'self-linear' = 'self' with the mirror's impedance
    on approach and on recession alike (the linear acoustic Riemann state, no dissipation limiter; its air gauge still
    climbed, to 15.7 Pa over 10.5-18 s, and its interface strayed 1.19 dp at rest: Sec. 6.8). mokos: with 'air' its water reached 0.3-1.0 m/s in 0.2 s
    of p25 sway at dp 5 mm, with 'wall' 0.05-0.09 m/s; docs/TWO_PHASE.md Sec. 1.5, 6.1, 6.3, 6.6)"""
    air_delta_interface: bool = False
    """drop delta-SPH for air particles with water neighbours, as for wall neighbours (DELTA_Dynamic): keeps the
    interface at rest (docs/TWO_PHASE.md Sec. 6.1); off by default: with it the p25 8.66 deg roll blew up at dp 5 mm"""
    air_cohesion: float | None = None
    """mokos: a' of eq. 13's cohesion -a' rho^2 [m^5/(kg s^2)] (None: 1.5 g L rho_W / rho_A^2, T19 eq. 13 with
    DualSPHysics issue #441's square; riemann: 0)"""
    air_cohesion_length: float | None = None
    """L of eq. 13 [m] (None: the still-water depth)"""
    rho_band_air: float | None = None
    """stop when an air density leaves [(1 - band), (1 + band)] rho0_air [-] (None: 0.2 mokos, 0.5 riemann)"""
    air_isolated: Literal["auto", "abort", "count", "off"] = "auto"
    """an air particle inside the water body (water fraction of its kernel > air_isolated_phi): stop, count, ignore;
    'auto': stop in a tank at rest (no motion: an isolated air particle there is a defect), count in a moving tank
    (entrainment is physical: T19 Fig. 18; the gap campaign's dp 5 mm p25 sway entrained air at 10.49 s). The count
    goes into the probe file (air_isolated_events)"""
    air_isolated_phi: float = 0.98
    """water fraction sum_water W V / sum_fluid W V above which an air particle is isolated in the water [-]"""


GROUPS = ("physics", "numerics", "gauges", "tuning", "control", "two_phase")
TABLE3_COEFH = 1.2         # T19 Table 3: h = 1.2 sqrt(dim) dp
TABLE3_COEFSOUND = 60.0    # T19 Table 3: c0 = 60 sqrt(g d_swl)


def preset_options(name: str, given) -> dict:
    """Preset ``name``'s options (sph/presets.py) less those that yield to options the user gives (``given``: flat
    names): a preset's coefsound to an explicit sound_speed, and its coefh / coefsound to an explicit two-phase
    value (coefh_two_phase / coefsound_two_phase). Used by RunConfig.flat and the CLI's preset defaults."""
    from . import presets

    chosen = presets.options(name)
    yields_to = {"coefsound": ("sound_speed", "coefsound_two_phase"), "coefh": ("coefh_two_phase",)}
    return {k: v for k, v in chosen.items() if not set(yields_to.get(k, ())) & set(given)}


@dataclass
class RunConfig:
    """All solver options. Units: SI (m, s, kg/m^3, Pa)."""

    dim: Literal[2, 3] = 2
    """2 (x-z plane) or 3"""
    dp: float = 0.8e-3
    """particle spacing (Table 3) [m]"""
    physics: Physics = field(default_factory=Physics)
    numerics: Numerics = field(default_factory=Numerics)
    gauges: Gauges = field(default_factory=Gauges)
    tuning: Tuning = field(default_factory=Tuning)
    control: Control = field(default_factory=Control)
    two_phase: TwoPhase = field(default_factory=TwoPhase)

    @classmethod
    def field_group(cls) -> dict[str, str]:
        """Flat option name -> group name ('' for dim and dp)."""
        out = {"dim": "", "dp": ""}
        for g in GROUPS:
            for f in dataclasses.fields(_GROUP_TYPES[g]):
                out[f.name] = g
        return out

    @classmethod
    def flat(cls, **options) -> "RunConfig":
        """A config from flat option names (``coefsound=20, device='cpu'``); unknown names are refused.
        ``preset=<name>`` starts from that preset's options (sph/presets.py); the other options win over them."""
        name = options.pop("preset", "paper")
        given = {k for k, v in options.items() if v is not None}
        return cls().replace(**preset_options(name, given), preset=name).replace(**options)

    def changed_from_default(self) -> list[str]:
        """The flat option names whose value differs from RunConfig()'s, in as_flat order."""
        flat, base = self.as_flat(), RunConfig().as_flat()
        return [k for k in flat if flat[k] != base[k]]

    def resolved(self) -> "RunConfig":
        """This config with the values a run uses where a field leaves the choice to the table (the one place that
        owns it): coefh and coefsound None -> Table 3's 1.2 / 60 with one phase; with phases 2 the TwoPhase group's
        coefh_two_phase / coefsound_two_phase (Table 6's 0.95 / 65; None there: Table 3's). A coefh or coefsound
        given by the user or a preset is kept as it is for either phase count (over a twin given as well; a preset's
        yields to a twin given explicitly, RunConfig.flat)."""
        ph, tp = self.physics, self.two_phase
        two = tp.phases == 2
        coefh = ph.coefh if ph.coefh is not None else (
            tp.coefh_two_phase if two and tp.coefh_two_phase is not None else TABLE3_COEFH)
        coefsound = ph.coefsound if ph.coefsound is not None else (
            tp.coefsound_two_phase if two and tp.coefsound_two_phase is not None else TABLE3_COEFSOUND)
        if ph.sound_speed is not None:
            coefsound = ph.coefsound       # c0 is given in m/s: no coefsound stands for it
        return self.replace(coefh=coefh, coefsound=coefsound)

    def replace(self, **options) -> "RunConfig":
        """A copy with flat-named options changed."""
        where = self.field_group()
        unknown = sorted(set(options) - set(where))
        if unknown:
            raise ValueError(f"unknown SPH option(s): {', '.join(unknown)}")
        top = {k: v for k, v in options.items() if where[k] == ""}
        groups = {g: dataclasses.replace(getattr(self, g), **{k: v for k, v in options.items() if where[k] == g})
                  for g in GROUPS}
        return dataclasses.replace(self, **top, **groups)

    def as_flat(self) -> dict:
        """Every option by its flat name (the inverse of :meth:`flat`)."""
        out = {"dim": self.dim, "dp": self.dp}
        for g in GROUPS:
            out.update(dataclasses.asdict(getattr(self, g)))
        return out

    def validate(self) -> None:
        """Raise ValueError (one line, naming the option) for a value no run can use."""
        self.validate_two_phase()
        self.validate_modes()
        ph, nu, ga, tu, co = self.physics, self.numerics, self.gauges, self.tuning, self.control
        from . import presets

        presets.options(co.preset)

        def positive(name, v):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")

        if self.dim not in (2, 3):
            raise ValueError(f"dim must be 2 or 3, got {self.dim}")
        positive("dp", self.dp)
        for name in ("coefh", "coefsound"):
            if getattr(ph, name) is not None:
                positive(name, getattr(ph, name))
        if not (math.isfinite(ph.gamma) and ph.gamma >= 1.0):
            raise ValueError(f"gamma must be >= 1 (polytropic index), got {ph.gamma}")
        if ph.sound_speed is not None:
            positive("sound_speed", ph.sound_speed)
            if ph.coefsound is not None:   # both set the water's c0; sound_speed used to win without a word
                raise ValueError(f"sound_speed ({ph.sound_speed:g} m/s) and coefsound ({ph.coefsound:g}) both set the "
                                 "water's sound speed: give one")
        for name in ("visc_alpha", "delta", "shift_coef"):
            v = getattr(ph, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be a finite number >= 0, got {v}")
        if ph.density_diffusion not in ("molteni", "fourtakas", "none"):
            raise ValueError(f"unknown density_diffusion {ph.density_diffusion!r}")
        if ph.boundary not in ("dbc", "mdbc"):
            raise ValueError(f"unknown boundary {ph.boundary!r} (use 'dbc' or 'mdbc')")
        positive("mdbc_det_min", ph.mdbc_det_min)
        if ph.mdbc_density_floor not in ("band", "rho0"):
            raise ValueError(f"unknown mdbc_density_floor {ph.mdbc_density_floor!r} (use 'band' or 'rho0')")
        if ph.boundary_layers is not None and (int(ph.boundary_layers) != ph.boundary_layers or ph.boundary_layers < 1):
            raise ValueError(f"boundary_layers must be an integer >= 1, got {ph.boundary_layers}")
        if co.end_time is not None and not (math.isfinite(co.end_time) and co.end_time >= 0):
            raise ValueError(f"end_time must be a finite number >= 0, got {co.end_time}")
        if not (0 < nu.cfl <= 1):
            raise ValueError(f"cfl must be in (0, 1], got {nu.cfl}")
        if nu.integrator not in ("symplectic", "verlet"):
            raise ValueError(f"integrator must be 'symplectic' or 'verlet', got {nu.integrator!r}")
        if int(nu.verlet_steps) != nu.verlet_steps or nu.verlet_steps < 1:
            raise ValueError(f"verlet_steps must be an integer >= 1, got {nu.verlet_steps}")
        if nu.integrator == "verlet" and ph.mdbc_corrector:
            raise ValueError("mdbc_corrector refits at the symplectic half step: the verlet integrator has none")
        if not (0 < nu.dt_collapse < 1):
            raise ValueError(f"dt_collapse must be in (0, 1), got {nu.dt_collapse}")
        if not (0 < nu.rho_band < 1):
            raise ValueError(f"rho_band must be in (0, 1), got {nu.rho_band}")
        if not (math.isfinite(co.check_every_s) and co.check_every_s > 0):
            raise ValueError(f"check_every_s must be a finite number > 0, got {co.check_every_s}")
        positive("restart_every_s", co.restart_every_s)
        if co.wall_limit_s is not None:
            positive("wall_limit_s", co.wall_limit_s)
            if not co.restart_file:
                raise ValueError("wall_limit_s needs restart_file (where the run stops, it writes its restart file)")
        if not (math.isfinite(ga.gauge_rate_hz) and ga.gauge_rate_hz >= 1000.0):
            raise ValueError(f"gauge_rate_hz must be >= 1000 Hz, got {ga.gauge_rate_hz}")
        if not (math.isfinite(ga.gauge_offset_h) and ga.gauge_offset_h >= 0):
            raise ValueError(f"gauge_offset_h must be a finite number >= 0, got {ga.gauge_offset_h}")
        positive("gauge_min_kernel_sum", ga.gauge_min_kernel_sum)
        if tu.lanes is not None and (int(tu.lanes) != tu.lanes or not 1 <= tu.lanes <= 256):
            raise ValueError(f"lanes must be an integer in [1, 256], got {tu.lanes}")
        if nu.skin_h is not None and not (0 < nu.skin_h <= 2.0):
            raise ValueError(f"skin_h must be in (0, 2] (in units of h), got {nu.skin_h}")
        if nu.fallback_rebuild_every is not None and (int(nu.fallback_rebuild_every) != nu.fallback_rebuild_every
                                                      or nu.fallback_rebuild_every < 1):
            raise ValueError(f"fallback_rebuild_every must be an integer >= 1, got {nu.fallback_rebuild_every}")
        if int(nu.skin_relax_steps) != nu.skin_relax_steps or nu.skin_relax_steps < 0:
            raise ValueError(f"skin_relax_steps must be an integer >= 0, got {nu.skin_relax_steps}")
        if nu.max_neighbours is not None and (int(nu.max_neighbours) != nu.max_neighbours or nu.max_neighbours < 8):
            raise ValueError(f"max_neighbours must be an integer >= 8, got {nu.max_neighbours}")
        if int(nu.sort_every) != nu.sort_every or nu.sort_every < 0:
            raise ValueError(f"sort_every must be an integer >= 0, got {nu.sort_every}")
        if not 0.25 <= tu.grid_cell_factor <= 1.0:
            raise ValueError(f"grid_cell_factor must be in [0.25, 1], got {tu.grid_cell_factor}")
        if tu.lane_sums not in ("tiles", "scratch"):
            raise ValueError(f"lane_sums must be 'tiles' or 'scratch', got {tu.lane_sums!r}")
        if tu.nbr_layout not in ("auto", "rows", "columns"):
            raise ValueError(f"nbr_layout must be 'auto', 'rows' or 'columns', got {tu.nbr_layout!r}")
        if int(tu.steps_per_graph) != tu.steps_per_graph or tu.steps_per_graph < 0:
            raise ValueError(f"steps_per_graph must be an integer >= 0, got {tu.steps_per_graph}")
        if nu.rebuild not in ("auto", "conditional"):
            try:
                k = int(nu.rebuild)
            except (TypeError, ValueError):
                raise ValueError(f"rebuild must be 'auto', 'conditional' or an integer, got {nu.rebuild!r}") from None
            if k < 1:
                raise ValueError("rebuild interval must be >= 1")

    def validate_modes(self) -> None:
        """Options that act only in a mode (two phases, one model, mDBC walls, shifting, the Verlet integrator) are
        refused, one line naming the first, when set away from their default without that mode: a run that ignored
        them would say in its probe file that it used them (``--two-phase mokos`` without ``--phases 2`` ran water
        only)."""
        changed = self.changed_from_default()
        tp, ph, nu = self.two_phase, self.physics, self.numerics
        needs = [("phases 2", tp.phases == 2, set(dataclasses.asdict(TwoPhase())) - {"phases"}),
                 ("two_phase mokos", tp.two_phase == "mokos", {"coefsound_air", "air_cohesion_length"}),
                 ("boundary mdbc", ph.boundary == "mdbc", {"mdbc_det_min", "mdbc_corrector", "mdbc_density_floor"}),
                 ("shifting", ph.shifting, {"shift_coef", "shift_fs_threshold"}),
                 ("integrator verlet", nu.integrator == "verlet", {"verlet_steps"})]
        for mode, on, names in needs:
            off = [k for k in changed if k in names]
            if off and not on:
                raise ValueError(f"{off[0]} acts only with {mode} (it would be ignored)")

    def validate_two_phase(self) -> None:
        """The TwoPhase group's checks (ValueError, one line naming the option); called by validate()."""
        tp = self.two_phase
        if tp.phases not in (1, 2):
            raise ValueError(f"phases must be 1 or 2, got {tp.phases!r}")
        if tp.two_phase not in ("mokos", "riemann"):
            raise ValueError(f"two_phase must be 'mokos' or 'riemann', got {tp.two_phase!r}")
        for name in ("coefh_two_phase", "coefsound_two_phase", "sound_speed_air", "air_cohesion_length"):
            v = getattr(tp, name)
            if v is not None and not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        if not (isinstance(tp.coefsound_air, (int, float)) and math.isfinite(tp.coefsound_air) and tp.coefsound_air > 0):
            raise ValueError(f"coefsound_air must be a finite number > 0, got {tp.coefsound_air!r}")
        if not (isinstance(tp.gamma_air, (int, float)) and math.isfinite(tp.gamma_air) and tp.gamma_air >= 1.0):
            raise ValueError(f"gamma_air must be >= 1 (polytropic index), got {tp.gamma_air!r}")
        if tp.background_pressure is not None and not (math.isfinite(tp.background_pressure)
                                                       and tp.background_pressure >= 0):
            raise ValueError(f"background_pressure must be a finite number >= 0, got {tp.background_pressure!r}")
        if tp.air_cohesion is not None:
            if not (math.isfinite(tp.air_cohesion) and tp.air_cohesion >= 0):
                raise ValueError(f"air_cohesion must be a finite number >= 0, got {tp.air_cohesion!r}")
            if tp.air_cohesion != 0 and tp.two_phase == "riemann":
                raise ValueError("air_cohesion is a 'mokos' constant: the riemann model has no cohesion")
        if tp.rho_band_air is not None and not (0 < tp.rho_band_air < 1):
            raise ValueError(f"rho_band_air must be in (0, 1), got {tp.rho_band_air!r}")
        if tp.air_wall_pressure not in (None, "air", "wall", "self", "self-linear"):
            raise ValueError("air_wall_pressure must be 'air', 'wall', 'self' or 'self-linear', "
                             f"got {tp.air_wall_pressure!r}")
        if tp.air_isolated not in ("auto", "abort", "count", "off"):
            raise ValueError(f"air_isolated must be 'auto', 'abort', 'count' or 'off', got {tp.air_isolated!r}")
        if not (math.isfinite(tp.air_isolated_phi) and 0 < tp.air_isolated_phi <= 1):
            raise ValueError(f"air_isolated_phi must be in (0, 1], got {tp.air_isolated_phi!r}")
        if tp.phases == 2 and self.physics.boundary != "dbc":
            raise ValueError("phases = 2 runs with boundary 'dbc' only (mDBC fits one phase's density)")

    def fingerprint_fields(self) -> dict:
        """The options that change the answer (everything but run control and progress), for restart
        fingerprints. Device tuning is included: it changes the order of the neighbour sums."""
        out = self.resolved().as_flat()    # a table value and the same value given explicitly give one answer
        for k in ("end_time", "device", "check_every_s", "progress", "preset",   # a preset's effect is in its values
                  "restart_file", "restart_every_s", "wall_limit_s",
                  "fuse_corrector"):     # the same arithmetic either way (tests/test_sph_fused.py)
            out.pop(k)
        return out


_GROUP_TYPES = {"physics": Physics, "numerics": Numerics, "gauges": Gauges, "tuning": Tuning, "control": Control,
                "two_phase": TwoPhase}

# CUDA defaults by dimension, from benchmarks/sph_profile.py on one H100 80GB HBM3 (Warp 1.19.0, 2026-12-15,
# benchmarks/results/sph_gpu_h100.json), p25 sway at coefh 1.2, steps/s of whole captured steps, one call:
#   2D dp 0.8 mm, 24,605 particles: tiles 32 lanes 9262, 1 lane 9886, scratch 4 lanes 11431, 8 9795, 16 6907
#   3D dp 1.6 mm, 2.15 M particles: 1 lane columns 52.4, rows 59.0, scratch 4 lanes 65.1, 8 58.1
# lanes per particle in the interaction pass (lane_sums "scratch"):
LANES_CUDA = {2: 4, 3: 4}
# (skin_h, fallback_rebuild_every): 3D with the thinner skin and twice the rebuilds, 70.4 steps/s against 65.1
# (fewer list entries, (2.15/2.3)^3 = 0.82); the skin guard allows the same speed: a particle may move 0.4 skin_h h
# in rebuild_every - 1 steps of dt = cfl h / c0, i.e. |v| < 0.4 skin_h c0 / (cfl (K - 1)) = 0.075 c0 (0.15, 5)
# against 0.067 c0 (0.3, 10). 2D not measured at 0.15: the paper's-list defaults stay.
NBR_CUDA = {2: (0.3, 10), 3: (0.15, 5)}
NBR_CPU = (0.3, 10)
KIND_FLUID = 0
KIND_BOUND = 1
KIND_ASIDE = 2      # a stray fluid particle set aside (Numerics.stray): parked, in no list, frozen
