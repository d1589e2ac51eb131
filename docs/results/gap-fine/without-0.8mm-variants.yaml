# campaign gap-fine with its comparison restricted to the runs made on 2026-12-24 (the dp 0.8 mm
# alpha 0.01 and accurate runs, batch gpu-gap-fine-0.8mm, are still to run): snakemake --configfile <this>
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
