"""Exceptions that carry enough context to print one clear line to a user."""

from __future__ import annotations


class CrankfilmError(Exception):
    """Base class of every error crankfilm raises on purpose."""


class InputError(CrankfilmError, ValueError):
    """A user-supplied value is missing, malformed, of the wrong dimension or out of range.

    Parameters
    ----------
    field
        Name of the option or case field (``--eccentricity``, ``piston.clearance``).
    value
        The offending value as the user wrote it.
    why
        What is allowed, e.g. ``"must be in [0, 1)"``.
    """

    def __init__(self, field: str, value: object, why: str) -> None:
        self.field = field
        self.value = value
        self.why = why
        # One line, of bounded length: a pasted megabyte or a newline stays out of the message.
        shown = str(value)
        if not shown.isprintable():  # control characters shown escaped, never as line breaks
            shown = "".join(c if c.isprintable() else repr(c)[1:-1] for c in shown)
        if len(shown) > 240:
            shown = f"{shown[:237]}..."
        super().__init__(f"{field} = {shown}: {why}")


class SolverError(CrankfilmError, RuntimeError):
    """A numerical model failed (film collapse, no convergence) at a known place."""


class FilmCollapse(SolverError):
    """A film, or the asperities under it, cannot carry the load at a point of the cycle.

    The design point has no lubricated periodic orbit: a finding of the model (the
    clearance, oil or load is past what the film carries), not a failure of the solver.
    """


class ContactError(SolverError):
    """A journal position reached the bearing wall (h ≤ 0 somewhere): a solver state,
    not an input.

    Parameters
    ----------
    h_min
        The smallest film thickness of the position [m].
    where
        The film and, in the dynamics, the crank angle.
    """

    def __init__(self, h_min: float, where: str = "journal") -> None:
        self.h_min = h_min
        super().__init__(f"{where}: the journal touches the bearing (h_min = {h_min:.3g} m; "
                         "the eccentricity must stay below 1)")


class CaseError(CrankfilmError, ValueError):
    """A case file has one or more problems; all of them are listed, one per line.

    Parameters
    ----------
    problems
        Every problem found, each an :class:`InputError` naming ``section.field``.
    name
        Name of the case (file stem, or ``baseline``).
    """

    #: What the message's first line calls the thing that has the problems.
    kind = "case"

    def __init__(self, problems: list[InputError], name: str = "case") -> None:
        self.problems = list(problems)
        self.name = name
        n = len(self.problems)
        head = f"{self.kind} {name!r} has {n} problem{'s' if n != 1 else ''}:"
        super().__init__("\n".join([head, *(f"  {p}" for p in self.problems)]))
