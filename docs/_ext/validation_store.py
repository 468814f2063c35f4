"""The stored validation rows: what a test session records, and the check of the stored
file against it.

The verification tests hand their rows to a :class:`Recorder` (a fixture of
``tests/verification/conftest.py``). At the end of the session :func:`finish` compares
them with the stored file (``docs/_generated/validation.json``, or
``$CRANKFILM_VALIDATION_JSON``): a section whose every row was recorded replaces the
stored one, and any recorded row that differs from the stored one beyond round-off, or
is not in it, makes the stored file stale, which fails the session.
"""

from __future__ import annotations

import dataclasses
import datetime
import json
import os
import subprocess
from pathlib import Path

import gen_validation

#: A number is taken as unchanged when it moved by at most this relative amount (the
#: page's six digits) ...
ROUND_OFF = 1e-6
#: ... or by at most this share of the row's allowed error: iterative solves stopped at
#: their tolerances differ that little between machines, and the verdict cannot move.
TOLERANCE_SHARE = 1e-3
#: The repository (its commit is stored with the rows).
ROOT = gen_validation.STORE.parents[2]
_TEXT_FIELDS = ("group", "case", "quantity", "tolerance", "kind", "source", "unit")


def store_path() -> Path:
    """``$CRANKFILM_VALIDATION_JSON`` if set, else the committed file."""
    env = os.environ.get("CRANKFILM_VALIDATION_JSON")
    return Path(env) if env else gen_validation.STORE


@dataclasses.dataclass
class Recorder:
    """Rows of each section by (case, quantity), and the tests that computed them."""

    rows: dict[str, dict[tuple[str, str], dict]] = dataclasses.field(default_factory=dict)
    tests: dict[str, set[str]] = dataclasses.field(default_factory=dict)

    def add(self, key: str, rows, test: str) -> None:
        if key not in {s.key for s in gen_validation.SECTIONS}:
            raise KeyError(f"no validation section {key!r}")
        section = self.rows.setdefault(key, {})
        for c in rows:
            section[(c.case, c.quantity)] = dataclasses.asdict(c)
        self.tests.setdefault(key, set()).add(test)


def _differs(a: dict, b: dict) -> str | None:
    """What differs between two stored rows beyond round-off, or None."""
    for f in _TEXT_FIELDS:
        if a[f] != b[f]:
            return f"{f} {a[f]!r} -> {b[f]!r}"
    allowed = b["tolerance"] * (abs(b["reference"]) if b["kind"] == "rel" else 1.0)
    for f in ("computed", "reference"):
        d = abs(a[f] - b[f])
        if d > ROUND_OFF * max(abs(a[f]), abs(b[f])) and d > TOLERANCE_SHARE * allowed:
            return f"{f} {a[f]:.9g} -> {b[f]:.9g}"
    return None


def stale(stored: dict | None, recorded: dict[tuple[str, str], dict],
          complete: bool) -> list[str]:
    """Why a stored section does not match the recorded rows (empty: it matches)."""
    if stored is None:
        return ["no stored rows"]
    old = {(r["case"], r["quantity"]): r for r in stored["rows"]}
    out = [f"new row {k}" for k in recorded if k not in old]
    out += [f"{k}: {why}" for k, r in recorded.items() if k in old
            and (why := _differs(old[k], r))]
    if complete:
        out += [f"row {k} no longer computed" for k in old if k not in recorded]
    return out


def _commit(root: Path) -> str:
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                              text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no",
                                "src", "tests"],
                               cwd=root, capture_output=True, text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head + ("+dirty" if dirty else "")


def finish(rec: Recorder, durations: dict[str, float], path: Path) -> list[str]:
    """Compare the recorded rows with the file at ``path``; rewrite the complete sections
    that changed. Returns one message per stale section (empty: the file is current)."""
    import crankfilm

    data = json.loads(path.read_text()) if path.exists() else {"sections": {}}
    check = path.exists()
    messages, changed = [], False
    now = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
    for s in gen_validation.SECTIONS:
        recorded = rec.rows.get(s.key)
        if not recorded:
            continue
        complete = len(recorded) == s.size()
        reasons = stale(data["sections"].get(s.key), recorded, complete)
        if reasons and check:
            messages.append(f"{s.title} ({s.key}): " + "; ".join(reasons[:3])
                            + (f" (+{len(reasons) - 3} more)" if len(reasons) > 3 else ""))
        if complete and reasons:
            tests = sorted(rec.tests[s.key])
            data["sections"][s.key] = {
                "title": s.title, "rows": list(recorded.values()), "tests": tests,
                "seconds": sum(durations.get(t, 0.0) for t in tests), "recorded": now,
                "version": crankfilm.__version__, "commit": _commit(ROOT)}
            changed = True
    if changed:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(data, indent=1, ensure_ascii=False) + "\n")
    return messages
