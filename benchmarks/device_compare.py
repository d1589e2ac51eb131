"""CPU vs CUDA agreement across machines: run the small dam-break case of
tests/test_sph_devices.py (or, with a two-phase model, the closed air-water box of
tests/test_sph_two_phase.py) on one device and save the state (npz); `compare` checks two files.
The GPU machine's Warp has no CPU compiler (pack-warp.sh drops it), so the pytest CPU = CUDA tests
cannot run there: this runs each side on its own machine.

    python benchmarks/device_compare.py run cuda:0 out_cuda.npz [lanes [steps [riemann|mokos [OPTION=VALUE ...]]]]
    python benchmarks/device_compare.py run cpu out_cpu.npz [lanes [steps [riemann|mokos]]]
    python benchmarks/device_compare.py compare out_cpu.npz out_cuda.npz [--out results.json --label NAME]

With --out, the differences and the verdict go into results.json under NAME (other labels there are kept), and a
pair that does not agree exits 1 after writing them (the differences of two CPU runs at other lane widths, i.e. in
another summation order, are the yardstick for a model that amplifies round-off).

On CUDA the first chunk adds the warm-up step issued before graph capture, so a run asked for
100 steps may record 101; `compare` then says which step count to rerun the other side with.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))


def run(device, out, steps=100, lanes=None, two_phase=None, options=None):
    import warp as wp

    wp.config.log_level = wp.LOG_WARNING
    import sph

    a = 0.05
    if two_phase is None:
        case = sph.box_case("dam", width=4 * a, height=2 * a, fluid_width=a, fluid_height=a)
        cfg = sph.RunConfig.flat(dim=2, dp=a / 10, coefsound=20.0, device=device, progress=False, steps_per_graph=50,
                                 sort_every=0, lanes=lanes)
    else:   # tests/test_sph_two_phase.py::_two_phase_box
        case = sph.box_case("box2", width=4 * a, height=2 * a, fluid_width=4 * a, fluid_height=a)
        cfg = sph.RunConfig.flat(dim=2, dp=a / 10, device=device, progress=False, sort_every=0, phases=2,
                                 two_phase=two_phase, coefh_two_phase=None, coefsound_two_phase=20.0,
                                 steps_per_graph=50, lanes=lanes, **(options or {}))
    s = sph.Solver(case, cfg)
    s.run_steps(steps)
    P = s.particles()
    np.savez(out, time=s.time_now(), steps=s.steps_done(), two_phase=str(two_phase),
             options=str(sorted((options or {}).items())), **P)


def compare(a, b, out_json=None, label=None):
    A, B = np.load(a), np.load(b)
    ma, mb = (str(X["two_phase"]) if "two_phase" in X.files else "None" for X in (A, B))
    if ma != mb:
        sys.exit(f"device_compare: {a} is of two_phase = {ma}, {b} of {mb}: not the same case")
    oa, ob = (str(X["options"]) if "options" in X.files else "[]" for X in (A, B))
    if oa != ob:
        sys.exit(f"device_compare: {a} ran with options {oa}, {b} with {ob}: not the same case")
    if int(A["steps"]) != int(B["steps"]):
        sys.exit(f"device_compare: {a} holds {int(A['steps'])} steps, {b} {int(B['steps'])}: "
                 f"rerun one side with steps = {max(int(A['steps']), int(B['steps']))}")
    out = {k: float(np.abs(A[k] - B[k]).max()) for k in ("pos", "vel", "rho", "prs")}
    out["time_rel"] = float(abs(A["time"] - B["time"]) / A["time"])
    rho_ok = out["rho"] < 1e-2
    if "mat" in A.files and (A["mat"] == 1).any():    # air: 1e-4 of its rest density (tests/test_sph_two_phase.py)
        air = A["mat"] == 1
        out["rho_air"] = float(np.abs(A["rho"][air] - B["rho"][air]).max())
        out["rho"] = float(np.abs(A["rho"][~air] - B["rho"][~air]).max())
        rho_ok = out["rho"] < 1e-2 and out["rho_air"] < 1e-4 * 1.204
    print(out)
    # single-phase CPU = CUDA tolerances of tests/test_sph_devices.py
    agree = bool(out["pos"] < 2e-6 and rho_ok and out["vel"] < 1e-3 and out["time_rel"] < 1e-6)
    if out_json:
        import json

        doc = json.load(open(out_json)) if os.path.exists(out_json) else {}
        doc[label or f"{os.path.basename(a)} vs {os.path.basename(b)}"] = {
            "a": os.path.basename(a), "b": os.path.basename(b), "two_phase": ma, "options": oa, "steps": int(A["steps"]),
            "max_abs_diff": out, "agree_at_single_phase_tolerance": agree,
            "tolerance": {"pos_m": 2e-6, "vel_m_s": 1e-3, "rho_water_kg_m3": 1e-2, "rho_air_kg_m3": 1.204e-4,
                          "time_rel": 1e-6}}
        with open(out_json, "w") as f:
            json.dump(doc, f, indent=1)
        if not agree:
            print("devices differ beyond the single-phase tolerance")
            sys.exit(1)
    assert agree
    print("devices agree")


if __name__ == "__main__":
    if sys.argv[1] == "run":
        opts = dict(kv.split("=", 1) for kv in sys.argv[7:])     # two-phase RunConfig options, e.g. air_wall_pressure=air
        run(sys.argv[2], sys.argv[3], lanes=int(sys.argv[4]) if len(sys.argv) > 4 else None,
            steps=int(sys.argv[5]) if len(sys.argv) > 5 else 100, two_phase=sys.argv[6] if len(sys.argv) > 6 else None,
            options=opts)
    else:
        import argparse

        ap = argparse.ArgumentParser()
        ap.add_argument("cmd")
        ap.add_argument("a")
        ap.add_argument("b")
        ap.add_argument("--out")
        ap.add_argument("--label")
        args = ap.parse_args()
        compare(args.a, args.b, args.out, args.label)
