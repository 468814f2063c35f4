"""Marching to a periodic orbit whose film content settles slowly (JFO), accelerated.

Newton shooting carries the film fraction θ from one revolution to the next rather than
solving for it (:mod:`crankfilm.dynamics.shaft_orbit`). Where the content settles within
a revolution or two (a film fed along a groove or the h_max line) that costs nothing. Fed
only through small holes in the journal, the coupled content and journal motion settle
slowly (about 0.8 per revolution on the baseline shaft): each Newton revolution then sees
another map, and its residual stops at the drift.

Marching is what the compressor does, and its fixed point is the orbit sought; Anderson
acceleration (Walker & Ni, SIAM J. Numer. Anal. 49, 2011) of the march over the whole
carried state (the shooting vector, θ and θ one step earlier) turns its linear rate into
a few revolutions' worth.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from crankfilm.dynamics.film_content import FilmCarry
from crankfilm.dynamics.shooting import attracting_orbit
from crankfilm.dynamics.shooting_result import ShootingResult

__all__ = ["CarriedContent", "ContentDrift", "DriftWatch", "MarchResult", "anderson_march",
           "content_round", "shoot_after_march"]

#: Revolutions the acceleration remembers.
MEMORY = 5


class CarriedContent:
    """The film content a cycle map carries between revolutions, read and written as one
    vector (θ, then θ one step earlier, of every film).

    Parameters
    ----------
    ref : list
        A one-element list holding the cycle map's carry: a tuple of
        :class:`~crankfilm.dynamics.film_content.FilmCarry` (or None before the first
        revolution).
    """

    def __init__(self, ref: list) -> None:
        self.ref = ref

    def get(self) -> np.ndarray | None:
        """θ and θ one step earlier of every film [-], flattened; None with no content."""
        carry = self.ref[0]
        if not carry or not all(isinstance(c, FilmCarry) for c in carry):
            return None
        return np.concatenate([np.r_[c.theta.ravel(), _prev(c).ravel()] for c in carry])

    def set(self, v: np.ndarray) -> None:
        """Replace the content by ``v`` (as :meth:`get` orders it), clipped to [0, 1]."""
        out, k = [], 0
        for c in self.ref[0]:
            n = c.theta.size
            th = np.clip(v[k:k + n], 0.0, 1.0).reshape(c.theta.shape)
            prev = np.clip(v[k + n:k + 2 * n], 0.0, 1.0).reshape(c.theta.shape)
            out.append(FilmCarry(c.solution, th, prev))
            k += 2 * n
        self.ref[0] = tuple(out)


class ContentDrift(Exception):
    """Newton's residual falls only linearly: the carried film content is still settling."""


#: Newton revolutions in a row whose residual falls by less than ``DRIFT_RATIO`` that mark
#: a drifting content (Newton on a smooth map converges quadratically; with a content
#: that settles within a revolution, by a few hundredths per revolution).
DRIFT_RUN, DRIFT_RATIO = 3, 0.5


class DriftWatch:
    """A cycle map that remembers its best revolution and stops Newton shooting
    (:class:`ContentDrift`) once its residual falls by less than ``DRIFT_RATIO`` over
    ``DRIFT_RUN`` revolutions with the tangent in a row."""

    def __init__(self, cycle: Callable) -> None:
        self.cycle = cycle
        self.best = None
        self.count = 0
        self._newton: list[float] = []

    def __call__(self, x: np.ndarray, tangent: bool):
        ev = self.cycle(x, tangent)
        self.count += 1
        if self.best is None or ev.residual < self.best.residual:
            self.best = ev
        if tangent:
            r = self._newton
            r.append(ev.residual)
            if len(r) > DRIFT_RUN and all(b > DRIFT_RATIO * a for a, b in
                                          zip(r[-DRIFT_RUN - 1:-1], r[-DRIFT_RUN:], strict=True)):
                raise ContentDrift(f"{r[-1] / r[-2]:.2f}")
        return ev

    def stopped(self, drift: ContentDrift) -> ShootingResult:
        """The search's result when :class:`ContentDrift` stopped it."""
        return ShootingResult(None, (), self.count, False, self.best.residual, (
            f"Newton's residual fell only by about {drift} per revolution (the film "
            "content still settling)"))


def _prev(c: FilmCarry) -> np.ndarray:
    return c.theta if c.theta_prev is None else c.theta_prev


@dataclass(frozen=True)
class MarchResult:
    """Where an accelerated march ended.

    Attributes
    ----------
    state : ndarray
        Shooting vector at the start of the last revolution's successor (its end).
    revolutions : int
        Revolutions marched.
    converged : bool
        True when a revolution repeated its state and its content within the tolerance.
    residual : float
        The last revolution's largest change, state or content [scaled units, -].
    """

    state: np.ndarray
    revolutions: int
    converged: bool
    residual: float


def anderson_march(cycle: Callable, content: CarriedContent, x0: np.ndarray, tol: float,
                   budget: int, progress: Callable[[int, float], None] | None = None,
                   memory: int = MEMORY) -> MarchResult:
    """Revolutions from ``x0`` with the carried content, Anderson-accelerated, until one
    repeats its state (scaled) and its film content within ``tol``.

    Parameters
    ----------
    cycle
        ``(x, tangent) -> CycleEval``, the cycle map that carries ``content``.
    content
        The map's carried content.
    x0
        Start vector [scaled units].
    tol
        Largest change of a component over the revolution that counts as repeating.
    budget
        Revolutions allowed.
    progress
        Called with (revolutions so far, residual) after each revolution.
    memory
        Past revolutions the least-squares mixing uses.
    """
    n = x0.size
    z = np.r_[x0, content.get()]
    zs: list[np.ndarray] = []
    fs: list[np.ndarray] = []
    res = np.inf
    for k in range(1, budget + 1):
        content.set(z[n:])
        ev = cycle(z[:n], False)
        g = np.r_[ev.end, content.get()]
        f = g - z
        res = float(np.max(np.abs(f)))
        if progress is not None:
            progress(k, res)
        if res <= tol:
            return MarchResult(ev.end, k, True, res)
        zs.append(z)
        fs.append(f)
        del zs[:-memory - 1], fs[:-memory - 1]
        z = _mixed(zs, fs, g)
    return MarchResult(z[:n], budget, False, res)


def _mixed(zs: list[np.ndarray], fs: list[np.ndarray], g: np.ndarray) -> np.ndarray:
    """The Anderson update from the remembered iterates ``zs`` and residuals ``fs``."""
    if len(fs) < 2:
        return g
    d_f = np.column_stack([b - a for a, b in zip(fs[:-1], fs[1:], strict=True)])
    d_g = np.column_stack([(zb + fb) - (za + fa) for za, zb, fa, fb
                           in zip(zs[:-1], zs[1:], fs[:-1], fs[1:], strict=True)])
    gamma = np.linalg.lstsq(d_f, fs[-1], rcond=None)[0]
    return g - d_g @ gamma


def shoot_after_march(cycle: Callable, content: CarriedContent, x0: np.ndarray,
                      failed: ShootingResult, tol: float, budget: int,
                      progress: Callable[[int, float], None] | None = None) -> ShootingResult:
    """After Newton shooting ``failed`` on a drifting film content: :func:`anderson_march`
    from ``x0`` until state and content repeat, then Newton from there (one revolution
    with the tangent when the march has settled: the orbit and its multipliers).

    Returns the search's result, its revolutions counted from the start of ``failed``.
    """
    done = failed.cycles

    def counted(k: int, r: float) -> None:
        if progress is not None:
            progress(done + k, r)

    march = anderson_march(cycle, content, x0, tol, max(budget - 1, 0), counted)
    used = done + march.revolutions
    if not march.converged:
        return dataclasses.replace(failed, cycles=used, message=(
            f"{failed.message}; then {march.revolutions} accelerated revolutions left the "
            f"state or the film content changing by {march.residual:.3g}"))
    result = attracting_orbit(cycle, march.state, tol=tol, max_total=budget - march.revolutions,
                              on_cycle=lambda k, r: counted(march.revolutions + k, r),
                              max_step=1.0)
    return dataclasses.replace(result, cycles=used + result.cycles, message=(
        f"{result.message}, after Newton stalled on the drifting film content and "
        f"{march.revolutions} accelerated revolutions settled it"))


def content_round(cycle: Callable, result: ShootingResult, tol: float, budget: int,
                  progress: Callable[[int, float], None] | None = None) -> ShootingResult:
    """One more revolution from a converged orbit's start, the film content carried on,
    for θ to settle (its change over the orbit's revolution was above ``tol``).

    The revolution starts where the orbit's did, with a content that differs from that
    revolution's by its θ change: it runs without the tangent, and Newton's correction is
    taken with the orbit's monodromy. Within ``tol``, the orbit is this revolution with
    that monodromy and its multipliers (the same start; the content moved them by far
    less than they are reported to). Otherwise Newton shooting goes on, with the
    tangent, from the corrected start.

    Returns the round's result, its revolutions counted from its start.
    """
    orbit = result.orbit
    m = orbit.cycle.monodromy
    ev = cycle(orbit.state, False)
    if progress is not None:
        progress(1, ev.residual)
    dx = np.linalg.solve(m - np.eye(m.shape[0]), ev.start - ev.end)
    if float(np.max(np.abs(dx))) < tol:
        ev = dataclasses.replace(ev, monodromy=m)
        return dataclasses.replace(result, cycles=1, residual=ev.residual, last_monodromy=m,
                                   orbit=dataclasses.replace(orbit, cycle=ev, correction=dx))
    again = attracting_orbit(cycle, ev.start + dx, tol=tol, max_total=budget - 1,
                             on_cycle=lambda k, r: progress(1 + k, r) if progress else None,
                             max_step=1.0)
    return dataclasses.replace(again, cycles=again.cycles + 1)
