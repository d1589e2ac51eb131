"""Run configuration of the SPH solver (one dataclass, paper values as defaults).

Defaults follow Trimulyono, Hashimoto & Matsuda (2019), J. Mar. Sci. Eng. 7(8):247,
doi:10.3390/jmse7080247, Table 3 (single-phase DualSPHysics settings) and Sec. 2.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field


@dataclass
class RunConfig:
    """All solver options. Units: SI (m, s, kg/m^3, Pa)."""

    dim: int = 2                     # 2 (x-z plane) or 3
    dp: float = 0.8e-3               # particle spacing [m] (Table 3)
    end_time: float | None = None    # [s]; None -> scene.end_time_s
    device: str | None = None        # "cpu", "cuda", "cuda:0"; None -> warp default
    # --- kernel / smoothing (eq. 8, Table 3) ---
    coefh: float = 1.2               # h = coefh * sqrt(dim) * dp
    # --- equation of state (eq. 12) ---
    coefsound: float = 60.0          # c0 = coefsound * sqrt(g * d_swl)
    gamma: float = 7.0               # Tait polytropic constant
    sound_speed: float | None = None # override c0 [m/s] (None: from coefsound)
    # --- momentum (eq. 9) ---
    visc_alpha: float = 0.07         # Monaghan artificial viscosity alpha (Table 3)
    # --- continuity (eq. 11) ---
    delta: float = 0.1               # delta-SPH coefficient (Table 3)
    density_diffusion: str = "molteni"   # "molteni" (Molteni & Colagrossi 2009), "fourtakas" (Fourtakas et al. 2019), "none"
    delta_near_boundary: bool = False    # False = DualSPHysics DELTA_Dynamic (no delta next to DBC walls)
    # --- time stepping (eqs. 14-20) ---
    cfl: float = 0.2                 # CFL number (Table 6; paper: 0.1 <= CFL <= 0.3)
    dt_collapse: float = 1e-3        # abort if dt < dt_collapse * (CFL h / c0)
    # --- boundaries ---
    boundary: str = "dbc"            # "dbc" (Crespo et al. 2007) or "mdbc" (English et al. 2022, sph/boundary.py)
    mdbc_det_min: float = 1e-3       # mDBC: |det A| below this -> zeroth-order (Shepard) boundary density
    mdbc_corrector: bool = False     # mDBC: also refit at the half step (DualSPHysics MdbcCorrector, default off)
    boundary_layers: int | None = None   # None -> ceil(2h/dp) layers (covers the kernel support)
    # --- particle shifting (Lind et al. 2012, doi:10.1016/j.jcp.2011.10.027) ---
    shifting: bool = False
    shift_coef: float = 2.0          # A in  dr = -A h |v| dt grad(C)  (DualSPHysics form)
    shift_fs_threshold: float | None = None  # div(r) below which a particle counts as free surface (None: 1.5 in 2D, 2.5 in 3D)
    # --- gauges (Sec. 4: gauge 1.5 h off the wall) ---
    gauge_offset_h: float = 1.5      # gauge placed gauge_offset_h * h along scene.gauge_normal
    gauge_rate_hz: float = 1000.0    # sampling rate (fixed, on device)
    gauge_min_kernel_sum: float = 0.5  # Shepard sum below this -> no fluid -> total p = 0
    # --- neighbour list (Verlet list with skin) ---
    skin_h: float | None = None      # list radius = 2h + skin_h*h; None -> NBR_CUDA[dim][0] on CUDA, 0.3 on the CPU
    rebuild: str = "auto"            # "auto": CPU adaptive (rebuild when max displacement > 0.4*skin), CUDA graph every
                                     # fallback_rebuild_every steps + skin guard; "conditional"; or an int K
    fallback_rebuild_every: int | None = None  # CUDA graphs' fixed interval; None -> NBR_CUDA[dim][1] (10 on the CPU)
    max_neighbours: int | None = None  # None -> estimated from lattice density
    lanes: int | None = None         # threads per particle in the interaction pass: 1 = one thread per particle,
                                     # > 1 = `lanes` threads split each neighbour list (combined as lane_sums says);
                                     # None -> 1 on the CPU, LANES_CUDA[dim] on CUDA (benchmarks/sph_profile.py)
    grid_cell_factor: float = 1.0    # hash-grid cell = factor * list radius (0.5: 5^3 smaller cells per query, fewer candidates)
    lane_sums: str = "scratch"       # lanes > 1: "scratch" = an ordinary launch of n x lanes threads, partial sums
                                     # combined in lane order by a second kernel; "tiles" = one block per particle
    nbr_layout: str = "auto"         # list layout: "columns" (entry k of particle i at [k, i]), "rows" ([i, k]),
                                     # "auto" -> columns for one thread per particle, rows for lanes > 1
    sort_every: int = 2000           # reorder particles by cell every N steps (locality), 0 = never
    # --- run control / blow-up detection ---
    steps_per_graph: int = 100       # CUDA graph: steps captured per graph launch
    check_every_s: float = 0.5       # wall seconds between host reads of the error/progress flags
    rho_band: float = 0.2            # abort if fluid density leaves [ (1-band) rho0, (1+band) rho0 ]
    progress: bool = True

    def replace(self, **kw) -> "RunConfig":
        return dataclasses.replace(self, **kw)

    def validate(self) -> None:
        if self.dim not in (2, 3):
            raise ValueError(f"dim must be 2 or 3, got {self.dim}")
        if not self.dp > 0:
            raise ValueError(f"dp must be > 0, got {self.dp}")
        if self.end_time is not None and self.end_time < 0:
            raise ValueError(f"end time must be >= 0, got {self.end_time}")
        if self.density_diffusion not in ("molteni", "fourtakas", "none"):
            raise ValueError(f"unknown density_diffusion {self.density_diffusion!r}")
        if self.boundary not in ("dbc", "mdbc"):
            raise ValueError(f"unknown boundary {self.boundary!r} (use 'dbc' or 'mdbc')")
        if not self.mdbc_det_min > 0:
            raise ValueError(f"mdbc_det_min must be > 0, got {self.mdbc_det_min}")
        if not (0 < self.cfl <= 1):
            raise ValueError(f"cfl must be in (0, 1], got {self.cfl}")
        if self.gauge_rate_hz < 1000.0:
            raise ValueError("gauge_rate_hz must be >= 1000 Hz")
        if self.lanes is not None and (int(self.lanes) != self.lanes or not 1 <= self.lanes <= 256):
            raise ValueError(f"lanes must be an integer in [1, 256], got {self.lanes}")
        if self.skin_h is not None and not (0 < self.skin_h <= 2.0):
            raise ValueError(f"skin_h must be in (0, 2] (in units of h), got {self.skin_h}")
        if self.fallback_rebuild_every is not None and (int(self.fallback_rebuild_every) != self.fallback_rebuild_every
                                                        or self.fallback_rebuild_every < 1):
            raise ValueError(f"fallback_rebuild_every must be an integer >= 1, got {self.fallback_rebuild_every}")
        if not 0.25 <= self.grid_cell_factor <= 1.0:
            raise ValueError(f"grid_cell_factor must be in [0.25, 1], got {self.grid_cell_factor}")
        if self.lane_sums not in ("tiles", "scratch"):
            raise ValueError(f"lane_sums must be 'tiles' or 'scratch', got {self.lane_sums!r}")
        if self.nbr_layout not in ("auto", "rows", "columns"):
            raise ValueError(f"nbr_layout must be 'auto', 'rows' or 'columns', got {self.nbr_layout!r}")
        if self.rebuild not in ("auto", "conditional"):
            try:
                k = int(self.rebuild)
            except ValueError as e:
                raise ValueError(f"rebuild must be 'auto' or an int, got {self.rebuild!r}") from e
            if k < 1:
                raise ValueError("rebuild interval must be >= 1")


# Solver kernel / material constants of the water phase (single phase now; an air phase slots
# in as material 1 with its own rho0, c0, EOS eq. 13 parameters).
MAT_WATER = 0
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
