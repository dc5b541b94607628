# loosejam: reproduce "An unexplored valley of binary packing: the loose jamming state".
#
# Table of contents
#   1. config and its validation (one JSON schema, shipped in the package)
#   2. theory: phi_RCP of the Zaccone scheme on the simulation grid + a fine grid
#   3. rule all
# Physics lives in the installed package (src/loosejam); scripts/ only call it.

from snakemake.utils import min_version, validate

from loosejam.config import schema_path, validate_config

min_version("8.0")


configfile: "config.yaml"


# loosejam's check first: one short message naming the key and the allowed range.
# Then Snakemake's own validate against the same schema, which fills the defaults.
validate_config(config)
validate(config, str(schema_path()))


rule all:
    default_target: True
    input:
        "results/theory.nc",


rule theory:
    output:
        "results/theory.nc",
    params:
        config=lambda wildcards: {"grid": config["grid"], "theory": config["theory"]},
    log:
        "logs/theory.log",
    conda:
        "envs/loosejam.yaml"
    threads: 1
    script:
        "scripts/theory.py"
