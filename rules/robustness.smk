# The robustness study (issue 16): snakemake --cores 2 robustness (not part of all).
# Delta of a few near-mono points under each protocol, from the same seeds, configured
# in config.yaml's `robustness:` section. One file per packing under
# {OUT}/robustness/<protocol>/: an interrupted run resumes, finished packings are kept.
# paper_md_z6 and paper_md_knee come from ONE damped compression (rule robustness_md).

import json

from loosejam.jamming import settings_for

ROBUSTNESS = config["robustness"]
ROBUSTNESS_BASE = {"law": config["simulation"]["law"],
                   **config["simulation"]["protocol_settings"],
                   **ROBUSTNESS["protocol_settings"]}
ROBUSTNESS_RUN = "n~{n}_Rr~{Rr}_Xs~{Xs}_seed~{seed}"
ROBUSTNESS_MD = ("paper_md_z6", "paper_md_knee")


# Every packing file of the design, (point, protocol, seed) order.
ROBUSTNESS_PACKINGS = [
    f"{OUT}/robustness/{protocol}/n~{ROBUSTNESS['n_particles']}_Rr~{float(p['size_ratio'])}_"
    f"Xs~{float(p['x_small'])}_seed~{seed}.nc"
    for p in ROBUSTNESS["points"] for protocol in ROBUSTNESS["protocols"]
    for seed in ROBUSTNESS["seeds"]
]


rule robustness:
    input:
        f"{OUT}/robustness.nc",
        expand(f"{FIGURES}/robustness.{{ext}}", ext=["pdf", "png"]),
        f"{FIGURES}/robustness.csv",


rule robustness_jam:
    output:
        f"{OUT}/robustness/{{protocol}}/{ROBUSTNESS_RUN}.nc",
    wildcard_constraints:
        protocol="extrapolate|bisect|paper_z6",
    params:
        # only what the protocol reads: tuning the md_* knobs reruns no packing of these
        settings=lambda wc: json.dumps(settings_for(
            {**ROBUSTNESS_BASE, "protocol": wc.protocol}).fields_read(), sort_keys=True),
        job=lambda wc: json.dumps({"n": int(wc.n), "Rr": float(wc.Rr), "Xs": float(wc.Xs),
                                   "seed": int(wc.seed)}),
        source=SOURCE,
    log:
        f"{OUT}/logs/robustness/{{protocol}}/{ROBUSTNESS_RUN}.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=120,
    # shell:, not script:: a script: job whose script is newer than its output reruns,
    # and in a fresh clone every committed packing's is (see the jam rule)
    shell:
        "NUMBA_NUM_THREADS={threads} python scripts/robustness_jam.py {params.job:q} "
        "{params.settings:q} {output:q} 2> {log:q}"


rule robustness_md:
    output:
        paper_md_z6=f"{OUT}/robustness/paper_md_z6/{ROBUSTNESS_RUN}.nc",
        paper_md_knee=f"{OUT}/robustness/paper_md_knee/{ROBUSTNESS_RUN}.nc",
    params:
        settings=json.dumps(ROBUSTNESS_BASE, sort_keys=True),
        job=lambda wc: json.dumps({"n": int(wc.n), "Rr": float(wc.Rr), "Xs": float(wc.Xs),
                                   "seed": int(wc.seed)}),
        source=SOURCE,
    log:
        f"{OUT}/logs/robustness/paper_md/{ROBUSTNESS_RUN}.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=120,
    shell:
        "NUMBA_NUM_THREADS={threads} python scripts/robustness_md.py {params.job:q} "
        "{params.settings:q} {output.paper_md_z6:q} {output.paper_md_knee:q} 2> {log:q}"


rule robustness_aggregate:
    input:
        ROBUSTNESS_PACKINGS,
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
