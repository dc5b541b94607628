"""Benchmarks of loosejam, outside the engine: ``dem`` (the DEM kernels against the
hand-written reference kernel in ``handwritten``)."""
