"""Adapter: one comparison's one-factor-at-a-time table at P1, its figure, and its errors against the SPH runs'
artificial viscosity (sloshing.factors, sloshing.plots)."""

from sloshing.cli import run_adapter


def main():
    from sloshing import factors, outputs, plots

    t = factors.table(snakemake.input.metrics, snakemake.params.comparison, snakemake.params.runs)  # noqa: F821
    with outputs.replacing(snakemake.output.table) as tmp:  # noqa: F821
        t.to_csv(tmp, index=False)
    plots.factor_effects(t, snakemake.output.figure)  # noqa: F821
    plots.viscosity_effects(t, snakemake.output.viscosity, empty_ok=True)  # noqa: F821


run_adapter(snakemake, main)  # noqa: F821
