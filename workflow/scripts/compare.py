"""Adapter: the paper's metrics for one comparison, with the reference's GCI band verdicts -> CSV."""

from sloshing.campaign import compare
from sloshing.cli import run_adapter


def main():
    gci = list(snakemake.input.gci)  # noqa: F821
    df = compare(snakemake.params.comparison, snakemake.params.runs, list(snakemake.input.probes),  # noqa: F821
                 gci_table=gci[0] if gci else None, no_band=snakemake.params.no_band or None,  # noqa: F821
                 allow_partial=bool(snakemake.params.allow_partial))  # noqa: F821
    df.to_csv(snakemake.output.metrics, index=False)  # noqa: F821


run_adapter(snakemake, main)  # noqa: F821
