"""CPU vs CUDA agreement across machines: run the small dam-break case of
tests/test_sph_devices.py (or, with a two-phase model, the closed air-water box of
tests/test_sph_two_phase.py) on one device and save the state (npz); `compare` checks two files.
The GPU machine's Warp has no CPU compiler (pack-warp.sh drops it), so the pytest CPU = CUDA tests
cannot run there: this runs each side on its own machine.

    python benchmarks/device_compare.py run cuda:0 out_cuda.npz [lanes [steps [riemann|mokos]]]
    python benchmarks/device_compare.py run cpu out_cpu.npz [lanes [steps [riemann|mokos]]]
    python benchmarks/device_compare.py compare out_cpu.npz out_cuda.npz

On CUDA the first chunk adds the warm-up step issued before graph capture, so a run asked for
100 steps may record 101; `compare` then says which step count to rerun the other side with.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))


def run(device, out, steps=100, lanes=None, two_phase=None):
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
                                 steps_per_graph=50, lanes=lanes)
    s = sph.Solver(case, cfg)
    s.run_steps(steps)
    P = s.particles()
    np.savez(out, time=s.time_now(), steps=s.steps_done(), two_phase=str(two_phase), **P)


def compare(a, b):
    A, B = np.load(a), np.load(b)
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
    assert out["pos"] < 2e-6 and rho_ok and out["vel"] < 1e-3 and out["time_rel"] < 1e-6
    print("devices agree")


if __name__ == "__main__":
    if sys.argv[1] == "run":
        run(sys.argv[2], sys.argv[3], lanes=int(sys.argv[4]) if len(sys.argv) > 4 else None,
            steps=int(sys.argv[5]) if len(sys.argv) > 5 else 100, two_phase=sys.argv[6] if len(sys.argv) > 6 else None)
    else:
        compare(sys.argv[2], sys.argv[3])
