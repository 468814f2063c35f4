"""The crankshaft on mass-conserving (JFO) journal films: the film content as state.

Independent checks: mass conservation over a periodic orbit (what the feed supplies, the
sides leak), the steady JFO film under a constant load (which, fed at h_max, carries the
load where the Reynolds film does), and the Reynolds film wherever nothing ruptures.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from crankfilm import adapters, config
from crankfilm.dynamics import crankshaft as cs
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.dynamics.film_content import FilmCarry
from crankfilm.dynamics.journal import FilmOptions
from crankfilm.errors import InputError
from crankfilm.film.feed import Feed

STEPS = 90
PIN = np.tile([[-300.0, 100.0]], (STEPS, 1))  # a constant crank-pin load [N]


def _shaft(cavitation: str, unbalance: float, feed="hmax"):
    case = config.load_case(None, [f"numerics.steps_per_cycle={STEPS}",
                                   "numerics.bearing_grid=36x12"])
    sp = adapters.shaft_params(case, cavitation=cavitation)
    unb = tuple(dataclasses.replace(u, mass_radius=u.mass_radius * unbalance)
                for u in sp.unbalances)
    fd = feed if isinstance(feed, Feed) else Feed(feed)
    bearings = tuple(dataclasses.replace(b, feed=fd) for b in sp.bearings)
    return dataclasses.replace(sp, unbalances=unb, bearings=bearings)


def _run(cavitation: str, unbalance: float):
    return so.run_crankshaft(_shaft(cavitation, unbalance), PIN, steps=STEPS, tol=1e-5,
                             coarsen=False, max_cycles=16)


@pytest.fixture(scope="module")
def rotating():
    """Constant pin load plus 30 % of the baseline's rotating unbalance, both models."""
    return {cav: _run(cav, 0.3) for cav in ("reynolds", "jfo")}


def test_mass_conserving_shaft_orbit_supplies_what_its_sides_leak(rotating):
    """Over a periodic orbit the film content returns: mean feed flow = mean side flow."""
    run = rotating["jfo"]
    assert run.converged, run.result.message
    cyc = run.cycle
    assert cyc.theta_change < 1e-3  # θ periodic too, not only the mechanical state
    assert np.all(cyc.mean_cavitated > 0.2)  # the films do rupture and re-form
    rel = np.abs(cyc.mean_supply - cyc.mean_leakage) / cyc.mean_leakage
    assert np.all(rel < 1e-3), rel
    assert cyc.theta.shape == (STEPS, 2, 36, 13)
    assert np.all((cyc.theta >= 0.0) & (cyc.theta <= 1.0))


def test_reynolds_film_is_not_mass_conserving_on_the_same_orbit(rotating):
    """The contrast that makes JFO worth it: under the Reynolds condition the feed line
    takes oil out of the film on balance while the sides leak."""
    cyc = rotating["reynolds"].cycle
    assert np.all(cyc.mean_supply < 0.0) and np.all(cyc.mean_leakage > 0.0)


def test_mass_conserving_orbit_stays_near_the_reynolds_one_when_fed_at_hmax(rotating):
    """Fed at h_max with a mild rotating load the cavity barely reaches the re-formation
    side, so both conditions carry the load with the same orbit to 1e-3 C."""
    a, b = (rotating[c].cycle.eccentricity[:, :, 0, :] for c in ("reynolds", "jfo"))
    assert np.max(np.abs(a - b)) < 1e-3


def test_film_content_memory_fades_within_revolutions(rotating):
    """θ's part of the cycle map contracts: a flooded film (θ = 1 everywhere) started on
    the orbit returns to the orbit's content; the mechanical state stays on the orbit."""
    run = rotating["jfo"]
    sp = _shaft("jfo", 0.3)
    body = sp.body
    dt = 2.0 * np.pi / (sp.omega * STEPS)
    start = so.from_vector(body, run.result.orbit.state, dt)
    # The orbit's own content at the start, from one revolution with the carried θ.
    carry = (start, None)
    (_, warm), _, _, _ = cs.shaft_cycle(sp, PIN, carry)
    (_, on_orbit), _, _, _ = cs.shaft_cycle(sp, PIN, (start, warm))
    flooded = tuple(FilmCarry(w.solution, np.ones_like(w.theta)) for w in on_orbit)
    first = max(float(np.abs(f.theta - w.theta).max())
                for f, w in zip(flooded, on_orbit, strict=True))
    state, w1 = start, flooded
    changes = []
    for _ in range(2):
        (state, w1), _, _, _ = cs.shaft_cycle(sp, PIN, (dataclasses.replace(state, t=0.0), w1))
        changes.append(max(float(np.abs(a.theta - b.theta).max())
                           for a, b in zip(w1, on_orbit, strict=True)))
    assert first > 0.3  # a large perturbation of the content
    # Measured (benchmarks/jfo_dynamics_checks.py): 0.89 -> 0.027 after one revolution,
    # 2e-10 after two.
    assert changes[0] < 0.1 * first and changes[1] < 1e-4 * first, changes


def test_constant_load_under_jfo_settles_where_the_reynolds_film_does():
    """Without a rotating load the orbit is the equilibrium; the steady JFO film fed at
    h_max and the Reynolds one carry the load at the same position, and the content
    balance closes to the solver's tolerance."""
    runs = {cav: _run(cav, 0.0) for cav in ("reynolds", "jfo")}
    a, b = (runs[c].cycle.eccentricity[:, :, 0, :] for c in ("reynolds", "jfo"))
    assert runs["jfo"].converged
    assert np.max(np.abs(a - b)) < 1e-6
    cyc = runs["jfo"].cycle
    rel = np.abs(cyc.mean_supply - cyc.mean_leakage) / cyc.mean_leakage
    assert np.all(rel < 1e-6), rel


def test_jfo_steps_equal_reynolds_steps_where_nothing_ruptures():
    """A groove fed well above the film's suction keeps the films full: no rupture, so the
    mass-conserving step is the Reynolds step to the Newton tolerance."""
    feed = Feed("groove", angle=np.pi / 2, width=np.radians(30.0), pressure=3e7)
    out = {}
    for cav in ("reynolds", "jfo"):
        sp = _shaft(cav, 0.0, feed)
        state, warm = so.quasi_static_start(sp, PIN[-1]), None
        dt = 2.0 * np.pi / (sp.omega * STEPS)
        for i in range(10):
            state, o, warm = cs.step_crankshaft(sp, state, dt, PIN[i], warm)
        out[cav] = (state.q, o)
    (qa, oa), (qb, ob) = out["reynolds"], out["jfo"]
    assert np.all(ob.cavitated == 0.0)
    assert np.max(np.abs(oa.force - ob.force)) < 1e-6 * np.max(np.abs(oa.force))
    scale = 1.0 / np.sqrt(_shaft("jfo", 1.0, feed).body.metric)
    assert np.max(np.abs(qa - qb) / scale) < 1e-7


def test_jfo_needs_the_finite_model():
    with pytest.raises(InputError, match="cavitation"):
        FilmOptions(viscosity=5e-3, model="short", cavitation="jfo")


@pytest.mark.slow
def test_jfo_monodromy_with_the_content_equals_differences_of_whole_revolutions(rotating):
    """The tangent carries the film content through the revolution (θ's response to the
    state, and the loads' response to the content history); against central differences
    of whole revolutions from the same carried film fraction, within 1e-6 of the largest
    entry (measured 1.2e-8 by benchmarks/monodromy_check.py)."""
    sp = _shaft("jfo", 0.3)
    sp = dataclasses.replace(sp, films=dataclasses.replace(sp.films, newton_tol=1e-10))
    body = sp.body
    dt = 2.0 * np.pi / (sp.omega * STEPS)
    x0 = rotating["jfo"].result.orbit.state
    (_, warm0), *_ = cs.shaft_cycle(sp, PIN, (so.from_vector(body, x0, dt), None))
    sc = so.state_scale(body)

    def cycle(x, tangent=False):
        (st, _), _, _, mono = cs.shaft_cycle(sp, PIN, (so.from_vector(body, x, dt), warm0),
                                             tangent)
        end = so.to_vector(body, dataclasses.replace(st, t=0.0))
        return end, (None if mono is None else (mono * sc[None, :]) / sc[:, None])

    _, m = cycle(x0, True)
    h = 1e-5
    fd = np.column_stack([(cycle(x0 + e)[0] - cycle(x0 - e)[0]) / (2 * h)
                          for e in h * np.eye(x0.size)])
    assert np.abs(m - fd).max() < 1e-6 * np.abs(fd).max()


def test_film_content_moved_with_the_start_is_the_content_of_the_moved_revolution(rotating):
    """The content a Newton step carries to its next start (moved_content: θ + ∂θ/∂y dy
    from the revolution's tangent) against the content a revolution from the moved start
    ends with: a first-order prediction, so its error falls as the square of the move,
    and it is far closer than the unmoved content."""
    from crankfilm.dynamics.film_content import moved_content

    sp = _shaft("jfo", 0.3)
    sp = dataclasses.replace(sp, films=dataclasses.replace(sp.films, newton_tol=1e-10))
    body = sp.body
    dt = 2.0 * np.pi / (sp.omega * STEPS)
    x0 = rotating["jfo"].result.orbit.state
    sc = so.state_scale(body)
    (_, warm0), *_ = cs.shaft_cycle(sp, PIN, (so.from_vector(body, x0, dt), None))

    def end_content(x, tangent=False):
        return cs.shaft_cycle(sp, PIN, (so.from_vector(body, x, dt), warm0), tangent)[0][1]

    tangent_end = end_content(x0, True)
    assert all(c.dtheta is not None for c in tangent_end)
    direction = np.linspace(1.0, -1.0, x0.size)  # every component moves
    errors, plain = [], []
    for h in (4e-3, 2e-3, 1e-3):
        dx = h * direction
        actual = end_content(x0 + dx)
        predicted = moved_content(tangent_end, dx * sc)
        errors.append(max(float(np.abs(p.theta - a.theta).max())
                          for p, a in zip(predicted, actual, strict=True)))
        plain.append(max(float(np.abs(t.theta - a.theta).max())
                         for t, a in zip(tangent_end, actual, strict=True)))
    # Measured: errors 6.0e-4, 2.0e-4, 5.7e-5 against 5.9e-3, 3.0e-3, 1.5e-3 unmoved.
    assert plain[-1] > 1e-3  # the move does change the content
    assert errors[-1] < 0.1 * plain[-1], (errors, plain)
    # Second order: each halving of the move cuts the error to about a quarter (0.34,
    # 0.28: a node near the cavity's front changes side within the largest move).
    assert all(b < 0.4 * a for a, b in zip(errors[:-1], errors[1:], strict=True)), errors


def _ruptured_steps(n: int = 20):
    """(shaft, step, state, warm) after ``n`` JFO steps from the quasi-static start under
    the full unbalance: the films have ruptured."""
    sp = _shaft("jfo", 1.0)
    dt = 2.0 * np.pi / (sp.omega * STEPS)
    state, warm = so.quasi_static_start(sp, PIN[-1]), None
    for i in range(n):
        state, _, warm = cs.step_crankshaft(sp, state, dt, PIN[i], warm)
    return sp, dt, state, warm


def test_jfo_position_derivative_on_the_banded_split_equals_its_sparse_lu_twin():
    """The split solver's position derivative (banded factor, Woodbury correction) and
    the assembled sparse-LU one solve the same linear system on a ruptured step film."""
    from crankfilm.dynamics.shaft_tangent import local_state
    from crankfilm.film import jfo
    from crankfilm.film.bearing import _jfo_terms
    from crankfilm.film.journal import journal_position_fields, journal_problem
    from crankfilm.film.journal_jfo import couette_position_fields

    sp, dt, state, warm = _ruptured_steps()
    body, opt = sp.body, sp.films
    sup, film = body.supports[0], warm[0].solution
    st = local_state(sup, state.q, state.v)
    problem, _ = journal_problem(sup.bearing, opt.grid, st, sp.omega, opt.viscosity, "hmax")
    hist = None  # steady-form terms suffice: both methods take the same terms
    terms = _jfo_terms(sup.bearing, opt.grid, st, sp.omega, opt.viscosity, 0.0, hist)
    dgt, dga, _ = journal_position_fields(sup.bearing, opt.grid, st, sp.omega, opt.viscosity)
    # the case's default bearings are rough: their Couette coefficient depends on h
    dc = couette_position_fields(sup.bearing, opt.grid, sp.omega, opt.viscosity, state=st)
    assert film.cavitated.mean() > 0.2
    a = jfo.position_derivative(problem, terms, film, dgt, dga, dc, with_theta=True)
    b = jfo.position_derivative(problem, terms, film, dgt, dga, dc, with_theta=True,
                                method="lu")
    for x, y in zip(a, b, strict=True):
        assert np.abs(x - y).max() < 1e-10 * np.abs(y).max()


def test_coupled_run_under_jfo_feeds_each_bearing_what_it_leaks():
    """A converged coupled run (piston on its Reynolds film, bearings under JFO, fed by
    the baseline's grooves): per bearing the cycle-mean feed flow equals the cycle-mean
    side flow within 0.1 % (measured 1e-7 and 2e-5 at these numerics)."""
    from crankfilm.runs import simulate

    case = config.load_case(None, [
        "numerics.cavitation=jfo", "numerics.piston_cavitation=reynolds",
        "numerics.piston_grid=18x10", "numerics.bearing_grid=36x12",
        "numerics.steps_per_cycle=180"])
    s = simulate(case).summary
    assert s["converged"]
    assert s["stability"]["shaft_max_multiplier"] < 1.0
    for name in ("main_bearing", "sub_bearing"):
        b = s[name]
        assert b["cavitated_fraction"] > 0.2
        rel = abs(b["supply_cm3_per_h"] - b["leakage_cm3_per_h"]) / b["leakage_cm3_per_h"]
        assert rel < 1e-3, (name, rel)


def test_jfo_step_film_differentiated_on_its_own_solve_equals_a_fresh_build():
    """A JFO step's film keeps its problem, terms and factorised split: the tangent's
    position derivative, content responses and the film's flows on them equal those of
    a film rebuilt and refactorised at the same state (same arithmetic, to 1e-12)."""
    from crankfilm.dynamics.step import step
    from crankfilm.film.bearing import content_sensitivity, film_flows

    sp, dt, state, warm = _ruptured_steps()
    body, opt = sp.body, sp.films
    q_ext = sp.pin_load(PIN[20]) + sp.unbalance_load(sp.omega * (state.t + dt))
    _, res, _ = step(body, state, dt, q_ext, warm)
    sup, film, feed = body.supports[0], res.films[0], res.feeds[0]
    assert film.kept_build and film.solution.split is not None
    assert film.solution.cavitated.mean() > 0.2  # a ruptured film: the split matters
    fresh = dataclasses.replace(film, problem=None, terms=None,
                                solution=dataclasses.replace(film.solution, split=None))
    args = (sup.bearing, opt.grid, film.state, sp.omega, opt.viscosity)
    kept, built = (content_sensitivity(*args, f, feed) for f in (film, fresh))
    rhs = np.random.default_rng(3).standard_normal((2, *film.h.shape))
    pairs = [(kept.stiffness, built.stiffness), (kept.theta_position, built.theta_position),
             *zip(kept.response(rhs), built.response(rhs), strict=True),
             (np.array(film_flows(*args, film, "finite", feed)),
              np.array(film_flows(*args, fresh, "finite", feed)))]
    for a, b in pairs:
        assert np.abs(a - b).max() <= 1e-12 * np.abs(b).max()
