"""Adapter: the benchmark results files (and the published figures of other codes, benchmarks/published/*.json,
drawn apart and labelled with their source; common.smk benchmark_results) -> one throughput table and figure; and
interFoam's cost against MPI ranks (benchmarks/openfoam_ranks.py files, common.smk openfoam_cost_results) -> a table."""

from sloshing.cli import run_adapter


def main():
    from sloshing import plots, throughput

    table = throughput.load(list(snakemake.input.results))  # noqa: F821
    table.to_csv(snakemake.output.table, index=False)  # noqa: F821
    plots.throughput(table, snakemake.output.figure)  # noqa: F821
    throughput.load_openfoam_cost(list(snakemake.input.openfoam)).to_csv(snakemake.output.openfoam_table, index=False)  # noqa: F821


run_adapter(snakemake, main)  # noqa: F821
