"""The baseline piston under the mass-conserving film with its rough surfaces: the
asperities carry the skirt where the smooth film lets it drift into the wall, and the orbit
the search reports attracts (Floquet multipliers inside the unit circle).

On 18x10 / 180 steps to 1e-3 of the clearance: the coarse level of the default numerics,
as the default search runs it (a minute on two cores). The default numerics are the
command ``crankfilm run --set numerics.cavitation=jfo``.
"""

from __future__ import annotations

import numpy as np
import pytest

from crankfilm.config import load_case
from crankfilm.runs import run_piston

COARSE = ["numerics.cavitation=jfo", "numerics.piston_grid=18x10",
          "numerics.steps_per_cycle=180", "numerics.max_cycles=60",
          "numerics.orbit_tolerance=1e-3"]


@pytest.mark.slow
def test_rough_piston_under_jfo_reaches_an_attracting_orbit_on_its_asperities():
    run = run_piston(load_case(None, COARSE))
    assert run.converged, run.message
    assert run.max_multiplier < 1.0
    # the asperities touch over part of the cycle and their boundary friction dissipates
    assert run.contact_fraction > 0.0 and run.max_contact_force > 0.0
    assert run.contact_power > 0.0
    assert np.isfinite(run.min_film_parameter) and run.min_film_parameter > -3.0
    print(f"h/sigma {run.min_film_parameter:.3f}, contact fraction {run.contact_fraction:.3f},"
          f" largest asperity force {run.max_contact_force:.3g} N, |lambda| "
          f"{run.max_multiplier:.4f}")
    o = run.outputs
    np.testing.assert_allclose(o["power"], -o["friction"] * o["v_p"], rtol=1e-12)
    assert np.all(o["boundary_power"] >= 0.0)
