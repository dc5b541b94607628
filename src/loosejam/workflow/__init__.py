"""Entry points the Snakemake scripts call, one module per study (mirroring rules/).

* :mod:`.job`: the one job function every study's packings go through (``run_job``),
  the job spec the archive key hashes, and the :class:`~.job.Job` record;
* :mod:`.grid`: the default grid (Figures 1 and 2): theory, jam points, aggregate,
  valley, pair correlation;
* :mod:`.accuracy`, :mod:`.polydisperse`, :mod:`.robustness`: the other studies;
* :mod:`.common`: what the aggregates share.

Each study module has ``jobs(config) -> list[Job]``: the packings it needs, which the
archive (``loosejam.archive``) keys and names. Functions take the validated config (or
its section) and paths, call the physics in the package, and write datasets through
``loosejam.io``.
"""
