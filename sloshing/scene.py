"""Scenes: a sloshing case described as data (YAML checked against a schema).

A scene names a tank (``data/tanks/<name>.yaml`` or an inline mapping), the fill depth,
the fluids, the prescribed motion and the run's settle time and duration. Both solvers
(the Warp SPH solver in ``sph/`` and the interFoam reference in ``openfoam_cases/``) are
generated from the same :class:`Scene`.

Tank frame (see ``docs/INTERFACES.md``): x along the direction of motion, centred
(x in [-W/2, W/2]); z up from the bottom (z in [0, H]); y along the length, centred.

Source of the shipped scenes: Trimulyono, Hashimoto & Matsuda (2019), "Experimental
validation of single- and two-phase SPH on sloshing in a prismatic tank", J. Mar. Sci.
Eng. 7(8):247, doi:10.3390/jmse7080247 (Table 1, Table 2, Fig. 3).
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml

__all__ = [
    "Chamfer",
    "Fluid",
    "Gauge",
    "Motion",
    "Scene",
    "SceneError",
    "Tank",
    "WaveProbe",
    "DATA_DIR",
    "list_scenes",
    "load",
    "from_dict",
]

DATA_DIR = Path(__file__).resolve().parent.parent / "data"
SCHEMA_PATH = Path(__file__).resolve().parent / "schemas" / "scene.schema.yaml"
ON_WALL_TOLERANCE_M = 1e-6
# An interior gauge this close to a wall is a wall gauge in all but name: 1 mm is a third of interFoam's finest
# 3 mm cell and 1.25 dp at the paper's dp 0.8 mm
INTERIOR_MIN_WALL_DISTANCE_M = 1e-3


class SceneError(ValueError):
    """A malformed or impossible scene; the message is one line naming the problem."""


@dataclass(frozen=True)
class Chamfer:
    dx_m: float
    dz_m: float


@dataclass(frozen=True)
class Fluid:
    density_kg_m3: float
    kinematic_viscosity_m2_s: float

    @property
    def dynamic_viscosity_pa_s(self) -> float:
        return self.density_kg_m3 * self.kinematic_viscosity_m2_s


@dataclass(frozen=True)
class Gauge:
    """A pressure gauge (m, tank frame). A wall gauge (the paper's P1-P3) lies on the section's wall: SPH samples
    it ``gauge_offset_h`` h in along the wall normal, interFoam on the wall face. An ``interior`` gauge is a
    point inside the water region, away from every wall: both solvers sample the fluid at the point itself
    (SPH: the gauge interpolation with no offset; interFoam: the value of the cell holding it)."""

    name: str
    x_m: float
    y_m: float
    z_m: float
    note: str = ""
    interior: bool = False


@dataclass(frozen=True)
class WaveProbe:
    """A wave probe: the vertical line x = ``x_m`` (m, tank frame, from the centre line).

    The free-surface elevation above the calm level d is measured along it
    (``sloshing.probes``, variable ``elevation_m``); the line moves with the tank.
    """

    name: str
    x_m: float
    note: str = ""


@dataclass(frozen=True)
class Tank:
    name: str
    width_m: float
    height_m: float
    length_m: float
    bottom_chamfer: Chamfer
    top_chamfer: Chamfer
    roll_axis_z_m: float
    gauges: tuple[Gauge, ...]
    wave_probes: tuple[WaveProbe, ...] = ()


@dataclass(frozen=True)
class Motion:
    """Prescribed rigid motion: q(t) = A ramp(t) sin(2 pi f (t - settle)).

    ``amplitude`` is in m for sway and heave, in degrees for roll. ``table`` is the
    absolute path of a user CSV (columns time_s, x_m, z_m, theta_deg) for kind "table".
    """

    kind: str
    frequency_hz: float = 0.0
    amplitude: float = 0.0
    ramp_s: float = 10.0
    table: str | None = None

    @property
    def period_s(self) -> float:
        if self.frequency_hz <= 0:
            raise SceneError(f"motion kind {self.kind!r} has no excitation period")
        return 1.0 / self.frequency_hz


WATER = Fluid(density_kg_m3=998.2, kinematic_viscosity_m2_s=1.004e-6)
AIR = Fluid(density_kg_m3=1.204, kinematic_viscosity_m2_s=1.516e-5)


@dataclass(frozen=True)
class Scene:
    name: str
    tank: Tank
    fill_depth_m: float
    motion: Motion
    settle_s: float
    duration_s: float
    gravity_m_s2: float = 9.81
    water: Fluid = WATER
    air: Fluid = AIR
    description: str = ""
    snapshots_s: tuple[float, ...] = ()
    """instants (s, settle included) at which solvers record the free surface (probe contract snapshot_*)"""
    source: str = field(default="", compare=False)
    raw: dict = field(default_factory=dict, compare=False, repr=False)

    # --- derived geometry -------------------------------------------------------------
    @property
    def end_time_s(self) -> float:
        return self.settle_s + self.duration_s

    @property
    def roll_axis_z_m(self) -> float:
        return self.tank.roll_axis_z_m

    @property
    def gauges(self) -> tuple[Gauge, ...]:
        return self.tank.gauges

    @property
    def fill_ratio(self) -> float:
        return self.fill_depth_m / self.tank.height_m

    @property
    def wave_probes(self) -> tuple[WaveProbe, ...]:
        """The wave probes (tank frame); an empty tuple when the scene has none."""
        return self.tank.wave_probes

    def wave_probe(self, name: str) -> WaveProbe:
        for w in self.tank.wave_probes:
            if w.name == name:
                return w
        raise SceneError(f"scene {self.name!r} has no wave probe {name!r} (has {[w.name for w in self.wave_probes]})")

    def wave_probe_line_m(self, name: str) -> tuple[float, float]:
        """(z_bottom, z_top) (m, tank frame) where wave probe ``name``'s vertical line is inside the section.

        The elevation it can read spans z_bottom - d .. z_top - d.
        """
        return z_extent_at(self.section_polygon(), self.wave_probe(name).x_m)

    def gauge(self, name: str) -> Gauge:
        for g in self.tank.gauges:
            if g.name == name:
                return g
        raise SceneError(f"scene {self.name!r} has no gauge {name!r} (has {[g.name for g in self.gauges]})")

    def section_polygon(self) -> np.ndarray:
        """Tank cross-section in the x-z plane: (N, 2) vertices (m), counter-clockwise.

        Starts at the left end of the floor; chamfer legs of zero size are dropped.
        """
        return _section_polygon(self.tank)

    def fluid_polygon(self) -> np.ndarray:
        """The calm water region: the section clipped at z = fill depth (counter-clockwise)."""
        return clip_polygon_below(self.section_polygon(), self.fill_depth_m)

    def section_area_m2(self) -> float:
        return polygon_area(self.section_polygon())

    def water_area_m2(self) -> float:
        return polygon_area(self.fluid_polygon())

    def free_surface_width_m(self) -> float:
        """Width of the calm free surface (m): the l of Faltinsen's eq. 21."""
        lo, hi = x_extent_at(self.section_polygon(), self.fill_depth_m)
        return hi - lo

    def gauge_normal(self, name: str) -> tuple[float, float]:
        """Inward unit normal (nx, nz) of the wall edge that gauge ``name`` lies on (an interior gauge has none)."""
        g = self.gauge(name)
        if g.interior:
            raise SceneError(f"gauge {name} is an interior point: it lies on no wall and has no wall normal")
        edge, dist = _nearest_edge(self.section_polygon(), np.array([g.x_m, g.z_m]))
        if dist > ON_WALL_TOLERANCE_M:
            raise SceneError(f"gauge {name} at (x={g.x_m}, z={g.z_m}) m is {dist:.3g} m off the tank wall")
        return _inward_normal(self.section_polygon(), edge)

    def interior_at_height_of(self, name: str) -> tuple[str, ...]:
        """The interior gauges at gauge ``name``'s height (a wall profile's points, scene order); () when there are
        none or the scene has no gauge ``name``."""
        if name not in [g.name for g in self.gauges]:
            return ()
        z = self.gauge(name).z_m
        return tuple(g.name for g in self.gauges if g.interior and abs(g.z_m - z) < 1e-9)

    def wall_distance_m(self, name: str) -> float:
        """Distance (m) from gauge ``name`` to the nearest wall of the section: 0 for a wall gauge."""
        g = self.gauge(name)
        return float(_nearest_edge(self.section_polygon(), np.array([g.x_m, g.z_m]))[1]) if g.interior else 0.0

    def hydrostatic_pressure_pa(self, name: str) -> float:
        """Calm-water hydrostatic pressure at a gauge: rho g max(d - z, 0) (Pa).

        The paper's "pressure" is hydrodynamic: measured minus this (Trimulyono et al.
        2019, §3).
        """
        g = self.gauge(name)
        return self.water.density_kg_m3 * self.gravity_m_s2 * max(self.fill_depth_m - g.z_m, 0.0)

    def calm_pressure_pa(self, z_m, phases: int):
        """Pressure of the calm tank at height ``z_m`` (m, tank frame) relative to the calm surface z = d (Pa).

        rho_w g (d - z) for z <= d (water); above the surface -rho_a g (z - d) when the run
        models the air (``phases`` = 2), 0 when it does not (``phases`` = 1). Hydrostatics
        of a fluid at rest, p(z) = p(d) - rho g (z - d). Works on floats (returns a float)
        and arrays. The probe contract subtracts this from the solvers' total pressure
        (``sloshing.probes.make_dataset``), so a gauge that is dry at rest reads 0 at rest.
        """
        if phases not in (1, 2):
            raise SceneError(f"phases must be 1 or 2, got {phases!r}")
        z = np.asarray(z_m, dtype=float)
        g, d = self.gravity_m_s2, self.fill_depth_m
        rho_above = self.air.density_kg_m3 if phases == 2 else 0.0
        p = np.where(z <= d, self.water.density_kg_m3 * g * (d - z), -rho_above * g * (z - d)) + 0.0  # + 0.0: no -0.0 for a dry gauge
        return float(p) if p.ndim == 0 else p

    def natural_frequency(self, mode: int = 1) -> float:
        """First (or ``mode``-th) linear sloshing frequency (Hz) of the chamfered section.

        Linear potential flow over the calm-water region (``sloshing.eigen``).
        """
        from sloshing import eigen

        if mode < 1:
            raise SceneError(f"mode must be >= 1, got {mode}")
        freqs = eigen.natural_frequencies(
            self.section_polygon(), self.fill_depth_m, self.gravity_m_s2, n_modes=max(mode, 1)
        )
        return float(freqs[mode - 1])

    def with_overrides(self, **changes: Any) -> "Scene":
        """A copy with fields changed; ``end_time_s`` shortens (or lengthens) the motion.

        ``end_time_s`` < ``settle_s`` also shortens the settle time.
        """
        end = changes.pop("end_time_s", None)
        for k, v in changes.items():
            if isinstance(v, float) and not math.isfinite(v):
                raise SceneError(f"{self.name}: {k}: {v} is not a finite number")
        new = replace(self, **changes)
        if end is not None:
            if not (math.isfinite(end) and end > 0):
                raise SceneError(f"end time must be a positive finite number of seconds, got {end} s")
            settle = min(new.settle_s, end)
            new = replace(new, settle_s=settle, duration_s=end - settle)
        _check_physics(new)
        return new

    def to_dict(self) -> dict:
        """A plain mapping (inline tank) that :func:`from_dict` reads back."""
        d = dataclasses.asdict(self)
        d.pop("raw")
        d.pop("source")
        t = d["tank"]
        # interior: written only where set, so that a scene without interior gauges keeps its dict (and fingerprints)
        t["gauges"] = [{k: v for k, v in g.items() if k != "interior" or v} for g in t["gauges"]]
        t["wave_probes"] = [dict(w) for w in t["wave_probes"]]
        if not t["wave_probes"]:
            del t["wave_probes"]
        m = d["motion"]
        motion = {"kind": m["kind"], "ramp_s": m["ramp_s"]}
        if m["kind"] in ("sway", "heave"):
            motion.update(frequency_hz=m["frequency_hz"], amplitude_m=m["amplitude"])
        elif m["kind"] == "roll":
            motion.update(frequency_hz=m["frequency_hz"], amplitude_deg=m["amplitude"])
        elif m["kind"] == "table":
            motion.update(table=m["table"])
            if m["frequency_hz"]:
                motion["frequency_hz"] = m["frequency_hz"]
        d["motion"] = motion
        d["snapshots_s"] = list(d["snapshots_s"])
        if not d["snapshots_s"]:
            del d["snapshots_s"]
        return d


# ----------------------------------------------------------------------------------------
# geometry helpers
def polygon_area(poly: np.ndarray) -> float:
    """Signed area (m^2) by the shoelace formula; positive for counter-clockwise."""
    x, z = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.sum(x * np.roll(z, -1) - np.roll(x, -1) * z))


def clip_polygon_below(poly: np.ndarray, z_cut: float) -> np.ndarray:
    """Sutherland–Hodgman clip of a polygon to the half plane z <= z_cut."""
    out = []
    n = len(poly)
    for i in range(n):
        p, q = poly[i], poly[(i + 1) % n]
        p_in, q_in = p[1] <= z_cut, q[1] <= z_cut
        if p_in:
            out.append(p)
        if p_in != q_in:
            s = (z_cut - p[1]) / (q[1] - p[1])
            out.append(p + s * (q - p))
    return np.array(out, dtype=float)


def point_in_polygon(poly: np.ndarray, pt: np.ndarray, tol: float = ON_WALL_TOLERANCE_M) -> bool:
    """True where ``pt`` is inside the convex counter-clockwise polygon (or on it, within tol)."""
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        e = b - a
        cross = e[0] * (pt[1] - a[1]) - e[1] * (pt[0] - a[0])
        if cross < -tol * np.hypot(*e):
            return False
    return True


def _section_polygon(t: Tank) -> np.ndarray:
    w2, h = 0.5 * t.width_m, t.height_m
    bx, bz = t.bottom_chamfer.dx_m, t.bottom_chamfer.dz_m
    tx, tz = t.top_chamfer.dx_m, t.top_chamfer.dz_m
    pts = [
        (-w2 + bx, 0.0),
        (w2 - bx, 0.0),
        (w2, bz),
        (w2, h - tz),
        (w2 - tx, h),
        (-w2 + tx, h),
        (-w2, h - tz),
        (-w2, bz),
    ]
    dedup = []
    for p in pts:
        if not dedup or np.hypot(p[0] - dedup[-1][0], p[1] - dedup[-1][1]) > 1e-12:
            dedup.append(p)
    if np.hypot(dedup[0][0] - dedup[-1][0], dedup[0][1] - dedup[-1][1]) <= 1e-12:
        dedup.pop()
    return np.array(dedup, dtype=float)


def x_extent_at(poly: np.ndarray, z: float, tol: float = 1e-12) -> tuple[float, float]:
    """(x_left, x_right) of a convex polygon cut by the horizontal line at height z (m).

    A horizontal edge counts only when z lies on it (within ``tol``); raises
    :class:`SceneError` when the line misses the polygon.
    """
    xs = []
    n = len(poly)
    for i in range(n):
        p, q = poly[i], poly[(i + 1) % n]
        lo, hi = min(p[1], q[1]), max(p[1], q[1])
        if hi - lo <= tol:
            if abs(z - p[1]) <= tol:
                xs.extend([p[0], q[0]])
        elif lo - tol <= z <= hi + tol:
            s = min(max((z - p[1]) / (q[1] - p[1]), 0.0), 1.0)
            xs.append(p[0] + s * (q[0] - p[0]))
    if not xs:
        raise SceneError(f"height z={z} m is outside the tank section")
    return min(xs), max(xs)


def z_extent_at(poly: np.ndarray, x: float, tol: float = 1e-12) -> tuple[float, float]:
    """(z_bottom, z_top) of a convex polygon cut by the vertical line at x (m).

    The transpose of :func:`x_extent_at`; raises :class:`SceneError` when the line misses.
    """
    try:
        lo, hi = x_extent_at(poly[:, ::-1], x, tol)
        return float(lo), float(hi)
    except SceneError:
        raise SceneError(f"x={x} m is outside the tank section") from None


def _nearest_edge(poly: np.ndarray, pt: np.ndarray) -> tuple[int, float]:
    best, best_d = -1, math.inf
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        e = b - a
        s = np.clip(np.dot(pt - a, e) / np.dot(e, e), 0.0, 1.0)
        d = float(np.hypot(*(a + s * e - pt)))
        if d < best_d:
            best, best_d = i, d
    return best, best_d


def _inward_normal(poly: np.ndarray, edge: int) -> tuple[float, float]:
    a, b = poly[edge], poly[(edge + 1) % len(poly)]
    e = (b - a) / np.hypot(*(b - a))
    return (float(-e[1]), float(e[0]))  # left normal of a counter-clockwise edge points inward


# ----------------------------------------------------------------------------------------
# loading
class YamlLoader(yaml.SafeLoader):
    """PyYAML's safe loader with YAML 1.2 (core schema) floats.

    YAML 1.1, which PyYAML implements, requires a dot in a float, so ``5e-3`` is read as
    the *string* "5e-3"; YAML 1.2 (§10.3.2, core schema) reads it as 0.005, as any user
    expects. Only the float rule changes; ``.inf`` and ``.nan`` still parse (and scenes
    refuse them: :func:`_refuse_non_finite`).
    """


YamlLoader.yaml_implicit_resolvers = {
    k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:float"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
YamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?
                 |[-+]?\.(?:inf|Inf|INF)
                 |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."),
)


def load_yaml(text: str):
    """Parse YAML text with :class:`YamlLoader` (YAML 1.2 floats)."""
    return yaml.load(text, Loader=YamlLoader)  # noqa: S506 - a SafeLoader subclass


def _refuse_non_finite(doc: Any, where: str, path: str = "") -> None:
    """SceneError naming the first infinite or NaN number (``.inf``, ``.nan``) in a document."""
    if isinstance(doc, dict):
        for k, v in doc.items():
            _refuse_non_finite(v, where, f"{path}/{k}" if path else str(k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            _refuse_non_finite(v, where, f"{path}/{i}")
    elif isinstance(doc, float) and not math.isfinite(doc):
        raise SceneError(f"{where}: {path or '(top level)'}: {doc} is not a finite number")


def _schema() -> dict:
    with open(SCHEMA_PATH) as f:
        return yaml.safe_load(f)


def _validate(doc: Any, where: str) -> None:
    import jsonschema

    _refuse_non_finite(doc, where)
    validator = jsonschema.Draft202012Validator(_schema())
    errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))
    if errors:
        e = errors[0]
        path = "/".join(str(p) for p in e.absolute_path) or "(top level)"
        msg = e.message if len(e.message) < 160 else e.message[:157] + "..."
        raise SceneError(f"{where}: {path}: {msg}")


def list_scenes() -> list[str]:
    """Names of the scenes shipped in data/scenes/."""
    return sorted(p.stem for p in (DATA_DIR / "scenes").glob("*.yaml"))


def _resolve(name_or_path: str | Path) -> Path:
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml"):
        if not p.is_file():
            raise SceneError(f"scene file not found: {p}")
        return p
    cand = DATA_DIR / "scenes" / f"{name_or_path}.yaml"
    if cand.is_file():
        return cand
    known = ", ".join(list_scenes()) or "none"
    raise SceneError(f"unknown scene {str(name_or_path)!r} (known: {known})")


def _read_mapping(path: Path, what: str) -> dict:
    """A YAML file that must hold a mapping (a scene, a tank); one-line SceneError otherwise."""
    try:
        doc = load_yaml(path.read_text())
    except yaml.YAMLError as exc:
        first = str(exc).splitlines()[0] if str(exc) else "YAML error"
        raise SceneError(f"{path}: not valid YAML: {first}") from None
    if not isinstance(doc, dict):
        raise SceneError(f"{path}: a {what} must be a YAML mapping")
    return doc


def load(name_or_path: str | Path) -> Scene:
    """Load and validate a scene by name (``data/scenes/<name>.yaml``) or path."""
    path = _resolve(name_or_path)
    doc = _read_mapping(path, "scene")
    doc.setdefault("name", path.stem)
    return from_dict(doc, where=str(path), base_dir=path.parent)


def _load_tank(name: str, where: str) -> dict:
    p = DATA_DIR / "tanks" / f"{name}.yaml"
    if not p.is_file():
        raise SceneError(f"{where}: tank: unknown tank {name!r} (no {p})")
    doc = _read_mapping(p, "tank")
    doc.setdefault("name", name)
    _validate({"tank": doc, "fill_depth_m": 1, "motion": {"kind": "rest"}, "settle_s": 0, "duration_s": 0}, str(p))
    return doc


def from_dict(doc: dict, where: str = "scene", base_dir: Path | None = None) -> Scene:
    """Build a :class:`Scene` from a mapping in the schema's form (validated)."""
    _validate(doc, where)
    tank_doc = _load_tank(doc["tank"], where) if isinstance(doc["tank"], str) else dict(doc["tank"])
    gauges_doc = doc.get("gauges", tank_doc["gauges"])
    gauges = tuple(
        Gauge(name=g["name"], x_m=float(g["x_m"]), y_m=float(g.get("y_m", 0.0)), z_m=float(g["z_m"]), note=g.get("note", ""),
              interior=bool(g.get("interior", False)))
        for g in gauges_doc
    )
    waves_doc = doc.get("wave_probes", tank_doc.get("wave_probes", []))
    wave_probes = tuple(WaveProbe(name=w["name"], x_m=float(w["x_m"]), note=w.get("note", "")) for w in waves_doc)
    tank = Tank(
        name=tank_doc.get("name", "inline"),
        width_m=float(tank_doc["width_m"]),
        height_m=float(tank_doc["height_m"]),
        length_m=float(tank_doc["length_m"]),
        bottom_chamfer=Chamfer(**{k: float(v) for k, v in tank_doc["bottom_chamfer"].items()}),
        top_chamfer=Chamfer(**{k: float(v) for k, v in tank_doc["top_chamfer"].items()}),
        roll_axis_z_m=float(doc.get("roll_axis_z_m", tank_doc["roll_axis_z_m"])),
        gauges=gauges,
        wave_probes=wave_probes,
    )
    m = doc["motion"]
    kind = m["kind"]
    table = None
    if kind == "table":
        tp = Path(m["table"])
        if not tp.is_absolute():
            tp = (base_dir or Path.cwd()) / tp
        table = str(tp)
    amplitude = m.get("amplitude_deg", 0.0) if kind == "roll" else m.get("amplitude_m", 0.0)
    motion = Motion(
        kind=kind,
        frequency_hz=float(m.get("frequency_hz", 0.0)),
        amplitude=float(amplitude),
        ramp_s=float(m.get("ramp_s", 10.0)),
        table=table,
    )
    scene = Scene(
        name=str(doc.get("name", "scene")),
        tank=tank,
        fill_depth_m=float(doc["fill_depth_m"]),
        motion=motion,
        settle_s=float(doc["settle_s"]),
        duration_s=float(doc["duration_s"]),
        gravity_m_s2=float(doc.get("gravity_m_s2", 9.81)),
        water=Fluid(**doc["water"]) if "water" in doc else WATER,
        air=Fluid(**doc["air"]) if "air" in doc else AIR,
        description=str(doc.get("description", "")),
        snapshots_s=tuple(sorted(float(t) for t in doc.get("snapshots_s", ()))),
        source=where,
        raw=doc,
    )
    _check_physics(scene, where)
    return scene


def _check_physics(s: Scene, where: str | None = None) -> None:
    """Checks the schema cannot express: chamfers fit, fill inside the tank, gauges on the wall, wave probes inside."""
    where = where or s.source or s.name
    t = s.tank
    if t.bottom_chamfer.dx_m + t.top_chamfer.dx_m > 0 and (
        2 * max(t.bottom_chamfer.dx_m, t.top_chamfer.dx_m) >= t.width_m
    ):
        raise SceneError(f"{where}: tank: chamfers of {t.bottom_chamfer.dx_m}/{t.top_chamfer.dx_m} m do not fit a {t.width_m} m wide tank")
    if t.bottom_chamfer.dz_m + t.top_chamfer.dz_m >= t.height_m:
        raise SceneError(f"{where}: tank: chamfer heights {t.bottom_chamfer.dz_m} + {t.top_chamfer.dz_m} m reach past the {t.height_m} m tank height")
    if not 0 < s.fill_depth_m < t.height_m:
        raise SceneError(f"{where}: fill_depth_m: {s.fill_depth_m} m is not inside the {t.height_m} m high tank")
    poly = _section_polygon(t)
    names = [g.name for g in t.gauges]
    if len(set(names)) != len(names):
        raise SceneError(f"{where}: gauges: duplicate gauge names {names}")
    for g in t.gauges:
        pt = np.array([g.x_m, g.z_m])
        if not point_in_polygon(poly, pt):
            raise SceneError(f"{where}: gauge {g.name} at (x={g.x_m}, z={g.z_m}) m lies outside the tank section")
        if abs(g.y_m) > 0.5 * t.length_m:
            raise SceneError(f"{where}: gauge {g.name} at y={g.y_m} m lies outside the {t.length_m} m long tank")
        _, dist = _nearest_edge(poly, pt)
        if g.interior and dist < INTERIOR_MIN_WALL_DISTANCE_M:
            raise SceneError(f"{where}: interior gauge {g.name} at (x={g.x_m}, z={g.z_m}) m is {dist:.3g} m from the wall "
                             f"(at least {INTERIOR_MIN_WALL_DISTANCE_M} m; a point on the wall is a wall gauge)")
        if not g.interior and dist > ON_WALL_TOLERANCE_M:
            raise SceneError(f"{where}: gauge {g.name} at (x={g.x_m}, z={g.z_m}) m is {dist:.3g} m inside the tank, not on a wall "
                             "(a point inside the water is a gauge with interior: true)")
    wnames = [w.name for w in t.wave_probes]
    if len(set(wnames)) != len(wnames):
        raise SceneError(f"{where}: wave_probes: duplicate wave probe names {wnames}")
    for w in t.wave_probes:
        if not abs(w.x_m) < 0.5 * t.width_m:
            raise SceneError(f"{where}: wave probe {w.name} at x={w.x_m} m is not inside the {t.width_m} m wide tank "
                             f"(|x| < {0.5 * t.width_m} m)")
    if s.motion.kind in ("sway", "heave", "roll") and s.motion.frequency_hz <= 0:
        raise SceneError(f"{where}: motion: frequency_hz must be positive")
    if s.motion.kind == "roll" and s.roll_axis_z_m < 0:
        raise SceneError(f"{where}: roll_axis_z_m: {s.roll_axis_z_m} m is below the tank bottom")
    if s.end_time_s <= 0:
        raise SceneError(f"{where}: settle_s + duration_s must be positive")
    if s.motion.kind == "table":
        if not Path(s.motion.table).is_file():
            raise SceneError(f"{where}: motion: table file not found: {s.motion.table}")
        from sloshing import motion as _motion  # here: sloshing.motion imports this module

        try:  # the table itself (columns, finite values, increasing time) and its span 0..end
            _motion.read_csv(s.motion.table, axis_z_m=s.roll_axis_z_m).require(
                0.0, s.end_time_s, what=f"motion table {s.motion.table}")
        except _motion.MotionError as exc:
            raise SceneError(f"{where}: motion: {exc}") from None
