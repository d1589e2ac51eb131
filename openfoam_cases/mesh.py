"""Meshes of a tank's (chamfered) section polygon: blockMeshDict layouts and the hybrid polyMesh.

Layout (the same idea as the v1912 tutorial ``multiphase/interFoam/laminar/sloshingTank2D``,
whose three blocks are a lower-chamfer trapezoid, a rectangle and an upper-chamfer
trapezoid): the section is cut by horizontal lines into *rows*; every row is ONE hex block
spanning the full section width at that height, so each row's left and right edges are
straight wall segments and all rows share the same number of cells across ``nx``. Grid
lines inside a row are horizontal (uniform split of both straight side edges), so every
cell has horizontal top and bottom faces; in the chamfer rows the "vertical" grid lines fan
out and the cells next to a 45 degree chamfer are 45 degree parallelograms (checkMesh
non-orthogonality up to ~45 deg, well under its 70 deg limit).

Horizontal cuts are placed at

* every polygon vertex height (mandatory: a row's side edges must be single wall segments);
* ``z_gauge -/+ hw`` around each gauge that lies on a non-horizontal wall (side wall or
  chamfer), ``hw <= cell/2``: that gauge then sits exactly at the centre of one wall face, so
  a ``patchProbes`` sample of ``p`` there carries no hydrostatic offset (a face centred
  ``cell/2`` away would be off by rho*g*cell/2, e.g. 20 Pa at 4 mm, more than the 2 %
  at-rest tolerance for P1, 7.5 mm under the 25 % free surface);
* the fill depth, when it is not too close (< 0.3 cell) to another cut, so the initial
  interface lies on faces (alpha is anyway initialised analytically, see ``case.py``).

Gauges on horizontal walls (floor, roof) need no cut: every face centre there is at the
gauge height.

3D: the same section is extruded over y in [-L/2, L/2] with ``round(L / cell)`` cells and
front/back are walls; 2D: one cell of thickness ``cell`` in y and front/back are ``empty``
(OpenFOAM v1912 User Guide, 4.3 "Mesh generation with blockMesh"; 5.2.1 "2D" / empty).

Layout ``"cgrid"`` (``plan(..., layout="cgrid")``; opt-in: ``CaseSettings.mesh_layout``)
-------------------------------------------------------------------------------------------

Why: with horizontal rows of ``nx`` cells, the grid line next to a 1:2 chamfer must travel
0.08 m sideways over 0.04 m of height, so the faces along the whole bottom chamfer are 63 deg
non-orthogonal and the floor/chamfer knuckle (153.4 deg) is one cell's corner (skewness 4.3):
the cell where the roll runs diverge (package docstring). No grading of the rows can change
that; the knuckle must lie inside a block edge. So the bottom is one C-grid region, three
straight-edged blocks (left chamfer, floor, right chamfer) side by side: their bottom edges are
the U of wall chamfer-floor-chamfer (nx cells of about equal length, so both floor knuckles
are nodes with one grid line through them), their top is the horizontal line at the wall top
``z_wall`` (the next vertex height above the chamfer knuckles; 0.16 m here) with the same
uniform nx cells as the rows above, and their side edges are the vertical walls from the
chamfer knuckle to ``z_wall``. Every layer of the C-grid runs from one side wall to the other;
in the middle it spans 0..z_wall, at the walls only z_knuckle..z_wall, so the wall rows are
finer (``nz`` scaled so that the C-grid has ~z_wall / cell layers: 3 mm at the wall, 4 mm in
the middle for 4 mm cells). The one-cell corner at the chamfer/wall knuckle (116.6 deg) is
the worst bottom cell: 26.6 deg non-orthogonality. Above ``z_wall`` the rows are as in
``"rows"`` (the 45 deg top chamfer keeps its 45 deg faces), each split at the C-grid's two
vertical block lines so that block faces match (blockMesh merges only whole block faces).
checkMesh at 4 mm (p25 and p50): max non-orthogonality 44.6 deg (top chamfer; bottom 26.2),
max skewness 1.90, "Mesh OK"; rows: 63.1 deg, 4.30, 1 failed check.

What stays: ``levels_m``/``nz`` still describe horizontal rows at the side walls (the C-grid
side edges are graded with one multi-grading section per row, so the wall nodes are
``z_faces_m()``: gauge bands, the elevation columns and ``n_cells = nx * sum(nz) * ny`` hold);
the band from the floor to the knuckle has ``nz = 0`` (its cells are the C-grid's, counted in
the wall rows). What does not: C-grid layers are not horizontal (they follow the U near the
bottom), so the calm surface cuts cells and ``case.initial_alpha`` (one value per row) is
wrong for it. :func:`water_fraction` gives the exact per-cell fraction for either layout (it
equals ``initial_alpha`` for ``"rows"``; cells are the bilinear images of the block grading,
which is what blockMesh makes of straight-edged blocks: :func:`cell_polygons`, checked against
``writeCellCentres`` in the tests). ``case.write_case(..., mesh_layout="cgrid")`` uses it, with
``water_fraction`` as the initial alpha.

C-grid to the fill depth (``layout="cgrid-fill"``): the same three C-grid blocks, but their top
edge is the calm surface z = d instead of the wall top (d must lie on the vertical wall), and the
rows start at d. Why: interFoam's momentum source ``-ghf snGrad(rho)`` (v1912 ``pEqn.H``,
``ghf = |g| (d - z_face)``) balances a discrete pressure gradient at rest only where rho jumps on
faces at z = d (``ghf = 0``); the ``cgrid`` layout's calm surface cuts tilted cells, and with one
fluid density the same mesh is exactly still, so that jump is what drives its spurious flow
(``TIMINGS.md``, Run E). With the C-grid's top at d, z = d is one straight grid line across the
section, the cells below are all water and above all air. Price: every C-grid layer runs from the
knuckle height to d at the walls but from the floor to d in the middle, so the wall rows are
(d - z_knuckle)/d of the middle's: 0.62 at 50 % fill (at rest P1 within 0.04 % of rho g depth over
4 s at 4 mm), 0.24 at 25 % (~1 mm wall rows at 4 mm cells; the strongly tilted top layer under the
surface lets the corrected snGrad(rho) drift P1 by 4 % in 4 s): use it for 50 % only.

Layout ``"hybrid"`` (``plan(..., layout="hybrid")``; issue #13 item 1, ``TIMINGS.md`` Run H)
-------------------------------------------------------------------------------------------

Why: the rows layout is exact at rest (the calm surface is a row line with whole rectangular rows on
both sides, so rho jumps only on faces at z = d where interFoam's ``ghf`` is zero) but its fanned
chamfer rows shear the cells along the bottom chamfer (63 deg) and put the floor/chamfer knuckle in
one cell's 153 deg corner, where the 8.66 deg rolls diverge; every C-grid variant mends the bottom
but tilts the cells the calm surface crosses (cgrid) or squeezes its wall rows to ~1 mm (cgrid-fill
at 25 %): a structured single-block bottom must put as many layers at the short wall segment above
the wall knuckle as over the floor. The hybrid layout drops that constraint with hanging nodes:

* vertical grid lines at piecewise-uniform x nodes (``MeshPlan.x_frac``): ``n_l`` cells over the left
  chamfer's x range, ``n_f`` over the floor, ``n_r`` over the right chamfer (each ``round(range /
  cell)``), so both floor knuckles are nodes with a vertical line through them (two cells at each
  153.4 deg knuckle: 90 and 63.4 deg; the 116.6 deg wall knuckle is one cell's corner, 26.6 deg, as
  in the C-grid);
* the rows plan's horizontal lines (``levels_m``/``nz``: vertex heights, gauge bands, the fill depth)
  run from wall to wall above the knuckle height and over the floor below it, exactly as in
  ``"rows"`` (the top chamfer's rows fan with the same node fractions);
* over a bottom chamfer each column (x_i..x_i+1) starts with ONE cell from its chamfer segment up to
  the lowest row line at least ``HYBRID_MIN_FRAC`` (0.4) cells above the segment's higher end (the
  column at the wall knuckle: up to the first row line above it); above it the column has the rows'
  rectangles. A row line that the chamfer cuts off ends on a column line:
  a hanging node on the neighbouring bottom cell's vertical edge. That cell is still a straight-edged
  quadrilateral (the node lies on its edge), a 7-faced polyhedron for OpenFOAM (v1912 polyMesh allows
  any polyhedral cell: User Guide 4.1.1).

So the chamfer meets columns at 63.4 deg (26.6 deg non-orthogonal), the worst bottom faces are the
hanging-node faces (36.5 deg at 4 and 2 mm, 39.5 deg at 3 mm; rows 63.1, cgrid 26.2), the overall
maximum is the top chamfer's 44.9 deg (all layouts), cells are 0.62-1.6 cell^2 (no thin wall rows:
about the rows layout's time step), and the calm start is the rows layout's, exact. blockMesh cannot
make hanging nodes, so this package writes the mesh itself (:func:`poly_mesh`, :func:`write_poly_mesh`:
``constant/polyMesh`` in the v1912 format, User Guide 4.1.2: internal faces in upper-triangular order,
owner -> neighbour normals, then the boundary patches ``walls``, ``front``, ``back``), and
``run.prepare`` skips blockMesh for it. Cells are layer by layer along y (2D: one layer), in
:func:`cell_polygons` order within a layer; :func:`water_fraction` follows that order.

Trade-off (``TIMINGS.md``, Run D): the cgrid runs the p25 roll through 35 s at 4 mm (the rows
layout diverges at 10-12 s), but the calm surface now cuts tilted cells, which gives interFoam a
spurious flow at rest (P1 up to 7.8 Pa, 11 % of rho g depth, at 4 mm; rows: 2.5e-4 Pa), and
the near-resonant p25 sway came out larger (P1 mean peak 424 vs 367 Pa). A horizontal grid
line at the fill depth is impossible in this topology without ~1 mm wall cells for p25 (all
C-grid layers below it would have to fit between the knuckle and the surface at the wall).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sloshing import scene as _scene

__all__ = ["MeshPlan", "MeshError", "plan", "block_mesh_dict", "x_extent_at", "cell_polygons", "water_fraction"]

_EPS = 1e-9
LAYOUTS = ("rows", "cgrid", "cgrid-fill", "hybrid")


def x_extent_at(poly: np.ndarray, z: float) -> tuple[float, float]:
    """(x_min, x_max) of the section at height ``z`` (m): sloshing.scene.x_extent_at with the mesher's tolerance."""
    return _scene.x_extent_at(poly, z, tol=_EPS)


class MeshError(ValueError):
    """Impossible mesh request (message is one line)."""


@dataclass(frozen=True)
class MeshPlan:
    """Rows of the block layout: ``levels[k]..levels[k+1]`` split into ``nz[k]`` cells."""

    levels_m: tuple[float, ...]
    nz: tuple[int, ...]
    nx: int
    ny: int
    dim: int
    length_m: float
    cell_m: float
    layout: str = "rows"  # "rows", "cgrid" or "hybrid" (module docstring)
    n_side: tuple[int, int] = (0, 0)  # cgrid, hybrid: cells along the left / right bottom chamfer
    k_cgrid: int = 0  # cgrid: levels_m[k_cgrid] is the top of the C-grid block (wall top)
    # hybrid: node fractions (nx + 1, 0..1) across each row line's width; () = uniform i / nx
    x_frac: tuple = ()
    n_cells_2d: int = 0  # hybrid: cells of one y layer (the chamfer columns have fewer than nx * sum(nz))
    z_full_m: float = 0.0  # hybrid: every column is made of whole rows from this height up

    @property
    def n_cells(self) -> int:
        if self.n_cells_2d:
            return self.n_cells_2d * self.ny
        return self.nx * sum(self.nz) * self.ny

    def fractions(self) -> np.ndarray:
        """Node fractions (nx + 1) across a row line's width (uniform unless ``x_frac``)."""
        return np.asarray(self.x_frac, float) if self.x_frac else np.arange(self.nx + 1) / self.nx

    def z_faces_m(self) -> np.ndarray:
        """All horizontal grid-line heights (m), bottom to top."""
        zs = [self.levels_m[0]]
        for k, n in enumerate(self.nz):
            a, b = self.levels_m[k], self.levels_m[k + 1]
            # n == 0: the cgrid's bottom band, which has no rows of its own (its cells are counted
            # in the wall rows above it); its top is still listed
            zs += list(a + (b - a) * np.arange(1, n + 1) / n) if n else [b]
        return np.array(zs)


def _is_convex_ccw(poly: np.ndarray) -> bool:
    n = len(poly)
    for i in range(n):
        a, b, c = poly[i], poly[(i + 1) % n], poly[(i + 2) % n]
        cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])
        if cross < -1e-12:
            return False
    return True


def _on_sloped_edge(poly: np.ndarray, x: float, z: float, tol: float = 1e-6) -> bool:
    """True when (x, z) lies on a non-horizontal polygon edge (within ``tol`` m)."""
    n = len(poly)
    for i in range(n):
        p0, p1 = poly[i], poly[(i + 1) % n]
        if abs(p1[1] - p0[1]) < _EPS:
            continue
        e = p1 - p0
        s = float(np.clip(np.dot([x - p0[0], z - p0[1]], e) / np.dot(e, e), 0.0, 1.0))
        if math.hypot(p0[0] + s * e[0] - x, p0[1] + s * e[1] - z) <= tol:
            return True
    return False


def plan(
    poly: np.ndarray,
    cell_m: float,
    *,
    fill_depth_m: float | None = None,
    gauges_xz: list[tuple[float, float]] = (),
    dim: int = 2,
    length_m: float = 0.0,
    layout: str = "rows",
) -> MeshPlan:
    """Choose the rows (module docstring) for a section polygon and a target cell size (m).

    ``layout``: ``"rows"`` (fanned rows, the default), ``"cgrid"`` (C-grid bottom block up to
    the wall top, module docstring; needs a floor, one sloped chamfer per side and vertical walls
    above them) or ``"cgrid-fill"`` (the same C-grid, but its top edge is the calm surface z = d,
    which must lie on the vertical wall: module docstring, "C-grid to the fill depth").
    """
    if layout not in LAYOUTS:
        raise MeshError(f"layout must be one of {', '.join(repr(x) for x in LAYOUTS)}, got {layout!r}")
    poly = np.asarray(poly, dtype=float)
    if not (cell_m > 0 and math.isfinite(cell_m)):
        raise MeshError(f"cell size must be a positive number of metres, got {cell_m!r}")
    if dim not in (2, 3):
        raise MeshError(f"dim must be 2 or 3, got {dim!r}")
    if poly.ndim != 2 or poly.shape[1] != 2 or len(poly) < 3:
        raise MeshError(f"section polygon must be (N>=3, 2), got shape {poly.shape}")
    if not _is_convex_ccw(poly):
        raise MeshError("section polygon must be convex and counter-clockwise")
    width = float(poly[:, 0].max() - poly[:, 0].min())
    height = float(poly[:, 1].max() - poly[:, 1].min())
    if cell_m > min(width, height) / 4:
        raise MeshError(f"cell size {cell_m} m is too coarse for a {width} x {height} m section (need <= {min(width, height) / 4:.4g} m)")
    mand = sorted({round(float(z), 12) for z in poly[:, 1]})
    gz = sorted(float(z) for (x, z) in gauges_xz if _on_sloped_edge(poly, x, z))
    levels: list[float] = [mand[0]]
    bands: set[int] = set()  # index k of rows that are one-cell gauge bands
    for a, b in zip(mand[:-1], mand[1:]):
        inside = [z for z in gz if a + 1e-6 < z < b - 1e-6]
        cuts: list[tuple[float, float]] = []
        for i, z in enumerate(inside):
            hw = min(cell_m / 2, z - a, b - z)
            if i > 0:
                hw = min(hw, (z - inside[i - 1]) / 2)
            if i + 1 < len(inside):
                hw = min(hw, (inside[i + 1] - z) / 2)
            # avoid a sliver (< cell/2) between the band and the segment ends: grow the band
            # (still centred on the gauge) up to the end when the other side has room
            for end, other in ((a, b), (b, a)):
                gap = abs(z - end) - hw
                room = abs(other - z) - hw
                if 0 < gap < 0.5 * cell_m and 2 * (hw + gap) <= 1.5 * cell_m and room - gap >= 0.5 * cell_m - 1e-12:
                    hw += gap
            cuts.append((z - hw, z + hw))
        brk = [a]
        for lo, hi in cuts:
            if lo > brk[-1] + 1e-9:
                brk.append(lo)
            bands.add(len(levels) - 1 + len(brk) - 1)
            brk.append(hi)
        if b > brk[-1] + 1e-9:
            brk.append(b)
        else:
            brk[-1] = b
        levels += brk[1:]
    # fill depth cut
    if fill_depth_m is not None:
        d = float(fill_depth_m)
        k = int(np.searchsorted(levels, d)) - 1
        if 0 <= k < len(levels) - 1 and k not in bands:
            if min(d - levels[k], levels[k + 1] - d) >= 0.3 * cell_m:
                levels.insert(k + 1, d)
                bands = {j + 1 if j > k else j for j in bands}
    nz = []
    for k in range(len(levels) - 1):
        h = levels[k + 1] - levels[k]
        nz.append(1 if k in bands else max(1, int(round(h / cell_m))))
    nx = max(1, int(round(width / cell_m)))
    ny = 1 if dim == 2 else max(1, int(round(length_m / cell_m)))
    if dim == 3 and not length_m > 0:
        raise MeshError("3D mesh needs a positive tank length")
    if layout in ("cgrid", "cgrid-fill"):
        top = None
        if layout == "cgrid-fill":
            if fill_depth_m is None:
                raise MeshError("cgrid-fill layout needs the fill depth")
            top = float(fill_depth_m)
            if not any(abs(z - top) < 1e-12 for z in levels):
                raise MeshError(f"cgrid-fill layout: the fill depth {top} m is not a grid line at cell {cell_m} m "
                                "(too close to a gauge band or a vertex); use layout='cgrid'")
        return _cgrid_plan(poly, levels, bands, nx, ny, dim, float(length_m), float(cell_m), top_m=top)
    if layout == "hybrid":
        return _hybrid_plan(poly, levels, bands, nz, ny, dim, float(length_m), float(cell_m))
    return MeshPlan(tuple(levels), tuple(nz), nx, ny, dim, float(length_m), float(cell_m))


def _cgrid_shape(poly: np.ndarray) -> tuple[float, float, float]:
    """(z_floor, z_knuckle, z_wall_top) of a section with a floor, one sloped chamfer per side
    reaching the same height z_knuckle, and vertical side walls from there to z_wall_top."""
    mand = sorted({round(float(z), 12) for z in poly[:, 1]})
    if len(mand) < 3:
        raise MeshError("cgrid layout needs a floor, bottom chamfers and vertical side walls")
    z0, zk, zw = mand[:3]
    (l0, r0), (lk, rk), (lw, rw) = (x_extent_at(poly, z) for z in (z0, zk, zw))
    floor = r0 - l0 > 1e-9
    chamfers = l0 - lk > 1e-9 and rk - r0 > 1e-9
    walls = abs(lw - lk) < 1e-9 and abs(rw - rk) < 1e-9
    if not (floor and chamfers and walls):
        raise MeshError("cgrid layout needs a floor, one bottom chamfer per side (both ending at the same "
                        "height) and vertical side walls above them")
    return z0, zk, zw


def _cgrid_plan(poly, levels, bands, nx, ny, dim, length_m, cell_m, top_m: float | None = None) -> MeshPlan:
    """Turn the rows plan into the cgrid plan (module docstring); ``top_m``: the C-grid's top
    edge (default the wall top; "cgrid-fill": the fill depth, strictly between knuckle and wall top)."""
    z0, zk, zb = _cgrid_shape(poly)
    if top_m is not None:
        if not zk < top_m < zb:
            raise MeshError(f"cgrid-fill layout: the fill depth {top_m} m must lie on the vertical wall "
                            f"({zk}..{zb} m); use layout='cgrid' or 'rows'")
        zb = min(levels, key=lambda z: abs(z - top_m))
    ik = min(range(len(levels)), key=lambda k: abs(levels[k] - zk))
    if any(k < ik for k in bands):
        raise MeshError("cgrid layout: a gauge on the bottom chamfer is not supported (use layout='rows')")
    lv = [levels[0]] + list(levels[ik:])  # a fill-depth cut below zk is not needed (alpha is per cell)
    bands = {k - (ik - 1) for k in bands}
    kb = lv.index(zb)
    # wall rows zk..zb: spacing hw so that the C-grid has ~(zb - z0)/cell layers, i.e. cells of
    # about one cell size in the middle (the wall side is shorter by the chamfer height)
    nj_target = max(1, int(round((zb - z0) / cell_m)))
    hw = (zb - zk) / nj_target
    nz = [0]
    for k in range(1, len(lv) - 1):
        h = lv[k + 1] - lv[k]
        if k < kb:
            nz.append(1 if k in bands else max(1, int(round(h / hw))))
        else:
            nz.append(1 if k in bands else max(1, int(round(h / cell_m))))
    # cells along each bottom chamfer: the U (chamfer + floor + chamfer) gets nx cells of equal length
    (l0, r0), (lk, rk) = x_extent_at(poly, z0), x_extent_at(poly, zk)
    cl, cr = math.hypot(l0 - lk, zk - z0), math.hypot(rk - r0, zk - z0)
    u = cl + (r0 - l0) + cr
    n_l, n_r = max(1, int(round(nx * cl / u))), max(1, int(round(nx * cr / u)))
    if nx - n_l - n_r < 1:
        raise MeshError(f"cell size {cell_m} m is too coarse for the cgrid layout (no cell left on the floor)")
    return MeshPlan(tuple(lv), tuple(nz), nx, ny, dim, length_m, cell_m, "cgrid", (n_l, n_r), kb)


def block_mesh_dict(poly: np.ndarray, mp: MeshPlan) -> dict:
    """Entries of system/blockMeshDict (for foamlib) for ``poly`` laid out as ``mp``.

    Vertex order of each hex follows the v1912 User Guide, 4.3.1.3 (right-handed local
    x1 = x, x2 = z, x3 = y with the back face at y = y0): with y as the third direction
    the local (x, z, y) system is left-handed in world terms, so the back plane is the
    larger y, which keeps every block right-handed (blockMesh refuses inside-out blocks).
    """
    poly = np.asarray(poly, dtype=float)
    if mp.layout == "hybrid":
        raise MeshError("the hybrid layout has hanging nodes: it is written as a polyMesh (write_poly_mesh), not by blockMesh")
    if mp.layout == "cgrid":
        return _cgrid_block_mesh_dict(poly, mp)
    if mp.dim == 2:
        y_back, y_front = mp.cell_m / 2, -mp.cell_m / 2
    else:
        y_back, y_front = mp.length_m / 2, -mp.length_m / 2
    levels = mp.levels_m
    # vertex ids: for level k: left back, right back, left front, right front
    verts: list[list[float]] = []
    for z in levels:
        xl, xr = x_extent_at(poly, z)
        verts += [[xl, y_back, z], [xr, y_back, z], [xl, y_front, z], [xr, y_front, z]]

    def vid(k: int, side: str, plane: str) -> int:
        return 4 * k + {"lb": 0, "rb": 1, "lf": 2, "rf": 3}[side[0] + plane]

    blocks: list = []
    walls: list = []
    front: list = []
    back: list = []
    for k, n in enumerate(mp.nz):
        # local x1 along +x, x2 along +z, x3 from back (y_back) to front (y_front):
        # (x, z, -y) is right-handed, so the hex is valid.
        v0, v1 = vid(k, "l", "b"), vid(k, "r", "b")
        v2, v3 = vid(k + 1, "r", "b"), vid(k + 1, "l", "b")
        v4, v5 = vid(k, "l", "f"), vid(k, "r", "f")
        v6, v7 = vid(k + 1, "r", "f"), vid(k + 1, "l", "f")
        blocks += ["hex", [v0, v1, v2, v3, v4, v5, v6, v7], [mp.nx, n, mp.ny], "simpleGrading", [1, 1, 1]]
        walls += [[v0, v4, v7, v3], [v1, v2, v6, v5]]  # left, right
        if k == 0:
            walls.append([v0, v1, v5, v4])  # floor
        if k == len(mp.nz) - 1:
            walls.append([v3, v7, v6, v2])  # roof
        back.append([v0, v3, v2, v1])
        front.append([v4, v5, v6, v7])
    side_type = "empty" if mp.dim == 2 else "wall"
    boundary = [
        ("walls", {"type": "wall", "faces": walls}),
        ("front", {"type": side_type, "faces": front}),
        ("back", {"type": side_type, "faces": back}),
    ]
    return {
        "scale": 1,
        "vertices": verts,
        "blocks": blocks,
        "edges": [],
        "boundary": boundary,
        "mergePatchPairs": [],
    }


@dataclass(frozen=True)
class _Block:
    """One hex block in the x-z plane: straight edges, corners counter-clockwise from the lower
    left (blockMesh v0..v3), ``ni`` cells along v0->v1 (uniform), node fractions ``eta`` along
    v0->v3 (and v1->v2, identical), wall sides among "bottom", "right", "top", "left"."""

    corners: tuple
    ni: int
    eta: tuple
    walls: tuple

    def nodes(self) -> np.ndarray:
        """(nj + 1, ni + 1, 2) node positions: the bilinear map of (i / ni, eta_j), which is what
        blockMesh makes of a straight-edged block whose opposite edges share one grading."""
        p00, p10, p11, p01 = (np.asarray(c, float) for c in self.corners)
        xi = np.arange(self.ni + 1)[None, :, None] / self.ni
        et = np.asarray(self.eta, float)[:, None, None]
        return (1 - xi) * (1 - et) * p00 + xi * (1 - et) * p10 + xi * et * p11 + (1 - xi) * et * p01


def _blocks(poly: np.ndarray, mp: MeshPlan) -> list[_Block]:
    """The layout's blocks in blockMeshDict order (= blockMesh's cell order, block by block)."""
    out = []
    lv = mp.levels_m
    if mp.layout == "rows":
        for k, n in enumerate(mp.nz):
            a, b = lv[k], lv[k + 1]
            (la, ra), (lb, rb) = x_extent_at(poly, a), x_extent_at(poly, b)
            walls = ("left", "right") + (("bottom",) if k == 0 else ()) + (("top",) if k == len(mp.nz) - 1 else ())
            out.append(_Block(((la, a), (ra, a), (rb, b), (lb, b)), mp.nx, tuple(np.arange(n + 1) / n), walls))
        return out
    kb = mp.k_cgrid
    z0, zk, zb = lv[0], lv[1], lv[kb]
    (l0, r0), (lk, rk), (lb, rb) = (x_extent_at(poly, z) for z in (z0, zk, zb))
    n_l, n_r = mp.n_side
    w = (rb - lb) / mp.nx
    zw = mp.z_faces_m()
    zw = zw[(zw >= zk - 1e-12) & (zw <= zb + 1e-12)]
    eta = tuple((zw - zk) / (zb - zk))
    yl, yr = (lb + n_l * w, zb), (rb - n_r * w, zb)
    out += [
        _Block(((lk, zk), (l0, z0), yl, (lb, zb)), n_l, eta, ("bottom", "left")),
        _Block(((l0, z0), (r0, z0), yr, yl), mp.nx - n_l - n_r, eta, ("bottom",)),
        _Block(((r0, z0), (rk, zk), (rb, zb), yr), n_r, eta, ("bottom", "right")),
    ]
    cuts = (0, n_l, mp.nx - n_r, mp.nx)
    for k in range(kb, len(mp.nz)):
        a, b, n = lv[k], lv[k + 1], mp.nz[k]
        (la, ra), (lb_, rb_) = x_extent_at(poly, a), x_extent_at(poly, b)
        wa, wb = (ra - la) / mp.nx, (rb_ - lb_) / mp.nx
        for m in range(3):
            i0, i1 = cuts[m], cuts[m + 1]
            walls = (("left",) if m == 0 else ()) + (("right",) if m == 2 else ()) + (("top",) if k == len(mp.nz) - 1 else ())
            out.append(_Block(((la + i0 * wa, a), (la + i1 * wa, a), (lb_ + i1 * wb, b), (lb_ + i0 * wb, b)),
                              i1 - i0, tuple(np.arange(n + 1) / n), walls))
    return out


def _cgrid_block_mesh_dict(poly: np.ndarray, mp: MeshPlan) -> dict:
    """blockMeshDict entries of the cgrid layout (same conventions as :func:`block_mesh_dict`)."""
    if mp.dim == 2:
        y_back, y_front = mp.cell_m / 2, -mp.cell_m / 2
    else:
        y_back, y_front = mp.length_m / 2, -mp.length_m / 2
    blocks_2d = _blocks(poly, mp)
    ids: dict = {}
    verts: list[list[float]] = []

    def vid(pt, plane):
        key = (round(float(pt[0]), 10), round(float(pt[1]), 10))
        if key not in ids:
            ids[key] = len(verts)
            verts.append([float(pt[0]), y_back, float(pt[1])])
            verts.append([float(pt[0]), y_front, float(pt[1])])
        return ids[key] + (0 if plane == "b" else 1)

    # wall rows of the C-grid side edges: one multi-grading section per row (length and cell
    # fractions, expansion 1), so the wall nodes are the plan's z_faces (gauge bands included)
    kb = mp.k_cgrid
    lv = mp.levels_m
    nj = sum(mp.nz[1:kb])
    spec = [[(lv[k + 1] - lv[k]) / (lv[kb] - lv[1]), mp.nz[k] / nj, 1] for k in range(1, kb)]
    blocks, walls, front, back = [], [], [], []
    for bi, blk in enumerate(blocks_2d):
        c = blk.corners
        v0, v1, v2, v3 = (vid(p, "b") for p in c)
        v4, v5, v6, v7 = (vid(p, "f") for p in c)
        nj_b = len(blk.eta) - 1
        if bi < 3:
            grading = ["edgeGrading", [1, 1, 1, 1, spec, spec, spec, spec, 1, 1, 1, 1]]
        else:
            grading = ["simpleGrading", [1, 1, 1]]
        blocks += ["hex", [v0, v1, v2, v3, v4, v5, v6, v7], [blk.ni, nj_b, mp.ny], *grading]
        side = {"bottom": [v0, v1, v5, v4], "top": [v3, v7, v6, v2], "left": [v0, v4, v7, v3],
                "right": [v1, v2, v6, v5]}
        walls += [side[wn] for wn in blk.walls]
        back.append([v0, v3, v2, v1])
        front.append([v4, v5, v6, v7])
    side_type = "empty" if mp.dim == 2 else "wall"
    return {
        "scale": 1,
        "vertices": verts,
        "blocks": blocks,
        "edges": [],
        "boundary": [
            ("walls", {"type": "wall", "faces": walls}),
            ("front", {"type": side_type, "faces": front}),
            ("back", {"type": side_type, "faces": back}),
        ],
        "mergePatchPairs": [],
    }


def cell_polygons(poly: np.ndarray, mp: MeshPlan) -> np.ndarray:
    """(n, 4, 2) x-z corners of every cell of one y layer, in blockMesh's cell order per block
    (x1 fastest, then x2); cells are straight-edged quadrilaterals (counter-clockwise). Hybrid: the
    polyMesh's cell order of one layer (:func:`_hybrid_quads`); a cell with a hanging node is still
    this quadrilateral (the node lies on its straight edge)."""
    if mp.layout == "hybrid":
        return _hybrid_quads(np.asarray(poly, float), mp)[0]
    out = []
    for blk in _blocks(np.asarray(poly, float), mp):
        nd = blk.nodes()
        q = np.stack([nd[:-1, :-1], nd[:-1, 1:], nd[1:, 1:], nd[1:, :-1]], axis=2)  # (nj, ni, 4, 2)
        out.append(q.reshape(-1, 4, 2))
    return np.concatenate(out)


def _area(p: np.ndarray) -> float:
    x, z = p[:, 0], p[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(z, -1)) - np.dot(z, np.roll(x, -1))))


def _below(p: np.ndarray, d: float) -> float:
    """Area of the part of polygon ``p`` below z = d (Sutherland-Hodgman, one half-plane)."""
    out = []
    for i in range(len(p)):
        a, b = p[i], p[(i + 1) % len(p)]
        if a[1] <= d:
            out.append(a)
        if (a[1] <= d) != (b[1] <= d):
            out.append(a + (d - a[1]) / (b[1] - a[1]) * (b - a))
    return _area(np.array(out)) if len(out) >= 3 else 0.0


def water_fraction(poly: np.ndarray, mp: MeshPlan, fill_depth_m: float) -> np.ndarray:
    """Exact water volume fraction of every cell (blockMesh order, 2D or 3D) for a calm surface
    at ``fill_depth_m``, for either layout. For ``rows`` it equals ``case.initial_alpha``."""
    poly = np.asarray(poly, float)
    if mp.layout == "hybrid":  # poly_mesh: layer by layer, y slowest
        q = cell_polygons(poly, mp)
        return np.tile(np.array([min(1.0, _below(c, fill_depth_m) / _area(c)) for c in q]), mp.ny)
    out = []
    for blk in _blocks(poly, mp):
        nd = blk.nodes()
        q = np.stack([nd[:-1, :-1], nd[:-1, 1:], nd[1:, 1:], nd[1:, :-1]], axis=2).reshape(-1, 4, 2)
        f = np.array([min(1.0, _below(c, fill_depth_m) / _area(c)) for c in q])
        out.append(np.tile(f, mp.ny))  # blockMesh: x1 fastest, then x2, then x3 (y)
    return np.concatenate(out)


# --- hybrid layout: rows over the floor and walls, columns over the bottom chamfers ---------------

HYBRID_MIN_FRAC = 0.4  # a chamfer column's bottom cell is at least this x the cell size tall at its low side


def _z_bottom(poly: np.ndarray, x: float) -> float:
    """Height of the section's lower boundary at ``x`` (convex polygon: the lowest edge crossing)."""
    zs = []
    for i in range(len(poly)):
        (x0, z0), (x1, z1) = poly[i], poly[(i + 1) % len(poly)]
        if abs(x1 - x0) < _EPS:
            continue
        if min(x0, x1) - 1e-12 <= x <= max(x0, x1) + 1e-12:
            zs.append(z0 + (x - x0) / (x1 - x0) * (z1 - z0))
    return float(min(zs))


def _hybrid_plan(poly, levels, bands, nz, ny, dim, length_m, cell_m) -> MeshPlan:
    """The rows plan with piecewise-uniform x nodes (left chamfer | floor | right chamfer), so that
    both floor knuckles are nodes with a vertical grid line through them (module docstring)."""
    z0, zk, zw = _cgrid_shape(poly)
    (l0, r0), (lk, rk) = x_extent_at(poly, z0), x_extent_at(poly, zk)
    if any(levels[k] < zk - 1e-12 for k in bands):
        raise MeshError("hybrid layout: a gauge on the bottom chamfer is not supported (use layout='rows')")
    n_l = max(1, int(round((l0 - lk) / cell_m)))
    n_f = max(1, int(round((r0 - l0) / cell_m)))
    n_r = max(1, int(round((rk - r0) / cell_m)))
    xs = np.concatenate([np.linspace(lk, l0, n_l + 1), np.linspace(l0, r0, n_f + 1)[1:], np.linspace(r0, rk, n_r + 1)[1:]])
    nx = n_l + n_f + n_r
    frac = tuple(float(f) for f in (xs - lk) / (rk - lk))
    mp = MeshPlan(tuple(levels), tuple(nz), nx, ny, dim, length_m, cell_m, "hybrid", (n_l, n_r), 0, frac)
    quads, tops = _hybrid_quads(poly, mp)
    return MeshPlan(tuple(levels), tuple(nz), nx, ny, dim, length_m, cell_m, "hybrid", (n_l, n_r), 0, frac,
                    len(quads), float(max(tops)))


def _hybrid_quads(poly: np.ndarray, mp: MeshPlan) -> tuple[np.ndarray, list]:
    """(n, 4, 2) cell corners (counter-clockwise from the lower left) of the hybrid layout, row by row
    bottom to top and left to right within a row; and each column's bottom-cell top height.

    Columns (x_i..x_i+1, the wall-zone nodes) run from the lower boundary up. Over the floor the
    lower boundary is a row line, so the column is plain rows. Over a chamfer the column's first cell
    runs from the chamfer segment up to the lowest row line at least ``HYBRID_MIN_FRAC`` cells above
    the segment's higher end (the column at a wall knuckle: the first row line above the knuckle, so
    its wall face is the rows layout's first wall row and a gauge band on the wall stays whole);
    above it the column has the rows' rectangles. Row lines that the
    chamfer cuts off end on a column line (a hanging node of the neighbouring bottom cell, which is
    still a straight-edged quadrilateral). At and above the knuckle height the rows are those of the
    ``rows`` layout (fanned in the top chamfer rows, with the same node fractions)."""
    z0, zk, zw = _cgrid_shape(poly)
    zf = mp.z_faces_m()
    fr = mp.fractions()
    lk, rk = x_extent_at(poly, zk)
    xs = lk + fr * (rk - lk)
    tops = []
    for i in range(mp.nx):
        cb = max(_z_bottom(poly, xs[i]), _z_bottom(poly, xs[i + 1]))
        if cb <= z0 + 1e-12:
            tops.append(float(zf[1]))  # over the floor: the first row
            continue
        wall = i in (0, mp.nx - 1) and abs(cb - zk) < 1e-12  # the column at a wall knuckle
        # at a wall knuckle: the first row line above it (the rows plan keeps rows >= 0.3 cell), so the
        # bottom cell's wall face is the rows layout's first wall row and never swallows a gauge band
        ok = zf[zf > cb + 1e-12] if wall else zf[zf >= cb + HYBRID_MIN_FRAC * mp.cell_m - 1e-12]
        if not len(ok):
            raise MeshError("hybrid layout: no row line above a chamfer column")
        tops.append(float(ok[0]))
    out = []
    for j in range(len(zf) - 1):
        a, b = zf[j], zf[j + 1]
        if b <= zk + 1e-12:
            xa = xb = xs
        else:
            (la, ra), (lb, rb) = x_extent_at(poly, a), x_extent_at(poly, b)
            xa, xb = la + fr * (ra - la), lb + fr * (rb - lb)
        for i in range(mp.nx):
            t = tops[i]
            if abs(b - t) < 1e-12:  # the column's bottom cell
                out.append([(xs[i], _z_bottom(poly, xs[i])), (xs[i + 1], _z_bottom(poly, xs[i + 1])),
                            (xb[i + 1], b), (xb[i], b)])
            elif a >= t - 1e-12:
                out.append([(xa[i], a), (xa[i + 1], a), (xb[i + 1], b), (xb[i], b)])
    return np.array(out, float), tops


def _poly_topology(quads: np.ndarray) -> tuple[np.ndarray, list]:
    """Points (m, 2) and, per cell, its vertex ids counter-clockwise, with the hanging nodes that
    neighbouring cells put on its vertical edges (so that every edge is shared by at most 2 cells)."""
    key = lambda x, z: (round(float(x) * 1e9), round(float(z) * 1e9))
    ids: dict = {}
    pts = []
    for q in quads:
        for x, z in q:
            k = key(x, z)
            if k not in ids:
                ids[k] = len(pts)
                pts.append((float(x), float(z)))
    by_x: dict = {}
    for (kx, kz), i in ids.items():
        by_x.setdefault(kx, []).append((kz, i))
    for v in by_x.values():
        v.sort()
    cells = []
    for q in quads:
        c = [ids[key(*p)] for p in q]
        poly = []
        for m in range(4):
            p0, p1 = q[m], q[(m + 1) % 4]
            poly.append(c[m])
            k0, k1 = key(*p0), key(*p1)
            if k0[0] == k1[0]:  # a vertical edge: insert the points strictly between its ends
                lo, hi = sorted((k0[1], k1[1]))
                mid = [i for kz, i in by_x[k0[0]] if lo < kz < hi]
                poly += mid if k1[1] > k0[1] else mid[::-1]
        cells.append(poly)
    return np.array(pts), cells


def poly_mesh(poly: np.ndarray, mp: MeshPlan, scale: float = 1.0) -> dict:
    """The hybrid layout as an OpenFOAM polyMesh: {"points": (n, 3), "faces": [[ids]], "owner",
    "neighbour", "patches": [(name, type, start, size)]}, in ``scale`` units per metre.

    2D: one layer y in [-cell/2, cell/2], front/back ``empty``; 3D: ``ny`` layers over the tank
    length, front/back walls (as ``block_mesh_dict``). Cells: layer by layer (y slowest), in
    :func:`cell_polygons` order within a layer. Faces follow the v1912 User Guide 4.1.2 rules:
    internal faces first, in upper-triangular order (by owner, then neighbour), normals from owner
    to neighbour (right-hand rule on the point order); then the boundary faces patch by patch,
    normals outward."""
    if mp.layout != "hybrid":
        raise MeshError("poly_mesh writes the hybrid layout only (the others go through blockMesh)")
    quads, _ = _hybrid_quads(np.asarray(poly, float), mp)
    pts2, cells = _poly_topology(quads)
    n2, nc2 = len(pts2), len(cells)
    if mp.dim == 2:
        ys = np.array([-mp.cell_m / 2, mp.cell_m / 2])
    else:
        ys = np.linspace(-mp.length_m / 2, mp.length_m / 2, mp.ny + 1)
    nl = len(ys) - 1
    points = np.concatenate([np.column_stack([pts2[:, 0], np.full(n2, y), pts2[:, 1]]) for y in ys]) * scale
    # 2D edges: (a, b) in the owner's counter-clockwise order -> cells
    edges: dict = {}
    for c, vs in enumerate(cells):
        for m in range(len(vs)):
            a, b = vs[m], vs[(m + 1) % len(vs)]
            edges.setdefault((min(a, b), max(a, b)), []).append((c, a, b))
    internal, walls = [], []
    for (lo, hi), users in edges.items():
        if len(users) > 2:
            raise MeshError("hybrid layout: an edge is shared by more than two cells (bug)")
        for lay in range(nl):
            if len(users) == 2:
                (c0, a, b), (c1, _, _) = sorted(users)
                own, nei = lay * nc2 + c0, lay * nc2 + c1
                # counter-clockwise a -> b of the owner: outward normal (x, z) = (dz, -dx); the quad
                # (a, a', b', b) with ' = next y plane has that normal (right-hand rule)
                internal.append((own, nei, [a + lay * n2, a + (lay + 1) * n2, b + (lay + 1) * n2, b + lay * n2]))
            else:
                c0, a, b = users[0]
                walls.append((lay * nc2 + c0, [a + lay * n2, a + (lay + 1) * n2, b + (lay + 1) * n2, b + lay * n2]))
    # y-planes: a cell polygon counter-clockwise in (x, z) has its normal along -y
    for lay in range(1, nl):
        for c, vs in enumerate(cells):
            internal.append(((lay - 1) * nc2 + c, lay * nc2 + c, [v + lay * n2 for v in vs[::-1]]))
    front = [(c, [v for v in vs]) for c, vs in enumerate(cells)]  # y = ys[0], outward -y
    back = [((nl - 1) * nc2 + c, [v + nl * n2 for v in vs[::-1]]) for c, vs in enumerate(cells)]
    internal.sort(key=lambda f: (f[0], f[1]))
    faces = [f[2] for f in internal]
    owner = [f[0] for f in internal]
    neighbour = [f[1] for f in internal]
    side_type = "empty" if mp.dim == 2 else "wall"
    patches = []
    for name, typ, lst in (("walls", "wall", sorted(walls)), ("front", side_type, front), ("back", side_type, back)):
        patches.append((name, typ, len(faces), len(lst)))
        faces += [f for _, f in lst]
        owner += [o for o, _ in lst]
    return {"points": points, "faces": faces, "owner": owner, "neighbour": neighbour, "patches": patches,
            "n_cells": nl * nc2}


def write_poly_mesh(directory, poly: np.ndarray, mp: MeshPlan, scale: float = 1.0) -> dict:
    """Write :func:`poly_mesh` as ASCII ``points``, ``faces``, ``owner``, ``neighbour``, ``boundary`` into
    ``directory`` (``constant/polyMesh``); returns the mesh dict."""
    from pathlib import Path

    m = poly_mesh(poly, mp, scale)
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    note = (f'"nPoints: {len(m["points"])} nCells: {m["n_cells"]} nFaces: {len(m["faces"])} '
            f'nInternalFaces: {len(m["neighbour"])}"')

    def head(cls, obj, extra=""):
        return ("FoamFile\n{\n    version     2.0;\n    format      ascii;\n"
                f"    class       {cls};\n{extra}    location    \"constant/polyMesh\";\n    object      {obj};\n}}\n\n")

    pts = "\n".join(f"({x:.12g} {y:.12g} {z:.12g})" for x, y, z in m["points"])
    (d / "points").write_text(head("vectorField", "points") + f"{len(m['points'])}\n(\n{pts}\n)\n")
    fcs = "\n".join(f"{len(f)}(" + " ".join(map(str, f)) + ")" for f in m["faces"])
    (d / "faces").write_text(head("faceList", "faces") + f"{len(m['faces'])}\n(\n{fcs}\n)\n")
    for name, lst in (("owner", m["owner"]), ("neighbour", m["neighbour"])):
        body = "\n".join(map(str, lst))
        (d / name).write_text(head("labelList", name, f"    note        {note};\n") + f"{len(lst)}\n(\n{body}\n)\n")
    bnd = "\n".join(f"    {n}\n    {{\n        type            {t};\n" + ("        inGroups        List<word> 1(wall);\n" if t == "wall" else "")
                    + f"        nFaces          {size};\n        startFace       {start};\n    }}"
                    for n, t, start, size in m["patches"])
    (d / "boundary").write_text(head("polyBoundaryMesh", "boundary") + f"{len(m['patches'])}\n(\n{bnd}\n)\n")
    return m
