"""The on-disk record store of a sweep: one directory per case, written as it finishes.

Layout of the output directory ``DIR``::

    DIR/cases/<case_id>/summary.json   the job's summary + case_id, status, error,
                                       overrides, varied (SI), sweep_key, job
    DIR/cases/<case_id>/result.nc      the job's dataset (ok cases only); its SHA-256 is
                                       in summary.json (result_sha256)
    DIR/cases/<case_id>/interrupted.json  a case a stopped sweep did not finish
    DIR/.sweep.lock                    held (flock) while a sweep runs into DIR

Resume: each record stores ``sweep_key``, a hash of the job, the crankfilm version, the
fully resolved case (every field in SI, so an edited ``[vary]``, ``[set]`` or base case
file all count) and the contents of the files the case reads (``gas.table``). A case is
skipped when its record has the current key and is ``ok`` with its ``result.nc`` intact,
or is ``failed`` by its own job (a deterministic failure such as a film collapse would
only fail again) unless ``retry_failed`` is set. A failure of the machinery rather than
the job (a worker process died, the cluster lost the task) is recorded too, marked
``transient``, and always retried. A record that does not parse, or whose ``result.nc``
does not match its digest (a truncated file), is recomputed. Records of cases no longer
in the sweep are left alone and ignored.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from crankfilm.errors import CrankfilmError
from crankfilm.results.files import write_atomic
from crankfilm.results.netcdf import NETCDF_LOCK, save_dataset
from crankfilm.studies.faults import file_digest, result_intact
from crankfilm.studies.jobs import error_text
from crankfilm.studies.spec import SweepCase, SweepSpec

__all__ = ["INTERRUPTED_NAME", "RECORD_KEYS", "CaseOutcome", "case_dir", "read_record",
           "records", "reusable", "sweep_key", "write_interrupted", "write_record"]

#: Keys of a case record that are the sweep's bookkeeping, not the job's summary.
RECORD_KEYS = ("case_id", "status", "error", "transient", "overrides", "varied", "sweep_key",
               "job", "traceback", "result_sha256")
#: Marker of a case a stopped sweep did not finish (see :func:`write_interrupted`).
INTERRUPTED_NAME = "interrupted.json"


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


def case_dir(out_dir: Path, sc: SweepCase) -> Path:
    """The directory of a case's record."""
    return out_dir / "cases" / sc.case_id


def sweep_key(sc: SweepCase, job: str) -> str:
    """The resume key of a case run by the job named ``job``.

    The package version and the contents of the files the case reads (a gas.table) are
    part of it: an upgrade or an edited table makes the old records another case's.
    """
    from importlib.metadata import PackageNotFoundError, version

    from crankfilm.results.datasets import case_attributes

    try:
        release = version("crankfilm")
    except PackageNotFoundError:  # pragma: no cover - run from a source tree
        release = "unknown"
    files = {"gas.table": file_digest(sc.case.gas.table)} if sc.case.gas.table else {}
    text = json.dumps({"job": job, "case": case_attributes(sc.case), "version": release,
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


def _write_json(path: Path, rec: dict) -> None:
    text = json.dumps(_json_safe(rec), indent=2) + "\n"
    write_atomic(path, lambda p: p.write_text(text, encoding="utf-8"))


def read_record(out_dir: Path, sc: SweepCase) -> dict | None:
    """The case's ``summary.json``, or None if there is none or it does not parse."""
    try:
        rec = json.loads((case_dir(out_dir, sc) / "summary.json").read_text("utf-8"))
    except (OSError, ValueError):
        return None
    return rec if isinstance(rec, dict) else None


def reusable(rec: dict | None, key: str, out_dir: Path, sc: SweepCase,
             retry_failed: bool) -> bool:
    """Whether the record ``rec`` of ``sc`` stands for this run (see the module docstring)."""
    if rec is None or rec.get("sweep_key") != key:
        return False
    if rec.get("status") == "ok":
        return result_intact(case_dir(out_dir, sc) / "result.nc", rec.get("result_sha256"),
                             NETCDF_LOCK)
    return rec.get("status") == "failed" and not rec.get("transient") and not retry_failed


def _save_result(nc: Path, sc: SweepCase, key: str, res: dict[str, Any]) -> dict[str, Any]:
    """Write an ok result's dataset; a dataset netCDF cannot hold fails the case."""
    ds = res["dataset"].assign_attrs({"sweep.case_id": sc.case_id, "sweep.key": key})
    try:
        save_dataset(ds, nc)
    except Exception as exc:  # e.g. attributes netCDF cannot hold
        return {**res, "status": "failed", "traceback": traceback.format_exc(),
                "error": f"could not write result.nc: {error_text(exc)}"}
    return res


def write_record(out_dir: Path, sc: SweepCase, key: str, job: str,
                 res: dict[str, Any]) -> CaseOutcome:
    """Write a finished case: ``result.nc`` (ok cases), then ``summary.json``."""
    d = case_dir(out_dir, sc)
    d.mkdir(parents=True, exist_ok=True)
    nc = d / "result.nc"
    if res["status"] == "ok":
        res = _save_result(nc, sc, key, res)
    status, error = res["status"], res.get("error", "")
    if status != "ok":
        nc.unlink(missing_ok=True)
    digest = file_digest(nc) if status == "ok" else None
    summary = {k: v for k, v in res.get("summary", {}).items() if k not in RECORD_KEYS}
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
        "job": job,
        **({"result_sha256": digest} if digest else {}),
    }
    if status != "ok":
        rec["traceback"] = res.get("traceback", "")
    # summary.json last: its presence with the current key is what marks the case done.
    _write_json(d / "summary.json", rec)
    (d / INTERRUPTED_NAME).unlink(missing_ok=True)
    return CaseOutcome(sc.case_id, sc.bearing_model, status, error, True)


def write_interrupted(out_dir: Path, sc: SweepCase, key: str, job: str) -> None:
    """Mark a case the sweep was stopped before: ``interrupted.json`` beside (never as) its
    ``summary.json``, which keeps meaning "done"; a rerun computes the case and drops it."""
    d = case_dir(out_dir, sc)
    d.mkdir(parents=True, exist_ok=True)
    _write_json(d / INTERRUPTED_NAME, {
        "case_id": sc.case_id, "status": "interrupted", "sweep_key": key, "job": job,
        "error": "the sweep was stopped (SIGINT or SIGTERM) before this case finished",
        "time": time.strftime("%Y-%m-%dT%H:%M:%S%z")})


def records(spec: SweepSpec, out: Path) -> list[dict]:
    """Every case's record, in the sweep's order, each checked to be of that case.

    Raises
    ------
    CrankfilmError
        If a case has no record, or its record is of another case.
    """
    recs = []
    for sc in spec.cases:
        rec = read_record(out, sc)
        if rec is None:
            raise CrankfilmError(f"case {sc.case_id} has no record in {case_dir(out, sc)}; "
                                 "run the sweep first")
        if rec.get("sweep_key") != sweep_key(sc, str(rec.get("job"))):
            raise CrankfilmError(f"the record in {case_dir(out, sc)} is of another case "
                                 "(the sweep or its base case changed); run the sweep again")
        recs.append(rec)
    return recs
