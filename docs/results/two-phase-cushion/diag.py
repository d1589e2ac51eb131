import sys, json, dataclasses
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
K_W = 1000 * s.materials[0].c0_m_s**2 if hasattr(s.materials[0], "c0_m_s") else None
print(s.materials[0], s.materials[1])
c = np.array([-0.186, 0.074])
for t in list(np.arange(0.90, 1.0, 0.02)) + list(np.arange(1.0, 1.0071, 0.001)):
    s.advance_to(t)
    P = s.particles(); fl = P["kind"] == 0; w = fl & (P["mat"] == 0); ai = fl & (P["mat"] == 1); wl = P["kind"] == 1
    x, z = P["pos"][:, 0], P["pos"][:, 2]
    r = np.hypot(x - c[0], z - c[1])
    near = r < 2 * s.h
    rw = P["rho"][wl & near] / 1000 - 1
    print(f"t {s.time_now():.3f} tank x range walls [{x[wl].min():.4f},{x[wl].max():.4f}] z [{z[wl].min():.4f},{z[wl].max():.4f}]; near: "
          f"water {np.sum(w&near)} air {np.sum(ai&near)} walls {np.sum(wl&near)}; air rho/rho0 [{(P['rho'][ai&near]/1.2).min() if (ai&near).any() else 0:.3f},{(P['rho'][ai&near]/1.2).max() if (ai&near).any() else 0:.3f}] "
          f"air |v| max {np.linalg.norm(P['vel'][ai&near],axis=1).max() if (ai&near).any() else 0:.3f}; water |v| max {np.linalg.norm(P['vel'][w&near],axis=1).max() if (w&near).any() else 0:.3f}; "
          f"wall q [{rw.min() if rw.size else 0:.2e},{rw.max() if rw.size else 0:.2e}] prs max {P['prs'][wl&near].max() if rw.size else 0:.1f}; air rho/rho0 global [{(P['rho'][ai]/1.2).min():.3f},{(P['rho'][ai]/1.2).max():.3f}]", flush=True)
