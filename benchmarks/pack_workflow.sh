#!/usr/bin/env bash
# Packs Snakemake and what it needs, and tyro (sph's CLI: `python -m sph run`), as Python 3.12 wheels for the GPU machine (no package index there) into
# .gpu/whl (git-ignored), for benchmarks/gpu_session.sh's "workflow" phase. Pure-Python wheels are built from
# this checkout's Snakemake version; the compiled ones are fetched for cp312. PuLP (16 MB, Snakemake's ILP
# scheduler) is left out: the phase runs with --scheduler greedy. PyYAML is on the GPU machine; rpds-py and
# jsonschema come in the Warp halves (pack-warp.sh's extras).
#   bash benchmarks/pack_workflow.sh
set -euo pipefail
root=$(git rev-parse --show-toplevel)
cd "$root"
py=${PYTHON:-.venv/bin/python}
ver=$($py -c 'import snakemake; print(snakemake.__version__)')
tyro_ver=$($py -c 'import importlib.metadata as m; print(m.version("tyro"))')
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
$py -m pip wheel -q -w "$work/all" "snakemake==$ver" "tyro==$tyro_ver"
mkdir -p .gpu/whl
rm -f .gpu/whl/*.whl
find "$work/all" -name '*-none-any.whl' ! -name 'pulp-*' -exec cp {} .gpu/whl/ \;
cp "$work"/all/psutil-*abi3*.whl .gpu/whl/ 2>/dev/null || true
ls "$work/all" | grep -v -- '-none-any\|abi3\|^pyyaml\|^rpds_py\|^PyYAML' | sed -E 's/^([A-Za-z0-9_]+)-([^-]+)-.*/\1==\2/' > "$work/bin.txt"
$py -m pip download -q --no-deps --only-binary=:all: --python-version 3.12 --implementation cp \
  --platform manylinux_2_28_x86_64 --platform manylinux_2_17_x86_64 --platform manylinux2014_x86_64 \
  --platform manylinux_2_5_x86_64 --platform manylinux1_x86_64 -d .gpu/whl -r "$work/bin.txt"
du -sh .gpu/whl
