"""Run status records and the stability table (sloshing.status; issue #13 item 4), on synthetic runs."""

import json

import numpy as np
import pandas as pd
import pytest

from sloshing import probes, report, scene, status

SCENE = "p25-roll-1.04hz-8.66deg"
END = 2.0


def _ds(t_end=END, complete=True, solver="sph-warp", steps=500, **attrs):
    s = scene.load(SCENE)
    t = np.arange(0.0, t_end + 1e-9, 0.01)
    p = np.zeros((len(t), len(s.gauges)))
    return probes.make_dataset(t, p, s, solver=solver, solver_version="0", dim=2, phases=1, resolution_m=0.005,
                               n_elements=1200, n_steps=steps, wall_time_s=12.5, device="cpu", complete=complete,
                               **attrs)


class Blowup(RuntimeError):
    pass


def _fields(run, solver="sph"):
    return dict(run=run, solver=solver, scene=SCENE, dim=2, resolution_m=0.005, end_time_s=END)


def _run(tmp_path, run, *, fail=None, record=True, ds=None, solver="sph", variant=""):
    """What an adapter does: a record around the 'solver call'; a recorded divergence writes the partial probes."""
    out = tmp_path / run / "probes.nc"
    out.parent.mkdir(parents=True, exist_ok=True)
    with status.recording(status.status_path(out), record_divergence=record, variant=variant,
                          is_divergence=lambda e: isinstance(e, Blowup), **_fields(run, solver)) as rec:
        assert json.loads(status.status_path(out).read_text())["state"] == "running"
        if fail is not None:
            rec.partial = _ds(t_end=1.23, complete=False, steps=321)
            rec.from_dataset(rec.partial)
            raise fail
        rec.from_dataset(ds if ds is not None else _ds())
    probes.write(rec.partial if rec.diverged else (ds if ds is not None else _ds()), out)
    return out, rec


def test_success_is_recorded_with_the_probe_files_numbers(tmp_path):
    first = "t = 1.500000 s, step 900: fluid density outside the allowed band; particle 7 at (x, y, z) = (0.1, 0, 0.2) m"
    out, rec = _run(tmp_path, "ok", ds=_ds(set_aside_particles=3, set_aside_first=first))
    st = status.read_status(status.status_path(out))
    assert st.set_aside_first == first
    assert st.state == "complete" and st.reached_end and st.error == ""
    assert (st.n_steps, st.wall_time_s, st.n_elements, st.set_aside_particles) == (500, 12.5, 1200, 3)
    assert st.t_reached_s == pytest.approx(END)
    assert st.started_utc and st.finished_utc


def test_a_recorded_divergence_is_swallowed_with_where_and_when(tmp_path):
    msg = "blow-up at t = 1.234567 s, step 321: fluid density outside the allowed band; particle 812 at (x, z) = (0.1, 0.05) m"
    out, rec = _run(tmp_path, "div", fail=Blowup(msg))
    assert rec.diverged
    st = status.read_status(status.status_path(out))
    assert st.state == "diverged" and not st.reached_end and st.error == msg
    assert (st.t_stop_s, st.step_stop, st.n_steps) == (1.234567, 321, 321)
    assert not probes.is_complete(probes.open(out, allow_partial=True))


def test_without_record_a_divergence_is_recorded_and_raised(tmp_path):
    with pytest.raises(Blowup):
        _run(tmp_path, "div", fail=Blowup("interFoam diverged: time step collapse at t = 10.5 s (time step 12891)"),
             record=False)
    st = status.read_status(tmp_path / "div" / status.STATUS_NAME)
    assert st.state == "diverged" and (st.t_stop_s, st.step_stop) == (10.5, 12891)


@pytest.mark.parametrize("exc, state", [(ValueError("bad option"), "failed"), (KeyboardInterrupt(), "interrupted")])
def test_other_errors_are_recorded_and_always_raised(tmp_path, exc, state):
    with pytest.raises(type(exc)):
        _run(tmp_path, "x", fail=exc, record=True)
    assert status.read_status(tmp_path / "x" / status.STATUS_NAME).state == state


def _campaign_runs(tmp_path):
    _run(tmp_path, "of-4mm", solver="openfoam", ds=_ds(solver="interFoam"), variant="mesh_layout=cgrid")
    _run(tmp_path, "sph-dbc", ds=_ds(set_aside_particles=0))
    _run(tmp_path, "sph-mdbc", fail=Blowup("blow-up at t = 1.230000 s, step 321: fluid density outside the allowed band"),
         variant="boundary=mdbc")
    names = ["of-4mm", "sph-dbc", "sph-mdbc"]
    return [str(tmp_path / n / "probes.nc") for n in names], names


def test_stability_table_and_check_from_records_with_a_diverged_run(tmp_path):
    paths, names = _campaign_runs(tmp_path)
    t = status.gather(paths, names)
    assert list(t.run) == names
    assert list(t.reached_end) == [True, True, False]
    bad = t.iloc[2]
    assert bad.state == "diverged" and bad.n_steps == 321 and bad.t_reached_s == pytest.approx(1.23)
    assert bad.variant == "boundary=mdbc" and "step 321" in bad.error
    assert t.set_aside_particles.tolist()[1] == 0 and np.isnan(t.set_aside_particles.iloc[0])
    t.to_csv(tmp_path / "stability.csv", index=False)
    back = pd.read_csv(tmp_path / "stability.csv")
    with pytest.raises(status.StabilityError, match=r"x: 1 of 3 run\(s\) did not reach their end time: sph-mdbc \(diverged: "
                                                     r"blow-up at t = 1.230000 s, step 321"):
        status.check(back, "x")
    status.check(back[back.reached_end])  # all complete: no error
    html = report.stability_section(back)
    assert "1 of 3 run(s) did not reach their end time" in html and html.count('<span class="fail">NO</span>') == 1
    assert "particles set aside" in html and "first set aside" in html


def test_set_aside_column_only_when_a_record_has_it(tmp_path):
    _run(tmp_path, "a", ds=_ds())
    t = status.gather([str(tmp_path / "a" / "probes.nc")], ["a"])
    assert "set_aside_particles" not in t.columns and "set_aside_first" not in t.columns
    assert "velocity_cap_step_share" not in t.columns and "velocity_cap_longest_hold_s" not in t.columns


def test_velocity_cap_counts_reach_the_record_the_table_and_the_report(tmp_path):
    """An interFoam probe file with the cap watch's attributes (openfoam_cases.probes.read_velocity_cap): its
    share and longest hold go into status.json and the stability table; a run without them shows blanks."""
    _run(tmp_path, "of", solver="openfoam", ds=_ds(solver="interFoam", velocity_cap_step_share=0.093,
                                                   velocity_cap_longest_hold_s=0.211))
    _run(tmp_path, "sph", ds=_ds())
    rec = json.loads((tmp_path / "of" / status.STATUS_NAME).read_text())
    assert rec["velocity_cap_step_share"] == pytest.approx(0.093) and rec["velocity_cap_longest_hold_s"] == 0.211
    t = status.gather([str(tmp_path / r / "probes.nc") for r in ("of", "sph")], ["of", "sph"])
    assert t.velocity_cap_step_share.iloc[0] == pytest.approx(0.093) and np.isnan(t.velocity_cap_longest_hold_s.iloc[1])
    html = report.stability_section(t)
    assert "steps at the velocity cap (share)" in html and "longest hold of the cap (s)" in html


def test_gather_refuses_missing_running_stale_and_foreign_records(tmp_path):
    paths, names = _campaign_runs(tmp_path)
    rec = tmp_path / "sph-dbc" / status.STATUS_NAME
    doc = json.loads(rec.read_text())
    with pytest.raises(status.StatusError, match="is of run 'sph-dbc', not 'other'"):
        status.gather(paths[1:2], ["other"])
    rec.write_text(json.dumps({**doc, "state": "running"}))
    with pytest.raises(status.StatusError, match="still running"):
        status.gather(paths, names)
    rec.write_text(json.dumps({**doc, "state": "diverged", "reached_end": False}))  # beside a complete file
    with pytest.raises(status.StatusError, match="says diverged but .* is marked complete = 1: the record is stale"):
        status.gather(paths, names)
    rec.write_text("{not json")
    with pytest.raises(status.StatusError, match="is malformed"):
        status.gather(paths, names)
    rec.write_text(json.dumps({**doc, "state": "exploded"}))
    with pytest.raises(status.StatusError, match="is malformed: 'exploded' is not one of"):
        status.gather(paths, names)
    rec.unlink()
    with pytest.raises(status.StatusError, match="no status record"):
        status.gather(paths, names)


def test_where_when_reads_both_solvers_messages():
    assert status.where_when("blow-up at t = 0.012345 s, step 2040: density") == (0.012345, 2040)
    assert status.where_when("interFoam failed (exit 136) at t = 22.03 s of 35 s; see log") == (22.03, None)
    assert status.where_when("Courant number blow-up at t = 10.2 s (time step 12891), max velocity") == (10.2, 12891)
    assert status.where_when("blockMesh failed (exit 1); see log") == (None, None)
    assert status.variant_of({"mesh_layout": "cgrid", "a": 1}) == "a=1, mesh_layout=cgrid" and status.variant_of(None) == ""


def test_for_run_and_record_outcome_take_the_runs_spec(tmp_path):
    """The two ways an adapter writes a record (around its solver call, or after a batch) agree on the fields."""
    s = scene.load(SCENE).with_overrides(end_time_s=END)
    spec = {"solver": "sph", "scene": SCENE, "dim": 2, "resolution_m": 0.005, "options": {"boundary": "mdbc"},
            "on_divergence": "record"}
    out = tmp_path / "a" / "probes.nc"
    out.parent.mkdir()
    with status.recording.for_run(out, run="a", solver="sph", spec=spec, scene=s,
                                  is_divergence=lambda e: isinstance(e, Blowup)) as rec:
        raise Blowup("blow-up at t = 0.5 s, step 7: x")
    assert rec.diverged  # on_divergence: record in the spec
    a = status.read_status(status.status_path(out))
    b = status.record_outcome(tmp_path / "b" / "probes.nc", run="a", solver="sph", spec=spec, scene=s,
                              ds=_ds(t_end=0.5, complete=False, set_aside_particles=2),
                              error=Blowup("blow-up at t = 0.5 s, step 7: x"))
    for k in ("state", "reached_end", "variant", "end_time_s", "t_stop_s", "step_stop", "error"):
        assert getattr(a, k) == getattr(b, k), k
    assert a.variant == "boundary=mdbc" and b.set_aside_particles == 2 and b.n_steps == 500
    ok = status.record_outcome(tmp_path / "c" / "probes.nc", run="c", solver="sph", spec=spec, scene=s, ds=_ds())
    assert ok.state == "complete" and ok.reached_end
    spec.pop("on_divergence")
    with pytest.raises(Blowup):  # without it the divergence is recorded and raised
        with status.recording.for_run(out, run="a", solver="sph", spec=spec, scene=s,
                                      is_divergence=lambda e: isinstance(e, Blowup)):
            raise Blowup("blow-up at t = 0.5 s, step 7: x")


def test_cli_stability_table_of_any_runs(tmp_path, capsys):
    """`python -m sloshing stability <probes...> --out t.csv`: the table of a subset of runs, each named by its
    own record; a missing record is a one-line error (exit 2, the CLI's user-error status) and leaves no table."""
    from sloshing import cli

    paths, names = _campaign_runs(tmp_path)
    out = tmp_path / "t.csv"
    assert cli.main(["stability", *paths[1:], "--out", str(out)]) == 0
    t = pd.read_csv(out)
    assert list(t.run) == names[1:] and list(t.reached_end) == [True, False]
    assert "2 run(s), 1 reached their end" in capsys.readouterr().out
    with pytest.raises(SystemExit) as e:
        cli.main(["stability", str(tmp_path / "nowhere" / "probes.nc"), "--out", str(tmp_path / "u.csv")])
    assert e.value.code == 2 and not (tmp_path / "u.csv").exists()
    assert "no status record" in capsys.readouterr().err


def test_stop_time_from_the_error_itself_before_its_message(tmp_path):
    """A solver error that carries its stop (sph.SimulationError, openfoam_cases' OpenFOAMRunError: t_s, step) is
    recorded from those, whatever its message says; one without them from the message (status.where_when)."""
    import sph
    import openfoam_cases as oc

    e = sph.SimulationError("blow-up somewhere (a message without numbers)", t_s=3.25, step=4100)
    assert status.stop_of(e) == (3.25, 4100)
    assert status.stop_of(oc.OpenFOAMDivergedError("interFoam diverged: ... at t = 9 s (time step 7)", t_s=8.5)) == (8.5, 7)
    assert status.stop_of(Blowup("blow-up at t = 1.230000 s, step 321: x")) == (1.23, 321)
    assert status.stop_of("no numbers here") == (None, None)
    with pytest.raises(sph.SimulationError):  # not a divergence to this record (_run's is Blowup): re-raised
        _run(tmp_path, "x", fail=sph.SimulationError("it blew up", t_s=1.2, step=300))
    doc = json.loads(status.status_path(tmp_path / "x" / "probes.nc").read_text())
    assert doc["state"] == "failed" and doc["t_stop_s"] == 1.2 and doc["step_stop"] == 300
