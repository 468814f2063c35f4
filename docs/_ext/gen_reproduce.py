"""The reproducing page's findings table, from a stored full ``crankfilm reproduce``.

``docs/data/reproduce/findings.json`` is the ``findings.json`` of a full run, copied as
written; ``run.json`` beside it says which run (command, commit, date, run counts, time).
Fields a finding may carry besides the verdict (``quote``, ``criterion``, ``margin``,
``reason``) are shown when present. Run alone to print the table:
``python docs/_ext/gen_reproduce.py``.
"""

from __future__ import annotations

import json
from pathlib import Path

DATA = Path(__file__).resolve().parents[1] / "data" / "reproduce"
#: Optional fields of a finding, shown as columns when any finding has them.
EXTRA = (("quote", "the paper's words"), ("criterion", "criterion"), ("margin", "margin"))


def _cell(x) -> str:
    if isinstance(x, float):
        x = f"{x:.3g}"
    return " ".join(str(x).split()).replace("|", "\\|")


def _verdict(f: dict) -> str:
    return "holds" if f.get("holds") else "**does not hold**"


def _under(f: dict, models: list[str]) -> str:
    cav = f.get("cavitation") or {}
    if not cav:
        return ", ".join(f.get("holds_under", [])) or "–"
    return "; ".join(f"{m}: {cav[m]['verdict']}" for m in models if m in cav)


def _summary(run: dict, findings: list[dict]) -> str:
    held = sum(bool(f.get("holds")) for f in findings)
    return (f"`{run['command']}` at {run['numerics']} numerics, commit {run['commit']}, "
            f"{run['date']}: {run['runs']} runs, {run['failed']} failed, "
            f"{run['attracting']} on attracting orbits of both the piston and the shaft; "
            f"**{held} of the {len(findings)} findings hold**. The run took "
            f"{run['seconds'] / 60:.0f} min ({run['seconds']:.0f} s) on "
            f"{run['machine']}." + (f" The verdicts were {run['judged']}." if run.get("judged")
                                    else ""))


def markdown(data: Path = DATA) -> str:
    """The run's summary line, the findings table and the reasons given."""
    stored = json.loads((data / "findings.json").read_text())
    run = json.loads((data / "run.json").read_text())
    findings, models = stored["findings"], stored.get("cavitation_models", [])
    extra = [(k, head) for k, head in EXTRA if any(k in f for f in findings)]
    head = ["the paper found", *(h for _, h in extra), "crankfilm, full run", "verdict",
            "per cavitation model (bearing findings)"]
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for f in findings:
        cells = [f["finding"], *(f.get(k, "") for k, _ in extra), f.get("ours", ""),
                 _verdict(f), _under(f, models)]
        rows.append("| " + " | ".join(_cell(c) for c in cells[:-2]) + " | "
                    + cells[-2] + " | " + _cell(cells[-1]) + " |")
    out = [_summary(run, findings), "", *rows, ""]
    reasons = [f for f in findings if f.get("reason")]
    if reasons:
        out += ["Why, where the run says:", ""]
        out += [f"- **{_cell(f['finding'])}** {_cell(f['reason'])}" for f in reasons]
        out.append("")
    return "\n".join(out)


if __name__ == "__main__":
    print(markdown())
