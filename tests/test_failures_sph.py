"""The bad-input table of the SPH command line (issue #10, SPH side: "refuse every bad input in one line").

Each case: the arguments of ``python -m sph`` (files written into tmp_path), the exit status (2 = bad
input, 0 = accepted) and a substring of the one-line message on stderr. Every refusal must come
before the run starts, as exactly one non-empty stderr line ``sph: error: ...``, with nothing written
at ``--out``. Cases marked "already fine" were refused in one line (or accepted) before issue #10 as
well (checked against the tree of 4686502, the message then often worded otherwise): they are
marked ``FINE`` (the others ``NEW``), and are kept so that they stay fine. The commands run
in-process through ``sph.cli.main`` (one Python start for the whole table); an exception other than
``SystemExit`` escaping ``main`` is what the command line shows as a traceback, and fails the case.
The tests after the table cover what happens after the start (blow-up, a failed write, the step
count line, a good run); ``test_real_process`` runs a few rows as real processes.
"""

from __future__ import annotations

import errno
import os
import re
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from sph import cli
from tests.cli_helpers import run_main

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "data" / "scenes"
SWAY = "p25-sway-1.08hz-6.52mm"
BASE = {"--dp": "0.01", "--end-time": "0.01", "--device": "cpu", "--quiet": None}


def run_args(d, *flags, scene="p25-rest", out=None):
    """``run <scene> flags`` on the valid base (dp 1 cm, 0.01 s, CPU, quiet, --out d/p.nc); a flag of the case
    replaces the base's."""
    given = {f for f in flags if isinstance(f, str) and f.startswith("--")}
    base = []
    for k, v in BASE.items():
        if k not in given:
            base += [k] if v is None else [k, v]
    if "--out" not in given:
        base += ["--out", str(d / "p.nc") if out is None else out]
    return ["run", scene, *flags, *base]


def _scene(d, edit=None, name=SWAY):
    """A copy of a shipped scene in d, with ``edit(text) -> text`` applied; its motion table (if any) beside it."""
    text = (SCENES / f"{name}.yaml").read_text()
    if (SCENES / "tables").is_dir():
        shutil.copytree(SCENES / "tables", d / "tables", dirs_exist_ok=True)
    (d / "s.yaml").write_text(edit(text) if edit else text)
    return str(d / "s.yaml")


def _sub(pattern, repl):
    def edit(text):
        new = re.sub(pattern, repl, text, flags=re.M)
        assert new != text, f"{pattern!r} not in the scene"
        return new
    return edit


def _fifo(d):
    os.mkfifo(d / "fifo")
    return str(d / "fifo")


def _device(d, name="full", minor=7):
    """A copy of /dev/full's (or /dev/null's, minor 3) node in tmp_path: the real ones must never be at risk in a
    test (the CLI before issue #10, run as root, renamed its output onto /dev/null and left a regular file there)."""
    try:
        os.mknod(d / name, 0o666 | stat.S_IFCHR, os.makedev(1, minor))
    except OSError:
        pytest.skip("cannot create a device node here (needs CAP_MKNOD)")
    return str(d / name)


def _symlink_to_null(d):
    os.symlink(_device(d, "null", 3), d / "null.nc")
    return str(d / "null.nc")


def _under_file(d):
    (d / "plain").write_text("x")
    return str(d / "plain" / "p.nc")


def _read_only_dir(d):
    (d / "ro").mkdir()
    os.chmod(d / "ro", 0o555)
    if os.access(d / "ro", os.W_OK):
        os.chmod(d / "ro", 0o755)
        pytest.skip("a read-only directory is writable here (root)")
    return str(d / "ro" / "p.nc")


R = run_args
FINE = True   # already fine: refused in one line (or accepted) before issue #10 too; kept so that it stays fine
NEW = False   # failed before issue #10 (a traceback, a wrong exit status, a misleading or multi-line message)
# (id, argv builder: tmp_path -> list[str], exit status, message substring, FINE or NEW)
CASES = [
    # --- physics constants (#10 item 6: ZeroDivisionError before)
    ("gamma-0", lambda d: R(d, "--gamma", "0"), 2, "--gamma must be >= 1", NEW),
    ("gamma-inf", lambda d: R(d, "--gamma", "inf"), 2, "--gamma must be a finite number", NEW),
    ("coefh-0", lambda d: R(d, "--coefh", "0"), 2, "--coefh must be a finite number > 0", NEW),
    ("coefh-negative", lambda d: R(d, "--coefh", "-1"), 2, "--coefh must be a finite number > 0", NEW),
    ("coefsound-0", lambda d: R(d, "--coefsound", "0"), 2, "--coefsound must be a finite number > 0", FINE),
    ("coefsound-nan", lambda d: R(d, "--coefsound", "nan"), 2, "--coefsound must be a finite number", FINE),
    ("sound-speed-negative", lambda d: R(d, "--sound-speed", "-3"), 2,
     "--sound-speed must be a finite number > 0", FINE),
    ("visc-alpha-negative", lambda d: R(d, "--visc-alpha", "-1"), 2, "--visc-alpha must be a finite number >= 0", NEW),
    ("density-diffusion-foo", lambda d: R(d, "--density-diffusion", "foo"), 2,
     "invalid choice 'foo' for argument '--density-diffusion'", FINE),
    ("boundary-foo", lambda d: R(d, "--boundary", "foo"), 2, "invalid choice 'foo' for argument '--boundary'", FINE),
    ("boundary-layers-0", lambda d: R(d, "--boundary-layers", "0"), 2,
     "--boundary-layers must be an integer >= 1", NEW),
    ("shifting-maybe", lambda d: R(d, "--shifting", "maybe"), 2, "--shifting takes no value, got 'maybe'", NEW),
    ("shifting-equals-maybe", lambda d: R(d, "--shifting=maybe"), 2, "--shifting takes no value, got 'maybe'", NEW),
    ("no-shifting-maybe", lambda d: R(d, "--no-shifting", "maybe"), 2, "--no-shifting takes no value", NEW),
    ("shifting-ok", lambda d: R(d, "--shifting"), 0, "wrote", NEW),
    ("dim-4", lambda d: R(d, "--dim", "4"), 2, "invalid choice '4' for argument '--dim'", NEW),
    # --- resolution
    ("dp-0", lambda d: R(d, "--dp", "0"), 2, "--dp must be a finite number > 0", FINE),
    ("dp-nan", lambda d: R(d, "--dp", "nan"), 2, "--dp must be a finite number, got nan", FINE),
    ("dp-abc", lambda d: R(d, "--dp", "abc"), 2, "--dp must be a number, got 'abc'", NEW),
    ("dp-too-coarse", lambda d: R(d, "--dp", "1"), 2, "dp=1.0 m is too large for this tank", FINE),
    ("dp-too-coarse-3d", lambda d: R(d, "--dim", "3", "--dp", "0.02"), 2, "is too large for this tank", FINE),
    # --- run control
    ("end-time-nan", lambda d: R(d, "--end-time", "nan"), 2, "--end-time must be a finite number, got nan", NEW),
    ("end-time-inf", lambda d: R(d, "--end-time", "inf"), 2, "--end-time must be a finite number, got inf", NEW),
    ("end-time-negative", lambda d: R(d, "--end-time", "-1"), 2, "--end-time must be a finite number >= 0", FINE),
    ("end-time-0", lambda d: R(d, "--end-time", "0"), 2, "end time must be a positive number", NEW),
    ("check-every-s-0", lambda d: R(d, "--check-every-s", "0"), 2, "--check-every-s must be a finite number > 0", NEW),
    ("device-tpu", lambda d: R(d, "--device", "tpu"), 2, "unknown device 'tpu'", FINE),
    ("device-cuda-99", lambda d: R(d, "--device", "cuda:99"), 2, "unknown device 'cuda:99'", FINE),
    # --- numerics
    ("cfl-0", lambda d: R(d, "--cfl", "0"), 2, "--cfl must be in (0, 1]", FINE),
    ("cfl-2", lambda d: R(d, "--cfl", "2"), 2, "--cfl must be in (0, 1]", FINE),
    ("rho-band-0", lambda d: R(d, "--rho-band", "0"), 2, "--rho-band must be in (0, 1)", NEW),
    ("dt-collapse-0", lambda d: R(d, "--dt-collapse", "0"), 2, "--dt-collapse must be in (0, 1)", NEW),
    ("skin-h-0", lambda d: R(d, "--skin-h", "0"), 2, "--skin-h must be in (0, 2]", FINE),
    ("skin-h-3", lambda d: R(d, "--skin-h", "3"), 2, "--skin-h must be in (0, 2]", FINE),
    ("fallback-rebuild-every-0", lambda d: R(d, "--fallback-rebuild-every", "0"), 2,
     "--fallback-rebuild-every must be an integer >= 1", FINE),
    ("rebuild-0", lambda d: R(d, "--rebuild", "0"), 2, "--rebuild interval must be >= 1", FINE),
    ("rebuild-abc", lambda d: R(d, "--rebuild", "abc"), 2,
     "--rebuild must be 'auto', 'conditional' or an integer", FINE),
    ("max-neighbours-4", lambda d: R(d, "--max-neighbours", "4"), 2, "--max-neighbours must be an integer >= 8", NEW),
    ("sort-every-2.5", lambda d: R(d, "--sort-every", "2.5"), 2, "--sort-every must be an integer, got '2.5'", NEW),
    # --- gauges and device tuning
    ("gauge-rate-hz-10", lambda d: R(d, "--gauge-rate-hz", "10"), 2, "--gauge-rate-hz must be >= 1000 Hz", FINE),
    ("gauge-offset-h-negative", lambda d: R(d, "--gauge-offset-h", "-1"), 2, "--gauge-offset-h must be", NEW),
    ("lanes-0", lambda d: R(d, "--lanes", "0"), 2, "--lanes must be an integer in [1, 256]", FINE),
    ("lanes-2.5", lambda d: R(d, "--lanes", "2.5"), 2, "--lanes must be None or an integer, got '2.5'", FINE),
    ("lanes-x", lambda d: R(d, "--lanes", "x"), 2, "--lanes must be None or an integer, got 'x'", FINE),
    ("lanes-missing-value", lambda d: ["run", "p25-rest", "--lanes"], 2, "Missing value for argument '--lanes'", NEW),
    ("grid-cell-factor-2", lambda d: R(d, "--grid-cell-factor", "2"), 2,
     "--grid-cell-factor must be in [0.25, 1]", FINE),
    ("lane-sums-foo", lambda d: R(d, "--lane-sums", "foo"), 2, "invalid choice 'foo' for argument '--lane-sums'", FINE),
    # --- options of a mode that is off (a review of 2026-12-25: each ran, ignored, and was written into the file)
    ("two-phase-model-without-phases-2", lambda d: R(d, "--two-phase", "mokos"), 2,
     "--two-phase acts only with --phases 2 (it would be ignored)", NEW),
    ("background-pressure-without-phases-2", lambda d: R(d, "--background-pressure", "100"), 2,
     "--background-pressure acts only with --phases 2", NEW),
    ("coefsound-air-with-riemann", lambda d: R(d, "--phases", "2", "--coefsound-air", "100"), 2,
     "--coefsound-air acts only with --two-phase mokos", NEW),
    ("mdbc-floor-with-dbc", lambda d: R(d, "--mdbc-density-floor", "rho0"), 2,
     "--mdbc-density-floor acts only with --boundary mdbc", NEW),
    ("shift-coef-without-shifting", lambda d: R(d, "--shift-coef", "9"), 2, "--shift-coef acts only with --shifting",
     NEW),
    ("verlet-steps-with-symplectic", lambda d: R(d, "--verlet-steps", "2"), 2,
     "--verlet-steps acts only with --integrator verlet", NEW),
    ("two-phase-model-with-phases-2", lambda d: R(d, "--phases", "2", "--two-phase", "mokos", "--end-time", "0.0005"),
     0, "wrote", NEW),
    ("sound-speed-and-coefsound", lambda d: R(d, "--sound-speed", "50", "--coefsound", "20"), 2,
     "--sound-speed (50 m/s) and --coefsound (20) both set the water's sound speed: give one", NEW),
    ("sound-speed-over-a-preset", lambda d: R(d, "--preset", "fast", "--sound-speed", "50"), 0, "wrote", NEW),
    # --- the command line itself
    ("unknown-flag", lambda d: R(d, "--bogus"), 2, "unknown option(s) --bogus", NEW),
    ("misspelt-flag", lambda d: R(d, "--coefsond", "30"), 2, "did you mean --coefsound?", NEW),
    ("unknown-subcommand", lambda d: ["fly", "p25-rest"], 2, "unknown command 'fly'", NEW),
    ("no-arguments", lambda d: [], 2, "no command given (usage: python -m sph run <scene>", NEW),
    ("no-scene", lambda d: ["run"], 2, "no scene given", NEW),
    ("two-scenes", lambda d: R(d, "p25-rest"), 2, "unexpected argument(s) p25-rest", NEW),
    # --- scenes (#10 item 6; the messages are sloshing.scene's)
    ("unknown-scene", lambda d: R(d, scene="p99-nothing"), 2, "unknown scene 'p99-nothing'", FINE),
    ("scene-yaml-does-not-parse", lambda d: R(d, scene=_scene(d, _sub(r"^motion: .*$", "motion: [unclosed"))), 2,
     "not valid YAML", FINE),
    ("scene-duration-inf", lambda d: R(d, scene=_scene(d, _sub(r"^duration_s: .*$", "duration_s: .inf"))), 2,
     "duration_s: inf is not a finite number", NEW),
    ("scene-settle-nan", lambda d: R(d, scene=_scene(d, _sub(r"^settle_s: .*$", "settle_s: .nan"))), 2,
     "settle_s: nan is not a finite number", NEW),
    ("scene-amplitude-5e-3", lambda d: R(d, scene=_scene(d, _sub(r"amplitude_m: [0-9.]+", "amplitude_m: 5e-3"))), 0,
     "wrote", NEW),
    ("scene-table-shorter-than-run", lambda d: R(d, scene=_scene(d, _sub(r"^duration_s: .*$", "duration_s: 20"),
                                                                 name="p25-sway-pulse")), 2,
     "covers 0..12 s, the run needs 0..20 s", FINE),
    ("end-time-past-table", lambda d: R(d, "--end-time", "13", scene="p25-sway-pulse"), 2,
     "a run past the end of a motion table is refused", NEW),
    ("end-time-past-periodic-scene", lambda d: R(d, "--end-time", "0.01", scene=SWAY), 0, "wrote", FINE),
    # --- the output path, checked before the run (#10 item 3)
    ("out-under-file", lambda d: R(d, out=_under_file(d)), 2, "is not a directory", NEW),
    ("out-directory", lambda d: R(d, out=str(d)), 2, "is a directory, not a regular file", NEW),
    ("out-dev-null", lambda d: R(d, out=_device(d, "null", 3)), 2,
     "null is a character device, not a regular file", NEW),
    ("out-symlink-to-dev-null", lambda d: R(d, out=_symlink_to_null(d)), 2,
     "null.nc (a symlink to ", NEW),
    ("out-device-node", lambda d: R(d, out=_device(d)), 2, "is a character device, not a regular file", NEW),
    ("out-fifo", lambda d: R(d, out=_fifo(d)), 2, "is a fifo, not a regular file", NEW),
    ("out-read-only-directory", lambda d: R(d, out=_read_only_dir(d)), 2, "is not writable", NEW),
    ("out-empty", lambda d: R(d, out=""), 2, "output path is empty", NEW),
    ("out-new-directory", lambda d: R(d, out=str(d / "sub" / "p.nc")), 0, "wrote", FINE),
]


def run_cli(argv, capsys):
    """(exit status, stdout, stderr) of ``python -m sph argv``, in-process."""
    return run_main(cli.main, argv, capsys)


def _written(d):
    return sorted(str(p.relative_to(d)) for p in d.rglob("*")
                  if p.name.endswith((".nc", ".part", ".previous")) and not p.is_symlink())


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_bad_input_table(case, tmp_path, capsys):
    name, argv_of, status, message, _already_fine = case
    argv = argv_of(tmp_path)
    capsys.readouterr()
    code, out, err = run_cli(argv, capsys)  # an escaping exception (a traceback on the command line) fails here
    assert code == status, f"{name}: exit {code}, expected {status}; stderr: {err.strip()}"
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if line.strip()]
    if status != 0:
        assert len(lines) == 1 and lines[0].startswith("sph: error: "), f"{name}: not one line: {err!r}"
        assert message in lines[0], f"{name}: {message!r} not in {lines[0]!r}"
        assert "[sph]" not in err                              # refused before the run started
        assert _written(tmp_path) == [], f"{name}: wrote {_written(tmp_path)}"
    else:
        assert message in lines[-1], f"{name}: {message!r} not in {err!r}"
        target = Path(argv[argv.index("--out") + 1])
        assert target.is_file() and _written(tmp_path) == [str(target.relative_to(tmp_path))]
    if name == "out-device-node":
        assert (tmp_path / "full").is_char_device()
    if name in ("out-dev-null", "out-symlink-to-dev-null"):
        assert (tmp_path / "null").is_char_device()
    if name == "out-symlink-to-dev-null":
        assert os.readlink(tmp_path / "null.nc") == str(tmp_path / "null")
    if name == "out-under-file":
        assert (tmp_path / "plain").read_text() == "x"


# --- after the start


def _old_file(d):
    (d / "p.nc").write_text("an older result of another configuration")
    return d / "p.nc"


def test_blowup_keeps_the_older_file_aside(tmp_path, capsys):
    """#10 item 4: a blow-up exits 1 with one line (time, step, where) and leaves nothing at --out; the older
    file stays as <out>.previous."""
    old = _old_file(tmp_path)
    code, _, err = run_cli(R(tmp_path, "--dp", "0.006", "--end-time", "0.2", "--rho-band", "1e-5", scene=SWAY),
                           capsys)
    assert code == 1, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert re.match(r"sph: blow-up at t = \d+\.\d+ s, step \d+: .*particle", lines[0]), lines[0]
    assert f"nothing written to {old}" in lines[0] and f"kept as {old}.previous" in lines[0]
    assert not old.exists()
    assert Path(f"{old}.previous").read_text() == "an older result of another configuration"
    assert not list(tmp_path.glob(".*.part"))


def test_failed_write_after_the_run_is_one_line(tmp_path, capsys, monkeypatch):
    """#10 item 3: a write that fails after the run (disk full) is one line, exit 1, no traceback; the older file
    stays as <out>.previous and no partial file is left."""
    import sloshing.probes

    def full(ds, path, *a, **k):
        Path(path).write_text("half")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))

    monkeypatch.setattr(sloshing.probes, "write", full)
    old = _old_file(tmp_path)
    code, _, err = run_cli(R(tmp_path), capsys)
    assert code == 1, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("sph: error: writing") and "No space left on device" in lines[0], lines[0]
    assert f"kept as {old}.previous" in lines[0]
    assert not old.exists() and Path(f"{old}.previous").is_file()
    assert not list(tmp_path.glob(".*.part"))


def test_interrupted_run_keeps_the_older_file_aside(tmp_path, capsys, monkeypatch):
    """#10 item 4: Ctrl-C during the run exits 130 with one line; nothing at --out, the older file kept aside."""
    import sph.solver

    def interrupted(self, progress=None):
        raise KeyboardInterrupt

    monkeypatch.setattr(sph.solver.Solver, "run", interrupted)
    old = _old_file(tmp_path)
    code, _, err = run_cli(R(tmp_path), capsys)
    assert code == 130, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("sph: interrupted at t = 0.0000 s, step 0"), err
    assert f"kept as {old}.previous" in lines[0]
    assert not old.exists() and Path(f"{old}.previous").is_file()


def test_read_only_directory_is_refused_before_the_run(tmp_path, capsys, monkeypatch):
    """#10 item 3 as a non-root user sees it (root may write anywhere, so the table's case skips as root): a
    directory without write permission is refused in one line before the run."""
    (tmp_path / "ro").mkdir()
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode, **k: False if (Path(p) == tmp_path / "ro" and mode & os.W_OK)
                        else real(p, mode, **k))
    code, _, err = run_cli(R(tmp_path, out=str(tmp_path / "ro" / "p.nc")), capsys)
    assert code == 2 and err.count("\n") == 1 and "is not writable" in err and "[sph]" not in err, err
    assert _written(tmp_path) == []


def test_step_count_is_printed_before_the_run(tmp_path, capsys):
    """#10 item 6: --coefsound 1e6 says how many steps it will take before it starts; --quiet says nothing."""
    argv = [a for a in R(tmp_path, "--coefsound", "1e6", "--end-time", "2e-5") if a != "--quiet"]
    code, _, err = run_cli(argv, capsys)
    assert code == 0, err
    lines = err.splitlines()
    m = re.match(r"\[sph\] p25-rest: (\d+) particles .*, about (\d+) steps to 2e-05 s on cpu$", lines[0])
    assert m, lines[0]
    steps = int(m.group(2))
    assert steps > 1000                                   # c0 ~ 7e5 m/s: dt ~ 2e-9 s
    done = int(re.search(r"(\d+) steps", lines[-1]).group(1))
    assert 0.5 * steps <= done <= 2 * steps, (steps, done)
    code, _, err = run_cli(R(tmp_path, "--coefsound", "1e6", "--end-time", "2e-6"), capsys)
    assert code == 0 and "steps to" not in err and "[sph] t =" not in err, err


def test_good_run_writes_a_complete_probe_file(tmp_path, capsys):
    import sloshing.probes

    old = _old_file(tmp_path)
    code, _, err = run_cli(R(tmp_path, "--end-time", "0.02", scene=SWAY), capsys)
    assert code == 0, err
    assert err.splitlines()[-1].endswith(f"wrote {old}")
    ds = sloshing.probes.open(old)
    assert int(ds.attrs["complete"]) == 1
    assert ds.sizes["time"] == 21 and list(ds.probe.values) == ["P1", "P2", "P3"]
    assert not Path(f"{old}.previous").exists() and not list(tmp_path.glob(".*.part"))


def test_real_process(tmp_path):
    """A few rows as real processes: the exit status and the single stderr line are what a user sees (Warp's own
    native note about a missing CUDA driver on a CPU machine included)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    for argv, status, message in [
        (R(tmp_path, "--dp", "1"), 2, "too large for this tank"),
        (R(tmp_path, "--shifting", "maybe"), 2, "--shifting takes no value"),
        (R(tmp_path, out=str(tmp_path)), 2, "is a directory"),
        (R(tmp_path, "--device", "cuda:99"), 2, "unknown device"),
    ]:
        r = subprocess.run([sys.executable, "-m", "sph", *argv], capture_output=True, text=True, cwd=tmp_path,
                           env=env, timeout=300)
        assert r.returncode == status and message in r.stderr and r.stderr.strip().count("\n") == 0, r.stderr


def test_one_line_reads_both_box_styles():
    """tyro draws its error box in ASCII (no terminal, as in the table) or in Unicode; both give the message."""
    unicode_box = ("╭─ Invalid choice ─────────────────────────╮\n"
                   "│ invalid choice 'foo' for argument        │\n"
                   "│ '--boundary'. Expected one of ('dbc',    │\n"
                   "│ 'mdbc').                                 │\n"
                   "│ ──────────────────────────────────────── │\n"
                   "│ For full helptext, run python -m sph run │\n"
                   "╰──────────────────────────────────────────╯\n")
    ascii_box = (" Invalid choice \n ---------------- \n  invalid choice 'foo' for argument\n"
                 "  '--boundary'. Expected one of ('dbc', 'mdbc').\n  ----------------\n  For full helptext\n")
    want = "invalid choice 'foo' for argument '--boundary'. Expected one of ('dbc', 'mdbc')."
    assert cli._one_line(unicode_box) == want and cli._one_line(ascii_box) == want
