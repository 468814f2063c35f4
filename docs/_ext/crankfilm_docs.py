"""Sphinx extension of the crankfilm docs: writes the generated pages before the build.

Nothing here computes a result: ``_generated/validation.md`` renders the rows the
verification tests stored (``_generated/validation.json``), ``_generated/perf_<name>.md``
the stored benchmark runs (``benchmarks/results``), ``_generated/reproduce_findings.md``
a stored full reproduction (``data/reproduce``); ``_generated/case_fields.md`` comes from
the case schema and ``_generated/public_api.md`` from ``crankfilm.__all__``.
"""

from __future__ import annotations

import inspect
from pathlib import Path


def _write_if_changed(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


def public_api() -> str:
    """A table of ``crankfilm.__all__``: each name, what it is (its docstring's first line)
    and where it is defined (a link to its page in the package reference)."""
    import crankfilm

    rows = ["| name | what it is | defined in |", "|---|---|---|"]
    for name in sorted(n for n in crankfilm.__all__ if not n.startswith("_")):
        obj = getattr(crankfilm, name)
        first = (inspect.getdoc(obj) or "").split("\n\n")[0].replace("\n", " ")
        first = first.replace("|", "\\|")
        if inspect.ismodule(obj):  # a sub-model's module (crankfilm.flow_factors)
            target, role = obj.__name__, "mod"
        else:
            target = f"{obj.__module__}.{obj.__qualname__}"
            role = "class" if inspect.isclass(obj) else "func"
        rows.append(f"| `crankfilm.{name}` | {first} | "
                    f"{{py:{role}}}`{target}` |")
    return "\n".join(rows) + "\n"


def _generate(app) -> None:
    import case_reference
    import gen_performance
    import gen_reproduce
    import gen_validation

    out = Path(app.srcdir) / "_generated"
    _write_if_changed(out / "case_fields.md", case_reference.markdown())
    _write_if_changed(out / "public_api.md", public_api())
    _write_if_changed(out / "validation.md", gen_validation.markdown(out / "validation.json"))
    _write_if_changed(out / "reproduce_findings.md", gen_reproduce.markdown())
    for name in gen_performance.BENCHMARKS:
        _write_if_changed(out / f"perf_{name}.md", gen_performance.markdown(name))


def setup(app):
    app.connect("builder-inited", _generate)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
