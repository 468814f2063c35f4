"""Short-bearing model against Ocvirk's closed forms, and the finite model's short limit."""

from __future__ import annotations

import numpy as np
import pytest

from crankfilm.film import Grid
from crankfilm.steady import dimensionless, ocvirk


@pytest.mark.parametrize("eps", [0.1, 0.3, 0.5, 0.7])
@pytest.mark.parametrize("l_over_d", [0.25, 0.5, 1.0])
def test_short_bearing_matches_ocvirk(l_over_d, eps):
    got = dimensionless(l_over_d, eps, "short", "gumbel", "none")
    ref = ocvirk(l_over_d, eps)
    assert got["sommerfeld"] == pytest.approx(ref["sommerfeld"], rel=0.005)
    assert np.tan(np.radians(got["attitude_deg"])) == pytest.approx(
        np.tan(np.radians(ref["attitude_deg"])), rel=0.005)
    assert got["side_flow_ratio"] == pytest.approx(ref["side_flow_ratio"], rel=0.005)


def test_short_bearing_matches_ocvirk_at_high_eccentricity_on_a_fine_grid():
    # At ε = 0.9 the pressure peak is narrow; the θ quadrature needs more nodes.
    got = dimensionless(0.5, 0.9, "short", "reynolds", "none", Grid(288, 24))
    ref = ocvirk(0.5, 0.9)
    assert got["sommerfeld"] == pytest.approx(ref["sommerfeld"], rel=0.005)
    assert got["side_flow_ratio"] == pytest.approx(ref["side_flow_ratio"], rel=0.005)


def test_reynolds_and_gumbel_coincide_for_aligned_short_bearing():
    a = dimensionless(0.5, 0.6, "short", "reynolds", "none")
    b = dimensionless(0.5, 0.6, "short", "gumbel", "none")
    assert a["sommerfeld"] == pytest.approx(b["sommerfeld"], rel=1e-12)


@pytest.mark.parametrize("eps", [0.3, 0.6])
def test_finite_bearing_tends_to_short_bearing_as_l_over_d_vanishes(eps):
    ratios = []
    for ld in (0.5, 0.25, 0.125):
        fin = dimensionless(ld, eps, "finite", "gumbel", "none")
        sho = dimensionless(ld, eps, "short", "gumbel", "none")
        ratios.append(sho["sommerfeld"] / fin["sommerfeld"])  # load ratio finite / short
    assert abs(ratios[-1] - 1.0) <= 0.03
    # and the gap closes monotonically as the bearing gets shorter
    assert abs(ratios[0] - 1) > abs(ratios[1] - 1) > abs(ratios[2] - 1)
