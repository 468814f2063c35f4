"""Parameter sweeps: a grid of cases run in parallel, every finished case kept on disk.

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

:func:`load_sweep` validates the whole sweep before any work, in two passes: first the
file's keys and every ``[vary]`` and ``[set]`` entry on its own (a case field? a valid value
for it?), then every resulting case as it will run, through
:func:`crankfilm.config.load_case` (the rules that tie fields together; a problem shared by
several cases is listed once, naming them). Paths in ``base``, ``[vary]`` and ``[set]`` are
relative to the sweep file. :func:`run_sweep` then runs a *job* per case on a
``concurrent.futures`` executor (local worker processes, or a Dask cluster through
``distributed.Client.get_executor()``) and writes each case as soon as it finishes.

On-disk layout of the output directory ``DIR``::

    DIR/cases/<case_id>/summary.json   the job's summary + case_id, status, error,
                                       overrides, varied (SI), sweep_key, job
    DIR/cases/<case_id>/result.nc      the job's dataset (ok cases only); its SHA-256 is
                                       in summary.json (result_sha256)
    DIR/cases/<case_id>/interrupted.json  a case a stopped sweep did not finish
    DIR/.sweep.lock                    held (flock) while a sweep runs into DIR
    DIR/sweep.csv                      one row per case (ok and failed)
    DIR/sweep.nc                       every case along a ``case`` dimension

Rules
-----
Case ids
    ``c<grid point>-<model>``, e.g. ``c003-finite``: the grid point counts the
    ``[vary]`` combinations in file order (last field fastest), so ``c003-finite`` and
    ``c003-short`` are the same physics under the two bearing models.
Resume
    Each record stores ``sweep_key``, a hash of the job, the crankfilm version, the fully
    resolved case (every field in SI, so an edited ``[vary]``, ``[set]`` or base case
    file all count) and the contents of the files the case reads (``gas.table``).
    A case is skipped when its record has the current key and is ``ok`` with its
    ``result.nc`` present, or is ``failed`` by its own job (a deterministic failure such
    as a film collapse would only fail again) unless ``retry_failed`` is set. A failure of
    the machinery rather than the job (a worker process died, the cluster lost the task)
    is recorded too, marked ``transient``, and always retried. A record that does not
    parse, or whose ``result.nc`` does not match its digest (a truncated file), is
    recomputed. Records of cases no longer in the sweep are left alone and ignored.
Faults
    One sweep at a time per directory (:func:`crankfilm.studies.faults.sweep_lock`).
    SIGINT and SIGTERM stop the local workers and mark each unfinished case with
    ``interrupted.json``; workers whose parent died (SIGKILL) end themselves within a
    second (:func:`crankfilm.studies.faults.watch_parent`).
Failures
    An exception raised by the job is caught in the worker; the case is recorded with
    ``status = "failed"`` and ``error = "<ExceptionType>: <message>"`` (plus the
    traceback in ``summary.json``), and the sweep goes on. A run that does not converge
    is not a failure: it is ``ok`` with ``converged = false``.
Joins
    ``sweep.nc`` holds *every* case of the sweep along ``case`` (case id as index), failed
    ones as NaN, with ``status``, ``error``, ``bearing_model`` and each varied field (SI,
    ``units`` attribute) as coordinates along ``case``, and the summary numbers as
    variables along ``case`` (named as the CSV columns). Its attributes are the case
    fields shared by every case (SI) and ``sweep.*`` (name, base, models, varied fields,
    fixed overrides, counts). ``sweep.csv`` has the columns ``case_id``,
    ``bearing_model``, ``status``, ``error``, each varied field (dotted name, SI value),
    then :data:`SUMMARY_COLUMNS` and any other numbers the job returned.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
import os
import pickle
import threading
import time
import tomllib
import traceback
from collections.abc import Callable, Iterator, Mapping
from concurrent.futures import Executor, Future, as_completed
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from crankfilm.config import BASELINE_NAME, SECTIONS, Case, load_case
from crankfilm.constants import BEARING_MODELS
from crankfilm.errors import CaseError, CrankfilmError, InputError
from crankfilm.results.files import write_atomic

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr

__all__ = [
    "BEARING_MODELS",
    "SUMMARY_COLUMNS",
    "CaseOutcome",
    "Job",
    "SweepCase",
    "SweepError",
    "SweepResult",
    "SweepSpec",
    "flatten_summary",
    "join_sweep",
    "load_sweep",
    "parse_sweep",
    "piston_job",
    "run_sweep",
]

#: Bearing models a sweep may name (the choices of ``numerics.bearing_model``).

#: Summary numbers every job returns, flattened with dots, in the order of ``sweep.csv``.
SUMMARY_COLUMNS: tuple[str, ...] = (
    "converged", "cycles", "wall_time_s",
    *(f"piston.{k}" for k in ("power_W", "leakage_cm3_per_h", "max_eccentricity_ratio",
                              "min_film_um")),
    *(f"{b}.{k}" for b in ("main_bearing", "sub_bearing")
      for k in ("power_W", "leakage_cm3_per_h", "max_eccentricity_ratio", "min_film_um",
                "max_pressure_MPa")),
    "stability.piston_max_multiplier", "stability.shaft_max_multiplier",
)

#: ``job(case, bearing_model) -> (summary, dataset)``; must be a picklable top-level function.
Job = Callable[[Case, str], "tuple[dict, xr.Dataset]"]

#: The HDF5 library under netCDF4 is not thread-safe: every netCDF read or write of this
#: process goes through this lock (sweeps may run side by side in threads).
NETCDF_LOCK = threading.RLock()

_TOP_KEYS = ("base", "bearing_models", "vary", "vary_together", "set")
#: Keys of a case record that are the sweep's bookkeeping, not the job's summary.
_RECORD_KEYS = ("case_id", "status", "error", "transient", "overrides", "varied", "sweep_key",
                "job", "traceback", "result_sha256")
#: Marker of a case a stopped sweep did not finish (see :func:`_write_interrupted`).
INTERRUPTED_NAME = "interrupted.json"
#: Most per-case problems listed when many grid points are invalid.
_MAX_LISTED = 20
#: Thread pools of the worker processes: one thread each, as Dask's nanny sets them, so that
#: N workers use N cores and the numbers match a Dask run to the last bit.
_ONE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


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

    def __init__(self, problems: list[InputError], name: str = "sweep") -> None:
        super().__init__(problems, name)
        n = len(self.problems)
        head = f"sweep {name!r} has {n} problem{'s' if n != 1 else ''}:"
        self.args = ("\n".join([head, *(f"  {p}" for p in self.problems)]),)

    def __str__(self) -> str:
        return self.args[0]


# --------------------------------------------------------------------------------------
# the sweep specification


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
        Varied fields and their values as written, in file order.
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


def _value_text(value: Any) -> str:
    """A TOML scalar as the right-hand side of a ``section.field=value`` override."""
    return repr(value) if isinstance(value, float) else str(value)


def _override(key: str, value: Any, base_dir: Path | None) -> str:
    """The ``section.field=value`` text of a sweep entry; file paths relative to the sweep."""
    text = _value_text(value)
    parts = key.split(".")
    spec = {f.name: f for f in dataclasses.fields(SECTIONS[parts[0]])}
    if spec[parts[-1]].metadata.get("kind") == "path" and base_dir is not None and text.strip():
        p = Path(text).expanduser()
        text = str(p if p.is_absolute() else (base_dir / p).resolve())
    return f"{key}={text}"


def _is_scalar(value: Any) -> bool:
    return isinstance(value, str | int | float) and not isinstance(value, bool)


def _key_problem(key: str, mass_names: list[str]) -> str | None:
    """Why ``key`` is not a case field a sweep may set, or None if it is one."""
    parts = key.split(".")
    section = parts[0]
    if section not in SECTIONS:
        return (f"not a case field: unknown section {section!r}; sections are "
                f"{', '.join(SECTIONS)}")
    if section == "eccentric_masses":
        if len(parts) != 3:
            return "eccentric masses are set as eccentric_masses.NAME.field"
        if parts[1] not in mass_names and not (parts[1].isdigit()
                                               and int(parts[1]) < len(mass_names)):
            return (f"no eccentric mass {parts[1]!r} in the base case; it has "
                    f"{', '.join(mass_names) or 'none'}")
    elif len(parts) != 2 or not all(parts):
        return "expected a dotted case field, section.field (e.g. main_bearing.clearance)"
    fields = [f.name for f in dataclasses.fields(SECTIONS[section])]
    if parts[-1] not in fields:
        return f"not a case field; {section} has {', '.join(fields)}"
    if key == "numerics.bearing_model":
        return 'name the models in bearing_models = ["finite", "short"] instead'
    return None


def _field_value(case: Case, key: str) -> Any:
    """The value of the dotted case field ``key`` in ``case``: SI float, int or text."""
    parts = key.split(".")
    obj: Any = getattr(case, parts[0])
    if parts[0] == "eccentric_masses":
        obj = next((m for i, m in enumerate(obj) if parts[1] in (m.name, str(i))))
    v = getattr(obj, parts[-1])
    if isinstance(v, tuple):
        return "x".join(str(x) for x in v)
    if v is None or isinstance(v, Path):
        return "" if v is None else str(v)
    return v


def _field_unit(key: str) -> str:
    """SI unit of the dotted case field ``key`` ("" when dimensionless or not a quantity)."""
    parts = key.split(".")
    f = next(f for f in dataclasses.fields(SECTIONS[parts[0]]) if f.name == parts[-1])
    return f.metadata.get("unit", "") if f.metadata.get("kind") == "quantity" else ""


def _case_problems(exc: CrankfilmError) -> list[InputError]:
    if isinstance(exc, CaseError):
        return list(exc.problems)
    if isinstance(exc, InputError):
        return [exc]
    return [InputError("case", "?", str(exc))]


def _probe(base_path: Path | None, overrides: list[str]) -> tuple[Case | None, list[InputError]]:
    try:
        return load_case(base_path, overrides), []
    except (CaseError, InputError) as exc:
        return None, _case_problems(exc)


def _mass_names(base_path: Path | None, problems: list[InputError]) -> list[str] | None:
    """Names of the base case's eccentric masses, from its raw TOML (None if unreadable)."""
    from crankfilm.config import baseline_text
    from crankfilm.textfiles import read_text

    try:
        text = baseline_text() if base_path is None else read_text(base_path, "base",
                                                                   "case file")
        raw = tomllib.loads(text)
    except InputError as exc:
        problems.append(exc)
        return None
    except (tomllib.TOMLDecodeError, RecursionError) as exc:
        problems.append(InputError("base", str(base_path), "not a readable case file: "
                                   f"{exc or 'nested too deeply'}"))
        return None
    entries = raw.get("eccentric_masses", [])
    return [str(e.get("name")) for e in entries if isinstance(e, dict)] if isinstance(
        entries, list) else []


def _own_problems(prefix: str, key: str, value: Any,
                  problems: list[InputError]) -> list[InputError]:
    """The problems of a case that are about the field ``key`` itself, as sweep problems.

    Problems of other fields may be settled by other entries of the sweep; they are
    judged once every case is assembled.
    """
    return [InputError(f"{prefix}.{key}", value, p.why) for p in problems if p.field == key]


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
    return out


def _resolve_base(base: Any, base_dir: Path | None, problems: list[InputError]):
    """(base text, base path or None, ok)."""
    if base is None:
        return BASELINE_NAME, None, True
    if not isinstance(base, str) or not base.strip():
        problems.append(InputError("base", base, f'must be "{BASELINE_NAME}" or a case file '
                                   "path (quoted text)"))
        return str(base), None, False
    if base == BASELINE_NAME:
        return base, None, True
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


def _check_list(where: str, values: Any, problems: list[InputError],
                example: str = '["7 um", "11 um"]',
                what: str = 'text with a unit ("7 um") or a number') -> tuple[Any, ...] | None:
    if not isinstance(values, list):
        problems.append(InputError(where, values, f"must be a list of values, e.g. {example}"))
        return None
    if not values:
        problems.append(InputError(where, "[]", f"must list at least one value, e.g. {example}"))
        return None
    bad = [v for v in values if not _is_scalar(v)]
    if bad:
        problems.append(InputError(where, bad[0], f"each value must be {what}"))
        return None
    return tuple(values)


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

    Returns
    -------
    SweepSpec

    Raises
    ------
    InputError
        If there is exactly one problem (one line).
    SweepError
        Listing every problem, if there are several.
    """
    problems: list[InputError] = []
    for key, value in raw.items():
        if key not in _TOP_KEYS:
            problems.append(InputError(key, value if not isinstance(value, dict) else "[...]",
                                       f"unknown sweep key; a sweep file has "
                                       f"{', '.join(_TOP_KEYS)}"))
    base, base_path, base_ok = _resolve_base(raw.get("base"), base_dir, problems)

    models_raw = raw.get("bearing_models")
    models: tuple[str, ...] | None = None
    if models_raw is not None:
        listed = _check_list("bearing_models", models_raw, problems,
                             example='["finite", "short"]',
                             what=f"a model name: {', '.join(BEARING_MODELS)}")
        if listed is not None:
            unknown = [m for m in listed if m not in BEARING_MODELS]
            if unknown:
                problems.append(InputError("bearing_models", unknown[0],
                                           f"unknown bearing model; allowed: "
                                           f"{', '.join(BEARING_MODELS)}"))
            elif len(set(listed)) != len(listed):
                problems.append(InputError("bearing_models", list(listed),
                                           "names a model twice"))
            else:
                models = listed

    tables: dict[str, dict] = {}
    for section in ("vary", "vary_together", "set"):
        t = raw.get(section, {})
        if not isinstance(t, dict):
            problems.append(InputError(section, t, f"must be a table: [{section}] with "
                                       '"section.field" = ... lines'))
            t = {}
        tables[section] = t
    for key in tables["vary"].keys() & tables["set"].keys():
        problems.append(InputError(f"set.{key}", tables["set"][key],
                                   "is also in [vary]; a field is either varied or set"))
    for key in tables["vary_together"].keys() & (tables["vary"].keys() | tables["set"].keys()):
        problems.append(InputError(f"vary_together.{key}", tables["vary_together"][key],
                                   "is also in [vary] or [set]; a field appears once"))

    names = _mass_names(base_path, problems) if base_ok else None

    # Each entry on its own: is it a case field, and is its value valid for that field?
    fixed: list[tuple[str, Any]] = []
    vary: list[tuple[str, tuple[Any, ...]]] = []
    together: list[tuple[str, tuple[Any, ...]]] = []
    if names is not None:
        for key, value in tables["set"].items():
            if (why := _key_problem(key, names)) is not None:
                problems.append(InputError(f"set.{key}", value, why))
            elif not _is_scalar(value):
                problems.append(InputError(f"set.{key}", value, "must be one value: text with "
                                           'a unit ("4 um") or a number'))
            else:
                bad = _probe(base_path, [_override(key, value, base_dir)])[1]
                problems += _own_problems("set", key, value, bad)
                fixed.append((key, value))
        set_texts = [_override(k, v, base_dir) for k, v in fixed]
        # [vary] fields are factors of the grid; [vary_together] lists (equal lengths) are
        # stepped in lock-step as one more factor.
        for section, into in (("vary", vary), ("vary_together", together)):
            for key, values in tables[section].items():
                if (why := _key_problem(key, names)) is not None:
                    problems.append(InputError(f"{section}.{key}", values, why))
                    continue
                listed = _check_list(f"{section}.{key}", values, problems)
                if listed is None:
                    continue
                for v in listed:
                    bad = _probe(base_path, [*set_texts, _override(key, v, base_dir)])[1]
                    problems += _own_problems(section, key, v, bad)
                into.append((key, listed))
        lengths = {len(v) for _, v in together}
        if len(lengths) > 1:
            problems.append(InputError(
                "vary_together", {k: len(v) for k, v in together},
                "every list in [vary_together] must have the same length"))
    if problems:
        _raise(problems, name)
    if models is None:  # the base case's own model, with [set] applied where it can be
        probe = _probe(base_path, set_texts)[0] or _probe(base_path, [])[0]
        models = (probe.numerics.bearing_model if probe is not None else BEARING_MODELS[0],)

    # Every case as it will run: rules that tie fields together are judged here. The
    # [vary_together] fields form one more factor, stepped in lock-step, after [vary].
    n_plain = len(vary)
    factors = [vals for _, vals in vary]
    if together:
        factors.append(tuple(zip(*(vals for _, vals in together), strict=True)))
    _check_count(math.prod(len(f) for f in factors) * len(models))
    points = [(*combo[:n_plain], *(combo[n_plain] if together else ()))
              for combo in itertools.product(*factors)]
    vary = [*vary, *together]
    width = max(3, len(str(len(points) - 1)))
    cases: list[SweepCase] = []
    failures: list[tuple[str, str, list[InputError]]] = []
    for i, combo in enumerate(points):
        texts = [_override(k, v, base_dir) for (k, _), v in zip(vary, combo, strict=True)]
        for model in models:
            case_id = f"c{i:0{width}d}-{model}"
            overrides = (*set_texts, *texts, f"numerics.bearing_model={model}")
            case, bad = _probe(base_path, list(overrides))
            if case is None:
                shown = ", ".join(f"{k} = {v}" for (k, _), v in zip(vary, combo, strict=True))
                failures.append((case_id, shown, bad))
                continue
            varied = tuple((k, _field_value(case, k)) for k, _ in vary)
            cases.append(SweepCase(case_id, i, model, varied, overrides, case))
    problems = _grouped(failures, len(points) * len(models))
    if len(problems) > _MAX_LISTED:
        n = len(problems) - _MAX_LISTED
        problems = [*problems[:_MAX_LISTED],
                    InputError("...", f"{n} more", "problems of the same kind")]
    # Two spellings of one value ("11 um", "0.011 mm") would run the same case twice.
    for j, (key, _) in enumerate(vary[:n_plain]):
        seen: dict[Any, Any] = {}
        for c in cases:
            text, si = points[c.point][j], c.varied[j][1]
            if si in seen and seen[si] != text:
                problems.append(InputError(f"vary.{key}", text, f"same value as {seen[si]!r}; "
                                           "each value may appear once"))
                break
            seen.setdefault(si, text)
    if problems:
        _raise(problems, name)
    return SweepSpec(name, base, base_path, models, tuple(vary), tuple(fixed), tuple(cases))


def _check_count(n_cases: int) -> None:
    # Counted before anything is built: a 10^6-case grid would take hours just to validate.
    from crankfilm.config.limits import sweep_size_problem

    if (p := sweep_size_problem(n_cases)) is not None:
        raise p


def _raise(problems: list[InputError], name: str) -> None:
    if len(problems) == 1:
        raise problems[0]
    raise SweepError(problems, name)


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and fully validate a sweep file; every case is resolved before any work.

    Parameters
    ----------
    path
        The sweep file (TOML). A relative ``base`` is taken relative to it.

    Returns
    -------
    SweepSpec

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


# --------------------------------------------------------------------------------------
# jobs


def piston_job(case: Case, bearing_model: str) -> tuple[dict, xr.Dataset]:
    """The piston alone (:func:`crankfilm.runs.run_piston`) as a sweep job.

    The piston model holds the crankshaft fixed and has no journal bearings, so the
    ``main_bearing`` and ``sub_bearing`` sections of the summary are NaN and the result
    does not depend on ``bearing_model`` (it is recorded only).

    Parameters
    ----------
    case
        The resolved case.
    bearing_model
        ``"finite"`` or ``"short"`` (not used by the piston model).

    Returns
    -------
    summary : dict
        Shaped like ``crankfilm run``'s summary.json: ``case``, ``bearing_model``,
        ``converged``, ``cycles``, ``wall_time_s`` [s], ``piston`` {``power_W`` [W],
        ``leakage_cm3_per_h`` [cm³/h], ``max_eccentricity_ratio`` [-], ``min_film_um``
        [µm]}, ``main_bearing`` and ``sub_bearing`` (all NaN).
    dataset : xarray.Dataset
        :func:`crankfilm.results.datasets.piston_dataset`.

    Raises
    ------
    SolverError
        If the piston film collapses.
    """
    from crankfilm.film.loads import M3S_TO_CM3H
    from crankfilm.results.datasets import piston_dataset
    from crankfilm.runs import run_piston

    t0 = time.perf_counter()
    run = run_piston(case)
    wall = time.perf_counter() - t0
    nan_bearing = {k: math.nan for k in ("power_W", "leakage_cm3_per_h",
                                         "max_eccentricity_ratio", "min_film_um",
                                         "max_pressure_MPa")}
    summary = {
        "case": case.name,
        "bearing_model": bearing_model,
        "converged": bool(run.converged),
        "cycles": int(run.cycles),
        "wall_time_s": wall,
        "piston": {
            "power_W": run.power,
            "leakage_cm3_per_h": run.leakage * M3S_TO_CM3H,
            "max_eccentricity_ratio": run.max_eccentricity_ratio,
            "min_film_um": run.min_film * 1e6,
        },
        "main_bearing": dict(nan_bearing),
        "sub_bearing": dict(nan_bearing),
        "stability": {"piston_max_multiplier": run.max_multiplier,
                      "shaft_max_multiplier": math.nan},
    }
    return summary, piston_dataset(run, case)


def _job_name(job: Callable) -> str:
    return f"{getattr(job, '__module__', '?')}:{getattr(job, '__qualname__', repr(job))}"


def _execute(job: Job, case: Case, bearing_model: str) -> dict[str, Any]:
    """Run ``job`` in a worker; never raises for the job's own errors (they are recorded)."""
    import xarray as xr

    from crankfilm.results.diagnose import check_summary, explained

    try:
        with explained(case):
            summary, ds = job(case, bearing_model)
        if not isinstance(summary, dict) or not isinstance(ds, xr.Dataset):
            raise TypeError(f"the job {_job_name(job)} must return (dict, xarray.Dataset), "
                            f"got ({type(summary).__name__}, {type(ds).__name__})")
        check_summary(summary)  # no eccentricity >= 1, no stray NaN or inf
    except Exception as exc:  # every job failure is recorded, the sweep goes on
        return {"status": "failed", "error": _error_text(exc),
                "traceback": traceback.format_exc()}
    return {"status": "ok", "summary": summary, "dataset": ds}


def _error_text(exc: BaseException) -> str:
    text = str(exc).strip() or "(no message)"
    return f"{type(exc).__name__}: {text}"


# --------------------------------------------------------------------------------------
# records on disk


@dataclass(frozen=True)
class CaseOutcome:
    """How one case of a sweep ended.

    Attributes
    ----------
    case_id, bearing_model : str
    status : str
        ``"ok"`` or ``"failed"``.
    error : str
        ``"<ExceptionType>: <message>"`` for a failed case, else ``""``.
    computed : bool
        True if computed in this run, False if an earlier run's record was reused.
    """

    case_id: str
    bearing_model: str
    status: str
    error: str
    computed: bool


@dataclass(frozen=True)
class SweepResult:
    """What :func:`run_sweep` did and wrote.

    Attributes
    ----------
    out_dir, csv_path, nc_path : Path
        The output directory, ``sweep.csv`` and ``sweep.nc``.
    outcomes : tuple of CaseOutcome
        One per case, in the sweep's order.
    table : pandas.DataFrame
        The contents of ``sweep.csv``.
    """

    out_dir: Path
    csv_path: Path
    nc_path: Path
    outcomes: tuple[CaseOutcome, ...]
    table: pd.DataFrame

    @property
    def n_ok(self) -> int:
        """Cases that ran (now or before) without error."""
        return sum(o.status == "ok" for o in self.outcomes)

    @property
    def n_failed(self) -> int:
        """Cases whose job failed (now or before)."""
        return sum(o.status == "failed" for o in self.outcomes)

    @property
    def n_computed(self) -> int:
        """Cases computed in this run."""
        return sum(o.computed for o in self.outcomes)

    @property
    def n_skipped(self) -> int:
        """Cases whose earlier record was reused."""
        return sum(not o.computed for o in self.outcomes)


def _case_dir(out_dir: Path, sc: SweepCase) -> Path:
    return out_dir / "cases" / sc.case_id


def _sweep_key(sc: SweepCase, job_name: str) -> str:
    # The package version and the contents of the files the case reads (a gas.table):
    # an upgrade or an edited table makes the old records another case's.
    from importlib.metadata import PackageNotFoundError, version

    from crankfilm.results.datasets import case_attributes
    from crankfilm.studies.faults import file_digest

    try:
        release = version("crankfilm")
    except PackageNotFoundError:  # pragma: no cover - run from a source tree
        release = "unknown"
    files = {"gas.table": file_digest(sc.case.gas.table)} if sc.case.gas.table else {}
    text = json.dumps({"job": job_name, "case": case_attributes(sc.case), "version": release,
                       "files": files}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _json_safe(obj: Any) -> Any:
    """NaN and infinities as null (strict JSON); numpy scalars as Python numbers."""
    if isinstance(obj, dict):
        return {str(k): _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_json_safe(v) for v in obj]
    if hasattr(obj, "item") and not isinstance(obj, str):  # numpy scalar
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def _read_record(out_dir: Path, sc: SweepCase) -> dict | None:
    try:
        rec = json.loads((_case_dir(out_dir, sc) / "summary.json").read_text("utf-8"))
    except (OSError, ValueError):
        return None
    return rec if isinstance(rec, dict) else None


def _reusable(rec: dict | None, key: str, out_dir: Path, sc: SweepCase,
              retry_failed: bool) -> bool:
    if rec is None or rec.get("sweep_key") != key:
        return False
    if rec.get("status") == "ok":
        from crankfilm.studies.faults import result_intact

        return result_intact(_case_dir(out_dir, sc) / "result.nc", rec.get("result_sha256"),
                             NETCDF_LOCK)
    return rec.get("status") == "failed" and not rec.get("transient") and not retry_failed


def _write_record(out_dir: Path, sc: SweepCase, key: str, job_name: str,
                  res: dict[str, Any]) -> CaseOutcome:
    d = _case_dir(out_dir, sc)
    d.mkdir(parents=True, exist_ok=True)
    nc = d / "result.nc"
    status, error = res["status"], res.get("error", "")
    if status == "ok":
        ds = res["dataset"].assign_attrs({"sweep.case_id": sc.case_id, "sweep.key": key})
        try:
            with NETCDF_LOCK:
                write_atomic(nc, lambda p: ds.to_netcdf(p, engine="netcdf4"))
        except Exception as exc:  # e.g. attributes netCDF cannot hold
            status, error = "failed", f"could not write result.nc: {_error_text(exc)}"
            res = {**res, "traceback": traceback.format_exc()}
    if status != "ok":
        nc.unlink(missing_ok=True)
    from crankfilm.studies.faults import file_digest

    digest = file_digest(nc) if status == "ok" else None
    summary = {k: v for k, v in res.get("summary", {}).items() if k not in _RECORD_KEYS}
    rec = {
        "case_id": sc.case_id,
        **({"bearing_model": sc.bearing_model} if "bearing_model" not in summary else {}),
        **summary,
        "status": status,
        "error": error,
        "transient": bool(res.get("transient", False)),
        "overrides": list(sc.overrides),
        "varied": dict(sc.varied),
        "sweep_key": key,
        "job": job_name,
        **({"result_sha256": digest} if digest else {}),
    }
    if status != "ok":
        rec["traceback"] = res.get("traceback", "")
    text = json.dumps(_json_safe(rec), indent=2) + "\n"
    # summary.json last: its presence with the current key is what marks the case done.
    write_atomic(d / "summary.json", lambda p: p.write_text(text, encoding="utf-8"))
    (d / INTERRUPTED_NAME).unlink(missing_ok=True)
    return CaseOutcome(sc.case_id, sc.bearing_model, status, error, True)


def flatten_summary(summary: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """The numbers of a summary, nested keys joined with dots.

    Text entries (``case``, ``bearing_model``) are left out; ``None`` (a NaN in JSON)
    becomes NaN.

    Examples
    --------
    >>> flatten_summary({"cycles": 5, "piston": {"power_W": 9.0}, "case": "baseline"})
    {'cycles': 5, 'piston.power_W': 9.0}
    """
    out: dict[str, Any] = {}
    for k, v in summary.items():
        name = f"{prefix}{k}"
        if isinstance(v, Mapping):
            out.update(flatten_summary(v, f"{name}."))
        elif v is None:
            out[name] = math.nan
        elif isinstance(v, bool | int | float):
            out[name] = v
    return out


# --------------------------------------------------------------------------------------
# executors


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


@contextmanager
def _one_thread_children() -> Iterator[None]:
    # Spawned workers inherit the environment at their start, which is inside submit().
    saved = {k: os.environ.get(k) for k in _ONE_THREAD}
    for k, v in _ONE_THREAD.items():
        os.environ.setdefault(k, v)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _open_executor(executor: Any, job: Job, workers: int | None, n_jobs: int):
    """(executor, close): ``close(wait)`` releases what this function opened."""
    if executor is None or executor == "processes":
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        try:  # fail here, not once per case in the pool's feeder thread
            pickle.dumps(job)
        except (pickle.PicklingError, AttributeError, TypeError) as exc:
            raise TypeError(f"the job {_job_name(job)} cannot be sent to worker processes "
                            f"({exc}); it must be a top-level function of a module") from None

        n = workers if workers is not None else _cores()
        if n < 1:
            raise InputError("--workers", n, "must be at least 1")
        # "spawn": fresh interpreters; forking a parent that holds threads (numba, dask,
        # rich) can deadlock, and spawn behaves the same on every platform.
        from crankfilm.studies.faults import stop_workers, watch_parent

        # Each worker watches this process: killed outright (SIGKILL), the sweep runs no
        # cleanup, and the workers end themselves within a second.
        pool = ProcessPoolExecutor(max_workers=min(n, n_jobs),
                                   mp_context=multiprocessing.get_context("spawn"),
                                   initializer=watch_parent, initargs=(os.getpid(),))

        def close(wait: bool) -> None:
            if not wait:  # interrupted: running cases must stop, not finish unseen
                stop_workers(pool)
            pool.shutdown(wait=wait, cancel_futures=True)

        return pool, close
    if isinstance(executor, str):
        try:
            from distributed import Client
        except ImportError:
            raise InputError("--scheduler", executor, "needs Dask's distributed package "
                             "(a crankfilm dependency): reinstall crankfilm") from None

        from crankfilm.studies.faults import SCHEDULER_TIMEOUT_S, check_scheduler_address

        check_scheduler_address(executor)
        try:
            client = Client(executor, timeout=SCHEDULER_TIMEOUT_S)
        except Exception as exc:  # every way of not connecting is the address's problem
            raise InputError("--scheduler", executor, f"cannot connect to a Dask scheduler "
                             f"({type(exc).__name__}: {' '.join(str(exc).split())[:160]})"
                             ) from None
        return client.get_executor(), lambda wait: client.close()
    if hasattr(executor, "get_executor"):  # a distributed.Client: the caller owns it
        return executor.get_executor(), lambda wait: None
    if isinstance(executor, Executor):
        return executor, lambda wait: None
    raise TypeError(f"executor must be None, 'processes', a scheduler address, a "
                    f"distributed.Client or a concurrent.futures.Executor, not {executor!r}")


# --------------------------------------------------------------------------------------
# running and joining

ProgressFn = Callable[[int, int, "CaseOutcome | None"], None]


def run_sweep(spec: SweepSpec, out_dir: str | Path, job: Job, *,
              executor: Any = None, workers: int | None = None,
              progress: ProgressFn | None = None, retry_failed: bool = False) -> SweepResult:
    """Run every case of ``spec`` not already done, then write ``sweep.csv`` and ``sweep.nc``.

    Parameters
    ----------
    spec
        From :func:`load_sweep`.
    out_dir
        Output directory (created); see the module docstring for the layout.
    job
        ``job(case, bearing_model) -> (summary, dataset)``, a picklable top-level function
        (:func:`piston_job`, ``crankfilm.runs.run_case``).
    executor
        None or ``"processes"``: local worker processes; a scheduler address
        (``"tcp://host:port"``): a Dask cluster, through a new ``distributed.Client``
        closed at the end; a ``distributed.Client`` (its ``get_executor()``) or any
        ``concurrent.futures.Executor``, used as given and left open.
    workers
        Worker processes for local runs (default: the usable cores); capped at the
        number of cases to compute. Ignored for other executors.
    progress
        ``progress(done, total, outcome)``: once as ``(0, total, None)`` before the first
        case, then after each computed case. ``total`` counts the cases to compute.
    retry_failed
        Recompute cases recorded as failed by their job (default: keep them).

    Returns
    -------
    SweepResult

    Raises
    ------
    KeyboardInterrupt
        Passed on after cancelling what had not started; finished cases stay on disk and
        a rerun resumes from them.
    """
    from crankfilm.studies.faults import stop_on_signals, sweep_lock

    out = Path(out_dir)
    (out / "cases").mkdir(parents=True, exist_ok=True)
    name = _job_name(job)
    keys = {sc.case_id: _sweep_key(sc, name) for sc in spec.cases}
    outcomes: dict[str, CaseOutcome] = {}
    with sweep_lock(out), stop_on_signals():
        todo: list[SweepCase] = []
        for sc in spec.cases:
            rec = _read_record(out, sc)
            if _reusable(rec, keys[sc.case_id], out, sc, retry_failed):
                assert rec is not None
                outcomes[sc.case_id] = CaseOutcome(sc.case_id, sc.bearing_model,
                                                   rec["status"], rec.get("error") or "", False)
            else:
                todo.append(sc)
        report = progress or (lambda done, total, outcome: None)
        report(0, len(todo), None)
        if todo:
            _compute(todo, out, job, keys, outcomes, report, executor, workers)
        csv_path, nc_path, table = join_sweep(spec, out)
    return SweepResult(out, csv_path, nc_path,
                       tuple(outcomes[sc.case_id] for sc in spec.cases), table)


def _compute(todo: list[SweepCase], out: Path, job: Job, keys: dict[str, str],
             outcomes: dict[str, CaseOutcome], report: ProgressFn, executor: Any,
             workers: int | None) -> None:
    """Run the ``todo`` cases, writing each record as it finishes (into ``outcomes``).

    On an interrupt (SIGINT, SIGTERM) the workers are stopped, every unfinished case is
    recorded as ``interrupted`` (transient: a rerun computes it) and the interrupt is
    passed on.
    """
    from crankfilm.studies.faults import signals_live

    name = _job_name(job)
    ex, close = _open_executor(executor, job, workers, len(todo))
    futures: dict[Future, SweepCase] = {}
    finished = False
    try:
        with _one_thread_children():
            for sc in todo:
                futures[ex.submit(_execute, job, sc.case, sc.bearing_model)] = sc
        waiting = as_completed(futures)
        for done in range(1, len(futures) + 1):
            with signals_live():  # the only place a signal stops the sweep
                fut = next(waiting)
            sc = futures[fut]
            try:
                res = fut.result()
            except Exception as exc:  # the machinery, not the job
                res = {"status": "failed", "transient": True,
                       "error": f"worker lost the case ({_error_text(exc)})",
                       "traceback": "".join(traceback.format_exception(exc))}
            outcomes[sc.case_id] = _write_record(out, sc, keys[sc.case_id], name, res)
            report(done, len(todo), outcomes[sc.case_id])
        finished = True
    finally:
        if not finished:
            for f in futures:
                f.cancel()
        close(finished)
        if not finished:
            for sc in todo:
                if sc.case_id not in outcomes:
                    _write_interrupted(out, sc, keys[sc.case_id], name)


def _write_interrupted(out_dir: Path, sc: SweepCase, key: str, job_name: str) -> None:
    """Mark a case the sweep was stopped before: ``interrupted.json`` beside (never as) its
    ``summary.json``, which keeps meaning "done"; a rerun computes the case and drops it."""
    d = _case_dir(out_dir, sc)
    d.mkdir(parents=True, exist_ok=True)
    rec = {"case_id": sc.case_id, "status": "interrupted", "sweep_key": key, "job": job_name,
           "error": "the sweep was stopped (SIGINT or SIGTERM) before this case finished",
           "time": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    write_atomic(d / INTERRUPTED_NAME,
                 lambda p: p.write_text(json.dumps(rec, indent=2) + "\n", encoding="utf-8"))


def _records(spec: SweepSpec, out: Path) -> list[dict]:
    recs = []
    for sc in spec.cases:
        rec = _read_record(out, sc)
        if rec is None:
            raise CrankfilmError(f"case {sc.case_id} has no record in {_case_dir(out, sc)}; "
                                 "run the sweep first")
        if rec.get("sweep_key") != _sweep_key(sc, str(rec.get("job"))):
            raise CrankfilmError(f"the record in {_case_dir(out, sc)} is of another case "
                                 "(the sweep or its base case changed); run the sweep again")
        recs.append(rec)
    return recs


def _table(spec: SweepSpec, recs: list[dict]) -> pd.DataFrame:
    import pandas as pd

    rows, extra = [], []
    for sc, rec in zip(spec.cases, recs, strict=True):
        numbers = flatten_summary({k: v for k, v in rec.items() if k not in _RECORD_KEYS})
        extra += [k for k in numbers if k not in SUMMARY_COLUMNS and k not in extra]
        rows.append({"case_id": sc.case_id, "bearing_model": sc.bearing_model,
                     "status": rec.get("status", "failed"), "error": rec.get("error") or "",
                     **dict(sc.varied), **numbers})
    columns = ["case_id", "bearing_model", "status", "error", *spec.varied_fields,
               *SUMMARY_COLUMNS, *extra]
    table = pd.DataFrame(rows, columns=columns)
    for col in columns[4 + len(spec.varied_fields):]:
        # Failed cases leave holes: keep flags and counts as such (True / 5, not 1.0 / 5.0).
        given = [r[col] for r in rows if col in r]
        if given and all(isinstance(v, bool) for v in given):
            table[col] = table[col].astype("boolean")
        elif given and all(isinstance(v, int) and not isinstance(v, bool) for v in given):
            table[col] = table[col].astype("Int64")
    return table


def _joined_dataset(spec: SweepSpec, out: Path, table: pd.DataFrame) -> xr.Dataset:
    import numpy as np
    import pandas as pd
    import xarray as xr

    ids = [sc.case_id for sc in spec.cases]
    ok = [sc for sc, s in zip(spec.cases, table["status"], strict=True) if s == "ok"]
    if ok:
        with NETCDF_LOCK:
            parts = [xr.load_dataset(_case_dir(out, sc) / "result.nc", engine="netcdf4")
                     for sc in ok]
        ds = xr.concat(parts, dim=pd.Index([sc.case_id for sc in ok], name="case"),
                       data_vars="all", coords="different", compat="equals", join="outer",
                       combine_attrs="drop_conflicts")
        ds = ds.reindex(case=ids)  # failed cases: NaN
    else:
        ds = xr.Dataset(coords={"case": ids})
    # Attributes: the case fields shared by every case of the sweep (whatever the ok
    # cases happen to share could mislead, e.g. a varied field whose other values all
    # failed), then the sweep's own. Per-case numbers are variables along ``case``.
    from crankfilm.results.datasets import case_attributes

    per_case = [case_attributes(sc.case) for sc in spec.cases]
    ds.attrs = {k: v for k, v in per_case[0].items()
                if k != "case" and all(a.get(k) == v for a in per_case[1:])}
    coords: dict[str, Any] = {
        "bearing_model": ("case", np.array([sc.bearing_model for sc in spec.cases], dtype=str)),
        "status": ("case", table["status"].to_numpy(dtype=str)),
        "error": ("case", table["error"].to_numpy(dtype=str),
                  {"long_name": "why a failed case failed"}),
    }
    for key in spec.varied_fields:
        vals = table[key].to_numpy()
        if vals.dtype == object:
            vals = vals.astype(str)
        unit = _field_unit(key)
        coords[key] = ("case", vals, {"units": unit, "long_name": f"varied case field {key}"}
                       if unit else {"long_name": f"varied case field {key}"})
    ds = ds.assign_coords(coords)
    for col in table.columns[4 + len(spec.varied_fields):]:
        if col in ds.variables:
            continue
        ds[col] = ("case", table[col].astype(float).to_numpy(),
                   {"long_name": f"summary {col}, as in sweep.csv"})
    ds.attrs.update({
        "sweep.name": spec.name, "sweep.base": spec.base,
        "sweep.bearing_models": ",".join(spec.bearing_models),
        "sweep.varied_fields": ",".join(spec.varied_fields),
        "sweep.set": "; ".join(f"{k}={_value_text(v)}" for k, v in spec.fixed),
        "sweep.cases": len(ids), "sweep.failed": int((table["status"] != "ok").sum()),
    })
    return ds


def join_sweep(spec: SweepSpec, out_dir: str | Path) -> tuple[Path, Path, pd.DataFrame]:
    """Write ``sweep.csv`` and ``sweep.nc`` from the case records in ``out_dir``.

    Parameters
    ----------
    spec
        The sweep; every one of its cases must have a record.
    out_dir
        The sweep's output directory.

    Returns
    -------
    csv_path, nc_path : Path
    table : pandas.DataFrame
        The rows of ``sweep.csv``: ``case_id``, ``bearing_model``, ``status``, ``error``,
        each varied field (dotted name, SI value), then the summary numbers
        (:data:`SUMMARY_COLUMNS`, then any others the job returned).

    Raises
    ------
    CrankfilmError
        If a case has no record, or the results cannot be joined (the per-case files and
        ``sweep.csv`` are kept).
    """
    out = Path(out_dir)
    table = _table(spec, _records(spec, out))
    csv_path, nc_path = out / "sweep.csv", out / "sweep.nc"
    write_atomic(csv_path, lambda p: table.to_csv(p, index=False))
    try:
        ds = _joined_dataset(spec, out, table)
        with NETCDF_LOCK:
            write_atomic(nc_path, lambda p: ds.to_netcdf(p, engine="netcdf4"))
    except (ValueError, TypeError, OSError, KeyError) as exc:
        raise CrankfilmError(f"could not join the cases into {nc_path}: {_error_text(exc)} "
                             f"(each case is in {out / 'cases'}, the table in {csv_path})"
                             ) from exc
    return csv_path, nc_path, table
