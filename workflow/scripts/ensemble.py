"""Adapter: one ensemble's probe files -> its scatter table (CSV; sloshing.campaign.ensemble_table)."""

from sloshing.cli import run_adapter


def main():
    from sloshing import campaign

    p = snakemake.params  # noqa: F821
    tab = campaign.ensemble_table(list(snakemake.input.probes), list(p.runs), p.window_s)  # noqa: F821
    tab.to_csv(snakemake.output.table, index=False)  # noqa: F821


run_adapter(snakemake, main)  # noqa: F821
