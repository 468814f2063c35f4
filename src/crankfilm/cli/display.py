"""What the commands print besides their results' lines: one table layout, the rows and the
error line on an orbit search, progress bars.

Every table of numbers goes through :func:`print_table` (rich, on stdout); the progress
bars (rich, on stderr) show only on a terminal.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from contextlib import contextmanager
from typing import Any

#: One row of a summary table: (label, key in the summary, format spec, unit).
RowSpec = tuple[str, str, str, str]


def summary_rows(values: Mapping[str, Any], spec: Iterable[RowSpec]) -> list[tuple[str, str, str]]:
    """The rows ``(label, formatted value, unit)`` of ``values`` that ``spec`` lists; a value
    that is None (not defined for this run, e.g. h/σ of smooth surfaces) has no row."""
    return [(label, format(values[key], fmt), unit) for label, key, fmt, unit in spec
            if values.get(key) is not None]


def stability_rows(part: str, stability: Mapping[str, Any],
                   search: Mapping[str, Any]) -> list[tuple[str, str, str]]:
    """The rows on ``part``'s orbit (``"piston"``, ``"shaft"``) from a summary's
    ``stability`` and ``orbit_search`` sections: its largest Floquet multiplier, or, for a
    search that gave up, ``no attracting orbit within N revolutions``, the largest
    multiplier of its last Newton matrix (if it had one) and its smallest residual."""
    lam = stability.get(f"{part}_max_multiplier")
    if search.get(f"{part}_converged") is None:  # not computed (only the piston ran)
        return []
    if search[f"{part}_converged"]:
        return [(f"{part}: largest Floquet multiplier |λ|", f"{lam:.4f}", "< 1: attracts")]
    rows = [(f"{part}: attracting orbit", "none", search[f"{part}_verdict"])]
    if lam is not None:
        rows.append((f"{part}: largest |λ| of the last Newton matrix", f"{lam:.4f}",
                     "not an orbit's"))
    res = search.get(f"{part}_residual")
    if res is not None:
        rows.append((f"{part}: smallest cycle-map residual", f"{res:.3g}", "scaled"))
    return rows


def no_orbit_error(search: Mapping[str, Any], note: str):
    """The :class:`~crankfilm.errors.SolverError` a command ends with when a part found no
    attracting orbit: ``piston: no attracting orbit within N revolutions (how the search
    went); NOTE`` (the CLI's one error line, exit status 2)."""
    from crankfilm.errors import SolverError

    parts = [f"{p}: {search[f'{p}_verdict']} ({search[f'{p}_search']})"
             for p in ("piston", "shaft") if search.get(f"{p}_converged") is False]
    return SolverError(f"{'; '.join(parts)}; {note}")


def print_table(title: str, rows: Sequence[Sequence[str]],
                header: Sequence[str] | None = ("quantity", "value", "unit")) -> None:
    """Print ``rows`` as a rich table; with ``header``, its columns' names (the values right
    aligned), without it a plain two-column list."""
    from rich.console import Console
    from rich.table import Table

    t = Table(title=title, show_header=header is not None)
    for i, name in enumerate(header or [""] * len(rows[0])):
        t.add_column(name, justify="right" if header is not None and i == 1 else "left")
    for r in rows:
        t.add_row(*r)
    Console().print(t)


@contextmanager
def cycle_progress(label: str, max_cycles: int, tol: float, enabled: bool = True):
    """Yield ``on_cycle(cycle, change)`` that advances a rich progress bar over cycles."""
    if not enabled:
        yield lambda cycle, change: None
        return
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(TextColumn("{task.description}"), BarColumn(),
                  TextColumn("revolution {task.completed:.0f}"),
                  TextColumn("{task.fields[change]}"), TimeElapsedColumn(),
                  console=Console(stderr=True), transient=False) as bar:
        task = bar.add_task(label, total=max_cycles, change="")

        def on_cycle(cycle: int, change: float) -> None:
            text = "" if change == float("inf") else f"cycle-map residual {change:.2e}"
            bar.update(task, completed=cycle, change=text)

        yield on_cycle


@contextmanager
def sweep_progress(label: str, enabled: bool = True):
    """Yield ``progress(done, total, outcome)`` for :func:`crankfilm.studies.sweeps.run_sweep`.

    A rich bar on stderr counting finished cases, with the ok / failed counts.
    """
    if not enabled:
        yield lambda done, total, outcome: None
        return
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    counts = {"ok": 0, "failed": 0}
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                  TextColumn("cases  ok {task.fields[ok]}  failed {task.fields[failed]}"),
                  TimeElapsedColumn(), TimeRemainingColumn(),
                  console=Console(stderr=True), transient=False) as bar:
        task = bar.add_task(label, total=None, ok=0, failed=0)

        def progress(done: int, total: int, outcome) -> None:
            if outcome is not None:
                counts[outcome.status] = counts.get(outcome.status, 0) + 1
            bar.update(task, total=total, completed=done, **counts)

        yield progress


@contextmanager
def runs_progress(enabled: bool = True):
    """Yield ``progress(done, total)`` counting finished runs on a rich bar (or None)."""
    if not enabled:
        yield None
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    with Progress("runs", BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  console=Console(stderr=True)) as bar:
        task = bar.add_task("runs", total=None)

        def progress(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        yield progress
