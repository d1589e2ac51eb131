#!/usr/bin/env bash
# GPU session driver (device machine): bash benchmarks/gpu_session.sh <phase>; output under $OUT.
# Staging first: pack Warp with what loading a scene and writing probes needs there (the machine has numpy, xarray,
# PyYAML, attrs; not netCDF4 or jsonschema):
#   bash ../shared/gpu/pack-warp.sh netCDF4 cftime jsonschema jsonschema-specifications referencing rpds-py
#   python benchmarks/warm_cuda_cache.py --arch 90 --lanes 4 --out .gpu/kcache     # CUDA binaries, built here
# call 1 carries .gpu/site.part-00 and .gpu/kcache (or .gpu/kcache.tar.xz: tar -cJf .gpu/kcache.tar.xz -C .gpu/kcache .)
# (and .whl, if any) and runs phase "stage"; call 2, right after
# (an idle machine goes back after ~30 s), carries the last part and runs any phase (it unpacks Warp first).
# A call carries 64 MiB with the tracked tree (26 MiB at 6d26396, 45.1 MiB at 7a8552d), so the pack needs more
# parts: `bash benchmarks/split_pack.sh` re-splits it to fit beside the tree and kcache.tar.xz and prints the calls
# (six at 8792615): "stage" then runs once per part but the last, each call carrying its part (stage keeps every
# part it is given).
# The workflow on the GPU box (phase "workflow": Snakemake and what it needs, Python 3.12 wheels):
#   bash benchmarks/pack_workflow.sh      # -> .gpu/whl
# A call carries at most 64 MiB with the working tree (~15 MiB), so .gpu/whl (~12 MiB) and the restart files of
# an unfinished batch (tar -cJf .gpu/results.tar.xz results/<campaign>/sph: what a fresh machine resumes from)
# go in a call of their own between the two: phase "carry" installs the wheels and unpacks results/ there.
set -o pipefail
export PYTHONPATH=/tmp/site:$PWD:/tmp/whl PYTHONUNBUFFERED=1
export WARP_CACHE_PATH=/tmp/kcache   # seeded by the stage call from .gpu/kcache (benchmarks/warm_cuda_cache.py)
phase=${1:-profile}
case $phase in
  stage|carry|mini|quick|profile|one|compare|bar|trees|finish|paper|sweep|batch|twophase|tp3d|verify|workflow) ;;
  *) echo "gpu_session.sh: unknown phase '$phase' (stage carry mini quick profile one compare bar trees finish paper sweep batch twophase tp3d verify workflow)" >&2; exit 2 ;;
esac
f() { grep -v "^Module\|^Warp\|^   \|^     "; }
if [ "$phase" = stage ]; then
  mkdir -p /tmp/stage && cp .gpu/site.part-?? /tmp/stage/ || exit 3
  mkdir -p /tmp/kcache && { [ ! -d .gpu/kcache ] || cp -r .gpu/kcache/. /tmp/kcache/; }
  [ ! -f .gpu/kcache.tar.xz ] || tar -xJf .gpu/kcache.tar.xz -C /tmp/kcache || exit 3   # the cache packed (1/14 the size)
  if ls .whl/*.whl >/dev/null 2>&1; then   # extra wheels (pack-warp.sh can also put them into the Warp halves)
    python3 -m pip install -q --no-index --no-deps --no-compile --no-cache-dir --upgrade --target /tmp/whl .whl/*.whl || exit 3
  fi
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
  exit 0
fi
install_wheels() {   # carried workflow wheels (pack_workflow.sh)
  if ls .gpu/whl/*.whl >/dev/null 2>&1 && [ ! -f /tmp/whl/.done ]; then
    python3 -m pip install -q --no-index --no-deps --no-compile --no-cache-dir --target /tmp/whl .gpu/whl/*.whl && touch /tmp/whl/.done
  fi
}
if [ "$phase" = carry ]; then
  install_wheels || exit 3
  [ ! -f .gpu/results.tar.xz ] || tar -xJf .gpu/results.tar.xz || exit 3   # kept there: results/ is ignored
  ls results/*/sph 2>/dev/null | head -20
  exit 0
fi
if [ ! -d /tmp/site/warp ]; then
  test -f /tmp/stage/site.part-00 || { echo "fresh machine: repeat the stage call"; exit 3; }
  ls .gpu/site.part-?? >/dev/null 2>&1 || { echo "carry the pack's last part (.gpu/site.part-NN)"; exit 3; }
  cp .gpu/site.part-?? /tmp/stage/ || exit 3
  mkdir -p /tmp/site && cat /tmp/stage/site.part-?? | tar -xJ -C /tmp/site || { echo "incomplete pack: stage the missing parts"; exit 3; }
fi
install_wheels
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv
# lane_check DIM DP LANES STEPS REPS: time the interaction's lane widths, keep the fastest in /tmp/best_lanes_<DIM>d
lane_check() {
  timeout ${LANE_TIMEOUT:-200} python3 benchmarks/sph_profile.py --device cuda --dim $1 --dp $2 --lanes $3 --steps $4 \
      --reps $5 --out $OUT/profile_$1d.json 2>&1 | f
  python3 benchmarks/pick_lanes.py $OUT/profile_$1d.json > /tmp/best_lanes_$1d
  echo "$1D lanes: $(cat /tmp/best_lanes_$1d)"
}
# device_check LANES...: CUDA answers of the small dam break (compare here with `device_compare.py compare`)
device_check() {
  for ln in "$@"; do timeout 90 python3 benchmarks/device_compare.py run cuda:0 $OUT/dev_cuda_l$ln.npz $ln 2>&1 | f | tail -3; done
  touch /tmp/dev_checked
}
# paper_run LIMIT_S: device answers and 2D lane widths (if not done yet), then the 2D paper run (35 s) until
# LIMIT_S seconds after the call; it stops at that wall budget with a checkpoint that a later call resumes from
paper_run() {
  local t0=$SECONDS
  [ -f /tmp/dev_checked ] || device_check 16
  [ -f /tmp/paper_ckpt.npz ] || [ ! -f .gpu/paper_ckpt.npz ] || cp .gpu/paper_ckpt.npz /tmp/paper_ckpt.npz  # carried restart
  local budget=$(( $1 - (SECONDS - t0) - 45 ))
  local setup=""   # the solver's CUDA defaults unless a compare call on this machine picked a faster set-up
  [ -f /tmp/best_lanes_2d ] && setup="--lanes $(cat /tmp/best_lanes_2d) --lane-sums $(cat /tmp/best_sums_2d 2>/dev/null || echo scratch)"
  # PAPER_ARGS: more paper_run.py options (e.g. "--set integrator=verlet"), PAPER_TAG: a suffix for its files
  local nc=$OUT/p25-sway-1.08hz-6.52mm_2d_dp0.8mm${PAPER_TAG:-}.nc
  timeout $(( budget + 40 )) python3 benchmarks/paper_run.py --device cuda $setup ${PAPER_ARGS:-} \
      --wall-budget $budget --checkpoint /tmp/paper_ckpt${PAPER_TAG:-}.npz --out $nc 2>&1 \
      | f | tee $OUT/paper${PAPER_TAG:-}.log | tail -30
  # an unfinished run brings its restart file home (carry it as .gpu/paper_ckpt.npz)
  [ -f $nc ] || { [ -f /tmp/paper_ckpt${PAPER_TAG:-}.npz ] && cp /tmp/paper_ckpt${PAPER_TAG:-}.npz $OUT/; }
}
case $phase in
mini)      # the least useful session: CUDA vs CPU answers, 2D lane widths at the paper resolution
  device_check 16
  lane_check 2 0.8e-3 1,16 2000 10
  ;;
quick)     # a short session: mini, then the 3D lane widths at 2.15 M particles
  device_check 16
  lane_check 2 0.8e-3 1,16,32 3000 10
  lane_check 3 1.6e-3 1,32 60 2
  ;;
profile)   # the full picture: both kernels' answers, per-stage profiles 2D and 3D, mDBC cost, free decay at dp 2 mm
  device_check 1 16
  lane_check 2 0.8e-3 1,4,8,16,32 2000 50
  lane_check 3 1.6e-3 1,8,16,32,64 150 5
  timeout 60 python3 benchmarks/sph_profile.py --device cuda --dim 2 --dp 0.8e-3 --lanes $(cat /tmp/best_lanes_2d) --boundary mdbc \
      --out $OUT/profile_2d_mdbc.json 2>&1 | f
  timeout 120 python3 tests/test_sph_sway.py cuda 0.002 2>&1 | f | tail -2 | tee $OUT/free_decay.log
  ;;
one)       # everything owed in one call: answers, 2D and 3D lane widths, throughput at >= 5 M particles,
           # then the 2D paper run in what is left (a later "paper" call resumes it from its checkpoint)
  t0=$SECONDS
  device_check 16
  LANE_TIMEOUT=100 lane_check 2 0.8e-3 1,16,32 1500 5
  LANE_TIMEOUT=120 lane_check 3 1.6e-3 1,32 60 2
  timeout 150 python3 benchmarks/sph_throughput.py --device cuda --lanes2d $(cat /tmp/best_lanes_2d) \
      --lanes3d $(cat /tmp/best_lanes_3d) --sizes2d 1e5,1e6,5e6 --sizes3d 5e6 --steps 200 \
      --out $OUT/sph_throughput.json 2>&1 | f | tee $OUT/bench.log
  paper_run $(( ${CALL_LIMIT:-590} - (SECONDS - t0) ))
  ;;
compare)   # this tree's kernels against a baseline tree (.gpu/base: git archive <commit> sph sloshing benchmarks data
           # pyproject.toml), same card, same call: 2D variants, then the 2D paper run (resumed from a carried
           # checkpoint) for PAPER_LIMIT s with the fastest 2D set-up, then 3D variants while the call has time
  t0=$SECONDS
  [ -n "$SKIP_DEVICE_CHECK" ] || device_check 16
  mkdir -p $OUT/prof
  P="python3 benchmarks/sph_profile.py --device cuda"
  left() { echo $(( ${CALL_LIMIT:-590} - (SECONDS - t0) - 15 )); }
  prof() {  # prof TREE TAG TIMEOUT ARGS...: one profile, skipped when the call has no time left for it
    local tree=$1 tag=$2 lim=$3; shift 3
    [ $(left) -gt $lim ] || { echo "skip $tag: $(left) s left"; return; }
    (cd $tree && timeout $lim $P "$@" --out $OUT/prof/$tag.json 2>&1 | f | cut -c1-300)
  }
  D2="--dim 2 --dp 0.8e-3 --steps 3000 --reps 10"
  D3="--dim 3 --dp 1.6e-3 --steps 60 --reps 2"
  prof .gpu/base base_2d 45 $D2 --lanes 32
  prof . new_2d 45 $D2 --lanes 32
  prof . new_2d_scratch 75 $D2 --lanes 4,8,16 --set lane_sums=scratch
  read ln sums < <(python3 benchmarks/pick_lanes.py $OUT/prof/new_2d*.json --sums)
  echo $ln > /tmp/best_lanes_2d; echo $sums > /tmp/best_sums_2d; touch /tmp/dev_checked
  pl=${PAPER_LIMIT:-$(( $(left) - 200 < 280 ? $(left) - 200 : 280 ))}   # keep ~200 s for the 3D variants
  echo "2D paper run set-up: lanes $ln, $sums, $pl s"
  if [ $pl -ge 60 ]; then paper_run $pl; else echo "skip the paper run: $pl s"; fi
  prof .gpu/base base_3d 80 $D3 --lanes 1
  prof . new_3d_columns 80 $D3 --lanes 1 --layout columns
  prof . new_3d_rows 80 $D3 --lanes 1 --layout rows
  prof . new_3d_scratch4 80 $D3 --lanes 4 --set lane_sums=scratch
  python3 benchmarks/pick_lanes.py $OUT/prof/new_3d*.json --throughput-args 3 > /tmp/best_args_3d
  prof . new_3d_rows_cell0.5 80 $D3 --lanes 1 --layout rows --set grid_cell_factor=0.5
  prof . new_2d_l1_l64 60 $D2 --lanes 1,64
  tar -cf $OUT/profiles.tar -C $OUT prof && rm -r $OUT/prof
  ;;
bar)       # the redesign's speed bar (issue #11: within 3 %): this tree against a baseline tree (.gpu/base: git archive
           # <commit> sph sloshing benchmarks data pyproject.toml), both at their CUDA defaults (4 scratch lanes; 3D skin
           # 0.15 h every 5 steps), same card, same call: 2D p25 sway dp 0.8 mm and 3D dp 1.6 mm, twice in alternating order
  [ -n "$SKIP_DEVICE_CHECK" ] || device_check 4
  mkdir -p $OUT/prof
  for r in 1 2; do
    for tree in base new; do
      dir=${NEW_TREE:-.}; [ $tree = base ] && dir=.gpu/base   # NEW_TREE: a committed tree (git archive) instead of the work tree
      (cd $dir && timeout 90 python3 benchmarks/sph_profile.py --device cuda --dim 2 --dp 0.8e-3 --steps 3000 --reps 10 \
          --lanes 4 --out $OUT/prof/${tree}_2d_$r.json 2>&1 | f | cut -c1-400)
      (cd $dir && timeout 150 python3 benchmarks/sph_profile.py --device cuda --dim 3 --dp 1.6e-3 --steps 60 --reps 2 \
          --lanes 4 --out $OUT/prof/${tree}_3d_$r.json 2>&1 | f | cut -c1-400)
    done
  done
  tar -cf $OUT/profiles.tar -C $OUT prof && rm -r $OUT/prof
  ;;
trees)     # variants as committed trees, same card, same call: TREES2D / TREES3D name trees .gpu/t_<name> (git archive
           # <commit> sph sloshing benchmarks/sph_profile.py benchmarks/overrides.py data pyproject.toml | tar -x -C
           # .gpu/t_<name>, carried) or "new" (this tree), each at its CUDA defaults; 2D p25 sway dp 0.8 mm REPS times in
           # alternating order, 3D dp 1.6 mm once, 2D two-phase riemann dp 1.6 mm once per TREES2P; all profiles in one tar
  mkdir -p $OUT/prof
  tp() {   # tree name dim dp steps reps extra...
    local dir=.gpu/t_$1; [ $1 = new ] && dir=.
    (cd $dir && PYTHONPATH=/tmp/site timeout 120 python3 benchmarks/sph_profile.py --device cuda --dim $3 --dp $4 --steps $5 \
        --reps $6 --lanes 4 "${@:7}" --out $OUT/prof/$2.json 2>&1 | f | grep -o '"us_per_step": [0-9.]*' | sed "s|^|$2 |")
  }
  for r in $(seq 1 ${REPS:-2}); do for t in ${TREES2D:-base new}; do tp $t ${t}_2d_$r 2 0.8e-3 3000 10; done; done
  for t in ${TREES3D:-}; do tp $t ${t}_3d_1 3 1.6e-3 60 2; done
  for t in ${TREES2P:-}; do tp $t ${t}_2p_1 2 1.6e-3 1000 5 --set phases=2 --set two_phase=riemann; done
  tar -cf $OUT/profiles.tar -C $OUT prof && rm -r $OUT/prof
  ;;
finish)    # a short session: answers, the 2D paper run to its end (solver defaults), then the
           # baseline-vs-this-tree 2D and 3D profiles of "compare" in what is left
  t0=$SECONDS
  device_check 16
  paper_run $(( ${CALL_LIMIT:-590} - 100 ))
  SKIP_DEVICE_CHECK=1 PAPER_LIMIT=0 CALL_LIMIT=$(( ${CALL_LIMIT:-590} - (SECONDS - t0) )) bash $0 compare | grep -v "^name\|^NVIDIA"
  ;;
paper)     # the 2D paper run in what is left of the call (resumes from a carried .gpu/paper_ckpt.npz)
  paper_run ${CALL_LIMIT:-590}
  ;;
sweep)     # throughput vs particle count, 10 k to 5 M, with the fastest set-ups of a compare call (if one ran on this
           # machine), then a thinner Verlet skin in 3D
  timeout ${BENCH_TIMEOUT:-330} python3 benchmarks/sph_throughput.py --device cuda \
      $([ -f /tmp/best_lanes_2d ] && echo --lanes2d $(cat /tmp/best_lanes_2d) --set2d lane_sums=$(cat /tmp/best_sums_2d 2>/dev/null || echo scratch)) \
      $(cat /tmp/best_args_3d 2>/dev/null) \
      --sizes2d 1e4,1e5,1e6,5e6 --sizes3d 1e5,2e6,5e6 --out $OUT/sph_throughput.json 2>&1 | f | tee $OUT/bench.log
  # a thinner Verlet skin (fewer list entries: (2.15/2.3)^3 = 0.82) against more frequent rebuilds
  timeout 100 python3 benchmarks/sph_profile.py --device cuda --dim 3 --dp 1.6e-3 \
      $(sed 's/--lanes3d/--lanes/; s/--set3d nbr_layout=/--layout /; s/--set3d/--set/g' /tmp/best_args_3d 2>/dev/null || echo --lanes 4) \
      --skin-h 0.15 --rebuild 5 --steps 60 --reps 2 --out $OUT/profile_3d_skin0.15.json 2>&1 | f
  ;;
batch)     # sph batch against one after the other: the paper campaign's 2D SPH set for SIM_S s each (issue #15 item 3)
  timeout ${BATCH_TIMEOUT:-400} python3 benchmarks/batch_speed.py --device cuda --sim-s ${SIM_S:-0.5} \
      --out $OUT/batch_speed.json 2>&1 | f | tail -25
  [ -n "$SKIP_RESTART" ] || timeout 90 python3 benchmarks/restart_check.py --device cuda --out $OUT/restart_cuda.json 2>&1 | f | tail -4
  ;;
twophase)  # the two-phase models on CUDA (issue #12): CPU = CUDA (pytest, if there), time step and cost in 2D at
           # dp 5 mm, then 3D at dp 1.6 mm (particles, rate, wall per simulated second)
  if python3 -c "import pytest" 2>/dev/null; then
    timeout ${PYTEST_TIMEOUT:-120} python3 -m pytest -q -p no:cacheprovider -m gpu tests/test_sph_two_phase.py \
        tests/test_sph_batch.py 2>&1 | tail -5 | tee $OUT/pytest_gpu.log
  else echo "no pytest on this machine"; fi
  # CPU = CUDA for both models (this Warp has no CPU compiler): the CUDA side here, compare at home with
  #   python benchmarks/device_compare.py run cpu cpu_<model>.npz 4 <steps> <model>; ... compare cpu_<model>.npz dev_tp_<model>.npz
  for m in riemann mokos; do timeout 60 python3 benchmarks/device_compare.py run cuda:0 $OUT/dev_tp_$m.npz 4 100 $m 2>&1 | f | tail -2; done
  timeout ${TP2D_TIMEOUT:-120} python3 benchmarks/two_phase_dt.py --device cuda --dp 0.005 --end 1.0 --mokos-end 0.05 \
      --out $OUT/two_phase_dt_2d_cuda.json 2>&1 | f | tee $OUT/two_phase_dt_cuda.log
  timeout ${TP3D_TIMEOUT:-150} python3 benchmarks/two_phase_dt.py --device cuda --dim 3 --dp 0.0016 --end 0.004 \
      --mokos-end 0.0004 --out $OUT/two_phase_dt_3d_cuda.json 2>&1 | f | tee $OUT/two_phase_dt_3d_cuda.log
  ;;
tp3d)      # 3D two-phase stability (issue #12): TP3D_MODEL (riemann) at TP3D_DP (5 mm) through 2 s of the p25 sway at full
           # amplitude (benchmarks/scenes/p25-sway-short.yaml), stopping at TP3D_WALL_S (420 s) with a restart file that
           # comes back (carry it as .gpu/tp3d_restart.npz) and that the next call resumes; TP3D_TWIN=1: then 1-phase
  m=${TP3D_MODEL:-riemann}; name=p25-sway-short_3d_${m}_dp${TP3D_DP:-0.005}
  [ -f /tmp/$name.npz ] || [ ! -f .gpu/tp3d_restart.npz ] || cp .gpu/tp3d_restart.npz /tmp/$name.npz
  timeout $(( ${TP3D_WALL_S:-420} + 90 )) python3 -m sph run benchmarks/scenes/p25-sway-short.yaml --dim 3 \
      --dp ${TP3D_DP:-0.005} --phases 2 --two-phase $m --device cuda \
      --restart-file /tmp/$name.npz --wall-limit-s ${TP3D_WALL_S:-420} --out $OUT/$name.nc 2>&1 | f | tee $OUT/$name.log | tail -25
  [ -f $OUT/$name.nc ] || { [ -f /tmp/$name.npz ] && cp /tmp/$name.npz $OUT/tp3d_restart.npz; }
  if [ -n "$TP3D_TWIN" ]; then   # the 1-phase twin on the same card (docs/results/two-phase-short: ~41 s on an H200)
    timeout ${TP3D_TWIN_TIMEOUT:-150} python3 -m sph run benchmarks/scenes/p25-sway-short.yaml --dim 3 --dp ${TP3D_DP:-0.005} \
        --device cuda --out $OUT/p25-sway-short_3d_single_dp${TP3D_DP:-0.005}.nc 2>&1 | f \
        | tee $OUT/p25-sway-short_3d_single_dp${TP3D_DP:-0.005}.log | tail -2
  fi
  ;;
verify)    # this tree's CUDA answers: the gpu-marked tests that need no CPU kernels (batch = solo on CUDA streams, the
           # cell list), and the two-phase CUDA files for CPU = CUDA (compare at home, as in "twophase")
  timeout ${PYTEST_TIMEOUT:-200} python3 -m pytest -q -p no:cacheprovider -m gpu tests/test_sph_batch.py \
      tests/test_sph_neighbours.py 2>&1 | tail -8 | tee $OUT/pytest_gpu.log
  for m in riemann mokos; do timeout 60 python3 benchmarks/device_compare.py run cuda:0 $OUT/dev_tp_$m.npz 4 100 $m 2>&1 | f | tail -2; done
  ;;
workflow)  # Snakemake on the GPU box: SMK_TARGET (default: the paper campaign's coarse 2D batch) with the project's own
           # rules; results/<campaign>/sph/ comes back as $OUT/sph_results.tar.xz (untar it in the CPU box's checkout).
           # SMK_RUNTIME_MIN: the SPH jobs' runtime (minutes), so that they stop inside the call with restart files
           # (sloshing.cli.job_wall_limit_s) which the next call on a warm machine resumes (results/ stays there;
           # on a fresh one, carry results/ back)
  c=${SMK_CAMPAIGN:-paper}
  res=""
  if [ -n "$SMK_RUNTIME_MIN" ]; then
    for r in sph_run $(python3 -c "import yaml; c = yaml.safe_load(open('workflow/config/config.yaml'))['campaigns']['$c']
print(' '.join('sph_batch_' + b for b in c.get('sph_batches') or {}))"); do res="$res $r:runtime=$SMK_RUNTIME_MIN"; done
    res="--set-resources$res"
  fi
  # --keep-incomplete: a batch job stopped at its wall limit fails, and Snakemake would delete the probe files its
  # finished runs wrote (complete = 1, status "complete"; unfinished runs write none): cs40's 35 s, twice (docs/results/cs)
  timeout ${SMK_TIMEOUT:-560} python3 -m snakemake ${SMK_TARGET:-sph_batch_gpu-2d-coarse} --config campaign=$c -c1 \
      --scheduler greedy --resources gpu=1 --rerun-incomplete --keep-incomplete $res 2>&1 | grep -v "^\s*$" | tail -40
  # packed: what comes back from $OUT is size-limited (a 19 MB tar of six dp 5 mm runs was left out, 2026-12-24)
  tar -cf - results/$c/sph results/$c/logs/sph 2>/dev/null | xz -4 -T0 > $OUT/sph_results.tar.xz; ls -la $OUT
  ;;
esac
echo "kernel cache: $(ls /tmp/kcache | wc -l) module variants ($(ls .gpu/kcache 2>/dev/null | wc -l) carried)"
