"""Adapter: the campaign's HTML validation report."""

from sloshing.cli import run_adapter


def main():
    from sloshing import report

    i, p = snakemake.input, snakemake.params  # noqa: F821
    # report_inputs (common.smk) lists each mesh series' files in the order of params.series
    series = [{"name": n, "table": t, "gci": g, "figure": f}
              for n, t, g, f in zip(p.series, i.convergence, i.gci, i.convergence_png, strict=True)]
    keys = set(i.keys())
    stability = list(i.stability) if "stability" in keys else []
    # report_inputs lists the factor tables and figures in the order of params.factors (common.smk factor_comparisons)
    factors = [{"comparison": n, "table": t, "figure": f, "viscosity": v, "column": c}
               for n, t, f, v, c in zip(p.factors, i.factors, i.factors_png, i.viscosity_png, i.column_png, strict=True)]
    # and the free-surface figures in the order of params.surfaces (common.smk surface_comparisons)
    surfaces = dict(zip(p.surfaces, i.surface_png, strict=True))
    # and the wall-profile figures in the order of params.walls (common.smk wall_comparisons)
    walls = dict(zip(p.walls, i.wall_png, strict=True))
    # and the ensemble tables in the order of params.ensembles (common.smk ensemble_names)
    ensembles = dict(zip(p.ensembles, i.ensembles, strict=True))
    report.build(p.name, p.campaign, list(i.metrics), list(i.figures), list(i.sections),
                 i.speed if "speed" in keys else None, i.speed_png if "speed_png" in keys else None,
                 series, list(i.probes), snakemake.output.html,  # noqa: F821
                 throughput_csv=i.throughput, throughput_png=i.throughput_png, openfoam_cost_csv=i.openfoam_cost,
                 stability_csv=stability[0] if stability else None, factors=factors,
                 surfaces=surfaces, ensembles=ensembles, walls=walls)


run_adapter(snakemake, main)  # noqa: F821
