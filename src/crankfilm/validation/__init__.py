"""Comparisons of crankfilm with independent references, as data.

Each public function runs one comparison and returns :class:`Comparison` rows: what was
computed, the reference value, the tolerance and the margin left. The verification tests
(``tests/verification``) assert ``row.holds`` on exactly these rows, and the documentation's
validation page is rendered from them (``docs/_ext/gen_validation.py``), so the page
shows the numbers the tests check, with the tolerances they use.

The references:

* Raimondi & Boyd (1958): the finite journal bearing table (L/D = 1 and 1/2);
* Lund & Thomsen (1978): the two-axial-groove bearing's equilibrium and dynamic
  coefficients (L/D = 1/2 and 1);
* Ocvirk's short-bearing closed forms, and the finite model's limit as L/D → 0;
* closed-form squeeze and sliding films of a concentric piston sleeve;
* Petroff's friction of a concentric journal;
* the work balance of the mechanism (crank work and gas power against ∮ p dV);
* a free gyroscopic rotor's precession rate ω I_p / I_t;
* a journal under a constant load settling at the steady equilibrium, and the mean film
  force balancing the mean of a rotating load over a periodic orbit;
* the periodic (shooting) solver against a long plain march from rest;
* Ausas, Jai & Buscaglia (2009): the mass-conserving film of an oscillating squeeze, its
  cavity front against the closed form and mass conservation.
"""

from __future__ import annotations

from crankfilm.validation.common import Comparison
from crankfilm.validation.dynamics import (
    MarchCheck,
    constant_load_orbit,
    gyroscopic_precession,
    long_plain_march,
    rotating_load,
    rotating_load_balance,
    work_balance,
)
from crankfilm.validation.films import (
    OCVIRK_FINE,
    concentric_sliding_film,
    finite_to_short_limit,
    finite_to_short_ratios,
    ocvirk_all,
    ocvirk_short_bearing,
    petroff_friction,
    raimondi_boyd,
    raimondi_boyd_table,
    sleeve_squeeze_force,
    squeeze_film_full,
    squeeze_film_half,
)
from crankfilm.validation.grooves import lund_thomsen, lund_thomsen_table
from crankfilm.validation.jfo_cases import ausas_squeeze

__all__ = [
    "OCVIRK_FINE",
    "Comparison",
    "ausas_squeeze",
    "MarchCheck",
    "concentric_sliding_film",
    "constant_load_orbit",
    "finite_to_short_limit",
    "finite_to_short_ratios",
    "gyroscopic_precession",
    "long_plain_march",
    "lund_thomsen",
    "lund_thomsen_table",
    "ocvirk_all",
    "ocvirk_short_bearing",
    "petroff_friction",
    "raimondi_boyd",
    "raimondi_boyd_table",
    "rotating_load",
    "rotating_load_balance",
    "sleeve_squeeze_force",
    "squeeze_film_full",
    "squeeze_film_half",
    "work_balance",
]
