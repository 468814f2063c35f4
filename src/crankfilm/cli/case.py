"""``crankfilm case show|new``: show a resolved case, start a new one."""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Annotated

import typer

from crankfilm.cli.options import CaseArg, SetOpt, load_cli_case
from crankfilm.errors import InputError


def show(case: CaseArg = None, sets: SetOpt = None) -> None:
    """Print the resolved case (defaults and overrides applied) as TOML with units."""
    from crankfilm.config import case_to_text

    typer.echo(case_to_text(load_cli_case(case, sets)), nl=False)


def new(
    name: Annotated[str, typer.Argument(help="File to write, NAME.toml.", show_default=False)],
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")] = False,
) -> None:
    """Write a commented copy of the baseline case to start a new one from."""
    from crankfilm.config import baseline_text
    from crankfilm.results.files import check_names, prepare_out_dir, write_atomic

    path = Path(name)
    check_names(path, "NAME")
    if path.suffix != ".toml":
        raise InputError("NAME", name, "must end in .toml")
    if path.is_dir():
        raise InputError("NAME", name, "is a directory; name a file, NAME.toml")
    if os.path.lexists(path) and not path.is_file():
        raise InputError("NAME", name, "exists and is not a regular file")
    if path.exists() and not force:
        raise InputError("NAME", name, "already exists; pass --force to overwrite")
    if not path.parent.is_dir():
        raise InputError("NAME", name, f"directory {path.parent} does not exist")
    prepare_out_dir(path.parent, "NAME", need_bytes=1e5)
    # The name goes into a TOML string: keep it to what needs no escaping.
    stem = path.stem if re.fullmatch(r"[\w.+-]+", path.stem) else "case"
    text = re.sub(r'^name = ".*"$', f'name = "{stem}"', baseline_text(), count=1,
                  flags=re.MULTILINE)
    write_atomic(path, lambda p: p.write_text(text, encoding="utf-8"))
    typer.echo(f"wrote {path} (a copy of the baseline; edit it, then `crankfilm case show {path}`)")
