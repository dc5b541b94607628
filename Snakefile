# loosejam: reproduce "An unexplored valley of binary packing: the loose jamming state".
#
# Table of contents
#   1. config and its validation (one JSON schema, shipped in the package)
#   2. the DEM fan-out: one `jam` job per unique (R_r, X_s, seed); mono-equivalent
#      points are simulated once per seed
#   3. `aggregate`: results/phi_rcp.nc; `theory`: results/theory.nc on the same grid
#   4. `valley` (results/valley.nc) and `pair_correlation` (results/pair_correlation.nc):
#      the analysis behind the figures; `figures`: Figures 1a, 1b, 2 and valley.csv,
#      drawn from those datasets (figures/, in the report)
#   5. rule all
#   6. `accuracy` (not in all): what accuracy costs, results/accuracy_cost.nc + figure
# Physics lives in the installed package (src/loosejam); scripts/ only call it.
# Rules declare no conda: environment (a copied env file cannot install this repository,
# and a named one makes snakemake call conda after every job): they run in the one
# snakemake runs in (requirements.lock, or conda env create -f envs/loosejam.yaml).

import os
import sys

from snakemake.utils import min_version

from loosejam import archive
from loosejam.io import source_hash
from loosejam.preflight import check_workflow_config
from loosejam.workflow.grid import canonical_point

min_version("8.0")


configfile: "config.yaml"


# The one validation (the package's JSON schema, the same as loosejam jam's, and
# loosejam.preflight: a named grid, N against the box and the memory, save_positions
# on the grid): one short message naming the key and the allowed range. `config`
# becomes the one filled copy: every default written out, so a rule's params see
# every setting.
config.update(check_workflow_config(config))

SOURCE = source_hash()
# Numba's cache belongs to the workflow (git-ignored) and is keyed by the source hash:
# numba checks only each kernel's own file, so an edit elsewhere would reuse stale code.
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.abspath(f".numba_cache/{SOURCE}"))

SIMULATION = config["simulation"]
OUT = config["output_dir"]
FIGURES = config["figures_dir"]
# The packing archive (loosejam.archive) of every study: each packing's path,
# packings/<group>/n~<N>_<point>_seed~<S>_<key>.nc, ends in its validity key (normalised
# engine source, library versions, the job spec), so a packing is made exactly when no
# file of its current key exists, with or without .snakemake metadata.
PACKINGS = archive.current_packings(config)
# Figure 2's panels (simulation.save_positions), each with the point simulated for
# it, and the archived packings that keep positions.
FIGURE2_PANELS = [
    {"size_ratio": float(p["size_ratio"]), "x_small": float(p["x_small"]),
     "packing": list(canonical_point(p["size_ratio"], p["x_small"], SIMULATION["n_particles"]))}
    for p in SIMULATION["save_positions"]
]
FIGURE2_PACKINGS = [str(p.paths[0]) for p in PACKINGS.values()
                    if "grid" in p.studies and p.job.spec["positions"]]
# The jam rule's `python` is the one running Snakemake (the environment with loosejam).
os.environ.update(PATH=os.pathsep.join([os.path.dirname(sys.executable),
                                        os.environ.get("PATH", "")]))


wildcard_constraints:
    stem=r"n~[0-9]+_[A-Za-z0-9~._]+_seed~[0-9]+",
    key=rf"[0-9a-f]{{{archive.KEY_CHARS}}}",


onstart:
    # Compile (or load) the numba kernels once, before jobs start in parallel.
    shell(f"{sys.executable} -m loosejam warm")


onsuccess:
    shell(f"tail -n 1 {OUT}/logs/aggregate.log 2>/dev/null || true")


rule all:
    default_target: True
    input:
        f"{OUT}/phi_rcp.nc",
        f"{OUT}/theory.nc",
        expand(f"{FIGURES}/{{stem}}.{{ext}}", stem=["fig1a", "fig1b", "fig2"],
               ext=["pdf", "png"]),
        f"{FIGURES}/valley.csv",


# Every study's packings, one rule (the damped compression's pair: jam_md). The job
# spec comes from the key's inputs, so the job computes what its file name says.
rule jam:
    output:
        f"{OUT}/packings/{{group}}/{{stem}}_{{key}}.nc",
    params:
        job=lambda wc, output: archive.job_spec(PACKINGS, output[0]),
    wildcard_constraints:
        group=r"(?!paper_md_)[A-Za-z0-9_-]+",
    log:
        f"{OUT}/logs/jam/{{group}}/{{stem}}_{{key}}.log",
    benchmark:
        f"{OUT}/benchmarks/jam/{{group}}/{{stem}}_{{key}}.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=60,
    # shell:, not script:: Snakemake reruns a script: job whose script is newer than its
    # output, i.e. every archived packing of a fresh clone (checkout sets the times).
    # No absolute paths in the command: with metadata, a moved clone would rerun all.
    shell:
        "NUMBA_NUM_THREADS={threads} python scripts/jam.py {params.job:q} 2> {log:q}"


rule jam_md:
    output:
        z6=f"{OUT}/packings/paper_md_z6/{{stem}}_{{key}}.nc",
        knee=f"{OUT}/packings/paper_md_knee/{{stem}}_{{key}}.nc",
    params:
        job=lambda wc, output: archive.job_spec(PACKINGS, output[0]),
    log:
        f"{OUT}/logs/jam/paper_md/{{stem}}_{{key}}.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=120,
    shell:
        "NUMBA_NUM_THREADS={threads} python scripts/jam.py {params.job:q} 2> {log:q}"


rule aggregate:
    input:
        archive.study_paths(PACKINGS, "grid"),
    output:
        f"{OUT}/phi_rcp.nc",
    params:
        config=lambda wildcards: dict(config),
    log:
        f"{OUT}/logs/aggregate.log",
    script:
        "scripts/aggregate.py"


rule theory:
    output:
        f"{OUT}/theory.nc",
    params:
        config=lambda wildcards: {
            "grid": {k: config["grid"][k] for k in ("size_ratio", "x_small")},
            "theory": config["theory"],
        },
    log:
        f"{OUT}/logs/theory.log",
    threads: 1
    script:
        "scripts/theory.py"


rule valley:
    input:
        f"{OUT}/phi_rcp.nc",
    output:
        f"{OUT}/valley.nc",
    log:
        f"{OUT}/logs/valley.log",
    threads: 1
    script:
        "scripts/valley.py"


rule pair_correlation:
    input:
        packings=FIGURE2_PACKINGS,
    output:
        f"{OUT}/pair_correlation.nc",
    params:
        panels=FIGURE2_PANELS,
    log:
        f"{OUT}/logs/pair_correlation.log",
    threads: 1
    script:
        "scripts/pair_correlation.py"


rule figures:
    input:
        phi_rcp=f"{OUT}/phi_rcp.nc",
        theory=f"{OUT}/theory.nc",
        valley=f"{OUT}/valley.nc",
        pair_correlation=f"{OUT}/pair_correlation.nc",
    output:
        fig1a_pdf=report(f"{FIGURES}/fig1a.pdf", caption="report/fig1a.rst",
                         category="Figures", subcategory="PDF"),
        fig1a_png=report(f"{FIGURES}/fig1a.png", caption="report/fig1a.rst",
                         category="Figures", subcategory="Figure 1a"),
        fig1b_pdf=report(f"{FIGURES}/fig1b.pdf", caption="report/fig1b.rst",
                         category="Figures", subcategory="PDF"),
        fig1b_png=report(f"{FIGURES}/fig1b.png", caption="report/fig1b.rst",
                         category="Figures", subcategory="Figure 1b"),
        fig2_pdf=report(f"{FIGURES}/fig2.pdf", caption="report/fig2.rst",
                        category="Figures", subcategory="PDF"),
        fig2_png=report(f"{FIGURES}/fig2.png", caption="report/fig2.rst",
                        category="Figures", subcategory="Figure 2"),
        valley=report(f"{FIGURES}/valley.csv", caption="report/valley.rst",
                      category="Valley verdict"),
    params:
        out_dir=lambda wildcards, output: os.path.dirname(output.valley),
    log:
        f"{OUT}/logs/figures.log",
    threads: 1
    script:
        "scripts/figures.py"



# --------------------------------------------------------------------------------------
# 6. The accuracy study: snakemake --cores 2 accuracy (docs/accuracy.md).
# --------------------------------------------------------------------------------------
# Its packings (one per method, N, point, seed, every level) are the archive's, made by
# the jam rule.


rule accuracy:
    input:
        f"{OUT}/accuracy_cost.nc",
        expand(f"{FIGURES}/accuracy_cost.{{ext}}", ext=["pdf", "png"]),


rule accuracy_aggregate:
    input:
        archive.study_paths(PACKINGS, "accuracy"),
    output:
        f"{OUT}/accuracy_cost.nc",
    params:
        config=lambda wildcards: {"simulation": dict(config["simulation"]),
                                  "theory": dict(config["theory"]),
                                  "accuracy": dict(config.get("accuracy", {}))},
    log:
        f"{OUT}/logs/accuracy_aggregate.log",
    threads: 1
    script:
        "scripts/accuracy_aggregate.py"


rule accuracy_figure:
    input:
        f"{OUT}/accuracy_cost.nc",
    output:
        pdf=report(f"{FIGURES}/accuracy_cost.pdf", caption="report/accuracy_cost.rst",
                   category="Accuracy", subcategory="PDF"),
        png=report(f"{FIGURES}/accuracy_cost.png", caption="report/accuracy_cost.rst",
                   category="Accuracy", subcategory="Figure"),
    params:
        stem=lambda wildcards, output: os.path.splitext(output.pdf)[0],
    log:
        f"{OUT}/logs/accuracy_figure.log",
    threads: 1
    script:
        "scripts/accuracy_figure.py"


# --------------------------------------------------------------------------------------
# 7. The robustness study: snakemake --cores 2 robustness (rules/robustness.smk).
# --------------------------------------------------------------------------------------
include: "rules/polydisperse.smk"
include: "rules/robustness.smk"
include: "rules/finite_size.smk"
include: "rules/friction.smk"
