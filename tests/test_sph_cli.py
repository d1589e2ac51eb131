"""CLI / API contract: bad input exits 2, a blow-up exits non-zero with a one-line message and
writes no file, a good short run writes a valid probe file."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _run(args, tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "sph", "run", *args], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=600)


@pytest.mark.parametrize("args", [
    ["p25-rest", "--dp", "0.5", "--device", "cpu"],          # dp too large for the tank
    ["p25-rest", "--end-time", "-1", "--device", "cpu"],     # negative end time
    ["p25-rest", "--device", "tpu"],                          # unknown device
    ["no-such-scene", "--device", "cpu"],                     # unknown scene
    ["p25-rest", "--skin-h", "0", "--device", "cpu"],         # no Verlet skin
    ["p25-rest", "--lanes", "x", "--device", "cpu"],          # not a number
])
def test_bad_input_exit_2(args, tmp_path):
    r = _run(args + ["--out", "x.nc"], tmp_path)
    assert r.returncode == 2, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr       # one line, Warp's native notes held back
    assert r.stderr.startswith("sph: error: ")
    assert not (tmp_path / "x.nc").exists()


def test_blowup_stops_run_and_writes_nothing(tmp_path):
    # a density band of 1e-5 rho0 is violated within the first steps of a sloshing start
    r = _run(["p25-sway-1.08hz-6.52mm", "--dp", "0.006", "--end-time", "0.2", "--device", "cpu",
              "--rho-band", "1e-5", "--out", "p.nc", "--quiet"], tmp_path)
    assert r.returncode == 1, r.stderr
    line = r.stderr.strip().splitlines()
    assert len(line) == 1, r.stderr
    assert "blow-up at t =" in line[0] and "step" in line[0] and "particle" in line[0]
    assert not (tmp_path / "p.nc").exists()


def test_short_run_writes_probe_file(tmp_path):
    import sloshing.probes

    r = _run(["p25-sway-1.08hz-6.52mm", "--dp", "0.006", "--end-time", "0.02", "--device", "cpu",
              "--out", "p.nc"], tmp_path)
    assert r.returncode == 0, r.stderr
    assert "particle-steps/s" in r.stderr.splitlines()[-1]
    ds = sloshing.probes.open(tmp_path / "p.nc")
    assert list(ds.probe.values) == ["P1", "P2", "P3"]
    assert ds.sizes["time"] == 21          # 1 kHz, t = 0 .. 0.02 s
    assert ds.attrs["solver"] == "sph-warp" and int(ds.attrs["dim"]) == 2


@pytest.mark.parametrize("field,value,msg", [
    ("skin_h", 0.0, "skin_h must be in"),
    ("skin_h", 3.0, "skin_h must be in"),
    ("fallback_rebuild_every", 0, "fallback_rebuild_every must be"),
    ("fallback_rebuild_every", 2.5, "fallback_rebuild_every must be"),
    ("lane_sums", "atomics", "lane_sums must be"),
    ("grid_cell_factor", 0.1, "grid_cell_factor must be"),
])
def test_impossible_list_settings_are_refused(field, value, msg):
    import sph

    with pytest.raises(ValueError, match=msg):
        sph.RunConfig.flat(dim=2, dp=0.004, **{field: value}).validate()


def test_cuda_list_defaults_resolve_per_dimension():
    # RunConfig leaves skin and rebuild interval open (None); the solver resolves them per device and dimension
    import sph
    from sph.config import NBR_CPU, NBR_CUDA

    cfg = sph.RunConfig.flat(dim=3, dp=0.004)
    assert cfg.numerics.skin_h is None and cfg.numerics.fallback_rebuild_every is None
    assert NBR_CPU == NBR_CUDA[2]             # 2D keeps the paper-era list on both devices
    skin3, every3 = NBR_CUDA[3]
    # the skin guard's speed limit 0.4 skin c0 / (cfl (K - 1)) must not drop below the 2D default's
    lim = lambda skin, k: 0.4 * skin / (cfg.numerics.cfl * (k - 1))   # noqa: E731
    assert lim(skin3, every3) >= lim(*NBR_CPU)
    s = sph.Solver(sph.box_case("box", 0.1, 0.06, 0.05, 0.04, length=0.04),
                   sph.RunConfig.flat(dim=3, dp=0.008, device="cpu", progress=False))
    assert (s.skin_h, s.fallback_rebuild_every) == NBR_CPU


def test_no_progress_flag_is_kept(tmp_path, capsys):
    """--no-progress (the config's progress option) drops the progress lines and keeps the start line and the
    summary; it was overridden by the CLI (progress = not --quiet) before 2026-12-25."""
    from sph import cli
    from tests.cli_helpers import run_main

    argv = ["run", "p25-rest", "--dp", "0.01", "--end-time", "0.01", "--device", "cpu", "--out", str(tmp_path / "p.nc")]
    code, _, err = run_main(cli.main, argv + ["--no-progress"], capsys)
    assert code == 0, err
    assert "[sph] t =" not in err and "[sph] done" in err
    code, _, err = run_main(cli.main, argv, capsys)
    assert code == 0 and "[sph] t =" in err


def test_a_run_inside_the_settle_says_so(tmp_path, capsys):
    """A moving scene run to an end time within its settle (the tank at rest throughout) gets a note, since its
    probe file still names the motion."""
    from sph import cli
    from tests.cli_helpers import run_main

    argv = ["run", "p25-sway-1.08hz-6.52mm", "--dp", "0.01", "--end-time", "0.01", "--device", "cpu",
            "--out", str(tmp_path / "p.nc")]
    code, _, err = run_main(cli.main, argv, capsys)
    assert code == 0 and "within the scene's 5 s settle: the tank does not move in it" in err
    code, _, err = run_main(cli.main, ["run", "p25-rest", *argv[2:]], capsys)
    assert code == 0 and "does not move" not in err


def test_cuda_only_options_on_the_cpu_get_a_note(tmp_path, capsys):
    """CUDA graph options (steps per graph, the fixed rebuild interval, the skin-overrun policy) do nothing on the
    CPU, whose lists are rebuilt adaptively; a run given them there says so."""
    from sph import cli
    from tests.cli_helpers import run_main

    argv = ["run", "p25-rest", "--dp", "0.01", "--end-time", "0.01", "--device", "cpu", "--out", str(tmp_path / "p.nc")]
    code, _, err = run_main(cli.main, argv + ["--steps-per-graph", "7", "--skin-overrun", "abort"], capsys)
    assert code == 0 and "--steps-per-graph, --skin-overrun act on CUDA only (not on cpu)" in err
    code, _, err = run_main(cli.main, argv, capsys)
    assert code == 0 and "CUDA only" not in err

