"""interFoam / interIsoFoam cases of the sloshing tank, generated from a scene (OpenFOAM v1912).

    import sloshing.scene, openfoam_cases
    ds = openfoam_cases.run(sloshing.scene.load("p25-sway-1.08hz-6.52mm"), cell_m=0.004,
                            end_time_s=3.0, threads=2, case_dir="cases/p25")   # -> xr.Dataset
    python -m openfoam_cases run p25-sway-1.08hz-6.52mm --dim 2 --cell-m 0.004 --end-time 3 \
        --threads 2 --out probes.nc [--case-dir DIR] [--solver interFoam|interIsoFoam]

Modules: ``mesh`` (the chamfered section's mesh: blockMeshDict layouts, the default hybrid polyMesh), ``case`` (the case directory,
written with foamlib), ``motion`` (tabulated6DoFMotion table from ``sloshing.motion``),
``probes`` (patchProbes output -> contract), ``run`` (blockMesh/checkMesh/decomposePar/
mpirun), ``__main__`` (CLI). Choices and their sources are in each module's docstring.

Output (``sloshing.probes`` contract): ``pressure(time, probe)`` = interFoam's ``p`` on the
wall face centred on each gauge (``patchProbes``, ``fixedLocations false``: the face moves
with the tank; see ``probes.py`` for why a wall face and not a cell probe off the wall), a
total pressure relative to the calm free-surface pressure (``run.to_dataset`` says exactly
how), minus ``scene.calm_pressure_pa(z_gauge, phases=2)`` (subtracted by
``sloshing.probes.make_dataset``; a dry gauge reads 0 at rest), sampled every solver time step (non-uniform time);
plus ``eta_left_m``/``eta_right_m(time)``: free-surface elevation above the calm level next
to each side wall (alpha integrated over the wall-adjacent cell column, sampled every 5 ms,
valid while the surface stays on the vertical wall); and, for a scene with ``wave_probes``, the
contract's optional ``elevation_m(time, wave_probe)`` (``case.wave_lines``: ``alpha.water`` in
every cell each tank-frame vertical crosses, highest 0.5 crossing, sampled every 5 ms and
interpolated onto the gauge times); ``gauge_alpha(time, probe)``, ``alpha.water`` on each gauge's
wall face (its wet fraction, an interFoam extra beside the contract); for a scene with ``snapshots_s``, the
contract's optional snapshots (version 4): ``alpha.water`` of every cell (3D: those within one cell of y = 0)
at each instant within the end time, the cell centres in the tank frame (m), ``snapshot_points = "cells"``,
``snapshot_spacing_m`` = cell_m (``case`` module docstring, "Snapshots"). Attributes: the contract's, plus
``case_dir``, ``length_scale``, ``probe_method``, ``max_co``, checkMesh figures.

Units: the cases run in MILLIMETRES by default (``length_scale = 1000``: blockMesh
``scale 1000``, g = -9810 mm/s^2, nu in mm^2/s, hRef/pRefPoint/probes/CofG/motion table in
mm, rho unchanged so p is in kg m^-3 mm^2 s^-2 = 1e-6 Pa and is divided by 1e6 on reading).
Why: in SI metres the same case diverges at rest within ~12 time steps on this 4 mm
chamfered mesh (velocity noise grows 1e4-1e7x per step from round-off 1e-17 m/s; Courant
number 1e13 at step 12, then SIGFPE in PCG). Findings (2026-12-14, interFoam v1912,
p25-rest, 4 mm, 3900 cells; ``tests/test_openfoam.py::test_si_units_diverge_mm_units_run``
keeps the evidence):

* the divergence does not depend on the mesh motion (staticFvMesh diverges the same), on the
  interface (all-water, or air density = water density, diverge the same), on p_rgh solver
  tolerances (1e-30 absolute: bit-identical), on momentumPredictor, nNonOrthogonalCorrectors
  (0 or 1), on uncorrected/limited 0.33 laplacians, on upwind U, on hRef or pRefValue (0 or 1e5);
* it DOES depend on the length unit alone, with every dimensional input scaled
  consistently (g, nu, hRef, pRef): L = 0.1, 1, 3, 10, 100 (units per metre) diverge at time
  steps 9, 12, 17, 24, 126; L = 1000 (mm) runs (Courant number stays ~1e-12 at rest for
  seconds). A physical or purely discretisation instability would not depend on the unit;
  this points to an absolute floor constant acting on the at-rest noise, e.g.
  OpenFOAM's SMALL = 1e-15 in ``ddtScheme::fvcDdtPhiCoeff`` (coefficient
  1 - min(|phiCorr|/(|phi| + SMALL), 1)) when face fluxes are ~1e-21 m^3/s (SI) instead of
  ~1e-12 mm^3/s. We could not switch that term off in v1912 to prove it (``Euler 0`` and
  ``experimentalDdtCorr 1`` change nothing), so this is the likely, not proven, mechanism.
* the chamfer mesh itself is valid but not pretty: checkMesh reports max non-orthogonality
  63 deg (the 1:2 bottom chamfer is 63 deg from the vertical grid lines) and max skewness
  ~4.3 (6 faces at the floor/chamfer knuckles), i.e. 1 failed check (skewness > 4); the
  noise first grows in the cells next to those knuckles, so in SI the mesh quality selects
  where, and the unit whether, it blows up. A rectangular box in SI ran (earlier report).

``length_scale=1`` (``CaseSettings``) still writes an SI case, for that comparison.

Robustness in violent sloshing (2026-12-14, interFoam v1912, 4 mm, 1 rank; numbers in
``TIMINGS.md``). Two separate instabilities; the first is fixed (new default), the second
is NOT yet:

1. ``div(rhoPhi,U) Gauss linearUpwind grad(U)`` (damBreak tutorial) -> ``Gauss vanLeerV``
   (``CaseSettings.div_rho_phi_u``; the v1912 interFoam ``sloshingTank2D`` tutorial's
   choice). The paper run p25-sway-1.08hz-6.52mm (35 s) crashed at t = 22.03 s (SIGFPE after
   deltaT fell from 1e-4 to 1e-101 s at constant t). Cause: a spurious air flow in the
   ullage, not a trapped air cell: the water never reached the upper chamfers (P2/P3 stayed
   at air pressure, run-up <= 74 mm), yet from ~15 s the air moved at 2-40 m/s against ~1 m/s
   in the water (at 19.58 s the 99th percentile of |U| over cells with alpha < 0.01 was
   29 m/s: a whole-ullage air vortex), so maxCo shortened deltaT until an exponential run-away
   (x2-3 every 6 steps from t = 22.00 s). Restarts from one 19.5 s state (80 ms each; max air
   |U| at 19.58 s, 18.9 m/s at the start): linearUpwind 36; maxCo = maxAlphaCo 0.25: 40;
   nOuterCorrectors 2 + momentumPredictor: 31; momentumPredictor alone: 29;
   ``cellLimited Gauss linear 1`` grad(U): 39; limited 0.33 laplacian/snGrad: blew up at
   19.557 s; ``limitedLinearV 1``: 23; ``vanLeerV``: 17 (decaying); upwind: 5.9 (too
   diffusive for the water). The more bounded the U convection, the slower the air; time step
   and PIMPLE settings do not help, consistent with the unlimited linear-upwind extrapolation
   of U across the 830:1 density jump feeding water momentum into the air. With vanLeerV the
   whole 35 s passes, the air stays at the water's speed (<= 0.91 m/s at 35 s) and it costs
   less (no air-limited steps). Up to 15 s P1 peaks agree with the old scheme to 0.3 %
   (364/365 Pa); at 15-20 s the old run was already contaminated (P1 peak 551 vs 375 Pa).
2. p25-roll-1.04hz-8.66deg still diverges with fix 1: at t = 12.41 s, and (another run, other
   write times) 10.02 s: Courant 0.5 -> 1.4 in one step, then deltaT -> 1e-9 s within ~50
   steps. Fields written every step from the 10.0 s state locate it: the run-away (|U| 2 ->
   3e4 m/s in 30 steps) is in the WATER, in the bottom-row cell next to the floor/chamfer
   knuckle at x = +71 mm, z = 2 mm (the most sheared cells of the fanned chamfer rows;
   checkMesh: max non-orthogonality 63 deg, skewness 4.3 at the knuckles), not trapped air.
   Restarts from 10.0 s, 0.5 s each: unchanged, maxCo = maxAlphaCo 0.25, p_rgh relTol 0,
   MULESCorr off + nAlphaSubCycles 3, correctPhi, nOuterCorrectors 2-3 + momentumPredictor
   (+ moveMeshOuterCorrectors), nAlphaSubCycles 3 + cAlpha 1.5, upwind U,
   nNonOrthogonalCorrectors 2, limited snGrad alone, limited laplacian alone: all diverge at
   10.01-10.14 s (46-112 steps); only a limited (0.33, 0.5) or no (``uncorrected``)
   non-orthogonal correction on both laplacian and snGrad passes the window (max air |U|
   0.75-1.5 m/s at 10.5 s). But full runs from t = 0 with limited 0.33 and with uncorrected
   (``CaseSettings.non_orth_limiter`` = 0.33 / 0) still diverged, at 12.06 s and 11.98 s,
   and changed the roll response a lot (interface speed at 7-9 s ~0.9 m/s corrected, ~0.2
   limited, ~0.13 uncorrected), so the option stays off by default (1 = ``corrected``).
   With the default ``rows`` layout the roll cases are NOT robust at 4 mm; the runner stops
   them within seconds with a clear error. 3. The opt-in C-grid layout
   (``CaseSettings.mesh_layout = "cgrid"``, mesh.py) has no sheared knuckle cells (checkMesh
   max non-orthogonality below the wall top 26 deg instead of 63) and ran the p25 roll through
   35 s at 4 mm; its price is a spurious flow at rest (P1 up to 11 % of rho g depth) because
   the calm surface cuts tilted cells (TIMINGS.md, Run D). The paper campaign uses it for
   the roll references only. 4. Why (TIMINGS.md, Run E): with one fluid density the same
   C-grid is exactly still, so the cause is interFoam's gravity flux ``-ghf snGrad(rho)``
   (v1912 ``pEqn.H``), which balances a discrete pressure gradient only where rho jumps on
   faces at z = d (``ghf = 0``). ``mesh_layout = "cgrid-fill"`` ends the C-grid at the calm
   surface (z = d is one grid line, no cut cells): at rest over 4 s at 4 mm P1 stays within
   0.24 Pa (0.04 % of rho g depth) at 50 % fill but drifts to 3.2 Pa (4.3 %) at 25 %, where the
   C-grid's top layer is strongly tilted (~1 mm wall rows against 4 mm in the middle) and the
   corrected ``snGrad(rho)``'s ``k . grad(rho)`` acts right under the surface. ``snGrad(rho)
   uncorrected`` (``CaseSettings.sn_grad_rho``) removes that drift (0.000 Pa) but is wrong in
   motion (P1 peaks 534-575 Pa against 368-386 Pa for rows, cgrid and cgrid-fill), so it is an
   experiment, not a default. In a ramped 3.5 s sway at 4 mm cgrid-fill follows the rows layout
   (p50: P1 RMS difference 18 Pa, 1.15x the steps). Not yet shown: that it survives the 35 s
   rolls (runs of 20+ min here). 5. The default is now ``mesh_layout = "hybrid"`` (issue #13
   item 1; mesh.py, TIMINGS.md Run H): the rows layout's horizontal lines (so the calm surface is a
   row line with whole rectangles on both sides: exact at rest), vertical lines through both floor
   knuckles, and over each bottom chamfer columns whose first cell runs from the chamfer up to a row
   line (the cut-off row lines end in hanging nodes). No sheared knuckle cell (bottom faces at most
   36.5-39.5 deg non-orthogonal; rows 63) and no thin wall rows (the C-grids' cost). blockMesh
   cannot make hanging nodes, so ``write_case`` writes its ``constant/polyMesh`` itself
   (``mesh.write_poly_mesh``) and ``run.prepare`` skips blockMesh for it. 6. On that mesh the finer runs stop
   on air jets instead (the 3 mm p25 roll at 15.6 s, the 2 mm p25 sway at 31.8 s: deltaT down to microseconds
   for 100-400 m/s in a few air cells). ``CaseSettings.velocity_limit_m_s`` caps |U| with v1912's
   ``limitVelocity`` fvOption: at 10 m/s (4x the fastest water) the 3 mm p25 roll runs 35 s (the 2 mm sway still
   crawls: the cap leaves the face flux, which sets the Courant number), and at 4 mm the
   cap is bit-for-bit inert until the first jet (32 s) and then changes P1 by what the motion table's sampling
   alone changes (TIMINGS.md, Run K). It is opt-in: it also keeps a real divergence from blowing up (the SI
   case at rest then ends with P1 in the tens of kPa), so a capped case is watched: it logs max |U| every
   step, and the run is stopped as diverged when the cap holds unbroken past ``velocity_cap_hold_s`` (0.5 s,
   half the slowest paper period; the SI case at rest holds it from its first step); the share of steps at the
   cap and the longest hold go into the probe file and the stability table (``run`` module docstring,
   TIMINGS.md Run L). The paper campaign runs its 8.66 deg rolls capped, every mesh of a series alike.

3D (``dim = 3``): the section extruded over the tank length (0.38 m) with front/back walls,
gauges as patchProbes on the side wall at their y; same generator, same workflow rule
(``dim: 3`` in a campaign run). Parallel runs use ``scotch`` for any rank count
(``case.decompose_par_dict``), falling back to a balanced ``hierarchical`` split where
scotch is the dummy stub (Debian). Cost: TIMINGS.md, Run E (~20 wall s per simulated s at
10 mm, ~67 at 8 mm, early ramp, one shared core).

``run_case`` also has a divergence watchdog (``run.py``): a deltaT below 1e-8 s, a Courant
blow-up (> 100) or a stalled time kills the solver at once with a one-line
:class:`OpenFOAMDivergedError` (what, simulated time, step, velocity estimate, onset).
"""

from .case import CaseBusyError, CaseError, CaseSettings, write_case
from .mesh import MeshError
from .run import (OpenFOAMDivergedError, OpenFOAMError, OpenFOAMInterruptedError, OpenFOAMNotFoundError, OpenFOAMRunError,
                  partial_dataset, prepare, run, run_case, to_dataset)

__all__ = [
    "run", "write_case", "prepare", "run_case", "to_dataset", "partial_dataset", "CaseSettings",
    "CaseError", "CaseBusyError", "MeshError", "OpenFOAMError", "OpenFOAMNotFoundError", "OpenFOAMRunError",
    "OpenFOAMDivergedError", "OpenFOAMInterruptedError",
]
