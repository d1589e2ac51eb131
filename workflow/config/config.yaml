# Campaigns of the sloshing-validation workflow (checked against workflow/schemas/config.schema.yaml).
# A run is one solver on one scene at one resolution; `end_time_s`/`settle_s` shorten a scene for
# quick campaigns. Resources (threads, gpu, memory) live on the rules and in the profiles, not here.
campaign: quick          # what plain `snakemake` builds; override with --config campaign=paper

campaigns:
  ci:
    description: "Tiny real cases for CI (2 CPU cores, a few minutes): hydrostatics at rest and free-decay frequency."
    runs:
      rest-of-6mm:   {solver: openfoam, scene: p50-rest, dim: 2, resolution_m: 0.006, end_time_s: 1.0}
      pulse-of-6mm:  {solver: openfoam, scene: p25-sway-pulse, dim: 2, resolution_m: 0.006, end_time_s: 6.0}
      rest-sph-5mm:  {solver: sph, scene: p50-rest, dim: 2, resolution_m: 0.005, end_time_s: 1.0, options: {coefsound: 20}}
    comparisons:
      - {name: rest, reference: rest-of-6mm, candidates: [rest-sph-5mm], window_s: [0.5, 1.0]}
      - {name: pulse, reference: pulse-of-6mm, candidates: [], window_s: [1.2, 6.0], frequency_check: true}

  quick:
    description: "Default campaign, <= 20 min on 2 CPU cores: 25 % sway near resonance by interFoam at three meshes and by 2D SPH on the CPU, single phase and with air (the cheap riemann model)."
    runs:
      rest-of-5mm:   {solver: openfoam, scene: p50-rest, dim: 2, resolution_m: 0.005, end_time_s: 1.0}
      pulse-of-5mm:  {solver: openfoam, scene: p25-sway-pulse, dim: 2, resolution_m: 0.005, end_time_s: 8.0}
      sway-of-6mm:   {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.006, end_time_s: 8.0, settle_s: 0.5}
      sway-of-4mm:   {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.004, end_time_s: 8.0, settle_s: 0.5}
      sway-of-3mm:   {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.003, end_time_s: 8.0, settle_s: 0.5}
      sway-sph-5mm:  {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.005, end_time_s: 8.0, settle_s: 0.5, options: {coefsound: 20}}
      # the cheap two-phase model (issue #12 item 6), the gap campaign's sph-air: only the air differs from sway-sph-5mm
      # (its 18 s there took 4.0x the single-phase run's wall time on the CPU)
      sway-sph-5mm-air: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.005, end_time_s: 8.0, settle_s: 0.5, options: {coefsound: 20, phases: 2, two_phase: riemann, coefh_two_phase: null, coefsound_two_phase: null, air_isolated: count}}
    comparisons:
      - {name: rest, reference: rest-of-5mm, candidates: [], window_s: [0.5, 1.0]}
      - {name: pulse, reference: pulse-of-5mm, candidates: [], window_s: [1.2, 8.0], frequency_check: true}
      - {name: sway, reference: sway-of-3mm, candidates: [sway-of-6mm, sway-of-4mm, sway-sph-5mm, sway-sph-5mm-air], window_s: [3.0, 8.0]}
    mesh_convergence:
      sway: [sway-of-6mm, sway-of-4mm, sway-of-3mm]

  reference:
    description: "The interFoam references of the paper campaign on the 2-core box (issue #13): 35 s of the 25 % and 50 % sway at 6, 4 and 3 mm on the default hybrid mesh, each 3 mm run with its GCI error bar; the 25 % sway at 2 mm too (it stops at 31.8 s on an air jet: recorded), with a 4/3/2 mm series over 15-31.5 s; a stability table and the meshes' cost against their distance from 3 mm."
    # a diverged run is recorded (status.json), not lost: the stability table says where it stopped
    on_divergence: record
    # measured 2026-12-22 on one shared core: the p25 sway at 6/4/3 mm in 66, 221 and 679 s. The 8.66 deg rolls are
    # in the paper campaign's series only: the p25 roll at 3 mm, sharing a core with five jobs, reached 15.85 s in
    # 38 min, its deltaT down from 1.7e-4 to 8e-6 s after 15.6 s (a Courant limit set by a fast air jet; the 4 mm
    # run's dips at 16.5-20 s recovered by themselves, TIMINGS Run H) and was stopped for time (TIMINGS Run I)
    runs: &reference_runs
      p25-sway-of-6mm:   {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.006}
      p25-sway-of-4mm:   {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.004}
      p25-sway-of-3mm:   {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.003}
      p25-sway-of-2mm:   {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.002}
      # the same under the rolls' 10 m/s velocity cap (the uncapped run's stop at 31.78 s was an air jet of ~1,800 m/s,
      # TIMINGS Run P; the cap's watch stops a run whose cap holds past 0.5 s, and its share of steps is recorded)
      p25-sway-of-2mm-vcap: {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.002, options: {velocity_limit_m_s: 10.0}}
      p50-sway-of-6mm:   {solver: openfoam, scene: p50-sway-1.34hz-6.52mm, dim: 2, resolution_m: 0.006}
      p50-sway-of-4mm:   {solver: openfoam, scene: p50-sway-1.34hz-6.52mm, dim: 2, resolution_m: 0.004}
      p50-sway-of-3mm:   {solver: openfoam, scene: p50-sway-1.34hz-6.52mm, dim: 2, resolution_m: 0.003}
    comparisons:
      - {name: p25-sway, reference: p25-sway-of-3mm, window_s: [15.0, 35.0], candidates: [p25-sway-of-6mm, p25-sway-of-4mm]}
      - {name: p50-sway, reference: p50-sway-of-3mm, window_s: [15.0, 35.0], candidates: [p50-sway-of-6mm, p50-sway-of-4mm]}
      # the p25 sway one mesh finer, against which the 3 mm reference is itself a candidate; its 4/3/2 mm series
      # (r = 1.33, 1.5) gives the finer GCI. The 2 mm run (2026-12-25, one shared core) crawled from t = 31.6 s
      # (deltaT 1.4e-4 -> 5.5e-7 s) and was stopped at 31.78 s (TIMINGS Run P), so this window ends at 31.5 s
      - {name: p25-sway-2mm, reference: p25-sway-of-2mm, window_s: [15.0, 31.5], candidates: [p25-sway-of-6mm, p25-sway-of-4mm, p25-sway-of-3mm]}
      # the capped 2 mm run, and against the uncapped one where both ran: it did not reach 35 s either (2026-12-25, one
      # core: deltaT down to 4.9e-5 s by 30.9 s, the cap acting on 21 % of its steps; stopped for time at 30.94 s,
      # TIMINGS Run Q), so both windows end at 30.9 s
      - {name: p25-sway-2mm-vcap, reference: p25-sway-of-2mm-vcap, window_s: [15.0, 30.9], candidates: [p25-sway-of-6mm, p25-sway-of-4mm, p25-sway-of-3mm]}
      - {name: p25-sway-2mm-cap-effect, reference: p25-sway-of-2mm, window_s: [15.0, 30.9], candidates: [p25-sway-of-2mm-vcap]}
    mesh_convergence:
      p25-sway: [p25-sway-of-6mm, p25-sway-of-4mm, p25-sway-of-3mm]
      p25-sway-fine: [p25-sway-of-4mm, p25-sway-of-3mm, p25-sway-of-2mm]
      p50-sway: [p50-sway-of-6mm, p50-sway-of-4mm, p50-sway-of-3mm]

  paper:
    description: "The paper's runs (Trimulyono et al. 2019): 30 s of motion after 5 s settling; SPH on a GPU."
    runs:
      # interFoam: the reference campaign's 6/4/3 mm runs (the merge key) and the rolls' series, default hybrid
      # layout (openfoam_cases/TIMINGS.md, Run H). The references are 3 mm with a 6/4/3 mm series each (r = 1.5 and
      # 1.33; Celik et al. 2008 ask r > 1.3) for their GCI error bar. The 2 mm runs stay as candidates, a check of
      # that bar (inside it or not) where a cluster runs them (~3.4x a 3 mm run per step count and cell count);
      # none has run 35 s on the hybrid mesh yet (on the older rows layout the p25 sway at 2 mm collapsed at 23.6 s)
      <<: *reference_runs
      # the 8.66 deg rolls under a 10 m/s velocity cap, every mesh of their series alike (4x the fastest water;
      # uncapped, the 3 mm rolls stop at 15.6 s on air jets of 100-400 m/s): its watch stops a run whose cap holds
      # past 0.5 s, and the stability table says how often it acted (openfoam_cases.run, TIMINGS.md Runs K, L)
      p25-roll-of-6mm:   {solver: openfoam, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.006, options: {velocity_limit_m_s: 10.0}}
      p25-roll-of-4mm:   {solver: openfoam, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.004, options: {velocity_limit_m_s: 10.0}}
      p25-roll-of-3mm:   {solver: openfoam, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.003, options: {velocity_limit_m_s: 10.0}}
      # the p25 roll at 4 mm again with the motion table sampled at 0.5, 2 and 4 ms (p25-roll-of-4mm: the campaign's
      # 1 ms series): ensemble p25-roll-4mm, the scatter that the oscillatory 6/4/3 mm series cannot resolve
      p25-roll-of-4mm-m0.5: {solver: openfoam, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.004, options: {velocity_limit_m_s: 10.0, motion_dt_s: 0.0005}}
      p25-roll-of-4mm-m2: {solver: openfoam, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.004, options: {velocity_limit_m_s: 10.0, motion_dt_s: 0.002}}
      p25-roll-of-4mm-m4: {solver: openfoam, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.004, options: {velocity_limit_m_s: 10.0, motion_dt_s: 0.004}}
      p50-roll-of-6mm:   {solver: openfoam, scene: p50-roll-1.30hz-8.66deg, dim: 2, resolution_m: 0.006, options: {velocity_limit_m_s: 10.0}}
      p50-roll-of-4mm:   {solver: openfoam, scene: p50-roll-1.30hz-8.66deg, dim: 2, resolution_m: 0.004, options: {velocity_limit_m_s: 10.0}}
      p50-roll-of-3mm:   {solver: openfoam, scene: p50-roll-1.30hz-8.66deg, dim: 2, resolution_m: 0.003, options: {velocity_limit_m_s: 10.0}}
      p25-sway-of-2mm:   {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.002}
      p25-roll-of-2mm:   {solver: openfoam, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.002, options: {velocity_limit_m_s: 10.0}}
      p50-sway-of-2mm:   {solver: openfoam, scene: p50-sway-1.34hz-6.52mm, dim: 2, resolution_m: 0.002}
      p50-roll-of-2mm:   {solver: openfoam, scene: p50-roll-1.30hz-8.66deg, dim: 2, resolution_m: 0.002, options: {velocity_limit_m_s: 10.0}}
      # 3D interFoam (issue #13 item 2), a cluster job (slurm profile: 16 ranks, 24 h). 3 mm is the finest a 16-rank
      # node runs in <= 12 h by openfoam_cases/TIMINGS.md Run E: 67 wall-s per simulated s at 8 mm on one core, cost
      # ~ cell^-5.4 between 10 and 8 mm, so 3 mm is ~ 67 (8/3)^5.4 x 35 s = 4.9e5 core-s, ~ 12 h at 16 ranks at 70 %
      # parallel efficiency (2 mm: ~ 2.6x more). An estimate from per-step costs, not a measured run.
      p25-sway-of3d-3mm: {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 3, resolution_m: 0.003}
      # Table 4 dp-convergence set (3D in the paper; 2D here and 3D on a GPU)
      p25-sway-sph2d-4.0mm: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0040}
      p25-sway-sph2d-3.2mm: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0032}
      p25-sway-sph2d-2.4mm: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0024}
      p25-sway-sph2d-1.6mm: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0016}
      p25-sway-sph2d-0.8mm: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0008}
      p25-sway-sph2d-0.8mm-mdbc: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0008, options: {boundary: mdbc}}
      p25-sway-sph3d-1.6mm: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 3, resolution_m: 0.0016}
      # the interior campaign's best wall and flow settings (mDBC + rho0 floor, coefsound 20, alpha 0.01, Fourtakas) at
      # the paper's length: does the P1 gap of the paper settings close over 15-35 s? (issue #14 items 3-4)
      p25-sway-sph2d-1.6mm-mdbc-floor-accurate: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0016, options: {boundary: mdbc, mdbc_density_floor: rho0, stray_max_fraction: 0.01, coefsound: 20, visc_alpha: 0.01, density_diffusion: fourtakas}}
      p25-sway-sph2d-0.8mm-mdbc-floor-accurate: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0008, options: {boundary: mdbc, mdbc_density_floor: rho0, stray_max_fraction: 0.01, coefsound: 20, visc_alpha: 0.01, density_diffusion: fourtakas}}
      # Fig. 6 coefsound set (roll, 25 %)
      p25-roll-sph2d-cs20: {solver: sph, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.0008, options: {coefsound: 20}}
      p25-roll-sph2d-cs40: {solver: sph, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.0008, options: {coefsound: 40}}
      p25-roll-sph2d-cs60: {solver: sph, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.0008, options: {coefsound: 60}}
      p25-roll-sph2d-cs80: {solver: sph, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.0008, options: {coefsound: 80}}
      p50-sway-sph2d-0.8mm: {solver: sph, scene: p50-sway-1.34hz-6.52mm, dim: 2, resolution_m: 0.0008}
      p50-roll-sph2d-0.8mm: {solver: sph, scene: p50-roll-1.30hz-8.66deg, dim: 2, resolution_m: 0.0008}
      # two-phase SPH (issue #12): the cheap Riemann model (one sound speed, single-phase dt; docs/TWO_PHASE.md),
      # Table 6's coefh 0.95 / coefsound 65; the like-for-like candidate for the two-phase VOF reference
      p25-sway-sph2d-1.6mm-air: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0016, options: {phases: 2, two_phase: riemann}}
      p25-sway-sph2d-0.8mm-air: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0008, options: {phases: 2, two_phase: riemann}}
      p25-roll-sph2d-0.8mm-air: {solver: sph, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.0008, options: {phases: 2, two_phase: riemann}}
      p50-sway-sph2d-0.8mm-air: {solver: sph, scene: p50-sway-1.34hz-6.52mm, dim: 2, resolution_m: 0.0008, options: {phases: 2, two_phase: riemann}}
      p50-roll-sph2d-0.8mm-air: {solver: sph, scene: p50-roll-1.30hz-8.66deg, dim: 2, resolution_m: 0.0008, options: {phases: 2, two_phase: riemann}}
      # the paper's own two-phase model (mokos, Table 6: c_A = 343 m/s, dt 0.63 us at dp 0.8 mm, 5.6e7 steps for 35 s;
      # docs/TWO_PHASE.md Sec. 4.2 estimates 2.6-3.9 h each on one H100, against the paper's 81 h for 30 s)
      p25-sway-sph2d-0.8mm-mokos: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0008, options: {phases: 2, two_phase: mokos}}
      p25-roll-sph2d-0.8mm-mokos: {solver: sph, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.0008, options: {phases: 2, two_phase: mokos}}
      p50-sway-sph2d-0.8mm-mokos: {solver: sph, scene: p50-sway-1.34hz-6.52mm, dim: 2, resolution_m: 0.0008, options: {phases: 2, two_phase: mokos}}
      p50-roll-sph2d-0.8mm-mokos: {solver: sph, scene: p50-roll-1.30hz-8.66deg, dim: 2, resolution_m: 0.0008, options: {phases: 2, two_phase: mokos}}
    comparisons:
      - {name: p25-sway, reference: p25-sway-of-3mm, window_s: [15.0, 35.0],
         candidates: [p25-sway-of-6mm, p25-sway-of-4mm, p25-sway-of-2mm, p25-sway-of3d-3mm, p25-sway-sph2d-4.0mm, p25-sway-sph2d-3.2mm, p25-sway-sph2d-2.4mm, p25-sway-sph2d-1.6mm, p25-sway-sph2d-0.8mm, p25-sway-sph2d-0.8mm-mdbc, p25-sway-sph2d-1.6mm-air, p25-sway-sph2d-0.8mm-air, p25-sway-sph2d-0.8mm-mokos, p25-sway-sph3d-1.6mm]}
      # Table 4's particle-spacing study in 2D (the batch gpu-2d-coarse and the 0.8 mm run alone, a few GPU calls):
      # the SPH dp series against the interFoam meshes and their GCI band, before the rest of the fine runs exist
      - {name: p25-sway-dp, reference: p25-sway-of-3mm, window_s: [15.0, 35.0],
         candidates: [p25-sway-of-6mm, p25-sway-of-4mm, p25-sway-sph2d-4.0mm, p25-sway-sph2d-3.2mm, p25-sway-sph2d-2.4mm,
                      p25-sway-sph2d-1.6mm, p25-sway-sph2d-0.8mm, p25-sway-sph2d-1.6mm-air,
                      p25-sway-sph2d-1.6mm-mdbc-floor-accurate, p25-sway-sph2d-0.8mm-mdbc-floor-accurate]}
      # the runs of batch gpu-2d-best against the reference and its mesh series alone, so that it can be made
      # without the rest of the paper campaign's SPH runs (their numbers over this window: docs/results/dp)
      - {name: p25-sway-best, reference: p25-sway-of-3mm, window_s: [15.0, 35.0],
         candidates: [p25-sway-of-6mm, p25-sway-of-4mm, p25-sway-sph2d-1.6mm-mdbc-floor-accurate,
                      p25-sway-sph2d-0.8mm-mdbc-floor-accurate]}
      - {name: p25-roll, reference: p25-roll-of-3mm, window_s: [15.0, 35.0],
         candidates: [p25-roll-of-6mm, p25-roll-of-4mm, p25-roll-of-2mm, p25-roll-sph2d-cs20, p25-roll-sph2d-cs40, p25-roll-sph2d-cs60, p25-roll-sph2d-cs80, p25-roll-sph2d-0.8mm-air, p25-roll-sph2d-0.8mm-mokos]}
      - {name: p50-sway, reference: p50-sway-of-3mm, window_s: [15.0, 35.0],
         candidates: [p50-sway-of-6mm, p50-sway-of-4mm, p50-sway-of-2mm, p50-sway-sph2d-0.8mm, p50-sway-sph2d-0.8mm-air, p50-sway-sph2d-0.8mm-mokos]}
      - {name: p50-roll, reference: p50-roll-of-3mm, window_s: [15.0, 35.0],
         candidates: [p50-roll-of-6mm, p50-roll-of-4mm, p50-roll-of-2mm, p50-roll-sph2d-0.8mm, p50-roll-sph2d-0.8mm-air, p50-roll-sph2d-0.8mm-mokos]}
    # runs of one case that differ in nothing physical (sloshing.ensemble; docs/results/reference/rolls)
    ensembles:
      p25-roll-4mm: {runs: [p25-roll-of-4mm, p25-roll-of-4mm-m0.5, p25-roll-of-4mm-m2, p25-roll-of-4mm-m4], window_s: [15.0, 35.0]}
    # one series per reference, its finest run the reference: 6/4/3 mm (r = 1.5, 1.33)
    mesh_convergence:
      p25-sway: [p25-sway-of-6mm, p25-sway-of-4mm, p25-sway-of-3mm]
      p25-roll: [p25-roll-of-6mm, p25-roll-of-4mm, p25-roll-of-3mm]
      p50-sway: [p50-sway-of-6mm, p50-sway-of-4mm, p50-sway-of-3mm]
      p50-roll: [p50-roll-of-6mm, p50-roll-of-4mm, p50-roll-of-3mm]
    # SPH runs made in one solver call on one GPU per batch (solvers.smk); one dim per batch
    sph_batches:
      gpu-2d-coarse: [p25-sway-sph2d-4.0mm, p25-sway-sph2d-3.2mm, p25-sway-sph2d-2.4mm, p25-sway-sph2d-1.6mm,
                      p25-sway-sph2d-1.6mm-air]
      # p25-sway-sph2d-0.8mm runs alone (rule sph_run: 440 s on an H100, one call), the finest point of p25-sway-dp
      # Fig. 6's coefsound set: dt scales as 1/coefsound, so cs20..80 cost 1/3..4/3 of one 0.8 mm run (~440 s on
      # an H100): about two 10-min GPU calls side by side, a batch of its own so that it fits a lent machine's session.
      # cs20 runs alone (rule sph_run): on an H200 (2026-12-24) it blew up at 16.51 s on its stray budget, and in a
      # batch a run that fails fails the whole job (this campaign has no on_divergence: record), so it would keep
      # the other three from landing (docs/results/cs)
      gpu-2d-cs: [p25-roll-sph2d-cs40, p25-roll-sph2d-cs60, p25-roll-sph2d-cs80]
      # one phase and riemann in batches of their own: the seven side by side on one H200 (2026-12-25, tree 7a8552d)
      # ran 1.5-3.0 s of 35 s in a 420 s call, the one-phase runs at the pace of the 93 k-particle two-phase ones
      # (1.9-2.7 h for the two-phase ones at that pace), where one 0.8 mm one-phase run alone makes 35 s in 388 s on an H100
      # (docs/results/fine-2d)
      gpu-2d-fine: [p25-sway-sph2d-0.8mm-mdbc, p50-sway-sph2d-0.8mm, p50-roll-sph2d-0.8mm]
      gpu-2d-fine-air: [p25-sway-sph2d-0.8mm-air, p25-roll-sph2d-0.8mm-air, p50-sway-sph2d-0.8mm-air, p50-roll-sph2d-0.8mm-air]
      gpu-2d-best: [p25-sway-sph2d-0.8mm-mdbc-floor-accurate, p25-sway-sph2d-1.6mm-mdbc-floor-accurate]
      gpu-2d-mokos: [p25-sway-sph2d-0.8mm-mokos, p25-roll-sph2d-0.8mm-mokos, p50-sway-sph2d-0.8mm-mokos,
                     p50-roll-sph2d-0.8mm-mokos]

  gap:
    description: "What moves the SPH error at P1, one factor at a time (issue #14 item 3), on 2 CPU cores in about an hour: p25 sway 1.08 Hz from a 0.5 s settle to 18 s, the 7.5 s at full amplitude after the 10 s ramp; SPH 2D at dp 5 mm (coefsound 20, the quick campaign's) with one setting changed per run (sound speed, artificial viscosity, delta-SPH form, gauge offset; resolution, mDBC walls and air are listed below, not measured yet), against interFoam at 6/4/3 mm (its own GCI band)."
    runs:
      of-6mm:        {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.006, end_time_s: 18.0, settle_s: 0.5}
      of-4mm:        {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.004, end_time_s: 18.0, settle_s: 0.5}
      of-3mm:        {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.003, end_time_s: 18.0, settle_s: 0.5}
      sph-base:      {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20}}
      sph-dp4mm:     {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.004, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20}}
      sph-cs60:      {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 60}}
      sph-alpha0.01: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20, visc_alpha: 0.01}}
      # sph-mdbc: diverged at t = 10.84 s on 2026-12-18 (a negative time-step bound from an mDBC wall density of about
      # -500 rho0), then, with the fit clamped to the density band (sph/boundary.py), set a run-up particle at the wall
      # aside at 8.48 s and stopped at 9.81 s on a second one (stray_max_fraction: 1 of 516 fluid particles allowed):
      # mDBC at dp 5 mm does not survive this sway with the default guard. As a diagnostic of what the walls do to P1
      # (not a setting to use), this run lets 1 % of the fluid (5 particles) be set aside; the count is in its probes
      sph-mdbc:      {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20, boundary: mdbc, stray_max_fraction: 0.01}}
      sph-fourtakas: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20, density_diffusion: fourtakas}}
      sph-offset1.0h: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20, gauge_offset_h: 1.0}}
      sph-offset2.0h: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20, gauge_offset_h: 2.0}}
      # two of the changes together (the candidate for a preset: less artificial viscosity, Fourtakas' delta-SPH)
      sph-a0.01-fourtakas: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20, visc_alpha: 0.01, density_diffusion: fourtakas}}
      # the air phase alone: the cheap Riemann model with the base's coefh 1.2 and coefsound 20 (not Table 6's
      # 0.95 / 65), so that only the air differs from sph-base
      # (a first run stopped at t = 10.49 s on 2026-12-18: an air particle entered the water body under the
      # air_isolated abort, then the default; entrained air is physical in this sway, so this run counts it)
      sph-air:       {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20, phases: 2, two_phase: riemann, coefh_two_phase: null, coefsound_two_phase: null, air_isolated: count}}
    comparisons:
      - {name: p25-sway, reference: of-3mm, window_s: [10.5, 18.0], base: sph-base,
         candidates: [of-6mm, of-4mm, sph-base, sph-cs60, sph-alpha0.01, sph-fourtakas, sph-offset1.0h, sph-offset2.0h,
                      sph-a0.01-fourtakas, sph-air, sph-dp4mm, sph-mdbc]}
    mesh_convergence:
      p25-sway: [of-6mm, of-4mm, of-3mm]

  gap-fine:
    description: "The gap campaign's one-factor-at-a-time study at dp 1.6 mm from the paper's Table 3 settings (issue #14 items 1, 3, 4): p25 sway 1.08 Hz from a 0.5 s settle to 18 s, 2D SPH at dp 1.6 mm (coefsound 60) with one setting changed per run (sound speed 20 = preset fast, preset accurate, artificial viscosity, delta-SPH form, mDBC walls, gauge offset, the air phase, dp 0.8 mm; and alpha 0.01, preset accurate and coefsound 20 again at dp 0.8 mm), as two GPU batches (sph_batch_gpu-gap-fine, sph_batch_gpu-gap-fine-0.8mm), against interFoam at 6/4/3 mm on the CPU (its own GCI band)."
    # a run that blows up (mDBC, air) is recorded (status.json) and the batch's other runs land
    on_divergence: record
    runs:
      of-6mm:        {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.006, end_time_s: 18.0, settle_s: 0.5}
      of-4mm:        {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.004, end_time_s: 18.0, settle_s: 0.5}
      of-3mm:        {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.003, end_time_s: 18.0, settle_s: 0.5}
      sph-base:      {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5}
      sph-cs20:      {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20}}
      sph-accurate:  {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20, visc_alpha: 0.01, density_diffusion: fourtakas}}
      sph-alpha0.01: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5, options: {visc_alpha: 0.01}}
      sph-fourtakas: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5, options: {density_diffusion: fourtakas}}
      # the stray budget of the gap campaign's mDBC run (1 % of the fluid; its count is in the probe file)
      sph-mdbc:      {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5, options: {boundary: mdbc, stray_max_fraction: 0.01}}
      sph-offset1.0h: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5, options: {gauge_offset_h: 1.0}}
      sph-offset2.0h: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5, options: {gauge_offset_h: 2.0}}
      # the cheap air phase with the base's coefh 1.2 and coefsound 60 (not Table 6's 0.95 / 65): only the air differs
      sph-air:       {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: riemann, coefh_two_phase: null, coefsound_two_phase: null, air_isolated: count}}
      sph-dp0.8mm:   {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5}
      # the changes that moved P1 most at 1.6 mm (artificial viscosity; sound speed; preset accurate), again at the paper's
      # dp 0.8 mm (batch gpu-gap-fine-0.8mm)
      sph-dp0.8mm-alpha0.01: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5, options: {visc_alpha: 0.01}}
      sph-dp0.8mm-accurate: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20, visc_alpha: 0.01, density_diffusion: fourtakas}}
      sph-dp0.8mm-cs20: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20}}
    comparisons:
      - {name: p25-sway, reference: of-3mm, window_s: [10.5, 18.0], base: sph-base,
         candidates: [of-6mm, of-4mm, sph-base, sph-cs20, sph-accurate, sph-alpha0.01, sph-fourtakas, sph-mdbc,
                      sph-offset1.0h, sph-offset2.0h, sph-air, sph-dp0.8mm, sph-dp0.8mm-alpha0.01,
                      sph-dp0.8mm-accurate, sph-dp0.8mm-cs20]}
    mesh_convergence:
      p25-sway: [of-6mm, of-4mm, of-3mm]
    sph_batches:
      gpu-gap-fine: [sph-base, sph-cs20, sph-accurate, sph-alpha0.01, sph-fourtakas, sph-mdbc, sph-offset1.0h,
                     sph-offset2.0h, sph-air, sph-dp0.8mm]
      gpu-gap-fine-0.8mm: [sph-dp0.8mm-alpha0.01, sph-dp0.8mm-accurate, sph-dp0.8mm-cs20]

  interior:
    description: "Is SPH's low P1 a wall effect or the flow's? (issue #14 item 3). The gap-fine study's p25 sway (0.5 s settle, to 18 s) on scene p25-sway-1.08hz-6.52mm-interior: P1 on the wall and pressure points in the water at P1's height 2, 4 and 10 mm in from the wall, read by both solvers; interFoam at 6/4/3 mm on the CPU, 2D SPH at dp 1.6 and 0.8 mm (the paper's settings, preset accurate, mDBC walls with the rho0 floor, and the last two together) as GPU batches; and at dp 5 mm the two two-phase models (riemann, the paper's mokos) beside one phase, all with Table 6's constants (issue #12 item 2), and at dp 0.8 mm the cheap model beside one phase with Table 6's h and c0 (issue #12: does the air close the gap at the paper's dp?)."
    on_divergence: record
    runs:
      of-6mm:       {solver: openfoam, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.006, end_time_s: 18.0, settle_s: 0.5}
      of-4mm:       {solver: openfoam, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.004, end_time_s: 18.0, settle_s: 0.5}
      of-3mm:       {solver: openfoam, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.003, end_time_s: 18.0, settle_s: 0.5}
      # the reference again with the motion table sampled at 0.5, 2 and 4 ms (of-3mm: 1 ms): ensemble p25-sway-3mm,
      # its run-to-run scatter at every gauge (issue #13 item 3; as the rolls' in the reference campaign)
      of-3mm-m0.5:  {solver: openfoam, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.003, end_time_s: 18.0, settle_s: 0.5, options: {motion_dt_s: 0.0005}}
      of-3mm-m2:    {solver: openfoam, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.003, end_time_s: 18.0, settle_s: 0.5, options: {motion_dt_s: 0.002}}
      of-3mm-m4:    {solver: openfoam, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.003, end_time_s: 18.0, settle_s: 0.5, options: {motion_dt_s: 0.004}}
      sph-base:     {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5}
      sph-accurate: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20, visc_alpha: 0.01, density_diffusion: fourtakas}}
      sph-mdbc:     {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5, options: {boundary: mdbc, stray_max_fraction: 0.01}}
      # mDBC with DualSPHysics' wall-density floor (max(rho, rho0), the hard campaign's steadier variant), at both dp
      sph-mdbc-floor: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5, options: {boundary: mdbc, mdbc_density_floor: rho0, stray_max_fraction: 0.01}}
      # its dp 0.8 mm twin ran to 12.86 s of 18 s in the device time there was (2026-12-24) and was resumed from its
      # restart file on 2026-12-25 (batch gpu-interior-mdbc-0.8mm; docs/results/interior)
      sph-dp0.8mm-mdbc-floor: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5, options: {boundary: mdbc, mdbc_density_floor: rho0, stray_max_fraction: 0.01}}
      # mDBC + floor with preset accurate's three settings (coefsound 20, alpha 0.01, Fourtakas): the wall fix and the
      # flow fix together, at both dp
      sph-mdbc-floor-accurate: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0016, end_time_s: 18.0, settle_s: 0.5, options: {boundary: mdbc, mdbc_density_floor: rho0, stray_max_fraction: 0.01, coefsound: 20, visc_alpha: 0.01, density_diffusion: fourtakas}}
      sph-dp0.8mm-mdbc-floor-accurate: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5, options: {boundary: mdbc, mdbc_density_floor: rho0, stray_max_fraction: 0.01, coefsound: 20, visc_alpha: 0.01, density_diffusion: fourtakas}}
      # the ripple on every impact of the last two (docs/results/interior): a viscosity between accurate's and the
      # paper's (alpha 0.03), and accurate's with twice the sound speed (coefsound 40: is the ripple acoustic?)
      sph-dp0.8mm-mdbc-floor-a0.03: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5, options: {boundary: mdbc, mdbc_density_floor: rho0, stray_max_fraction: 0.01, coefsound: 20, visc_alpha: 0.03, density_diffusion: fourtakas}}
      sph-dp0.8mm-mdbc-floor-cs40: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5, options: {boundary: mdbc, mdbc_density_floor: rho0, stray_max_fraction: 0.01, coefsound: 40, visc_alpha: 0.01, density_diffusion: fourtakas}}
      # what the cheap two-phase model costs against the paper's (issue #12 item 2; docs/TWO_PHASE.md Sec. 5.6) at a dp
      # where the paper's model runs in minutes on a GPU (dt 3.9 us): both with Table 6's constants, and one phase
      # with Table 6's h and c0 (coefh 0.95, coefsound 65), so that the air is the one difference
      sph-5mm-t6:      {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {coefh: 0.95, coefsound: 65}}
      sph-5mm-riemann: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: riemann}}
      # made (2026-12-25, tree 6b63d0d) when mokos' X defaulted to rho_W g H_tank: that X pinned here (the default is 0 since)
      sph-5mm-mokos:   {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: mokos, background_pressure: 2056.39182}}
      # why the paper's model does not slosh at dp 5 mm (docs/results/two-phase-5mm: its wall elevations hardly move,
      # its air pressure climbs to ~600 Pa): each of its air ingredients taken out in turn - background pressure X,
      # cohesion a', both, the air sound speed (343 -> 140 m/s, 3x the water's) - and particle shifting added
      sph-5mm-mokos-x0:    {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: mokos, background_pressure: 0.0}}
      sph-5mm-mokos-a0:    {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: mokos, air_cohesion: 0.0}}
      sph-5mm-mokos-x0a0:  {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: mokos, background_pressure: 0.0, air_cohesion: 0.0}}
      sph-5mm-mokos-ca140: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: mokos, sound_speed_air: 140.0}}
      sph-5mm-mokos-shift: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: mokos, shifting: true}}
      # X was the one: without it the paper's model sloshes (gpu-interior-mokos-5mm). How much X does it take?
      sph-5mm-mokos-x100: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: mokos, background_pressure: 100.0}}
      sph-5mm-mokos-x300: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: mokos, background_pressure: 300.0}}
      sph-5mm-mokos-x1000: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: mokos, background_pressure: 1000.0}}
      # the two-phase question at the paper's dp (issue #12, "does two-phase close the gap?"): the cheap model and one
      # phase with the same Table 6 h and c0 (coefh 0.95, coefsound 65), so that the air is the one difference
      sph-dp0.8mm-t6:      {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5, options: {coefh: 0.95, coefsound: 65}}
      # made (2026-12-25, tree 90176e1) while 'self' walls were riemann's default: air left through the left wall from
      # 4.35 s on and the run stopped at 8.26 s on its stray budget (docs/TWO_PHASE.md Sec. 6.6); its 'wall' twin is
      # batch gpu-interior-air-wall-0.8mm (2026-12-25: 18 s in 1,046 s of one H200)
      sph-dp0.8mm-riemann: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: riemann, air_wall_pressure: self}}
      sph-dp0.8mm-riemann-wall: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: riemann}}
      # the same with preset fast's sound speed (coefsound 20 for the water, and so for riemann's air): a third of the
      # steps, the cheap model's bid for issue #12's 10 min for 35 s at dp 0.8 mm. On one H200 (2026-12-25) it set
      # aside its first air particle at 10.16 s (the right wall's run-up) and stopped at 12.00 s on its budget
      sph-dp0.8mm-riemann-wall-cs20: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: riemann, coefsound_two_phase: 20.0}}
      # why the paper's model without X still carries an air pressure (P2 mean 35.9 Pa over 10.5-18 s against riemann's
      # 2.0; docs/results/two-phase-5mm): the air reading walls as itself ('self', docs/TWO_PHASE.md Sec. 6.6), and
      # with the density diffusion off; and riemann at dp 5 mm with 'self' walls
      sph-5mm-mokos-x0-self: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: mokos, background_pressure: 0.0, air_wall_pressure: self}}
      sph-5mm-mokos-x0-dd0:  {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: mokos, background_pressure: 0.0, density_diffusion: none}}
      sph-5mm-riemann-self:  {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: riemann, air_wall_pressure: self}}
      # 'self' walls with the mirror's impedance both ways (docs/TWO_PHASE.md Sec. 6.8): does the one-sided term pump
      # the closed air's pressure up (18 Pa over 10.5-18 s with 'self', 2 Pa with 'wall')? A CPU run (51 min on the
      # shared 2-core box, 2026-12-25): no, 15.7 Pa (docs/results/two-phase-5mm, fourth part)
      sph-5mm-riemann-self-linear: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.005, end_time_s: 18.0, settle_s: 0.5, options: {phases: 2, two_phase: riemann, air_wall_pressure: self-linear}}
      sph-dp0.8mm:  {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5}
      sph-dp0.8mm-accurate: {solver: sph, scene: p25-sway-1.08hz-6.52mm-interior, dim: 2, resolution_m: 0.0008, end_time_s: 18.0, settle_s: 0.5, options: {coefsound: 20, visc_alpha: 0.01, density_diffusion: fourtakas}}
    comparisons:
      # not sph-mdbc: on one H100 (2026-12-24, tree d46699a) it set aside more strays than its 1 % budget at 15.16 s
      # (gap-fine's run of the same settings reached 18 s with 38), so its file does not cover the window
      - {name: p25-sway, reference: of-3mm, window_s: [10.5, 18.0], base: sph-base,
         candidates: [of-6mm, of-4mm, sph-base, sph-accurate, sph-mdbc-floor, sph-mdbc-floor-accurate, sph-dp0.8mm,
                      sph-dp0.8mm-accurate, sph-dp0.8mm-mdbc-floor, sph-dp0.8mm-mdbc-floor-accurate,
                      sph-dp0.8mm-mdbc-floor-a0.03, sph-dp0.8mm-mdbc-floor-cs40]}
      # the two-phase models against each other, one phase and the reference (dp 5 mm, Table 6's constants)
      - {name: p25-sway-air-5mm, reference: of-3mm, window_s: [10.5, 18.0],
         candidates: [of-6mm, of-4mm, sph-5mm-t6, sph-5mm-riemann, sph-5mm-mokos]}
      # the paper's model with each air ingredient taken out (the runs above; not sph-5mm-mokos-ca140: on one H100
      # (2026-12-25, tree c7aa371) it blew up at 1.9 ms, in the settle, so its file covers no window)
      - {name: p25-sway-mokos-5mm, reference: of-3mm, window_s: [10.5, 18.0],
         candidates: [sph-5mm-riemann, sph-5mm-mokos, sph-5mm-mokos-x0, sph-5mm-mokos-a0, sph-5mm-mokos-x0a0,
                      sph-5mm-mokos-shift]}
      - {name: p25-sway-mokos-x-5mm, reference: of-3mm, window_s: [10.5, 18.0],
         candidates: [sph-5mm-riemann, sph-5mm-mokos-x0, sph-5mm-mokos-x100, sph-5mm-mokos-x300, sph-5mm-mokos-x1000,
                      sph-5mm-mokos]}
      # one phase with Table 6's h and c0 at the paper's dp (the cheap two-phase model's 'wall' twin has a comparison
      # of its own, p25-sway-air-wall-0.8mm); and the 'self' run over the seconds it covers (it stopped at 8.26 s)
      - {name: p25-sway-air-0.8mm, reference: of-3mm, window_s: [10.5, 18.0],
         candidates: [of-6mm, of-4mm, sph-dp0.8mm-t6]}
      # the cheap model with 'wall' walls at the paper's dp (batch gpu-interior-air-wall-0.8mm, one H200, 2026-12-25),
      # a comparison of its own so that it can be made without sph-dp0.8mm-t6's probe file (that run's row:
      # p25-sway-air-0.8mm, same reference and window). Not its cs20 twin: it set aside more air particles than its
      # budget at 12.00 s (docs/results/two-phase-0.8mm), so it is compared over the window it covers, below
      - {name: p25-sway-air-wall-0.8mm, reference: of-3mm, window_s: [10.5, 18.0],
         candidates: [of-6mm, of-4mm, sph-dp0.8mm-riemann-wall]}
      - {name: p25-sway-air-wall-0.8mm-cs20, reference: of-3mm, window_s: [4.5, 11.9],
         candidates: [of-4mm, sph-dp0.8mm-riemann-wall, sph-dp0.8mm-riemann-wall-cs20]}
      - {name: p25-sway-air-0.8mm-early, reference: of-3mm, window_s: [4.5, 8.2],
         candidates: [of-4mm, sph-dp0.8mm-t6, sph-dp0.8mm-riemann]}
      # the walls read as itself by the air, both models, and the paper's model without density diffusion (their bases
      # with 'wall' walls: sph-5mm-riemann in p25-sway-air-5mm, sph-5mm-mokos-x0 in p25-sway-mokos-5mm)
      - {name: p25-sway-air-self-5mm, reference: of-3mm, window_s: [10.5, 18.0],
         candidates: [sph-5mm-riemann-self, sph-5mm-mokos-x0-self, sph-5mm-mokos-x0-dd0]}
      # the three air-wall contacts of riemann at dp 5 mm (the 'wall' and 'self' rows: p25-sway-air-5mm and
      # p25-sway-air-self-5mm, GPU runs of the same tree's modes 1 and 2)
      - {name: p25-sway-air-self-linear-5mm, reference: of-3mm, window_s: [10.5, 18.0],
         candidates: [of-6mm, of-4mm, sph-5mm-riemann-self-linear]}
      # the window that sph-mdbc still covers (its probe file, complete = 0, ends at 15.157 s): does mDBC remove the
      # wall layer? (a campaign that records divergences compares a stopped run over a window it covers)
      - {name: p25-sway-15s, reference: of-3mm, window_s: [10.5, 15.0],
         candidates: [sph-base, sph-mdbc, sph-mdbc-floor, sph-dp0.8mm]}
    mesh_convergence:
      p25-sway: [of-6mm, of-4mm, of-3mm]
    ensembles:
      p25-sway-3mm: {runs: [of-3mm, of-3mm-m0.5, of-3mm-m2, of-3mm-m4], window_s: [10.5, 18.0]}
    sph_batches:
      gpu-interior-1.6mm: [sph-base, sph-accurate, sph-mdbc]
      gpu-interior-0.8mm: [sph-dp0.8mm, sph-dp0.8mm-accurate]
      # ran as one batch with its dp 0.8 mm twin on one H100 (2026-12-24, tree 77c3002, two calls, 300 + 120 s job
      # limits): it finished 18 s, the twin stopped at 12.86 s with a restart file, resumed on 2026-12-25 (below)
      gpu-interior-mdbc-1.6mm: [sph-mdbc-floor]
      gpu-interior-mdbc-accurate: [sph-mdbc-floor-accurate, sph-dp0.8mm-mdbc-floor-accurate]
      gpu-interior-mdbc-0.8mm: [sph-dp0.8mm-mdbc-floor]
      gpu-interior-mdbc-ripple: [sph-dp0.8mm-mdbc-floor-a0.03, sph-dp0.8mm-mdbc-floor-cs40]
      gpu-interior-air-5mm: [sph-5mm-t6, sph-5mm-riemann, sph-5mm-mokos]
      gpu-interior-mokos-5mm: [sph-5mm-mokos-x0, sph-5mm-mokos-a0, sph-5mm-mokos-x0a0, sph-5mm-mokos-ca140, sph-5mm-mokos-shift]
      gpu-interior-mokos-x-5mm: [sph-5mm-mokos-x100, sph-5mm-mokos-x300, sph-5mm-mokos-x1000]
      gpu-interior-air-0.8mm: [sph-dp0.8mm-riemann, sph-dp0.8mm-t6, sph-5mm-riemann-self]
      gpu-interior-air-self-5mm: [sph-5mm-mokos-x0-self, sph-5mm-mokos-x0-dd0]
      gpu-interior-air-wall-0.8mm: [sph-dp0.8mm-riemann-wall, sph-dp0.8mm-riemann-wall-cs20]
      cpu-interior-air-self-linear-5mm: [sph-5mm-riemann-self-linear]

  fig11:
    description: "The paper's Fig. 11 on 2 CPU cores (about an hour): the free surface of the 25 % roll 8.66 deg 1.04 Hz at 11.0, 11.2 and 11.4 s of motion (16.0-16.4 s with the 5 s settle), single- and two-phase 2D SPH at dp 5 mm (coefsound 20) beside interFoam 4 mm, and P1/P2 over the 1.5 s before."
    # a two-phase roll blow-up is a result, recorded (status.json) rather than lost
    on_divergence: record
    runs:
      of-4mm:     {solver: openfoam, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.004, end_time_s: 16.5}
      sph-1phase: {solver: sph, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.005, end_time_s: 16.5, options: {coefsound: 20}}
      # the cheap two-phase model with the single-phase run's coefh 1.2 / coefsound 20, so only the air differs
      sph-air:    {solver: sph, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.005, end_time_s: 16.5, options: {coefsound: 20, phases: 2, two_phase: riemann, coefh_two_phase: null, coefsound_two_phase: null}}
    comparisons:
      - {name: p25-roll, reference: of-4mm, window_s: [15.0, 16.5], candidates: [sph-1phase, sph-air]}

  hard:
    description: "The violent paper cases (issue #13 item 4): 25 % roll 8.66 deg 1.04 Hz and 50 % roll 8.66 deg 1.30 Hz, 35 s, interFoam and 2D SPH (DBC and mDBC walls) at the coarsest resolution worth running; a stability table, and stability_check fails if any run stops early."
    # a diverged run is recorded (status.json, probes so far marked complete = 0), not lost; no comparisons,
    # so the report (the stability table) stands whatever diverged
    on_divergence: record
    runs:
      # interFoam 4 mm, default hybrid layout (openfoam_cases/TIMINGS.md, Run H): 35 s passed for both rolls
      # (p25: 49,906 steps, 1126 s wall; p50: 65,819 steps, 1822 s, one shared core); the C-grid's p50 crawl
      # (deltaT 1.4e-7 s at 6.5-7.0 s) and the rows layout's divergence at 10-12 s are in Runs C/D and the watchdog test
      p25-roll-of-4mm:     {solver: openfoam, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.004}
      p50-roll-of-4mm:     {solver: openfoam, scene: p50-roll-1.30hz-8.66deg, dim: 2, resolution_m: 0.004}
      # SPH dp 5 mm (~10 particles over the 52.5 mm layer): where the mDBC p25 roll was seen to abort
      # over one stray particle (issue #13 item 4). On CUDA (2026-12-22) both mDBC rolls stopped on the skin
      # guard (8.35 / 9.67 s), which is repaired since 1950e35; on the CPU in the same rebuild policy the p25 mDBC
      # roll then stops on its stray budget (9.80 s with the default 0.1 %; 11.28 s with 1 %): docs/results/hard
      p25-roll-sph-5mm-dbc:  {solver: sph, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.005}
      p25-roll-sph-5mm-mdbc: {solver: sph, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.005, options: {boundary: mdbc}}
      p50-roll-sph-5mm-dbc:  {solver: sph, scene: p50-roll-1.30hz-8.66deg, dim: 2, resolution_m: 0.005}
      p50-roll-sph-5mm-mdbc: {solver: sph, scene: p50-roll-1.30hz-8.66deg, dim: 2, resolution_m: 0.005, options: {boundary: mdbc}}
      # mDBC with DualSPHysics' own wall-density floor (max(rho, rho0): a wall never pulls), which carried the p25
      # mDBC roll past its first stray at 8.365 s on the CPU (sph/boundary.py, docs/results/hard)
      p25-roll-sph-5mm-mdbc-floor: {solver: sph, scene: p25-roll-1.04hz-8.66deg, dim: 2, resolution_m: 0.005, options: {boundary: mdbc, mdbc_density_floor: rho0}}
      p50-roll-sph-5mm-mdbc-floor: {solver: sph, scene: p50-roll-1.30hz-8.66deg, dim: 2, resolution_m: 0.005, options: {boundary: mdbc, mdbc_density_floor: rho0}}
    comparisons: []
    sph_batches:
      hard-2d: [p25-roll-sph-5mm-dbc, p25-roll-sph-5mm-mdbc, p50-roll-sph-5mm-dbc, p50-roll-sph-5mm-mdbc,
                p25-roll-sph-5mm-mdbc-floor, p50-roll-sph-5mm-mdbc-floor]
