"""Weakly-compressible SPH (DualSPHysics-like) in NVIDIA Warp for the prismatic sloshing tank of
Trimulyono, Hashimoto & Matsuda (2019), doi:10.3390/jmse7080247.

Modules: kernels (eq. 8), eos (eq. 12), physics (eqs. 9, 11, 18-20), integrator (eqs. 14-17),
neighbours (Verlet lists on the solver's own cell list, sph/cells.py), motion (rigid tank motion on device), gauges,
geometry (particles), model (Model/State), solver, api (sph.run), cli.
"""
from .api import make_solver, run, to_dataset
from .config import RunConfig
from .geometry import Case, InputError, box_case, case_from_scene, particle_counts
from .solver import SimulationError, Solver, WallLimitReached, __version__

__all__ = ["RunConfig", "Solver", "SimulationError", "WallLimitReached", "InputError", "Case", "box_case", "case_from_scene",
           "particle_counts", "run", "make_solver", "to_dataset", "__version__"]
