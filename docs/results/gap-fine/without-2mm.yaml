# campaign gap-fine with only its p25-sway comparison (against interFoam 3 mm): the p25-sway-2mm comparison's
# reference, interFoam 2 mm, has not reached 18 s on this box (its time step collapsed after 13 s, 2026-12-24):
# snakemake <targets> --configfile workflow/config/config.yaml <this>
campaigns:
  gap-fine:
    comparisons:
    - name: p25-sway
      reference: of-3mm
      window_s:
      - 10.5
      - 18.0
      base: sph-base
      candidates:
      - of-6mm
      - of-4mm
      - sph-base
      - sph-cs20
      - sph-accurate
      - sph-alpha0.01
      - sph-fourtakas
      - sph-mdbc
      - sph-offset1.0h
      - sph-offset2.0h
      - sph-air
      - sph-dp0.8mm
      - sph-dp0.8mm-alpha0.01
      - sph-dp0.8mm-accurate
      - sph-dp0.8mm-cs20
