"""Scenes: the shipped scenes load, their geometry is consistent, bad input fails in one line."""

import subprocess
import sys

import numpy as np
import pytest
import yaml

from sloshing import scene
from sloshing.scene import SceneError


@pytest.mark.parametrize("name", scene.list_scenes())
def test_every_shipped_scene_loads_with_gauges_on_walls(name):
    s = scene.load(name)
    poly = s.section_polygon()
    assert scene.polygon_area(poly) > 0, "section must be counter-clockwise"
    for g in s.gauges:
        if g.interior:   # a point in the water, off every wall (test_interior_gauges)
            assert scene.point_in_polygon(poly, np.array([g.x_m, g.z_m]), tol=0)
            continue
        n = np.array(s.gauge_normal(g.name))
        assert abs(np.hypot(*n) - 1) < 1e-12
        # a point a little along the inward normal is inside the tank
        assert scene.point_in_polygon(poly, np.array([g.x_m, g.z_m]) + 1e-3 * n, tol=0)


def test_paper_scenes_present():
    names = set(scene.list_scenes())
    for n in ["p25-sway-1.08hz-6.52mm", "p25-roll-1.04hz-8.66deg", "p50-sway-1.34hz-6.52mm", "p50-roll-1.30hz-8.66deg", "p25-rest", "p50-rest"]:
        assert n in names


def test_paper_dimensions_and_fills():
    # Trimulyono et al. 2019, Table 2: 0.30 x 0.21 x 0.38 m; fills 0.0525 and 0.105 m
    s25, s50 = scene.load("p25-rest"), scene.load("p50-sway-1.34hz-6.52mm")
    assert (s25.tank.width_m, s25.tank.height_m, s25.tank.length_m) == (0.30, 0.21, 0.38)
    assert s25.fill_depth_m == 0.0525 and s50.fill_depth_m == 0.105
    assert s50.motion.kind == "sway" and s50.motion.amplitude == pytest.approx(6.52e-3)
    assert s25.fill_ratio == pytest.approx(0.25)


def test_p1_near_calm_surface_at_25_and_submerged_at_50():
    s25, s50 = scene.load("p25-rest"), scene.load("p50-rest")
    p1 = s25.gauge("P1")
    # paper §3: P1 near the calm free surface at 25 % fill, on the side wall
    assert 0 < s25.fill_depth_m - p1.z_m < 0.02
    assert abs(abs(p1.x_m) - s25.tank.width_m / 2) < 1e-9
    assert s50.hydrostatic_pressure_pa("P1") == pytest.approx(s50.water.density_kg_m3 * s50.gravity_m_s2 * (0.105 - p1.z_m))


def test_water_area_of_rectangle_without_chamfers():
    doc = yaml.safe_load(open(scene.DATA_DIR / "tanks" / "nrife-prismatic.yaml"))
    doc["bottom_chamfer"] = {"dx_m": 0.0, "dz_m": 0.0}
    doc["gauges"] = [{"name": "P1", "x_m": 0.15, "z_m": 0.02}]
    s = scene.from_dict({"tank": doc, "fill_depth_m": 0.05, "motion": {"kind": "rest"}, "settle_s": 0, "duration_s": 1})
    assert s.water_area_m2() == pytest.approx(0.30 * 0.05)
    assert s.free_surface_width_m() == pytest.approx(0.30)


def test_with_overrides_shortens_run():
    s = scene.load("p25-sway-1.08hz-6.52mm").with_overrides(settle_s=0.5).with_overrides(end_time_s=3.0)
    assert (s.settle_s, s.duration_s, s.end_time_s) == (0.5, 2.5, 3.0)
    with pytest.raises(SceneError):
        s.with_overrides(end_time_s=-1)


def test_to_dict_round_trip(tmp_path):
    s = scene.load("p25-roll-1.04hz-8.66deg")
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(s.to_dict()))
    assert scene.load(p) == s


def test_paper_tank_wave_probes_hold_the_calm_surface_at_both_fills():
    """W1, W2 at x = -/+0.14 m (issue #14): each line crosses the calm level at 25 % and 50 % fill."""
    for name in ("p25-rest", "p50-rest"):
        s = scene.load(name)
        assert [(w.name, w.x_m) for w in s.wave_probes] == [("W1", -0.14), ("W2", 0.14)]
        for w in s.wave_probes:
            z0, z1 = s.wave_probe_line_m(w.name)
            # bottom chamfer (0.07..0.15, 0..0.04) gives z0 = 0.035; top chamfer (0.10..0.15, 0.16..0.21) z1 = 0.17
            assert (z0, z1) == pytest.approx((0.035, 0.17), abs=1e-12)
            assert z0 < s.fill_depth_m < z1


def test_wave_probes_override_and_round_trip(tmp_path):
    s = scene.load(_write(tmp_path, {**BASE, "wave_probes": [{"name": "C", "x_m": 0.0}]}))
    assert [(w.name, w.x_m) for w in s.wave_probes] == [("C", 0.0)]
    assert s.wave_probe_line_m("C") == pytest.approx((0.0, 0.21))
    with pytest.raises(SceneError, match="no wave probe 'W1'"):
        s.wave_probe("W1")
    assert scene.load(_write(tmp_path, {**BASE, "wave_probes": []})).wave_probes == ()
    p = tmp_path / "rt.yaml"
    p.write_text(yaml.safe_dump(s.to_dict()))
    assert scene.load(p).wave_probes == s.wave_probes


def _write(tmp_path, doc):
    p = tmp_path / "bad.yaml"
    p.write_text(doc if isinstance(doc, str) else yaml.safe_dump(doc))
    return p


BASE = {"tank": "nrife-prismatic", "fill_depth_m": 0.05, "motion": {"kind": "sway", "frequency_hz": 1.0, "amplitude_m": 0.001}, "settle_s": 1, "duration_s": 1}


@pytest.mark.parametrize(
    "change, expect",
    [
        ({"fill_depth_m": 0.3}, "fill_depth_m"),
        ({"fill_depth_m": -1}, "fill_depth_m"),
        ({"colour": "red"}, "colour"),
        ({"tank": "no-such-tank"}, "unknown tank"),
        ({"motion": {"kind": "sway"}}, "frequency_hz"),
        ({"motion": {"kind": "spin"}}, "motion"),
        ({"gauges": [{"name": "P1", "x_m": 0.5, "z_m": 0.05}]}, "outside the tank"),
        ({"gauges": [{"name": "P1", "x_m": 0.0, "z_m": 0.05}]}, "not on a wall"),
        ({"motion": {"kind": "table", "table": "nope.csv"}}, "table file not found"),
        ({"wave_probes": [{"name": "W1", "x_m": 0.0}, {"name": "W1", "x_m": 0.1}]}, "duplicate wave probe names"),
        ({"wave_probes": [{"name": "W1", "x_m": 0.15}]}, "not inside the 0.3 m wide tank"),
        ({"wave_probes": [{"name": "W1", "x_m": -0.2}]}, "not inside the 0.3 m wide tank"),
        ({"wave_probes": [{"name": "W1"}]}, "x_m"),
        ({"wave_probes": [{"name": "1W", "x_m": 0.0}]}, "wave_probes/0/name"),
    ],
)
def test_bad_scenes_fail_with_one_line(tmp_path, change, expect):
    doc = {**BASE, **change}
    with pytest.raises(SceneError) as e:
        scene.load(_write(tmp_path, doc))
    msg = str(e.value)
    assert expect in msg and "\n" not in msg


def test_malformed_yaml_and_unknown_name(tmp_path):
    with pytest.raises(SceneError, match="not valid YAML"):
        scene.load(_write(tmp_path, "tank: [unclosed"))
    with pytest.raises(SceneError, match="unknown scene"):
        scene.load("p99-nothing")


def test_cli_check_bad_scene_exits_2_with_one_line(tmp_path, root):
    p = _write(tmp_path, {**BASE, "fill_depth_m": 0.5})
    r = subprocess.run([sys.executable, "-m", "sloshing", "check", str(p)], capture_output=True, text=True, cwd=root)
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "fill_depth_m" in r.stderr


def test_yaml_1_2_floats(tmp_path):
    """`amplitude_m: 5e-3` is 0.005 (YAML 1.2 core schema), not the string PyYAML's YAML 1.1 gives."""
    text = ("tank: nrife-prismatic\nfill_depth_m: 5.25e-2\nmotion: {kind: sway, frequency_hz: 1.08, amplitude_m: 5e-3}\n"
            "settle_s: 1\nduration_s: 2E+0\n")
    s = scene.load(_write(tmp_path, text))
    assert s.motion.amplitude == 0.005 and s.fill_depth_m == 0.0525 and s.duration_s == 2.0
    assert scene.load_yaml("a: 5\nb: '5e-3'\nc: 1_000\nd: 0x10\ne: .5\nf: yes") == {
        "a": 5, "b": "5e-3", "c": 1000, "d": 16, "e": 0.5, "f": True}  # only the float rule changes


@pytest.mark.parametrize("field, value", [("duration_s", ".inf"), ("settle_s", ".nan"), ("fill_depth_m", "-.inf"),
                                          ("motion", "{kind: sway, frequency_hz: .inf, amplitude_m: 0.001}")])
def test_non_finite_numbers_refused_in_one_line(tmp_path, field, value):
    doc = {"tank": "nrife-prismatic", "fill_depth_m": "0.05", "motion": "{kind: rest}", "settle_s": "1", "duration_s": "1"}
    doc[field] = value
    text = "".join(f"{k}: {v}\n" for k, v in doc.items())
    with pytest.raises(SceneError, match="is not a finite number") as e:
        scene.load(_write(tmp_path, text))
    assert field in str(e.value) and "\n" not in str(e.value)


def test_with_overrides_refuses_infinite_end():
    s = scene.load("p25-rest")
    for bad in (float("inf"), float("nan")):
        with pytest.raises(SceneError, match="finite"):
            s.with_overrides(end_time_s=bad)


def test_snapshot_instants_round_trip_and_bad_ones_are_refused():
    """Scene.snapshots_s (the free-surface snapshots of the probe contract 4): sorted, kept by to_dict, and a
    negative or repeated instant is a one-line SceneError naming the key."""
    doc = scene.load("p25-roll-1.04hz-8.66deg").to_dict()
    doc["snapshots_s"] = [16.2, 16.0]
    s = scene.from_dict(doc)
    assert s.snapshots_s == (16.0, 16.2) and scene.from_dict(s.to_dict()).snapshots_s == (16.0, 16.2)
    for bad in ([-1.0], [1.0, 1.0], ["x"]):
        with pytest.raises(SceneError, match="snapshots_s"):
            scene.from_dict({**doc, "snapshots_s": bad})


def _with_gauges(gauges):
    doc = yaml.safe_load((scene.DATA_DIR / "scenes" / "p25-sway-1.08hz-6.52mm.yaml").read_text())
    doc["name"] = "t"
    doc["gauges"] = gauges
    return doc


def test_interior_gauges():
    """A gauge with interior: true is a point in the water: no wall normal, refused on (or within 1 mm of) a wall,
    and a plain wall gauge inside the water is refused with a message that names the interior flag."""
    s = scene.load("p25-sway-1.08hz-6.52mm-interior")
    inner = [g.name for g in s.gauges if g.interior]
    assert inner == ["P1_2mm", "P1_4mm", "P1_10mm"]
    assert not s.gauge("P1").interior
    with pytest.raises(SceneError, match="interior point"):
        s.gauge_normal("P1_10mm")
    # the calm state is the same function of z for both kinds
    assert s.calm_pressure_pa(s.gauge("P1_10mm").z_m, 1) == s.calm_pressure_pa(s.gauge("P1").z_m, 1)
    on_wall = _with_gauges([{"name": "Q", "x_m": 0.15, "z_m": 0.045, "interior": True}])
    with pytest.raises(SceneError, match="from the wall"):
        scene.from_dict(on_wall, where="t")
    near = _with_gauges([{"name": "Q", "x_m": 0.1495, "z_m": 0.045, "interior": True}])
    with pytest.raises(SceneError, match="0.0005 m from the wall"):
        scene.from_dict(near, where="t")
    plain = _with_gauges([{"name": "Q", "x_m": 0.14, "z_m": 0.045}])
    with pytest.raises(SceneError, match="interior: true"):
        scene.from_dict(plain, where="t")
    # a scene without interior gauges keeps its dict (no interior key): fingerprints of old runs hold
    assert all("interior" not in g for g in scene.load("p25-sway-1.08hz-6.52mm").to_dict()["tank"]["gauges"])
    back = scene.from_dict(s.to_dict(), where="round trip")
    assert [g.interior for g in back.gauges] == [g.interior for g in s.gauges]
