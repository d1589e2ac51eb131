# Stage 4: the validation report (one self-contained HTML page per campaign).


rule report:
    input:
        # report_inputs (common.smk): metrics, figures, per mesh series its tables and figure
        unpack(report_inputs),
    output:
        html="reports/{campaign}.html",
    params:
        campaign=lambda wc: CAMPAIGNS[wc.campaign],
        name=lambda wc: wc.campaign,
        series=lambda wc: list(mesh_series(CAMPAIGNS[wc.campaign])),
        factors=lambda wc: factor_comparisons(wc.campaign),
        surfaces=lambda wc: surface_comparisons(wc.campaign),
        walls=lambda wc: wall_comparisons(wc.campaign),
        ensembles=lambda wc: ensemble_names(wc.campaign),
    log:
        "results/{campaign}/logs/report.log",
    localrule: True
    conda:
        "../envs/sloshing.yaml"
    script:
        "../scripts/report.py"
