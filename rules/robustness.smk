# The robustness study (issue 16): snakemake --cores 2 robustness (not part of all).
# Delta of a few near-mono points under each protocol, from the same seeds, configured
# in config.yaml's `robustness:` section. Its packings are the archive's (the jam and
# jam_md rules; loosejam.workflow.robustness.jobs): an interrupted run resumes, finished
# packings are kept. paper_md_z6 and paper_md_knee come from ONE damped compression.

ROBUSTNESS = config["robustness"]


rule robustness:
    input:
        f"{OUT}/robustness.nc",
        expand(f"{FIGURES}/robustness.{{ext}}", ext=["pdf", "png"]),
        f"{FIGURES}/robustness.csv",


rule robustness_aggregate:
    input:
        archive.study_paths(PACKINGS, "robustness"),
    output:
        f"{OUT}/robustness.nc",
    params:
        config=lambda wildcards: dict(config),
    log:
        f"{OUT}/logs/robustness_aggregate.log",
    threads: 1
    script:
        "../scripts/robustness_aggregate.py"


rule robustness_figure:
    input:
        f"{OUT}/robustness.nc",
    output:
        pdf=report(f"{FIGURES}/robustness.pdf", caption="../report/robustness.rst",
                   category="Robustness", subcategory="PDF"),
        png=report(f"{FIGURES}/robustness.png", caption="../report/robustness.rst",
                   category="Robustness", subcategory="Figure"),
        csv=report(f"{FIGURES}/robustness.csv", caption="../report/robustness_table.rst",
                   category="Robustness", subcategory="Table"),
    params:
        stem=lambda wildcards, output: os.path.splitext(output.pdf)[0],
    log:
        f"{OUT}/logs/robustness_figure.log",
    threads: 1
    script:
        "../scripts/robustness_figure.py"
