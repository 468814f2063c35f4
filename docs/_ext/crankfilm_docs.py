"""Sphinx extension of the crankfilm docs: writes the generated pages before the build.

``_generated/validation.md`` comes from :mod:`crankfilm.validation` (the functions the
verification tests call) and ``_generated/case_fields.md`` from the case schema.
"""

from __future__ import annotations

from pathlib import Path


def _write_if_changed(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


def _generate(app) -> None:
    import case_reference
    import gen_validation

    out = Path(app.srcdir) / "_generated"
    _write_if_changed(out / "case_fields.md", case_reference.markdown())
    _write_if_changed(out / "validation.md", gen_validation.markdown(out / "validation.json"))


def setup(app):
    app.connect("builder-inited", _generate)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
