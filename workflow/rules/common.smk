# Configuration, its schema check, and the lookups the other rules share.
import sys
from pathlib import Path

from snakemake.utils import min_version, validate

min_version("9.0")

ROOT = Path(workflow.basedir)
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


configfile: str(ROOT / "workflow" / "config" / "config.yaml")


validate(config, "../schemas/config.schema.yaml")

CAMPAIGNS = config["campaigns"]
CAMPAIGN = config["campaign"]
if CAMPAIGN not in CAMPAIGNS:
    raise ValueError(f"config: campaign {CAMPAIGN!r} is not defined (defined: {', '.join(CAMPAIGNS)})")



wildcard_constraints:
    campaign="[A-Za-z0-9_-]+",
    run="[A-Za-z0-9_.-]+",
    solver="openfoam|sph",
    comparison="[A-Za-z0-9_.-]+",
    series="[A-Za-z0-9_.-]+",
    ensemble="[A-Za-z0-9_.-]+",


from sloshing.campaign import check_ensembles, check_mesh_series, check_sph_batches, mesh_series, mesh_series_files
from sloshing.campaign import sph_batch_of
from sloshing.campaign import snapshot_instants
from sloshing.factors import check_base


def _check_campaigns():
    for cname, camp in CAMPAIGNS.items():
        for comp in camp["comparisons"]:
            for r in [comp["reference"], *comp["candidates"]]:
                if r not in camp["runs"]:
                    raise ValueError(f"config: campaign {cname}: comparison {comp['name']} names unknown run {r!r}")
            check_base(cname, comp)
        check_mesh_series(cname, camp)
        check_sph_batches(cname, camp)
        check_ensembles(cname, camp)


_check_campaigns()


def records_divergence(campaign):
    """The campaign records a diverged run (status.json, partial probes) instead of failing its job."""
    return CAMPAIGNS[campaign].get("on_divergence", "fail") == "record"


# the adapters read on_divergence from the run's spec (params.spec); set only where the campaign asks,
# so the params of other campaigns' runs, and so their up-to-date results, are untouched
for _cname in CAMPAIGNS:
    if records_divergence(_cname):
        for _spec in CAMPAIGNS[_cname]["runs"].values():
            _spec["on_divergence"] = "record"

# the active campaign's runs resolve and its windows fit its runs: refused here, before any solver time
from sloshing.campaign import check_campaign

check_campaign(CAMPAIGN, CAMPAIGNS[CAMPAIGN])


def run_spec(wildcards):
    camp = CAMPAIGNS[wildcards.campaign]
    if wildcards.run not in camp["runs"]:
        raise ValueError(f"campaign {wildcards.campaign} has no run {wildcards.run!r}")
    return camp["runs"][wildcards.run]


def comparison_spec(wildcards):
    for comp in CAMPAIGNS[wildcards.campaign]["comparisons"]:
        if comp["name"] == wildcards.comparison:
            return comp
    raise ValueError(f"campaign {wildcards.campaign} has no comparison {wildcards.comparison!r}")


def run_dir(campaign, run):
    """results/<campaign>/<solver>/<run>: the solver in the path picks the rule that makes it."""
    spec = CAMPAIGNS[campaign]["runs"][run]
    return f"results/{campaign}/{spec['solver']}/{run}"


def probes_of(wildcards):
    comp = comparison_spec(wildcards)
    return [f"{run_dir(wildcards.campaign, r)}/probes.nc" for r in [comp["reference"], *comp["candidates"]]]


def reference_scene(wildcards):
    return "{}/scene.yaml".format(run_dir(wildcards.campaign, comparison_spec(wildcards)["reference"]))


def all_probes(wildcards):
    return [f"{run_dir(wildcards.campaign, r)}/probes.nc" for r in CAMPAIGNS[wildcards.campaign]["runs"]]


def comparison_names(campaign):
    return [c["name"] for c in CAMPAIGNS[campaign]["comparisons"]]


def factor_comparisons(campaign):
    """The comparisons with a base run (one factor at a time, sloshing.factors)."""
    return [c["name"] for c in CAMPAIGNS[campaign]["comparisons"] if c.get("base")]


def surface_comparisons(campaign):
    """The comparisons whose reference run reaches a snapshot instant of its scene (the free-surface figure)."""
    camp = CAMPAIGNS[campaign]
    return [c["name"] for c in camp["comparisons"] if snapshot_instants(camp, c)]


def wall_comparisons(campaign):
    """The comparisons whose reference scene has points in the water at P1's height (the wall-profile figure)."""
    from sloshing.campaign import has_interior_profile

    camp = CAMPAIGNS[campaign]
    return [c["name"] for c in camp["comparisons"] if has_interior_profile(camp, c)]


def mesh_convergence_targets(campaign):
    """Every mesh series' per-mesh table and figure (the GCI tables come with the tables)."""
    files = [mesh_series_files(campaign, s) for s in mesh_series(CAMPAIGNS[campaign])]
    return [f["table"] for f in files] + [f["figure"] for f in files]


def ensemble_names(campaign):
    return list(CAMPAIGNS[campaign].get("ensembles") or {})


def ensemble_probes(wildcards):
    runs = CAMPAIGNS[wildcards.campaign]["ensembles"][wildcards.ensemble]["runs"]
    return [f"{run_dir(wildcards.campaign, r)}/probes.nc" for r in runs]


def report_inputs(wildcards):
    c = wildcards.campaign
    names = comparison_names(c)
    d = {
        "metrics": [f"results/{c}/metrics/{n}.csv" for n in names],
        "figures": [f"results/{c}/figures/{n}-pressure.png" for n in names],
        "sections": [f"results/{c}/figures/{n}-section.png" for n in names],
        "speed": f"results/{c}/figures/speed-vs-error.csv",
        "speed_png": f"results/{c}/figures/speed-vs-error.png",
        # per mesh series, in config order: table, GCI table, figure (report.smk pairs them by order)
        "convergence": [mesh_series_files(c, s)["table"] for s in mesh_series(CAMPAIGNS[c])],
        "gci": [mesh_series_files(c, s)["gci"] for s in mesh_series(CAMPAIGNS[c])],
        "convergence_png": [mesh_series_files(c, s)["figure"] for s in mesh_series(CAMPAIGNS[c])],
        "throughput": f"results/{c}/figures/throughput.csv",
        "throughput_png": f"results/{c}/figures/throughput.png",
        "openfoam_cost": f"results/{c}/figures/openfoam_cost.csv",
        "probes": all_probes(wildcards),
        "stability": stability_targets(c)[:1],
        "factors": [f"results/{c}/factors/{n}.csv" for n in factor_comparisons(c)],
        "factors_png": [f"results/{c}/figures/{n}-factors.png" for n in factor_comparisons(c)],
        "viscosity_png": [f"results/{c}/figures/{n}-viscosity.png" for n in factor_comparisons(c)],
        "column_png": [f"results/{c}/figures/{n}-column.png" for n in factor_comparisons(c)],
        "surface_png": [f"results/{c}/figures/{n}-surface.png" for n in surface_comparisons(c)],
        "wall_png": [f"results/{c}/figures/{n}-wall.png" for n in wall_comparisons(c)],
        "ensembles": [f"results/{c}/ensemble/{n}.csv" for n in ensemble_names(c)],
    }
    if not names:  # no comparison: no speed-vs-error table (e.g. the hard campaign: a stability table)
        del d["speed"], d["speed_png"]
    return d


def stability_targets(campaign):
    """The stability table and its check (a campaign with on_divergence: record), else none."""
    if records_divergence(campaign):
        return [f"results/{campaign}/stability.csv", f"results/{campaign}/stability.ok"]
    return []


def benchmark_results(wildcards):
    """Throughput files written by the benchmark scripts (tracked files, not workflow outputs) benchmarks/results/sph_*.json,
    and the published figures of other codes, benchmarks/published/*.json (drawn apart, sloshing.throughput)."""
    # absolute: source files of the repository, whatever the working directory (-d) is
    return sorted(str(p) for p in (ROOT / "benchmarks" / "results").glob("sph_*.json")) + sorted(
        str(p) for p in (ROOT / "benchmarks" / "published").glob("*.json"))


def openfoam_cost_results(wildcards):
    """interFoam cost files written by benchmarks/openfoam_ranks.py (tracked files): benchmarks/results/openfoam_ranks_*.json."""
    return sorted(str(p) for p in (ROOT / "benchmarks" / "results").glob("openfoam_ranks_*.json"))
