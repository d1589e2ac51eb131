"""Adapter: a comparison's gauge pressure per water column above it -> CSV and figure."""

from sloshing.cli import run_adapter


def main():
    from sloshing import campaign, plots

    comp = snakemake.params.comparison  # noqa: F821
    t = campaign.column_table(comp, list(snakemake.input.probes),  # noqa: F821
                              allow_partial=bool(snakemake.params.allow_partial))  # noqa: F821
    t.to_csv(snakemake.output.table, index=False)  # noqa: F821
    plots.column_pressure(t, snakemake.output.figure, reference=comp["reference"])  # noqa: F821


run_adapter(snakemake, main)  # noqa: F821
