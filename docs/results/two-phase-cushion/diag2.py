import sys, json, dataclasses
import numpy as np
import sloshing.scene, sph
opts = {}
args = sys.argv[1:]
cx, cz, t1, t2 = map(float, args[:4])
for a in args[4:]:
    k, v = a.split("=", 1)
    try: v = json.loads(v)
    except Exception: pass
    opts[k] = v
scene = sloshing.scene.load("p25-roll-1.04hz-8.66deg")
scene = scene.with_overrides(settle_s=0.2, motion=dataclasses.replace(scene.motion, ramp_s=0.3), end_time_s=2.5)
cfg = sph.RunConfig.flat(dim=2, dp=0.005, device="cpu", progress=False, end_time=2.5, phases=2,
                         air_isolated="count", two_phase="riemann", coefh_two_phase=None, coefsound_two_phase=20.0, **opts)
s = sph.make_solver(scene, cfg)
KA = 1.204 * s.materials[1].c0_m_s ** 2
c = np.array([cx, cz])
for t in np.arange(t1, t2 + 1e-9, 0.002):
    try:
        s.advance_to(t)
    except Exception as e:
        print(e); break
    P = s.particles(); fl = P["kind"] == 0; w = fl & (P["mat"] == 0); ai = fl & (P["mat"] == 1); wl = P["kind"] == 1
    x, z = P["pos"][:, 0], P["pos"][:, 2]
    near = np.hypot(x - c[0], z - c[1]) < 1.5 * s.h
    ia = np.where(ai & near)[0]
    top = ia[np.argsort(-P["rho"][ia])][:3]
    out = []
    for i in top:
        r = np.hypot(x - x[i], z - z[i]); nb = r < 2 * s.h
        pw = P["prs"][wl & nb]
        out.append(f"air {i} e {P['rho'][i]/1.204-1:+.3f} |v| {np.linalg.norm(P['vel'][i]):.2f} dwall {r[wl].min()/0.005:.2f}dp nW {np.sum(w&nb)} walls P/KA [{pw.min()/KA if pw.size else 0:.2f},{pw.max()/KA if pw.size else 0:.2f}]")
    print(f"t {s.time_now():.3f}: " + " | ".join(out), flush=True)
