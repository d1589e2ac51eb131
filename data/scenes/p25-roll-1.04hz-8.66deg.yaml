# Trimulyono, Hashimoto & Matsuda (2019), Table 1: roll, 1.04 Hz, 8.66 deg, 25 % fill.
description: "25 % fill, roll 1.04 Hz, 8.66 deg, linear ramp over the first 10 s of motion (Fig. 3)"
tank: nrife-prismatic
fill_depth_m: 0.0525
motion: {kind: roll, frequency_hz: 1.04, amplitude_deg: 8.66, ramp_s: 10.0}
settle_s: 5.0      # paper §4: 5 s without motion to settle the particles
duration_s: 30.0   # paper Table 3: 30 s of sloshing
# free-surface snapshots (probe contract 4) at Figs. 8 and 11's t = 11.0, 11.2, 11.4 s, read as time since the
# motion started (Fig. 3's axis: its first 10 s are the ramp), plus the 5 s settle
snapshots_s: [16.0, 16.2, 16.4]
