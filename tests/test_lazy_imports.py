"""Heavy libraries load where they are used, not at import: the command line, ``--help``
and loading a case stay quick (issue #19). Checked by ``sys.modules`` in a fresh process,
not by the clock."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

#: Libraries that cost tenths of a second to seconds to import, none needed to parse a
#: command line or to read a case.
HEAVY = ("pandas", "dask", "matplotlib", "numba", "CoolProp", "xarray", "scipy.sparse",
         "netCDF4", "distributed")


def loaded_after(code: str) -> set[str]:
    """The modules of :data:`HEAVY` (and pint, pydantic) loaded after running ``code``."""
    probe = ("import json, sys\n" + code + "\nprint(json.dumps(sorted(m for m in "
             f"{(*HEAVY, 'pint', 'pydantic')!r} if m in sys.modules)))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True)
    return set(json.loads(out.stdout.strip().splitlines()[-1]))


@pytest.mark.slow
def test_importing_the_command_line_loads_no_heavy_library_nor_the_case_schema():
    assert loaded_after("import crankfilm, crankfilm.cli") == set()


@pytest.mark.slow
@pytest.mark.parametrize("args", [["--help"], ["run", "--help"], ["piston", "--help"]])
def test_help_loads_no_heavy_library(args):
    code = ("from crankfilm.cli import main\ntry:\n    main(" + repr(args) + ")\n"
            "except SystemExit:\n    pass")
    # typer itself imports pydantic to coerce option values; the case schema stays unbuilt.
    assert loaded_after(code + "\nimport crankfilm.config.schema as s\n"
                        "assert s.case_adapter.cache_info().currsize == 0") <= {"pydantic"}


@pytest.mark.slow
def test_the_configuration_loads_neither_pandas_nor_pint_until_a_case_is_read():
    assert loaded_after("import crankfilm.config.limits") == set()
    assert loaded_after("from crankfilm.config import Case, load_case, validate") == {"pydantic"}


@pytest.mark.slow
def test_loading_a_case_needs_pint_and_pydantic_only_and_leaves_dask_importable():
    code = "import crankfilm\ncrankfilm.load_case(None, ['numerics.bearing_grid=36x12'])"
    assert loaded_after(code) == {"pint", "pydantic"}
    # pint is imported with dask hidden (crankfilm.units.pint_module); dask imports after.
    assert "dask" in loaded_after(code + "\nimport dask.base")


@pytest.mark.slow
def test_a_piston_run_without_files_loads_neither_xarray_nor_pandas():
    # xarray (with pandas) is imported where a dataset is made or a file written.
    code = ("from crankfilm.runs import run_piston, simulate\n"
            "from crankfilm.results import diagnose, netcdf, summaries")
    assert not loaded_after(code) & {"xarray", "pandas", "matplotlib", "dask"}
