"""Compile the solver's Warp modules for a CUDA architecture ahead of time, on a machine without a GPU.

The GPU machine is lent by the minute; compiling there is time the budget pays for. Warp can build
CUDA binaries anywhere (NVRTC ships inside warp-lang), so this writes them into a kernel-cache
layout (<cache>/<module identifier>/) that Warp on the GPU machine finds and loads instead of
compiling. A module whose hash does not match there (another Warp, other options) is compiled as
usual, so a stale cache costs nothing but the carry.

    python benchmarks/warm_cuda_cache.py --arch 90 --lanes 1,4,8,16,32,64 --out .gpu/kcache
    (GPU machine)  WARP_CACHE_PATH=$PWD/.gpu/kcache python3 ...
"""
from __future__ import annotations

import argparse
import importlib
import os
import time

import warp as wp

MODULES = ("sph.physics", "sph.integrator", "sph.neighbours", "sph.boundary", "sph.gauges")
DEFAULT_BLOCK_DIM = 256     # Warp's default for wp.launch
TILED_MODULE = "sph.physics"


def compile_variant(module, block_dim: int, arch: int, cache_dir: str) -> str:
    m = wp.get_module(module.__name__)
    saved = m.options["block_dim"]
    m.options["block_dim"] = block_dim
    try:
        ident = m.get_module_identifier(block_dim=block_dim)
        wp.compile_aot_module(module, arch=arch, module_dir=os.path.join(cache_dir, ident), use_ptx=False)
    finally:
        m.options["block_dim"] = saved
    return ident


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--arch", type=int, default=90, help="CUDA SM architecture (H100/H200: 90)")
    ap.add_argument("--lanes", default="1,4,8,16,32,64", help="tiled block widths to build for sph.physics")
    ap.add_argument("--out", required=True, help="kernel-cache directory to fill")
    args = ap.parse_args(argv)
    wp.config.log_level = wp.LOG_WARNING
    wp.init()
    os.makedirs(args.out, exist_ok=True)
    t0 = time.time()
    for name in MODULES:
        mod = importlib.import_module(name)
        dims = {DEFAULT_BLOCK_DIM}
        if name == TILED_MODULE:
            dims |= {int(x) for x in args.lanes.split(",") if int(x) > 1}
        for bd in sorted(dims):
            print(f"{compile_variant(mod, bd, args.arch, args.out)}  (block_dim {bd}, sm_{args.arch})")
    print(f"[warm_cuda_cache] done in {time.time() - t0:.1f} s -> {args.out}")


if __name__ == "__main__":
    main()
