"""``reproduce`` writes each output atomically: a write interrupted halfway (a full disk, a
signal) leaves the previous file whole and no temporary file behind.

The studies themselves are stood in for (their numbers are not the point): two runs of
the baseline point, a figure, and fixed findings; everything reproduce writes from them
is written for real.
"""

from __future__ import annotations

import errno
import io
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from crankfilm.studies import reproduce as rp
from crankfilm.studies.findings import Finding

BEARINGS = ("main_bearing", "sub_bearing")
OUTPUTS = ("fig03.png", "table2.csv", "findings.json", "findings.csv", "report.html")


def _row(model: str, power: float) -> dict:
    r = {"case_id": f"c000-{model}", "bearing_model": model, "status": "ok", "error": "",
         "converged": True, "cycles": 10, "stability.piston_max_multiplier": 0.5,
         "stability.shaft_max_multiplier": 0.6}
    for b in BEARINGS:
        r.update({f"{b}.power_W": power, f"{b}.max_eccentricity_ratio": 0.3,
                  f"{b}.leakage_cm3_per_h": 500.0})
    return r


def _results(out_dir, *args, **kwargs) -> dict[str, rp.StudyResult]:
    study = rp.Study("baseline", "baseline", ("fig03",), {})
    rows = [_row("finite", 4.3), _row("short", 4.1)]
    return {"baseline": rp.StudyResult(study, pd.DataFrame(rows),
                                       {r["case_id"]: None for r in rows})}


def _figures(results) -> dict[str, Figure]:
    fig = Figure(figsize=(2, 2))
    fig.add_subplot().plot(np.arange(5.0), np.arange(5.0) ** 2)
    return {"fig03": fig}


def _findings(results, decompositions=None) -> list[Finding]:
    return [Finding("Finite model: higher bearing friction power than the short model.",
                    "4.3 W against 4.1 W", True)]


@pytest.fixture
def stand_ins(monkeypatch):
    monkeypatch.setattr(rp, "run_studies", _results)
    monkeypatch.setattr(rp, "figures", _figures)
    monkeypatch.setattr(rp, "findings", _findings)


def _cut_short(target: str, monkeypatch) -> None:
    """Make the writes of ``target`` (or of a temporary file named after it) put half of
    their bytes on disk, then fail as a full disk does."""

    def cut(path, data: bytes) -> None:
        Path(path).write_bytes(data[: len(data) // 2])
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    def hit(path) -> bool:
        return isinstance(path, str | Path) and target in Path(path).name

    savefig, to_csv, write_text = Figure.savefig, pd.DataFrame.to_csv, Path.write_text

    def cut_savefig(self, fname, *args, **kwargs):
        if not hit(fname):
            return savefig(self, fname, *args, **kwargs)
        buf = io.BytesIO()
        savefig(self, buf, *args, format="png", **kwargs)
        cut(fname, buf.getvalue())

    def cut_to_csv(self, path_or_buf=None, *args, **kwargs):
        if not hit(path_or_buf):
            return to_csv(self, path_or_buf, *args, **kwargs)
        cut(path_or_buf, to_csv(self, None, *args, **kwargs).encode())

    def cut_write_text(self, data, *args, **kwargs):
        if not hit(self):
            return write_text(self, data, *args, **kwargs)
        cut(self, data.encode())

    monkeypatch.setattr(Figure, "savefig", cut_savefig)
    monkeypatch.setattr(pd.DataFrame, "to_csv", cut_to_csv)
    monkeypatch.setattr(Path, "write_text", cut_write_text)


@pytest.mark.parametrize("target", OUTPUTS)
def test_an_interrupted_write_leaves_the_previous_file_whole(tmp_path, stand_ins,
                                                            monkeypatch, target):
    rp.reproduce(tmp_path)
    before = {name: (tmp_path / name).read_bytes() for name in OUTPUTS}
    assert all(before.values())
    _cut_short(target, monkeypatch)
    with pytest.raises(OSError, match="No space left"):
        rp.reproduce(tmp_path)
    assert (tmp_path / target).read_bytes() == before[target]
    assert not [p.name for p in tmp_path.iterdir() if ".tmp" in p.name]
