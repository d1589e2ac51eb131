# Stage 3: metrics (the paper's mean, mean peak, RMSE), figures, mesh convergence.


rule compare:
    input:
        probes=probes_of,
    output:
        metrics="results/{campaign}/metrics/{comparison}.csv",
    params:
        comparison=comparison_spec,
        runs=lambda wc: CAMPAIGNS[wc.campaign]["runs"],
    log:
        "results/{campaign}/logs/compare/{comparison}.log",
    localrule: True
    conda:
        "../envs/sloshing.yaml"
    script:
        "../scripts/compare.py"


rule plot_comparison:
    input:
        probes=probes_of,
        scene=lambda wc: reference_scene(wc),
    output:
        pressure="results/{campaign}/figures/{comparison}-pressure.png",
        section="results/{campaign}/figures/{comparison}-section.png",
    params:
        comparison=comparison_spec,
    log:
        "results/{campaign}/logs/plot/{comparison}.log",
    localrule: True
    conda:
        "../envs/sloshing.yaml"
    script:
        "../scripts/plot_comparison.py"


rule speed_vs_error:
    input:
        metrics=lambda wc: [f"results/{wc.campaign}/metrics/{n}.csv" for n in comparison_names(wc.campaign)],
    output:
        table="results/{campaign}/figures/speed-vs-error.csv",
        figure="results/{campaign}/figures/speed-vs-error.png",
    log:
        "results/{campaign}/logs/speed_vs_error.log",
    localrule: True
    conda:
        "../envs/sloshing.yaml"
    script:
        "../scripts/speed_vs_error.py"


rule throughput:
    input:
        results=benchmark_results,
    output:
        table="results/{campaign}/figures/throughput.csv",
        figure="results/{campaign}/figures/throughput.png",
    log:
        "results/{campaign}/logs/throughput.log",
    localrule: True
    conda:
        "../envs/sloshing.yaml"
    script:
        "../scripts/throughput.py"


rule mesh_convergence:
    input:
        probes=lambda wc: [f"{run_dir(wc.campaign, r)}/probes.nc" for r in CAMPAIGNS[wc.campaign]["mesh_convergence"]],
    output:
        table="results/{campaign}/mesh_convergence.csv",
        figure="results/{campaign}/figures/mesh_convergence.png",
    log:
        "results/{campaign}/logs/mesh_convergence.log",
    localrule: True
    conda:
        "../envs/sloshing.yaml"
    script:
        "../scripts/mesh_convergence.py"
