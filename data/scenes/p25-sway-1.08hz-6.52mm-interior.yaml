# The 25 % sway of p25-sway-1.08hz-6.52mm (Trimulyono, Hashimoto & Matsuda 2019, Table 1), with pressure points in the
# water at P1's height beside the tank's wall gauges (issue #14 item 3: is SPH's low P1 a wall effect or the flow's?).
# P1_2mm, P1_4mm: about where SPH samples P1 (1.5 h off the wall: 2.0 mm at dp 0.8 mm, 4.1 mm at dp 1.6 mm, coefh 1.2);
# P1_10mm: under wave probe W2's line (x = 0.14 m), where the column above the point is measured.
description: "25 % fill, sway 1.08 Hz, 6.52 mm, linear ramp over the first 10 s of motion (Fig. 3); P1 and points 2, 4, 10 mm in from its wall"
tank: nrife-prismatic
fill_depth_m: 0.0525
motion: {kind: sway, frequency_hz: 1.08, amplitude_m: 0.00652, ramp_s: 10.0}
settle_s: 5.0
duration_s: 30.0
gauges:
  - {name: P1, x_m: 0.15, y_m: 0.0, z_m: 0.045, note: "side wall, 5 mm above the bottom-chamfer knuckle, 7.5 mm below the 25 % calm surface"}
  - {name: P2, x_m: 0.1429, y_m: 0.0, z_m: 0.1671, note: "upper chamfer, 10 mm along it from the wall knuckle (0.15, 0.16)"}
  - {name: P1_2mm, x_m: 0.148, y_m: 0.0, z_m: 0.045, interior: true, note: "P1's height, 2 mm in from its wall"}
  - {name: P1_4mm, x_m: 0.146, y_m: 0.0, z_m: 0.045, interior: true, note: "P1's height, 4 mm in from its wall"}
  - {name: P1_10mm, x_m: 0.14, y_m: 0.0, z_m: 0.045, interior: true, note: "P1's height, 10 mm in, on wave probe W2's line"}
