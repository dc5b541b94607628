# loosejam: reproduce "An unexplored valley of binary packing: the loose jamming state".
#
# Table of contents
#   1. config and its validation (one JSON schema, shipped in the package)
#   2. the DEM fan-out: one `jam` job per unique (R_r, X_s, seed); mono-equivalent
#      points are simulated once per seed
#   3. `aggregate`: results/phi_rcp.nc; `theory`: results/theory.nc on the same grid
#   4. `figures`: Figures 1a, 1b, 2 and the valley verdict (figures/, in the report)
#   5. rule all
#   6. `accuracy` (not in all): what accuracy costs, results/accuracy_cost.nc + figure
# Physics lives in the installed package (src/loosejam); scripts/ only call it.

import os
import sys

import pandas as pd
from snakemake.utils import Paramspace, min_version, validate

from loosejam.config import schema_path, validate_config
from loosejam.io import source_hash
from loosejam.workflow import (
    accuracy_jobs,
    canonical_point,
    jam_points,
    wants_positions,
)

min_version("8.0")


configfile: "config.yaml"


# loosejam's check first: one short message naming the key and the allowed range.
# Then Snakemake's own validate against the same schema, which fills the defaults.
FILLED = validate_config(config)
validate(config, str(schema_path()))

SOURCE = source_hash()
# Numba's cache belongs to the workflow (git-ignored) and is keyed by the source hash:
# numba checks only each kernel's own file, so an edit elsewhere would reuse stale code.
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.abspath(f".numba_cache/{SOURCE}"))

SIMULATION = config["simulation"]
OUT = config["output_dir"]
FIGURES = config["figures_dir"]
JAM = Paramspace(pd.DataFrame(jam_points(config), columns=["Rr", "Xs", "seed"]),
                 filename_params="*")


wildcard_constraints:
    Rr=r"[0-9.]+",
    Xs=r"[0-9.]+",
    seed=r"[0-9]+",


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


rule jam:
    output:
        f"{OUT}/packings/{JAM.wildcard_pattern}.nc",
    params:
        point=JAM.instance,
        simulation=SIMULATION,
        save_positions=lambda wc: wants_positions(config, float(wc.Rr), float(wc.Xs)),
        source=SOURCE,
    log:
        f"{OUT}/logs/jam/{JAM.wildcard_pattern}.log",
    benchmark:
        f"{OUT}/benchmarks/jam/{JAM.wildcard_pattern}.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    conda:
        "envs/loosejam.yaml"
    script:
        "scripts/jam.py"


rule aggregate:
    input:
        expand(f"{OUT}/packings/{{pattern}}.nc", pattern=JAM.instance_patterns),
    output:
        f"{OUT}/phi_rcp.nc",
    params:
        config=lambda wildcards: dict(config),
    log:
        f"{OUT}/logs/aggregate.log",
    conda:
        "envs/loosejam.yaml"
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
    conda:
        "envs/loosejam.yaml"
    threads: 1
    script:
        "scripts/theory.py"


def figure2_panels():
    """Figure 2's panels (config simulation.save_positions) and the point simulated."""
    n = SIMULATION["n_particles"]
    return [{"size_ratio": float(p["size_ratio"]), "x_small": float(p["x_small"]),
             "packing": list(canonical_point(p["size_ratio"], p["x_small"], n))}
            for p in SIMULATION["save_positions"]]


def figure2_packings(wildcards):
    """The jam outputs that keep positions (the packings of Figure 2's panels)."""
    return [f"{OUT}/packings/{pattern}.nc"
            for pattern, row in zip(JAM.instance_patterns, JAM.dataframe.itertuples())
            if wants_positions(config, float(row.Rr), float(row.Xs))]


rule figures:
    input:
        phi_rcp=f"{OUT}/phi_rcp.nc",
        theory=f"{OUT}/theory.nc",
        packings=figure2_packings,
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
        panels=figure2_panels(),
        out_dir=lambda wildcards, output: os.path.dirname(output.valley),
    log:
        f"{OUT}/logs/figures.log",
    conda:
        "envs/loosejam.yaml"
    threads: 1
    script:
        "scripts/figures.py"



# --------------------------------------------------------------------------------------
# 6. The accuracy study: snakemake --cores 2 accuracy (README "What accuracy costs").
# --------------------------------------------------------------------------------------
ACCURACY = FILLED["accuracy"]
ACCURACY_METHODS = {m["name"]: m for m in ACCURACY["methods"]}
ACCURACY_BASE = {"law": FILLED["simulation"]["law"], **FILLED["simulation"]["protocol_settings"]}
ACCURACY_RUN = "{method}/n~{n}_Rr~{Rr}_Xs~{Xs}_seed~{seed}"


wildcard_constraints:
    method=r"[A-Za-z0-9_-]+",
    n=r"[0-9]+",


rule accuracy:
    input:
        f"{OUT}/accuracy_cost.nc",
        expand(f"{FIGURES}/accuracy_cost.{{ext}}", ext=["pdf", "png"]),


rule accuracy_jam:
    output:
        f"{OUT}/accuracy/{ACCURACY_RUN}.nc",
    params:
        method=lambda wc: ACCURACY_METHODS[wc.method],
        base=ACCURACY_BASE,
        job=lambda wc: {"method": wc.method, "n": int(wc.n), "Rr": float(wc.Rr),
                        "Xs": float(wc.Xs), "seed": int(wc.seed)},
        source=source_hash(extra=("jamming/accuracy.py",)),
    log:
        f"{OUT}/logs/accuracy/{ACCURACY_RUN}.log",
    benchmark:
        f"{OUT}/benchmarks/accuracy/{ACCURACY_RUN}.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=60,
    conda:
        "envs/loosejam.yaml"
    script:
        "scripts/accuracy_jam.py"


rule accuracy_aggregate:
    input:
        [f"{OUT}/accuracy/{j['method']}/n~{j['n']}_Rr~{j['Rr']}_Xs~{j['Xs']}_seed~{j['seed']}.nc"
         for j in accuracy_jobs(FILLED)],
    output:
        f"{OUT}/accuracy_cost.nc",
    params:
        config=lambda wildcards: {"simulation": dict(config["simulation"]),
                                  "theory": dict(config["theory"]),
                                  "accuracy": dict(config.get("accuracy", {}))},
    log:
        f"{OUT}/logs/accuracy_aggregate.log",
    conda:
        "envs/loosejam.yaml"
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
    conda:
        "envs/loosejam.yaml"
    threads: 1
    script:
        "scripts/accuracy_figure.py"


# --------------------------------------------------------------------------------------
# 7. The robustness study: snakemake --cores 2 robustness (rules/robustness.smk).
# --------------------------------------------------------------------------------------
include: "rules/robustness.smk"
