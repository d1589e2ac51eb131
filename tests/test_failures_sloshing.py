"""The bad-input table of the solver-agnostic side (issue #10, "nothing lost, nothing silently wrong").

Each case: the arguments of ``python -m sloshing`` (with files written into tmp_path), the
exit status (2 = bad input, 0 = accepted), and a substring of the one-line message (stderr on
failure, stdout on success). Cases that were already fine before issue #10 are kept so that
they stay fine. The commands run in-process through ``sloshing.cli.main`` (one Python start
for the whole table); an exception other than ``SystemExit`` escaping ``main`` is what the
command line shows as a traceback, and fails the case. ``test_real_process`` runs a few of
them as real processes.
"""

from __future__ import annotations

import os
import stat
import subprocess
import sys

import numpy as np
import pytest

from sloshing import cli, probes, scene
from tests.cli_helpers import run_main

REF_METRICS = os.path.join(os.path.dirname(__file__), "..", "docs", "results", "reference", "metrics_p25-sway.csv")

SCENE = "p25-sway-1.08hz-6.52mm"
HEADER = "time_s,x_m,z_m,theta_deg\n"
GOOD_ROWS = "".join(f"{t:g},0,0,0\n" for t in np.arange(0, 2.001, 0.5))  # 0 .. 2 s, at rest


def _probe_file(path, t_end, complete=True, scene_name=None):
    s = scene.load(scene_name or SCENE)
    t = np.arange(0.0, t_end + 5e-4, 1e-3)
    p = np.stack([100 * np.sin(2 * np.pi * 1.08 * t)] * len(s.gauges), axis=1)
    ds = probes.make_dataset(t, p, s, solver="test", solver_version="0", dim=2, phases=1, resolution_m=1e-3,
                             n_elements=1, n_steps=t.size, wall_time_s=1.0, device="cpu",
                             **({} if complete else {"complete": 0}))
    probes.write(ds, path)


def _scene(tmp_path, motion="{kind: sway, frequency_hz: 1.08, amplitude_m: 0.001}", duration="2", settle="0",
           fill="0.0525", extra=""):
    (tmp_path / "s.yaml").write_text(f"tank: nrife-prismatic\nfill_depth_m: {fill}\nmotion: {motion}\n"
                                     f"settle_s: {settle}\nduration_s: {duration}\n{extra}")
    return str(tmp_path / "s.yaml")


def _table(tmp_path, text, duration="2"):
    (tmp_path / "m.csv").write_text(text)
    return _scene(tmp_path, motion="{kind: table, table: m.csv}", duration=duration)


def _files(tmp_path):
    """The probe files the metrics cases use: 3 s reference, 1.5 s candidate, a partial one, junk."""
    _probe_file(tmp_path / "ref.nc", 3.0)
    _probe_file(tmp_path / "short.nc", 1.5)
    _probe_file(tmp_path / "part.nc", 3.0, complete=False)
    _probe_file(tmp_path / "p50.nc", 3.0, scene_name="p50-sway-1.34hz-6.52mm")
    _probe_file(tmp_path / "int.nc", 3.0, scene_name="p25-sway-1.08hz-6.52mm-interior")   # P1 plus points inside
    (tmp_path / "junk.nc").write_text("not netcdf")


def _fifo(tmp_path):
    os.mkfifo(tmp_path / "fifo")
    return str(tmp_path / "fifo")


def _device(tmp_path):
    """A copy of /dev/full's node in tmp_path: the real one must never be at risk in a test."""
    try:
        os.mknod(tmp_path / "full", 0o666 | stat.S_IFCHR, os.makedev(1, 7))
    except OSError:
        pytest.skip("cannot create a device node here (needs CAP_MKNOD)")
    return str(tmp_path / "full")


def _under_file(tmp_path):
    (tmp_path / "plain").write_text("x")
    return str(tmp_path / "plain" / "m.csv")


M = ["metrics"]
P = ["plot"]
# (id, argv builder: tmp_path -> list[str], exit status, message substring, already fine before #10)
CASES = [
    # --- metrics: windows and periods (#10 item 2)
    ("metrics-window-past-candidate", lambda d: M + [f"{d}/short.nc", f"{d}/ref.nc", "--t-start", "1", "--t-end", "3"],
     2, "covers only [0, 1.5] s", False),
    ("metrics-window-before-data", lambda d: M + [f"{d}/ref.nc", f"{d}/ref.nc", "--t-start", "-1", "--t-end", "2"],
     2, "[0, 3] s", True),
    ("metrics-clip", lambda d: M + [f"{d}/short.nc", f"{d}/ref.nc", "--t-start", "1", "--t-end", "3", "--clip"],
     0, "window used: [1, 1.5] s (asked [1, 3] s, clipped", False),
    ("metrics-window-printed", lambda d: M + [f"{d}/short.nc", f"{d}/ref.nc", "--t-start", "0.2", "--t-end", "1.4"],
     0, "window used: [0.2, 1.4] s; mean peak over 1 cycles", False),
    ("metrics-clip-no-overlap", lambda d: M + [f"{d}/short.nc", f"{d}/ref.nc", "--t-start", "2", "--t-end", "3", "--clip"],
     2, "does not overlap", False),
    ("metrics-period-0", lambda d: M + [f"{d}/ref.nc", f"{d}/ref.nc", "--t-start", "1", "--t-end", "2", "--period", "0"],
     2, "period must be a positive", False),
    ("metrics-period-negative", lambda d: M + [f"{d}/ref.nc", f"{d}/ref.nc", "--t-start", "1", "--t-end", "2", "--period", "-1"],
     2, "period must be a positive", False),
    ("metrics-period-nan", lambda d: M + [f"{d}/ref.nc", f"{d}/ref.nc", "--t-start", "1", "--t-end", "2", "--period", "nan"],
     2, "period must be a positive", False),
    ("metrics-empty-window", lambda d: M + [f"{d}/ref.nc", f"{d}/ref.nc", "--t-start", "2", "--t-end", "1"],
     2, "is empty", True),
    ("metrics-nan-window", lambda d: M + [f"{d}/ref.nc", f"{d}/ref.nc", "--t-start", "nan", "--t-end", "1"],
     2, "finite", True),
    ("metrics-missing-file", lambda d: M + [f"{d}/none.nc", f"{d}/ref.nc", "--t-start", "1", "--t-end", "2"],
     2, "probe file not found", True),
    ("metrics-junk-file", lambda d: M + [f"{d}/junk.nc", f"{d}/ref.nc", "--t-start", "1", "--t-end", "2"],
     2, "not a readable NetCDF", True),
    ("metrics-partial-file", lambda d: M + [f"{d}/part.nc", f"{d}/ref.nc", "--t-start", "1", "--t-end", "2"],
     2, "a partial result (complete = 0", False),
    ("metrics-different-cases", lambda d: M + [f"{d}/p50.nc", f"{d}/ref.nc", "--t-start", "1", "--t-end", "2"],
     2, "are not the same case: fill_depth_m 0.105 against 0.0525", False),
    ("metrics-different-cases-allowed", lambda d: M + [f"{d}/p50.nc", f"{d}/ref.nc", "--t-start", "1", "--t-end", "2",
                                                       "--allow-different-cases"], 0, "window used: [1, 2] s", False),
    # --- check: motion tables (#10 item 5)
    ("check-table-not-increasing", lambda d: ["check", _table(d, HEADER + "0,0,0,0\n1,0,0,0\n0.5,0,0,0\n2,0,0,0\n")],
     2, "data row 3: time is not strictly increasing", False),
    ("check-table-nan", lambda d: ["check", _table(d, HEADER + "0,0,0,0\n1,nan,0,0\n2,0,0,0\n")],
     2, "data row 2: x_m = nan is not finite", False),
    ("check-table-inf-time", lambda d: ["check", _table(d, HEADER + "0,0,0,0\n1,0,0,0\ninf,0,0,0\n")],
     2, "data row 3: time_s = inf is not finite", False),
    ("check-table-inf-value", lambda d: ["check", _table(d, HEADER + "0,0,0,0\n1,0,0,inf\n2,0,0,0\n")],
     2, "data row 2: theta_deg = inf is not finite", False),
    ("check-table-missing-column", lambda d: ["check", _table(d, "time_s,x_m,theta_deg\n0,0,0\n2,0,0\n")],
     2, "missing column(s) z_m", False),
    ("check-table-one-row", lambda d: ["check", _table(d, HEADER + "0,0,0,0\n")],
     2, "at least 2 data rows, has 1", False),
    ("check-table-non-numeric", lambda d: ["check", _table(d, HEADER + "0,0,0,0\n1,a,0,0\n2,0,0,0\n")],
     2, "data row 2: x_m = 'a' is non-numeric", False),
    ("check-table-too-short", lambda d: ["check", _table(d, HEADER + GOOD_ROWS, duration="3")],
     2, "covers 0..2 s, the run needs 0..3 s", False),
    ("check-end-time-past-table", lambda d: ["check", _table(d, HEADER + GOOD_ROWS), "--end-time", "5"],
     2, "a run past the end of a motion table is refused", False),
    ("check-table-ok", lambda d: ["check", _table(d, HEADER + GOOD_ROWS)], 0, "OK: s passes", False),
    ("check-table-missing-file", lambda d: ["check", _scene(d, motion="{kind: table, table: nope.csv}")],
     2, "table file not found", True),
    # --- check: YAML numbers (#10 item 6)
    ("check-duration-inf", lambda d: ["check", _scene(d, duration=".inf")], 2, "duration_s: inf is not a finite number", False),
    ("check-settle-nan", lambda d: ["check", _scene(d, settle=".nan")], 2, "settle_s: nan is not a finite number", False),
    ("check-fill-minus-inf", lambda d: ["check", _scene(d, fill="-.inf")], 2, "fill_depth_m: -inf is not a finite number", False),
    ("check-amplitude-5e-3", lambda d: ["check", _scene(d, motion="{kind: sway, frequency_hz: 1.08, amplitude_m: 5e-3}")],
     0, "OK", False),
    ("check-end-time-inf", lambda d: ["check", SCENE, "--end-time", "inf"], 2, "--end-time must be a positive finite", False),
    ("check-end-time-negative", lambda d: ["check", SCENE, "--end-time", "-1"], 2, "--end-time must be a positive finite", False),
    ("check-end-time-past-scene", lambda d: ["check", SCENE, "--end-time", "40"], 0, "40001 samples over 0..40 s", False),
    # --- check: cases that were already refused
    ("check-shipped-scene", lambda d: ["check", SCENE], 0, "first natural frequency 1.1", True),
    ("check-shipped-scene-ok-line", lambda d: ["check", SCENE], 0, "OK: p25-sway-1.08hz-6.52mm passes", False),
    ("check-unknown-scene", lambda d: ["check", "p99-nothing"], 2, "unknown scene", True),
    ("check-bad-yaml", lambda d: ["check", _scene(d, motion="[unclosed")], 2, "not valid YAML", True),
    ("check-fill-too-deep", lambda d: ["check", _scene(d, fill="0.5")], 2, "fill_depth_m: 0.5 m is not inside", True),
    ("check-gauge-off-wall", lambda d: ["check", _scene(d, extra="gauges: [{name: P1, x_m: 0.0, z_m: 0.05}]\n")],
     2, "not on a wall", True),
    ("check-gauge-outside", lambda d: ["check", _scene(d, extra="gauges: [{name: P1, x_m: 0.5, z_m: 0.05}]\n")],
     2, "lies outside the tank section", True),
    ("check-wrong-motion-kind", lambda d: ["check", _scene(d, motion="{kind: spin}")], 2, "motion", True),
    ("check-string-number", lambda d: ["check", _scene(d, duration="'2'")], 2, "is not of type 'number'", True),
    # --- motion: the output path, checked before the work (#10 item 3)
    ("motion-out-device", lambda d: ["motion", SCENE, "-o", _device(d)], 2, "is a character device, not a regular file", False),
    ("motion-out-fifo", lambda d: ["motion", SCENE, "-o", _fifo(d)], 2, "is a fifo, not a regular file", False),
    ("motion-out-directory", lambda d: ["motion", SCENE, "-o", str(d)], 2, "is a directory, not a regular file", False),
    ("motion-out-under-file", lambda d: ["motion", SCENE, "-o", _under_file(d)], 2, "is not a directory", False),
    ("motion-dt-0", lambda d: ["motion", SCENE, "-o", f"{d}/m.csv", "--dt", "0"], 2, "sampling step must be", True),
    ("motion-dt-nan", lambda d: ["motion", SCENE, "-o", f"{d}/m.csv", "--dt", "nan"], 2, "sampling step must be a positive", False),
    ("motion-ok", lambda d: ["motion", "p25-rest", "-o", f"{d}/m.csv"], 0, "", True),
    ("motion-ok-new-directory", lambda d: ["motion", "p25-rest", "-o", f"{d}/sub/m.csv"], 0, "", False),
    # --- plot: every input checked before the figure is drawn; a refused call writes no file
    ("plot-ok", lambda d: P + [f"{d}/ref.nc", f"{d}/short.nc", "--names", "ref", "c", "--reference", "ref", "--window",
                              "0.5", "1.5", "--xlim", "0", "2", "--probes", "P1", "--out", f"{d}/fig.png"], 0, "wrote", False),
    ("plot-names-count", lambda d: P + [f"{d}/ref.nc", "--names", "a", "b", "--out", f"{d}/fig.png"], 2,
     "gives 2 names for 1 files", False),
    ("plot-names-repeated", lambda d: P + [f"{d}/ref.nc", f"{d}/short.nc", "--names", "a", "a", "--out", f"{d}/fig.png"],
     2, "names must be unique", False),
    ("plot-reference-unknown", lambda d: P + [f"{d}/ref.nc", "--reference", "x", "--out", f"{d}/fig.png"], 2,
     "is none of the names", False),
    ("plot-not-png", lambda d: P + [f"{d}/ref.nc", "--out", f"{d}/fig.pdf"], 2, "must end in .png", False),
    ("plot-window-reversed", lambda d: P + [f"{d}/ref.nc", "--window", "2", "1", "--out", f"{d}/fig.png"], 2,
     "the start must be before the end", False),
    ("plot-unknown-probe", lambda d: P + [f"{d}/ref.nc", "--probes", "P9", "--out", f"{d}/fig.png"], 2, "no probe P9", False),
    ("plot-probe-missing-in-second-file", lambda d: P + [f"{d}/int.nc", f"{d}/ref.nc", "--probes", "P1", "P1_2mm",
                                                       "--out", f"{d}/fig.png"], 2, "no probe P1_2mm in ", False),
    ("plot-partial-file", lambda d: P + [f"{d}/part.nc", "--out", f"{d}/fig.png"], 2, "a partial result", False),
    ("plot-out-directory", lambda d: P + [f"{d}/ref.nc", "--out", str(d)], 2, "must end in .png", False),
    # --- speed-error: the comparison CSVs of rule compare (a committed one: docs/results/reference)
    ("speed-error-ok", lambda d: ["speed-error", REF_METRICS, "--out", f"{d}/fig.png"], 0, "wrote", True),
    ("speed-error-missing-csv", lambda d: ["speed-error", f"{d}/none.csv", "--out", f"{d}/fig.png"], 2,
     "no comparison CSV", False),
    ("speed-error-not-png", lambda d: ["speed-error", REF_METRICS, "--out", f"{d}/fig.svg"], 2, "must end in .png", False),
]


def run_cli(argv, capsys):
    """(exit status, stdout, stderr) of ``python -m sloshing argv``, in-process."""
    return run_main(cli.main, argv, capsys)


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_bad_input_table(case, tmp_path, capsys):
    name, argv_of, status, message, _already_fine = case
    if name.startswith(("metrics", "plot")):
        _files(tmp_path)
    argv = argv_of(tmp_path)
    capsys.readouterr()
    code, out, err = run_cli(argv, capsys)  # an escaping exception (a traceback on the command line) fails here
    assert code == status, f"{name}: exit {code}, expected {status}; stderr: {err.strip()}"
    assert "Traceback" not in err
    if status != 0:
        assert err.startswith("error: ") and err.strip().count("\n") == 0, f"{name}: not one line: {err!r}"
        assert message in err, f"{name}: {message!r} not in {err!r}"
    else:
        assert message in out, f"{name}: {message!r} not in {out!r}"
    if name.startswith("motion-out"):  # the refused target is untouched, nothing was written beside it
        assert not any(p.name.endswith((".part", ".previous")) for p in tmp_path.rglob("*"))
    if name == "motion-out-device":
        assert (tmp_path / "full").is_char_device()
    if name.startswith("motion-ok"):
        assert (tmp_path / argv[-1]).is_file()
    if name.startswith(("plot", "speed-error")):
        assert (tmp_path / "fig.png").is_file() == (status == 0)
        assert (tmp_path / "fig.csv").is_file() == (status == 0 and name.startswith("speed-error"))
        assert not any(p.name.endswith((".part", ".previous")) for p in tmp_path.rglob("*"))


def test_real_process(tmp_path, root):
    """A few rows as real processes: the exit status and the single stderr line are what a user sees."""
    _files(tmp_path)
    for argv, status, message in [
        (["metrics", f"{tmp_path}/short.nc", f"{tmp_path}/ref.nc", "--t-start", "1", "--t-end", "3"], 2, "covers only"),
        (["metrics", f"{tmp_path}/ref.nc", f"{tmp_path}/ref.nc", "--t-start", "1", "--t-end", "2", "--period", "0"], 2, "period"),
        (["check", _scene(tmp_path, duration=".inf")], 2, "not a finite number"),
    ]:
        r = subprocess.run([sys.executable, "-m", "sloshing", *argv], capture_output=True, text=True, cwd=root)
        assert r.returncode == status and message in r.stderr and r.stderr.strip().count("\n") == 0, r.stderr
