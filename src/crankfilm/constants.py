"""Option vocabularies and defaults, each written once.

A leaf module: it imports nothing from crankfilm. The case schema, the solvers, the
sweeps and the command line all take their choices and defaults from here.
"""

from __future__ import annotations

from typing import Literal

#: Journal-bearing film models: the 2-D finite Reynolds film, or the short-bearing
#: (Ocvirk) approximation.
BEARING_MODELS: tuple[str, ...] = ("finite", "short")
BearingModel = Literal["finite", "short"]

#: Cavitation conditions of the films: the Reynolds (Swift–Stieber) condition p ≥ 0, the
#: Gümbel (half-Sommerfeld) one, or the mass-conserving JFO (Elrod–Adams) condition, whose
#: film fraction θ is part of the dynamic state.
CAVITATION_MODELS: tuple[str, ...] = ("reynolds", "gumbel", "jfo")
#: The steady films take the same conditions (kept as a name of its own for the CLI).
STEADY_CAVITATION_MODELS: tuple[str, ...] = CAVITATION_MODELS

#: Oil feeds of a journal film: none, a supply line at the largest film, or an axial
#: groove fixed in the bearing.
FEEDS: tuple[str, ...] = ("none", "hmax", "groove")
#: The feeds the dynamics take: all of them (a groove is fixed in the bearing frame, in
#: which the dynamics solve the films).
DYNAMIC_FEEDS: tuple[str, ...] = FEEDS

#: Cylinder-pressure models: polytropic compression and expansion, real gas along the
#: isentrope (CoolProp), or a measured p–φ table.
GAS_MODELS: tuple[str, ...] = ("polytropic", "real-gas", "table")

#: Time-integration schemes of the journal dynamics.
SCHEMES: tuple[str, ...] = ("bdf2", "euler")
#: Journal-film stiffness used by the step predictor: from the rotating film, or none.
STIFFNESS_MODELS: tuple[str, ...] = ("rotating", "none")

#: h_min / C at or below which a film counts as collapsed (metal contact) [-].
COLLAPSE_FRACTION: float = 0.02

#: Default journal-film grid: circumferential nodes x axial intervals.
BEARING_GRID: tuple[int, int] = (72, 24)
#: Default piston skirt-film grid: circumferential nodes x axial intervals.
PISTON_GRID: tuple[int, int] = (36, 20)
#: Default time steps per revolution.
STEPS_PER_CYCLE: int = 360

#: Largest radial clearance of any film, as a fraction of its radius: C / R ≤ this [-].
MAX_CLEARANCE_RATIO: float = 0.01

#: Sliding speed below which asperity (boundary) friction is regularised,
#: μ_b p_c tanh(u / u_s) [m/s]: small beside the piston's mean speed (a few m/s), so the
#: friction reverses within about a degree of crank angle at the dead centres.
BOUNDARY_SLIP_SPEED: float = 0.01
#: Peklenik numbers γ the Patir–Cheng flow-factor tables cover [-].
PATTERN_RATIO_RANGE: tuple[float, float] = (1.0 / 9.0, 9.0)

#: Deepest the nominal gap of rough surfaces may close, as h/σ [-]. Where the film
#: parameter H = h/σ falls below 0 the mean planes of the two surfaces have passed each
#: other and the asperities alone carry the load (Greenwood–Tripp is defined there); below
#: -3 they would be pressed through by more than three roughness heights, beyond what an
#: asperity model describes, and the step fails naming the crank angle.
MIN_FILM_PARAMETER: float = -3.0
