"""Named presets of RunConfig options (issue #14 item 4): ``--preset fast|accurate|paper``.

``paper`` is the reproduction default: the RunConfig defaults, i.e. Trimulyono et al. (2019),
doi:10.3390/jmse7080247, Table 3. The other presets change a few options from it, each chosen from a
measured speed-against-error study and documented with it (``EVIDENCE``): ``fast`` from the ``gap``
campaign (one factor at a time at dp 5 mm), ``accurate`` from the same campaign's run with two
changes; both measured again from the paper's settings at dp 1.6 mm (campaign ``gap-fine``, on a GPU). Explicit options always win over a preset's (``RunConfig.flat(preset="fast", coefsound=40)`` runs coefsound 40).
"""
from __future__ import annotations

PRESETS: dict[str, dict] = {
    "paper": {},
    # c0 = 20 sqrt(g d) instead of 60: 1/2.9 of the particle-steps, and closer to interFoam at dp 5 mm
    "fast": {"coefsound": 20.0},
    # fast, with a seventh of the Monaghan alpha (0.07 -> 0.01) and Fourtakas' delta-SPH: closer on all but the mean peak
    "accurate": {"coefsound": 20.0, "visc_alpha": 0.01, "density_diffusion": "fourtakas"},
}

EVIDENCE: dict[str, str] = {
    "paper": "Trimulyono et al. 2019 Table 3 (the RunConfig defaults)",
    "fast": ("campaign gap (docs/results/gap/factors_p25-sway.csv; p25 sway, 2D, dp 5 mm, P1 over 10.5-18 s against "
             "interFoam 3 mm): coefsound 20 against the paper's 60 at 0.34 x the particle-steps: mean peak -3.9 % "
             "against -57.1 % of the reference's, lag 64 against 140 ms, RMSE 127 against 131 Pa. Its cost: the "
             "softer equation of state rings +5.0 % off the linear natural frequency in free decay at dp 4 mm "
             "(+0.47 ... +0.66 % at 60, tests/test_sph_sway.py), and a larger density variation (Mach 0.07 at 1 m/s). "
             "Again at dp 1.6 mm (campaign gap-fine, docs/results/gap-fine/factors_p25-sway.csv, base = paper, P1 over "
             "10.5-18 s): mean peak -8.9 % against the paper's -40.0 %, lag 90 against 184 ms, RMSE 127 against 169 Pa, "
             "0.35 x the particle-steps; at dp 0.8 mm +7.4 % against -23.4 %, 73 against 133 ms, 120 against 154 Pa. "
             "Violent rolls (8.66 deg, dp 5 mm, docs/results/hard): stable 35 s in both; P1 mean peak over 15-35 s "
             "-3 % of interFoam 4 mm's in the p25 roll (paper: -60 %), but +214 % in the p50 roll"),
    "accurate": ("campaign gap, run sph-a0.01-fourtakas against sph-base (= fast), same work: RMSE 104 against 127 Pa, "
                 "lag-corrected RMSE 87 against 113 Pa, lag 50 against 64 ms, wet fraction 0.60 against 1.00 (the "
                 "reference 0.46), mean error -36 against +75 Pa; mean peak +8.0 % against -3.9 %. Violent rolls "
                 "(8.66 deg, dp 5 mm, docs/results/hard): stable 35 s in both, but P1's mean peak over 15-35 s is "
                 "+69 % (p25) and +205 % (p50) of interFoam 4 mm's: not for violent impacts. At dp 1.6 mm (campaign "
                 "gap-fine, base = paper, P1 over 10.5-18 s, docs/results/gap-fine/factors_p25-sway.csv): mean peak "
                 "+0.5 % against the paper's -40.0 %, lag 39 against 184 ms, RMSE 90 against 169 Pa, wet 43 % of the "
                 "window (interFoam 46 %), W1 elevation 28 against 140 ms late, at 0.35 x the particle-steps; "
                 "alpha 0.01 alone at the paper's coefsound 60: +0.6 %, 61 ms, 110 Pa at 1.0 x. At dp 0.8 mm (same "
                 "campaign and window): mean peak +14.2 % (the paper's setting at 0.8 mm -23.4 %), lag 36 against "
                 "133 ms, RMSE 83 against 154 Pa at 2.34 against 6.71 x the 1.6 mm base's particle-steps; alpha 0.01 "
                 "alone at 0.8 mm overshoots, +29.0 %"),
}


def options(name: str) -> dict:
    """The options of preset ``name`` (a copy); ``ValueError`` in one line for an unknown name."""
    if name not in PRESETS:
        raise ValueError(f"unknown preset {name!r} (use {', '.join(repr(p) for p in PRESETS)})")
    return dict(PRESETS[name])
