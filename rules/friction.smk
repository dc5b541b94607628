# The friction study (issue 35): snakemake --cores 2 friction (not part of all).
# phi_J(mu) and z_J(mu) of mono spheres under the protocol friction, and Delta of the
# near-mono points of config `friction:` against mono at a few mu, paired by seed; its
# packings are the archive's (the jam rule; loosejam.workflow.friction.jobs): an
# interrupted run resumes.


rule friction:
    input:
        f"{OUT}/friction.nc",
        expand(f"{FIGURES}/friction.{{ext}}", ext=["pdf", "png"]),


rule friction_aggregate:
    input:
        archive.study_paths(PACKINGS, "friction"),
    output:
        f"{OUT}/friction.nc",
    params:
        config=lambda wildcards: dict(config),
    log:
        f"{OUT}/logs/friction_aggregate.log",
    threads: 1
    script:
        "../scripts/friction_aggregate.py"


rule friction_figure:
    input:
        f"{OUT}/friction.nc",
    output:
        pdf=report(f"{FIGURES}/friction.pdf", caption="../report/friction.rst",
                   category="Friction", subcategory="PDF"),
        png=report(f"{FIGURES}/friction.png", caption="../report/friction.rst",
                   category="Friction", subcategory="Figure"),
    params:
        stem=lambda wildcards, output: os.path.splitext(output.pdf)[0],
    log:
        f"{OUT}/logs/friction_figure.log",
    threads: 1
    script:
        "../scripts/friction_figure.py"
