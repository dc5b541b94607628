# The finite-size study (issue 36): snakemake --cores 2 finite_size (not part of all).
# phi_J under the simulation's protocol at N = 500 ... 50000 for the points of config
# `finite_size:`; its packings are the archive's (the jam rule;
# loosejam.workflow.finite_size.jobs): an interrupted run resumes, and N = 5000 packings
# that the robustness study made with the same key are reused.


rule finite_size:
    input:
        f"{OUT}/finite_size.nc",
        expand(f"{FIGURES}/finite_size.{{ext}}", ext=["pdf", "png"]),


rule finite_size_aggregate:
    input:
        archive.study_paths(PACKINGS, "finite_size"),
    output:
        f"{OUT}/finite_size.nc",
    params:
        config=lambda wildcards: dict(config),
    log:
        f"{OUT}/logs/finite_size_aggregate.log",
    threads: 1
    script:
        "../scripts/finite_size_aggregate.py"


rule finite_size_figure:
    input:
        f"{OUT}/finite_size.nc",
    output:
        pdf=report(f"{FIGURES}/finite_size.pdf", caption="../report/finite_size.rst",
                   category="Finite size", subcategory="PDF"),
        png=report(f"{FIGURES}/finite_size.png", caption="../report/finite_size.rst",
                   category="Finite size", subcategory="Figure"),
    params:
        stem=lambda wildcards, output: os.path.splitext(output.pdf)[0],
    log:
        f"{OUT}/logs/finite_size_figure.log",
    threads: 1
    script:
        "../scripts/finite_size_figure.py"
