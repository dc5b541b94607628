# The polydisperse study: snakemake --cores 2 polydisperse (not part of all).
# One DEM packing per (family, delta, seed) of config 'polydisperse' (delta = 0 is the
# mono packing, simulated once per seed and shared by the families), the theory of
# each closure, results/polydisperse.nc and figures/polydisperse.pdf/.png.
# Its packings are the archive's (the jam rule). Physics in the package:
# loosejam.workflow.polydisperse (jobs, theory, aggregate),
# loosejam.jamming.packing.diameters_for, loosejam.theory.polydisperse,
# loosejam.analysis.polydisperse, loosejam.figures.polydisperse.

rule polydisperse:
    input:
        f"{OUT}/polydisperse.nc",
        expand(f"{FIGURES}/polydisperse.{{ext}}", ext=["pdf", "png"]),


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
        packings=archive.study_paths(PACKINGS, "polydisperse"),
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
