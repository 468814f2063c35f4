"""The sweep specification: a sweep file validated whole, and every case it resolves to.

A sweep file (TOML) names a base case, the fields to vary and the bearing models::

    base = "baseline"                      # or a case file, relative to the sweep file
    bearing_models = ["finite", "short"]   # optional; default: the base case's model
    [vary]                                 # full factorial grid, in file order
    "main_bearing.clearance" = ["7 um", "11 um", "13 um"]
    "oil.viscosity" = ["3 mPa*s", "5 mPa*s"]
    [vary_together]                        # optional: equal-length lists, zipped, one
    "piston.mass" = ["24.5 g", "35 g"]     # more factor of the grid (scale parts together)
    "rod.mass" = ["21 g", "30 g"]
    [set]                                  # optional fixed overrides for every case
    "piston.clearance" = "4 um"

:func:`load_sweep` validates the whole sweep before any work, in three passes, and lists
every problem found, one line each (``field = value: why``):

1. the file's shape (:class:`crankfilm.studies.schema.SweepFile`, a pydantic model): its
   keys, the base, the models, each ``[vary]`` list and each table;
2. every ``[vary]`` and ``[set]`` entry on its own: a case field? a valid value for it?
3. every resulting case as it will run, through :func:`crankfilm.config.load_case`
   (the rules that tie fields together; a problem shared by several cases is listed once,
   naming them).

Paths in ``base``, ``[vary]`` and ``[set]`` are relative to the sweep file. Case ids are
``c<grid point>-<model>``, e.g. ``c003-finite``: the grid point counts the ``[vary]``
combinations in file order (last field fastest), so ``c003-finite`` and ``c003-short``
are the same physics under the two bearing models.
"""

from __future__ import annotations

import itertools
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from crankfilm.config import BASELINE_NAME, Case, load_case
from crankfilm.constants import BEARING_MODELS
from crankfilm.errors import CaseError, CrankfilmError, InputError
from crankfilm.studies.fields import field_value, key_problem, mass_names, override
from crankfilm.studies.schema import SweepFile, is_scalar, overlaps, raw_tables, read_shape

__all__ = ["SweepCase", "SweepError", "SweepSpec", "load_sweep", "parse_sweep"]

#: Most per-case problems listed when many grid points are invalid.
MAX_LISTED = 20


class SweepError(CaseError):
    """A sweep file has several problems; all of them are listed, one per line.

    Parameters
    ----------
    problems
        Every problem, each an :class:`InputError` naming the sweep key
        (``vary.main_bearing.clearance``, ``set.piston.clearance``, ``bearing_models``,
        ``case c003-finite: rod.length``).
    name
        The sweep file's name.
    """

    kind = "sweep"


@dataclass(frozen=True)
class SweepCase:
    """One case of a sweep: a grid point under one bearing model.

    Attributes
    ----------
    case_id : str
        Stable, readable id, e.g. ``c003-finite`` (also the record's directory name).
    point : int
        Index of the grid point (combination of ``[vary]`` values), from 0.
    bearing_model : str
        ``"finite"`` or ``"short"``.
    varied : tuple of (str, object)
        Each varied field's dotted name and its value as the model uses it: SI float,
        int, or text (grids as ``"36x20"``).
    overrides : tuple of str
        The ``section.field=value`` texts applied to the base case: ``[set]``, then the
        grid point's ``[vary]`` values, then ``numerics.bearing_model``.
    case : Case
        The resolved, validated case.
    """

    case_id: str
    point: int
    bearing_model: str
    varied: tuple[tuple[str, Any], ...]
    overrides: tuple[str, ...]
    case: Case


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: the base case, the grid and every resolved case.

    Attributes
    ----------
    name : str
        The sweep file's stem (``"sweep"`` when parsed from a mapping).
    base : str
        ``"baseline"`` or the case file as written in the sweep file.
    base_path : Path or None
        The base case file, resolved (None for the baseline).
    bearing_models : tuple of str
        Models every grid point runs under, in file order.
    vary : tuple of (str, tuple)
        Varied fields and their values as written, in file order (``[vary]``, then
        ``[vary_together]``).
    fixed : tuple of (str, object)
        The ``[set]`` overrides as written.
    cases : tuple of SweepCase
        Every case, grid point by grid point, models innermost.
    """

    name: str
    base: str
    base_path: Path | None
    bearing_models: tuple[str, ...]
    vary: tuple[tuple[str, tuple[Any, ...]], ...]
    fixed: tuple[tuple[str, Any], ...]
    cases: tuple[SweepCase, ...]

    @property
    def varied_fields(self) -> tuple[str, ...]:
        """Dotted names of the varied fields, in file order."""
        return tuple(k for k, _ in self.vary)


# --------------------------------------------------------------------------------------
# pass 2: each entry on its own


def _problems_of(exc: CrankfilmError) -> list[InputError]:
    if isinstance(exc, CaseError):
        return list(exc.problems)
    if isinstance(exc, InputError):
        return [exc]
    return [InputError("case", "?", str(exc))]


def _probe(base_path: Path | None, overrides: list[str]) -> tuple[Case | None, list[InputError]]:
    try:
        return load_case(base_path, overrides), []
    except (CaseError, InputError) as exc:
        return None, _problems_of(exc)


def _own(prefix: str, key: str, value: Any, found: list[InputError]) -> list[InputError]:
    """The problems of a case that are about the field ``key`` itself, as sweep problems.

    Problems of other fields may be settled by other entries of the sweep; they are
    judged once every case is assembled.
    """
    own = [InputError(f"{prefix}.{key}", value, p.why) for p in found if p.field == key]
    # a place within the field (main_bearing.feeds[1].width): named, with its own value
    # and the entry it is in (one of several in [vary])
    return own + [InputError(f"{prefix}.{p.field}", p.value, p.why + (
        f" (in {value!r})" if str(value) != str(p.value) else "")) for p in found
        if p.field.startswith(f"{key}[")]


def _resolve_base(base: str | None, base_dir: Path | None,
                  problems: list[InputError]) -> tuple[str, Path | None, bool]:
    """(base text, base path or None, whether it was found)."""
    if base is None or base == BASELINE_NAME:
        return BASELINE_NAME, None, True
    p = Path(base).expanduser()
    if not p.is_absolute() and base_dir is not None:
        p = base_dir / p
    try:
        is_file = p.is_file()
    except OSError:  # a name too long for the file system
        is_file = False
    if not is_file:
        problems.append(InputError("base", base, f'no such case file ({p}); use "{BASELINE_NAME}" '
                                   "or a path relative to the sweep file"))
        return base, None, False
    return base, p.resolve(), True


def _key_first(problems: list[InputError], tables: dict[str, dict],
               masses: list[str]) -> list[InputError]:
    """Shape problems of entries whose key is no case field: the key is the problem."""
    out = []
    for p in problems:
        section, _, key = p.field.partition(".")
        why = key_problem(key, masses) if key in tables.get(section, {}) else None
        out.append(p if why is None else InputError(p.field, tables[section][key], why))
    return out


@dataclass
class _Entries:
    """The entries of a sweep that are sound on their own."""

    fixed: list[tuple[str, Any]]
    vary: list[tuple[str, tuple[Any, ...]]]
    together: list[tuple[str, tuple[Any, ...]]]
    set_texts: list[str]


def _entries(shape: SweepFile, base_path: Path | None, base_dir: Path | None,
             masses: list[str], problems: list[InputError]) -> _Entries:
    """Each ``[set]``, ``[vary]`` and ``[vary_together]`` entry judged on its own."""
    out = _Entries([], [], [], [])
    for key, value in shape.fixed.items():
        if (why := key_problem(key, masses)) is not None:
            problems.append(InputError(f"set.{key}", value, why))
        elif not is_scalar(value):
            problems.append(InputError(f"set.{key}", value, "must be one value: text with "
                                       'a unit ("4 um") or a number'))
        else:
            problems += _own("set", key, value,
                             _probe(base_path, [override(key, value, base_dir)])[1])
            out.fixed.append((key, value))
    out.set_texts = [override(k, v, base_dir) for k, v in out.fixed]
    for section, table, into in (("vary", shape.vary, out.vary),
                                 ("vary_together", shape.vary_together, out.together)):
        for key, values in table.items():
            if (why := key_problem(key, masses)) is not None:
                problems.append(InputError(f"{section}.{key}", list(values), why))
                continue
            for v in values:
                found = _probe(base_path, [*out.set_texts, override(key, v, base_dir)])[1]
                problems += _own(section, key, v, found)
            into.append((key, values))
    if len({len(v) for _, v in out.together}) > 1:
        problems.append(InputError("vary_together", {k: len(v) for k, v in out.together},
                                   "every list in [vary_together] must have the same length"))
    return out


# --------------------------------------------------------------------------------------
# pass 3: every case as it will run


def _grouped(failures: list[tuple[str, str, list[InputError]]],
             n_cases: int) -> list[InputError]:
    """Per-case problems, each distinct one once, naming the cases it concerns."""
    groups: dict[tuple[str, str, str], list[tuple[str, str]]] = {}
    for case_id, shown, problems in failures:
        for p in problems:
            groups.setdefault((p.field, str(p.value), p.why), []).append((case_id, shown))
    out = []
    for (field, value, why), where in groups.items():
        if len(where) == n_cases and n_cases > 1:
            head = "every case"
        elif len(where) == 1:
            head = f"case {where[0][0]}" + (f" ({where[0][1]})" if where[0][1] else "")
        else:
            ids = ", ".join(w[0] for w in where[:3])
            more = f" and {len(where) - 3} more" if len(where) > 3 else ""
            head = f"cases {ids}{more}"
        out.append(InputError(f"{head}: {field}", value, why))
    if len(out) > MAX_LISTED:
        out = [*out[:MAX_LISTED],
               InputError("...", f"{len(out) - MAX_LISTED} more", "problems of the same kind")]
    return out


def _points(e: _Entries, n_models: int) -> list[tuple[Any, ...]]:
    """Every grid point: the ``[vary]`` factors, then ``[vary_together]`` as one more."""
    factors = [vals for _, vals in e.vary]
    if e.together:
        factors.append(tuple(zip(*(vals for _, vals in e.together), strict=True)))
    # Counted before anything is built: a 10^6-case grid would take hours just to validate.
    from crankfilm.config.limits import sweep_size_problem

    if (p := sweep_size_problem(math.prod(len(f) for f in factors) * n_models)) is not None:
        raise p
    n_plain = len(e.vary)
    return [(*combo[:n_plain], *(combo[n_plain] if e.together else ()))
            for combo in itertools.product(*factors)]


def _cases(e: _Entries, points: list[tuple[Any, ...]], models: tuple[str, ...],
           base_path: Path | None, base_dir: Path | None) -> tuple[list[SweepCase],
                                                                   list[InputError]]:
    """Every case of the grid resolved, and the problems of those that do not resolve."""
    vary = [*e.vary, *e.together]
    width = max(3, len(str(len(points) - 1)))
    cases: list[SweepCase] = []
    failures: list[tuple[str, str, list[InputError]]] = []
    for i, combo in enumerate(points):
        texts = [override(k, v, base_dir) for (k, _), v in zip(vary, combo, strict=True)]
        for model in models:
            case_id = f"c{i:0{width}d}-{model}"
            overrides = (*e.set_texts, *texts, f"numerics.bearing_model={model}")
            case, bad = _probe(base_path, list(overrides))
            if case is None:
                shown = ", ".join(f"{k} = {v}" for (k, _), v in zip(vary, combo, strict=True))
                failures.append((case_id, shown, bad))
                continue
            varied = tuple((k, field_value(case, k)) for k, _ in vary)
            cases.append(SweepCase(case_id, i, model, varied, overrides, case))
    return cases, _grouped(failures, len(points) * len(models))


def _same_values(e: _Entries, points: list[tuple[Any, ...]],
                 cases: list[SweepCase]) -> list[InputError]:
    """Two spellings of one value ("11 um", "0.011 mm") would run the same case twice."""
    problems = []
    for j, (key, _) in enumerate(e.vary):
        seen: dict[Any, Any] = {}
        for c in cases:
            text, si = points[c.point][j], c.varied[j][1]
            if si in seen and seen[si] != text:
                problems.append(InputError(f"vary.{key}", text, f"same value as {seen[si]!r}; "
                                           "each value may appear once"))
                break
            seen.setdefault(si, text)
    return problems


def _raise(problems: list[InputError], name: str) -> None:
    if len(problems) == 1:
        raise problems[0]
    raise SweepError(problems, name)


def parse_sweep(raw: Mapping[str, Any], base_dir: Path | None = None,
                name: str = "sweep") -> SweepSpec:
    """Validate a sweep given as a mapping (the parsed TOML) and resolve all its cases.

    Parameters
    ----------
    raw
        ``{"base": ..., "bearing_models": [...], "vary": {...}, "set": {...}}``.
    base_dir
        Directory a relative ``base`` path is taken from (the sweep file's).
    name
        Name used in messages and in ``sweep.nc``.

    Raises
    ------
    InputError
        If there is exactly one problem (one line).
    SweepError
        Listing every problem, if there are several.
    """
    shape, problems, base_ok = read_shape(raw)
    tables = raw_tables(raw)
    n_shape = len(problems)
    base, base_path, found = _resolve_base(shape.base, base_dir, problems)
    problems += overlaps(tables)
    masses = mass_names(base_path, problems) if base_ok and found else None
    e = _Entries([], [], [], [])
    if masses is not None:
        problems[:n_shape] = _key_first(problems[:n_shape], tables, masses)
        e = _entries(shape, base_path, base_dir, masses, problems)
    if problems:
        _raise(problems, name)
    models = shape.bearing_models
    if models is None:  # the base case's own model, with [set] applied where it can be
        probe = _probe(base_path, e.set_texts)[0] or _probe(base_path, [])[0]
        models = (probe.numerics.bearing_model if probe is not None else BEARING_MODELS[0],)
    points = _points(e, len(models))
    cases, problems = _cases(e, points, models, base_path, base_dir)
    problems += _same_values(e, points, cases)
    if problems:
        _raise(problems, name)
    return SweepSpec(name, base, base_path, models, (*e.vary, *e.together), tuple(e.fixed),
                     tuple(cases))


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and fully validate a sweep file; every case is resolved before any work.

    A relative ``base`` is taken relative to the file.

    Raises
    ------
    InputError
        If the file is missing or not TOML, or has exactly one problem.
    SweepError
        Listing every problem, if there are several.
    """
    from crankfilm.textfiles import read_text

    p = Path(path)
    text = read_text(p, "SWEEP", "sweep file")
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError("SWEEP", str(path), f"not valid TOML: {exc}") from None
    except RecursionError:  # tomllib recurses once per level of nesting
        raise InputError("SWEEP", str(path), "not valid TOML for a sweep: nested too deeply"
                         ) from None
    return parse_sweep(raw, p.resolve().parent, p.stem)
