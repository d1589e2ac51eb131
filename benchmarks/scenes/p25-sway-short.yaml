# A short version of p25-sway-1.08hz-6.52mm for stability runs that must fit one GPU call (issue #12, 3D two-phase):
# 0.5 s of settling, the full 6.52 mm at 1.08 Hz after a 0.5 s ramp, 2 s of motion in all.
description: "25 % fill, sway 1.08 Hz, 6.52 mm, 0.5 s ramp, 0.5 s settle, 2 s of motion (a stability run)"
tank: nrife-prismatic
fill_depth_m: 0.0525
motion: {kind: sway, frequency_hz: 1.08, amplitude_m: 0.00652, ramp_s: 0.5}
settle_s: 0.5
duration_s: 2.0
