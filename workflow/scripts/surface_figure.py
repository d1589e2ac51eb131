"""Adapter: the free surface at the scene's snapshot instants for one comparison (sloshing.plots)."""

from pathlib import Path

from sloshing.cli import run_adapter


def main():
    from sloshing import plots, probes, scene

    comp = snakemake.params.comparison  # noqa: F821
    names = [comp["reference"], *comp["candidates"]]
    dss = {n: probes.open(p) for n, p in zip(names, snakemake.input.probes)}  # noqa: F821
    plots.free_surface_snapshots(dss, scene.load(Path(snakemake.input.scene)), snakemake.output.figure,  # noqa: F821
                                 reference=comp["reference"])


run_adapter(snakemake, main)  # noqa: F821
