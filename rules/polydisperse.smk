# The polydisperse study: snakemake --cores 2 polydisperse (not part of all).
# One DEM packing per (family, delta, seed) of config 'polydisperse' (delta = 0 is the
# mono packing, simulated once per seed and shared by the families), the theory of
# each closure, results/polydisperse.nc and figures/polydisperse.pdf/.png.
# Physics in the package: loosejam.workflow_polydisperse (entry points),
# loosejam.jamming.packing.diameters_for, loosejam.theory.polydisperse,
# loosejam.analysis.polydisperse, loosejam.figures.polydisperse.

from loosejam.workflow_polydisperse import polydisperse_jobs

POLY = config["polydisperse"]
POLY_RUN = "{family}/delta~{delta}_seed~{seed}"


wildcard_constraints:
    family=r"[a-z]+",
    delta=r"[0-9.]+",


rule polydisperse:
    input:
        f"{OUT}/polydisperse.nc",
        expand(f"{FIGURES}/polydisperse.{{ext}}", ext=["pdf", "png"]),


rule polydisperse_jam:
    output:
        f"{OUT}/polydisperse/{POLY_RUN}.nc",
    params:
        job=lambda wc: {"family": wc.family, "delta": float(wc.delta), "seed": int(wc.seed)},
        n_particles=POLY["n_particles"],
        placement=POLY["placement"],
        simulation={k: config["simulation"][k] for k in ("protocol", "law", "protocol_settings")},
        source=SOURCE,
    log:
        f"{OUT}/logs/polydisperse/{POLY_RUN}.log",
    benchmark:
        f"{OUT}/benchmarks/polydisperse/{POLY_RUN}.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=60,
    script:
        "../scripts/polydisperse_jam.py"


rule polydisperse_theory:
    output:
        f"{OUT}/polydisperse_theory.nc",
    params:
        config=lambda wildcards: {"theory": dict(config["theory"]),
                                  "polydisperse": dict(config.get("polydisperse", {}))},
    log:
        f"{OUT}/logs/polydisperse_theory.log",
    threads: 1
    script:
        "../scripts/polydisperse_theory.py"


rule polydisperse_aggregate:
    input:
        packings=[f"{OUT}/polydisperse/{j['family']}/delta~{j['delta']}_seed~{j['seed']}.nc"
                  for j in polydisperse_jobs(config)],
        theory=f"{OUT}/polydisperse_theory.nc",
    output:
        f"{OUT}/polydisperse.nc",
    params:
        config=lambda wildcards: {"simulation": dict(config["simulation"]),
                                  "theory": dict(config["theory"]),
                                  "polydisperse": dict(config.get("polydisperse", {}))},
    log:
        f"{OUT}/logs/polydisperse_aggregate.log",
    threads: 1
    script:
        "../scripts/polydisperse_aggregate.py"


rule polydisperse_figure:
    input:
        f"{OUT}/polydisperse.nc",
    output:
        pdf=report(f"{FIGURES}/polydisperse.pdf", caption="../report/polydisperse.rst",
                   category="Polydisperse", subcategory="PDF"),
        png=report(f"{FIGURES}/polydisperse.png", caption="../report/polydisperse.rst",
                   category="Polydisperse", subcategory="Figure"),
    params:
        stem=lambda wildcards, output: os.path.splitext(output.pdf)[0],
    log:
        f"{OUT}/logs/polydisperse_figure.log",
    threads: 1
    script:
        "../scripts/polydisperse_figure.py"
