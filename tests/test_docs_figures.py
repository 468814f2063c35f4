"""The documentation's own figures: the mechanism sketch and the gallery's image settings."""

from __future__ import annotations

import importlib.util
import runpy
import xml.etree.ElementTree as ET
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"


def _sketch_module():
    spec = importlib.util.spec_from_file_location("mechanism_sketch",
                                                  DOCS / "_ext" / "mechanism_sketch.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_mechanism_sketch_script_writes_an_svg_with_both_views(tmp_path):
    out = _sketch_module().main(tmp_path / "mechanism.svg")
    root = ET.parse(out).getroot()
    assert root.tag.endswith("svg")
    # one axes group per view (top and side), drawn by matplotlib
    axes = [g for g in root.iter() if g.get("id", "").startswith("axes_")]
    assert len(axes) == 2


def test_mechanism_sketch_is_committed_and_shown_on_theory_and_landing_pages():
    assert (DOCS / "_static" / "mechanism.svg").stat().st_size > 10_000
    for page in ("theory.md", "index.md"):
        assert "```{figure} _static/mechanism.svg" in (DOCS / page).read_text()


def test_gallery_writes_each_figure_also_at_twice_the_resolution():
    conf = runpy.run_path(str(DOCS / "conf.py"))
    assert "2x" in conf["sphinx_gallery_conf"]["image_srcset"]
