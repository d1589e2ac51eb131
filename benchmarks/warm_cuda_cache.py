"""Compile the solver's Warp modules for a CUDA architecture ahead of time, on a machine without a GPU.

The GPU machine is lent by the minute; compiling there is time the budget pays for. Warp can build
CUDA binaries anywhere (NVRTC ships inside warp-lang), so this writes them into a kernel-cache
layout (<cache>/<module identifier>/) that Warp on the GPU machine finds and loads instead of
compiling. Warp 1.19 looks for a module in $WARP_CACHE_PATH/<warp version>/<module identifier>/, so that
is the layout written here. A module whose hash does not match there (another Warp, other options) is
compiled as usual, so a stale cache costs nothing but the carry. The interaction kernels of each scheme
live in modules of their own (sph/interaction.py builds them as closures); they are built here too.

    python benchmarks/warm_cuda_cache.py --arch 90 --lanes 4 --out .gpu/kcache
    (GPU machine)  WARP_CACHE_PATH=$PWD/.gpu/kcache python3 ...
"""
from __future__ import annotations

import argparse
import importlib
import os
import time

import warp as wp

MODULES = ("sph.integrator", "sph.neighbours", "sph.cells", "sph.boundary", "sph.gauges")
DEFAULT_BLOCK_DIM = 256     # Warp's default for wp.launch


def compile_variant(m, block_dim: int, arch: int, cache_dir: str) -> str:
    """Build one warp Module for sm_<arch> at one block size into <cache_dir>/<module identifier>/."""
    saved = m.options["block_dim"]
    m.options["block_dim"] = block_dim
    try:
        ident = m.get_module_identifier(block_dim=block_dim)
        wp.compile_aot_module(m, arch=arch, module_dir=os.path.join(cache_dir, ident), use_ptx=False)
    finally:
        m.options["block_dim"] = saved
    return ident


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--arch", type=int, default=90, help="CUDA SM architecture (H100/H200: 90)")
    ap.add_argument("--lanes", default="4", help="block widths to build for the tiled interaction kernel (lane_sums tiles)")
    ap.add_argument("--out", required=True, help="kernel-cache directory to fill")
    args = ap.parse_args(argv)
    wp.config.log_level = wp.LOG_WARNING
    wp.init()
    cache = os.path.join(args.out, wp.__version__)
    os.makedirs(cache, exist_ok=True)
    t0 = time.time()
    from sph import interaction
    from sph.schemes import SCHEMES

    jobs = [(wp.get_module(importlib.import_module(name).__name__), {DEFAULT_BLOCK_DIM}) for name in MODULES]
    tiled = {int(x) for x in args.lanes.split(",") if int(x) > 1}
    for scheme in SCHEMES.values():
        ks = interaction.kernels(scheme)
        for key in ("interact", "interact_lanes", "combine_lanes", "combine_correct"):
            jobs.append((ks[key].module, {DEFAULT_BLOCK_DIM}))
        jobs.append((ks["interact_tiled"].module, tiled))
    for m, dims in jobs:
        for bd in sorted(dims):
            print(f"{compile_variant(m, bd, args.arch, cache)}  (block_dim {bd}, sm_{args.arch})", flush=True)
    print(f"[warm_cuda_cache] done in {time.time() - t0:.1f} s -> {args.out}")


if __name__ == "__main__":
    main()
