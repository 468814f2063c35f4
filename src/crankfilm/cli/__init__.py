"""The ``crankfilm`` command line: one typer app, one module per command.

- :mod:`~crankfilm.cli.app`: the app, its guard (every failure one ``error:`` line) and
  the one place where the commands are registered;
- :mod:`~crankfilm.cli.options`: option types the commands share (choices from
  :mod:`crankfilm.constants`, journal sizes with units, the case argument, ``--set``);
- :mod:`~crankfilm.cli.usage`: typer's usage errors as ``--option = value: why``;
- :mod:`~crankfilm.cli.display`: the one table layout and the progress bars;
- one module per command, each defining its command function and nothing global:
  ``bearing``, ``orbit``, ``piston``, ``run``, ``loads``, ``case`` (``show``, ``new``),
  ``sweep``, ``reproduce``;
- :mod:`~crankfilm.cli.harness`: runs the command line in-process (fuzz tests, benchmarks).

The command line is the top layer: it imports from every layer below (studies, runs,
results, config, dynamics, film, mechanism, the leaf modules); nothing imports it.
"""

from __future__ import annotations

from crankfilm.cli.app import app, main

__all__ = ["app", "main"]
