"""The rest_with_air fixture (tests/test_sph_two_phase.py) with extra TwoPhase options (key=value), plus wall pressures."""
import sys, json, time
import numpy as np
import sloshing.scene, sph
opts = {}
for a in sys.argv[1:]:
    k, v = a.split("=", 1)
    try: v = json.loads(v)
    except Exception: pass
    opts[k] = v
scene = sloshing.scene.load("p50-rest")
dp, settle, window = 0.005, 1.5, 2.0
base = dict(dim=2, dp=dp, device="cpu", progress=False, end_time=settle + window, phases=2,
            two_phase="riemann", coefh_two_phase=None, coefsound_two_phase=20.0, air_delta_interface=True)
base.update(opts)
cfg = sph.RunConfig.flat(**base)
s = sph.make_solver(scene, cfg)
d = scene.fill_depth_m
t0 = time.time()
worst = []
for t in np.arange(0.1, settle + window + 1e-9, 0.1):
    s.advance_to(t)
    P = s.particles(); fl = P["kind"] == 0; w = fl & (P["mat"] == 0); ai = fl & (P["mat"] == 1); wl = P["kind"] == 1
    x, z = P["pos"][:, 0], P["pos"][:, 2]
    zw, za = z[w].max(), z[ai].min()
    inner = np.abs(x) < 0.15 - 2 * s.h
    zi = []
    for c0 in np.arange(-0.15, 0.15, 2 * dp):
        cw, ca = w & inner & (x >= c0) & (x < c0 + 2 * dp), ai & inner & (x >= c0) & (x < c0 + 2 * dp)
        if cw.any() and ca.any():
            zi.append(0.5 * (z[cw].max() + z[ca].min()))
    rho_air = P["rho"][ai].astype(float)
    air = s.materials[1]
    p_air = air.b_pa * ((rho_air / air.rho0_kg_m3) ** air.gamma - 1.0)
    pw = P["prs"].astype(float)
    up = wl & (z > d + 2 * s.h); mid = wl & (np.abs(z - d) <= 2 * s.h)
    va = np.linalg.norm(P["vel"][ai], axis=1).max()
    worst.append((s.time_now(), np.abs(np.array(zi) - d).max() / dp, (zw - d) / dp, (d - za) / dp, p_air.mean(),
                  np.sum(z[ai] < d - dp), pw[up].mean(), pw[up].max(), pw[mid].max(), va))
    print("t %.1f int %.2f wat %.2f air %.2f cush %.2f Pa nbelow %d | walls in air P mean %.2f max %.2f | waterline walls P max %.1f | air vmax %.4f [%.0f s]"
          % (worst[-1] + (time.time() - t0,)), flush=True)
worst = np.array(worst)
ds = sph.to_dataset(s)
t, p = ds["time"].values, ds["pressure"].values
i = list(ds["probe"].values).index("P1")
p_hs = scene.hydrostatic_pressure_pa("P1")
nwin = int(round(window / 0.2))
means = np.array([c.mean() for c in np.array_split(p[t >= settle, i], nwin)]) / p_hs
ts, cushion = worst[:, 0], worst[:, 4]
cush = np.array([cushion[(ts > settle + 0.2 * k + 1e-6) & (ts <= settle + 0.2 * (k + 1) + 1e-6)].mean() for k in range(nwin)]) / p_hs
m0 = np.array([p[(t > 0.2 * k) & (t <= 0.2 * (k + 1)), i].mean() for k in range(int(round((settle + window) / 0.2)))]) / p_hs
print("opts", opts)
print(f"P1 % per 0.2 s window (t >= 1.5 s): {np.round(100 * means, 2)}")
print(f"cushion %: {np.round(100 * cush, 2)}; P1 - cushion %: {np.round(100 * (means - cush), 2)}; drift {100*((means-cush)[-1]-(means-cush)[0]):.2f}")
print(f"P1 % per 0.2 s window from t = 0: {np.round(100 * m0, 2)}")
print(f"max |z_int - d|/dp {worst[:, 1].max():.2f}; max (z_water - d)/dp {worst[:, 2].max():.2f}; max (d - z_air)/dp {worst[:, 3].max():.2f}; "
      f"air below d-dp at 0.5 s marks {worst[4::5, 5].astype(int)}; cushion Pa at 0.5 s marks {np.round(worst[4::5, 4], 2)}; isolated {s.air_isolated_count()}")
print(f"issue criterion (all |P1| < 2 %): {bool(np.all(np.abs(means) < 0.02))}; with_air test: "
      f"{bool(np.all(np.abs(means - cush) < 0.02) and abs((means - cush)[-1] - (means - cush)[0]) < 0.01 and worst[:, 1].max() < 1 and worst[:, 2].max() < 1 and worst[:, 3].max() < 1 and s.air_isolated_count() == 0)}")
print(s.summary(), f"wall {time.time() - t0:.0f} s")
