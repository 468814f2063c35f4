"""The baseline piston under the mass-conserving film with its rough surfaces: the
asperities carry the skirt where the smooth film lets it drift into the wall, and the orbit
the search reports attracts (Floquet multipliers inside the unit circle).

On 18x10 / 180 steps (a minute on two cores; the default numerics' coarse level). The
default numerics are the note's command, ``crankfilm run --set numerics.cavitation=jfo``.
"""

from __future__ import annotations

import numpy as np
import pytest

from crankfilm.config import load_case
from crankfilm.runs import run_piston

COARSE = ["numerics.cavitation=jfo", "numerics.piston_grid=18x10",
          "numerics.steps_per_cycle=180", "numerics.max_cycles=60"]


@pytest.mark.slow
def test_rough_piston_under_jfo_reaches_an_attracting_orbit_on_its_asperities():
    run = run_piston(load_case(None, COARSE))
    assert run.converged, run.message
    assert run.max_multiplier < 1.0
    # the asperities carry part of the side load: contact over part of the cycle,
    # boundary friction dissipating, the film parameter down to a few tenths or below
    assert run.contact_fraction > 0.0 and run.max_contact_force > 1.0
    assert run.contact_power > 0.0
    assert run.min_film_parameter < 1.0
    o = run.outputs
    np.testing.assert_allclose(o["power"], -o["friction"] * o["v_p"], rtol=1e-12)
    assert np.all(o["boundary_power"] >= 0.0)
