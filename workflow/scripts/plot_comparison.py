"""Adapter: pressure overlay and section picture for one comparison."""

from pathlib import Path

from sloshing.cli import run_adapter


def main():
    from sloshing import plots, probes, scene

    comp = snakemake.params.comparison  # noqa: F821
    names = [comp["reference"], *comp["candidates"]]
    partial = bool(snakemake.params.allow_partial)  # noqa: F821
    dss = {n: probes.open(p, allow_partial=partial) for n, p in zip(names, snakemake.input.probes)}  # noqa: F821
    plots.pressure_overlay(dss, snakemake.output.pressure, tuple(comp["window_s"]), reference=comp["reference"])  # noqa: F821
    plots.section(scene.load(Path(snakemake.input.scene)), snakemake.output.section)  # noqa: F821


run_adapter(snakemake, main)  # noqa: F821
