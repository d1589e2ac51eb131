"""Adapter: a comparison's gauge beside the points in the water at its height -> CSV and figure."""

from sloshing.cli import run_adapter


def main():
    import pandas as pd

    from sloshing import campaign, plots

    comp = snakemake.params.comparison  # noqa: F821
    t = campaign.wall_profile_table(comp, pd.read_csv(snakemake.input.metrics), list(snakemake.input.probes),  # noqa: F821
                                    allow_partial=bool(snakemake.params.allow_partial))  # noqa: F821
    t.to_csv(snakemake.output.table, index=False)  # noqa: F821
    plots.wall_profile(t, snakemake.output.figure, reference=comp["reference"])  # noqa: F821


run_adapter(snakemake, main)  # noqa: F821
