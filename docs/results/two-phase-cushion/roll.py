"""test_p25_roll_survives_with_air's run with extra TwoPhase options (key=value)."""
import sys, json, time, dataclasses
import numpy as np
import sloshing.scene, sph
opts = {}
for a in sys.argv[1:]:
    k, v = a.split("=", 1)
    try: v = json.loads(v)
    except Exception: pass
    opts[k] = v
scene = sloshing.scene.load("p25-roll-1.04hz-8.66deg")
scene = scene.with_overrides(settle_s=0.2, motion=dataclasses.replace(scene.motion, ramp_s=0.3), end_time_s=2.5)
cfg = sph.RunConfig.flat(dim=2, dp=0.005, device="cpu", progress=False, end_time=2.5, phases=2,
                         air_isolated="count", two_phase="riemann", coefh_two_phase=None, coefsound_two_phase=20.0, **opts)
s = sph.make_solver(scene, cfg)
t0 = time.time()
err = None
try:
    s.run()
except Exception as e:
    err = repr(e)
P = s.particles(); fl = P["kind"] == 0; w = fl & (P["mat"] == 0); ai = fl & (P["mat"] == 1)
ds = sph.to_dataset(s)
dt = float(s.state.dt.numpy()[0])
print("opts", opts, "error", err)
print(f"t {s.time_now():.4f}; {s.summary()}; final dt {dt*1e6:.2f} us (nominal {s.dt_nominal*1e6:.2f}); water {w.sum()}/{s.n_water}, air {ai.sum()}/{s.n_air}; "
      f"rho water [{P['rho'][w].min():.1f}, {P['rho'][w].max():.1f}], air [{P['rho'][ai].min():.3f}, {P['rho'][ai].max():.3f}]; "
      f"isolated {s.air_isolated_count()}; set aside {s.set_aside_count()} {s.set_aside_first()}; gauges finite {np.all(np.isfinite(ds['pressure'].values))}; wall {time.time()-t0:.0f} s")
