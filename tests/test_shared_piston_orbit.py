"""Coupled runs that differ only in their bearings share one piston orbit.

Neither the shaft nor its bearings act back on the piston, so a study over the bearings
(clearances, feeds, film model, the bearings' cavitation) has one piston for all its
points: a process solves it once and every later run reuses it, to the last bit.
"""

from __future__ import annotations

import numpy as np
import pytest

from crankfilm import runs
from crankfilm.config import load_case

COARSE = ["numerics.piston_grid=18x10", "numerics.bearing_grid=36x12",
          "numerics.steps_per_cycle=180"]


@pytest.fixture()
def searches(monkeypatch):
    """Count the piston orbit searches, from an empty memory."""
    monkeypatch.setattr(runs, "_PISTONS", type(runs._PISTONS)())
    count = [0]
    search = runs.periodic_piston

    def counted(*args, **kwargs):
        count[0] += 1
        return search(*args, **kwargs)

    monkeypatch.setattr(runs, "periodic_piston", counted)
    return count


@pytest.mark.slow
def test_runs_differing_only_in_their_bearings_share_one_piston_orbit(searches):
    a = runs.simulate(load_case(None, COARSE))
    b = runs.simulate(load_case(None, [*COARSE, "main_bearing.clearance=14 um"]), "short")
    assert searches[0] == 1
    for key, value in a.piston.outputs.items():
        np.testing.assert_array_equal(b.piston.outputs[key], value, err_msg=key)
    assert a.summary["piston"] == b.summary["piston"]
    assert a.summary["main_bearing"] != b.summary["main_bearing"]  # the shaft did change
    # What the memory hands out is a copy: a consumer that changes it changes nothing else.
    b.piston.outputs["power"][:] = 0.0
    c = runs.simulate(load_case(None, COARSE))
    assert c.summary == {**a.summary, "wall_time_s": c.summary["wall_time_s"]}


@pytest.mark.slow
def test_a_change_of_the_piston_solves_its_orbit_again_and_a_fresh_process_agrees(searches):
    shared = runs.run_piston(load_case(None, COARSE))
    other = runs.run_piston(load_case(None, [*COARSE, "piston.clearance=12 um"]))
    assert searches[0] == 2
    assert other.power != shared.power
    runs._PISTONS.clear()  # as a fresh process would: the same orbit, bit for bit
    again = runs.run_piston(load_case(None, COARSE))
    assert searches[0] == 3
    for key, value in shared.outputs.items():
        np.testing.assert_array_equal(again.outputs[key], value, err_msg=key)
