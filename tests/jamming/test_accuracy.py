"""The accuracy study's job: every level from one start, bisection levels from one run."""

from __future__ import annotations

import numpy as np
import pytest

from loosejam.jamming import jam_packing
from loosejam.jamming.accuracy import accuracy_runs, method_settings
from loosejam.jamming.protocols import DEFAULTS

BISECT = {"name": "bisect", "protocol": "bisect", "knob": "bisect_tol",
          "levels": [4e-3, 1e-3]}


def test_bisection_levels_equal_separate_bisections_bit_for_bit():
    # A looser bisection is the tighter one stopped earlier: watching one run must
    # give exactly what a separate run at the looser tolerance gives.
    watched = accuracy_runs(BISECT, {}, 24, 0.9, 0.2, 3, progress=None)
    alone = accuracy_runs(dict(BISECT, levels=[4e-3, 4e-3 / 2]), {}, 24, 0.9, 0.2, 3,
                          progress=None)
    assert watched.status.values.tolist() == [0, 0]
    assert watched.phi_j.values[0] == alone.phi_j.values[0]
    assert watched.force_evaluations.values[0] == alone.force_evaluations.values[0]
    # the tighter level costs more and its bracket is inside the looser one
    assert watched.force_evaluations.values[1] > watched.force_evaluations.values[0]
    assert abs(watched.phi_j.values[1] - watched.phi_j.values[0]) <= 4e-3 / 2
    assert watched.phi_j_err.values[1] <= 1e-3 / 2


def test_extrapolate_level_equal_to_the_default_reproduces_the_pipeline_job():
    method = {"name": "x", "protocol": "extrapolate", "knob": "pressure_floor",
              "levels": [1e-4, DEFAULTS["pressure_floor"]]}
    runs = accuracy_runs(method, {}, 32, 0.9, 0.1, 5, progress=None)
    job = jam_packing(0.9, 0.1, 5, 32, progress=None)
    assert runs.phi_j.values[1] == job.outcome.phi_j
    assert runs.force_evaluations.values[1] == job.force_evaluations
    # the looser floor stops earlier: fewer force evaluations, a different fit
    assert runs.force_evaluations.values[0] < runs.force_evaluations.values[1]
    assert np.isfinite(runs.phi_j.values).all()


def test_method_settings_reject_unknown_knob_and_bad_levels():
    with pytest.raises(ValueError, match="nope: unknown protocol setting"):
        method_settings({"name": "m", "protocol": "bisect", "knob": "nope", "levels": [1, 2]}, {})
    # a knob the protocol never reads would give identical levels
    with pytest.raises(ValueError, match="'bisect' does not read the knob 'pressure_floor'"):
        method_settings({"name": "m", "protocol": "bisect", "knob": "pressure_floor",
                         "levels": [1e-5, 1e-6]}, {})
    with pytest.raises(ValueError, match="must decrease"):
        accuracy_runs(dict(BISECT, levels=[1e-3, 4e-3]), {}, 16, 1.0, 0.0, 1, progress=None)
