"""Named presets of SPH options (issue #14 item 4, sph/presets.py): what each sets, that explicit options win,
one-line errors, and that the preset name is recorded but not part of the restart fingerprint."""

import subprocess
import sys

import pytest

from sph import presets
from sph.cli import parse
from sph.config import RunConfig


def test_paper_preset_is_the_table_3_defaults():
    assert presets.options("paper") == {}
    assert RunConfig.flat(preset="paper") == RunConfig()
    assert RunConfig().control.preset == "paper"


@pytest.mark.parametrize("name", sorted(presets.PRESETS))
def test_each_preset_sets_its_options_and_explicit_options_win(name):
    cfg = RunConfig.flat(preset=name)
    flat = cfg.as_flat()
    assert flat["preset"] == name
    for k, v in presets.options(name).items():
        assert flat[k] == v
    assert name in presets.EVIDENCE and presets.EVIDENCE[name]
    # an explicit option wins over the preset's, from Python and from the command line
    assert RunConfig.flat(preset=name, coefsound=33.0).physics.coefsound == 33.0
    args = parse(["run", "p50-rest", "--preset", name, "--coefsound", "33"])
    assert args.config.physics.coefsound == 33.0 and args.config.control.preset == name
    args = parse(["run", "p50-rest", f"--preset={name}"])
    assert args.config.as_flat() == cfg.as_flat()


def test_fingerprint_ignores_the_name_of_a_preset():
    a = RunConfig.flat(preset="paper", coefsound=20.0)
    b = RunConfig.flat(coefsound=20.0).replace(preset="paper")
    assert a.fingerprint_fields() == b.fingerprint_fields()
    assert "preset" not in a.fingerprint_fields()


def test_unknown_preset_is_one_line_and_exit_2():
    with pytest.raises(ValueError, match="unknown preset 'bogus'"):
        RunConfig.flat(preset="bogus")
    r = subprocess.run([sys.executable, "-m", "sph", "run", "p50-rest", "--preset", "bogus"], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == [f"sph: error: unknown preset 'bogus' (use {', '.join(repr(p) for p in presets.PRESETS)})"]
    with pytest.raises(ValueError, match="unknown preset"):
        RunConfig().replace(preset="bogus").validate()


@pytest.mark.parametrize("how", ["python", "cli"])
def test_a_chosen_sound_speed_or_h_holds_with_two_phases(how):
    """With phases = 2, Table 6's coefh 0.95 / coefsound 65 replace the physics defaults (Table 3) only: a
    coefsound or coefh that the user or a preset chose stays (it was silently replaced by 65 / 0.95 before), however
    the config was made (flat, replace, the dataclasses, the CLI)."""
    def physics(*argv, **kw):
        cfg = parse(["run", "p50-rest", *argv]).config if how == "cli" else RunConfig.flat(**kw)
        e = cfg.resolved().physics
        return e.coefh, e.coefsound

    if how == "cli":
        assert physics("--phases", "2") == (0.95, 65.0)
        assert physics("--phases", "2", "--coefsound", "20") == (0.95, 20.0)
        assert physics("--phases=2", "--preset", "fast") == (0.95, 20.0)
        assert physics("--phases", "2", "--coefh=1.2") == (1.2, 65.0)
        assert physics("--phases", "2", "--coefsound-two-phase", "40") == (0.95, 40.0)
        assert physics("--phases", "2", "--coefsound", "20", "--coefsound-two-phase", "40") == (0.95, 20.0)
        assert physics("--phases", "2", "--preset", "fast", "--coefsound-two-phase", "40") == (0.95, 40.0)
        assert physics("--coefsound", "20") == (1.2, 20.0)
    else:
        assert physics(phases=2) == (0.95, 65.0)
        assert physics(phases=2, coefsound=20.0) == (0.95, 20.0)
        assert physics(phases=2, preset="fast") == (0.95, 20.0)
        # an explicit two-phase value wins over a preset's one-phase value, and an explicit coefsound over both
        assert physics(phases=2, preset="fast", coefsound_two_phase=40.0) == (0.95, 40.0)
        assert physics(phases=2, coefsound=20.0, coefsound_two_phase=40.0) == (0.95, 20.0)
        assert physics(phases=2, coefh=1.2) == (1.2, 65.0)
        assert RunConfig().replace(coefsound=20.0, phases=2).resolved().physics.coefsound == 20.0
        assert RunConfig.flat(phases=2).replace(coefsound=20.0).resolved().physics.coefsound == 20.0
        assert physics(phases=2, coefh_two_phase=None, coefsound_two_phase=None) == (1.2, 60.0)
        assert physics() == (1.2, 60.0)
        # a config's flat form reads back the same config; a table value given explicitly is the same run
        cfg = RunConfig.flat(phases=2, coefsound=20.0)
        assert RunConfig.flat(**cfg.as_flat()) == cfg
        assert RunConfig.flat(phases=2, coefsound=65.0).fingerprint_fields() == RunConfig.flat(phases=2).fingerprint_fields()
        assert RunConfig.flat(coefh=1.2).fingerprint_fields() == RunConfig().fingerprint_fields()
