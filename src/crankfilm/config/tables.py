"""The crank-angle CSV tables a user gives, read with pandas into checked SI arrays.

- the measured cylinder pressure of the ``table`` gas model (``gas.table``): columns
  ``crank_angle_deg``, ``p_cyl_Pa``;
- the load table of ``crankfilm orbit`` (``LOADS``): columns ``crank_angle_deg``,
  ``F_x_N``, ``F_y_N`` over one revolution.

Every problem is an :class:`~crankfilm.errors.InputError` naming the file or the column,
the value and what is allowed.
"""

from __future__ import annotations

import io
import warnings
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from crankfilm.errors import InputError
from crankfilm.textfiles import check_readable, read_text

if TYPE_CHECKING:  # pandas is imported where a table is read: it costs ~0.4 s
    import pandas as pd

__all__ = ["LOAD_COLUMNS", "PRESSURE_COLUMNS", "read_load_table", "read_pressure_table"]

#: Columns a pressure table must have (others are ignored).
PRESSURE_COLUMNS = ("crank_angle_deg", "p_cyl_Pa")
#: Columns a load table must have (others are ignored).
LOAD_COLUMNS = ("crank_angle_deg", "F_x_N", "F_y_N")


def read_pressure_table(path: str | Path, field_name: str = "gas.table"
                        ) -> tuple[NDArray, NDArray]:
    """Read a measured p–φ curve.

    The CSV has a header naming the columns ``crank_angle_deg`` and ``p_cyl_Pa``
    (absolute pressure; other columns are ignored), as written by ``crankfilm loads``;
    ``#`` starts a comment.

    Parameters
    ----------
    path
        CSV file.
    field_name
        Field named in error messages.

    Returns
    -------
    deg, p
        Crank angles in [0, 360) sorted ascending [deg] and pressures [Pa].

    Raises
    ------
    InputError
        If the file is missing, unreadable or its values make no periodic curve.
    """
    import pandas as pd

    path = check_readable(path, field_name, "file")

    def bad(why: str) -> InputError:
        return InputError(field_name, str(path), why)

    try:
        with warnings.catch_warnings():
            # A row longer than the header would silently become an index: refuse it.
            warnings.simplefilter("error", pd.errors.ParserWarning)
            df = pd.read_csv(path, comment="#", encoding="utf-8", skipinitialspace=True,
                             index_col=False)
    except pd.errors.EmptyDataError:
        df = pd.DataFrame()
    except (OSError, ValueError, pd.errors.ParserWarning) as exc:
        raise bad(f"not a readable CSV ({exc})") from None
    df.columns = [str(c).strip() for c in df.columns]
    if not set(PRESSURE_COLUMNS) <= set(df.columns):
        raise bad(f"needs columns {', '.join(PRESSURE_COLUMNS)}; has {tuple(df.columns)}")
    deg, p = (pd.to_numeric(df[c], errors="coerce").to_numpy(float) for c in PRESSURE_COLUMNS)
    if deg.size < 4:
        raise bad(f"needs at least 4 rows, has {deg.size}")
    if not (np.all(np.isfinite(deg)) and np.all(np.isfinite(p))):
        raise bad("has empty or non-numeric values")
    if np.any(p <= 0):
        raise bad("pressures must be positive (absolute, Pa)")
    if np.any(deg < 0) or np.any(deg >= 360):
        raise bad("crank angles must lie in [0, 360) deg")
    order = np.argsort(deg)
    deg, p = deg[order], p[order]
    if np.any(np.diff(deg) <= 0):
        raise bad("crank angles must be distinct")
    return deg, p


def _load_cells(path: str | Path) -> pd.DataFrame:
    """The load table's cells as stripped text, the columns of :data:`LOAD_COLUMNS`."""
    import pandas as pd

    p = Path(path)
    text = read_text(p, "LOADS", "file (a CSV with columns " + ", ".join(LOAD_COLUMNS) + ")")
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise InputError("LOADS", str(path), "is empty; needs a header "
                         + ",".join(LOAD_COLUMNS) + " and at least 2 rows")
    try:
        header = pd.read_csv(io.StringIO(lines[0]), header=None, dtype=str,
                             keep_default_na=False).iloc[0].str.strip().tolist()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", pd.errors.ParserWarning)  # longer rows: cut
            df = pd.read_csv(io.StringIO("\n".join(lines)), dtype=str, keep_default_na=False,
                             index_col=False, usecols=lambda c: c.strip() in LOAD_COLUMNS)
    except ValueError as exc:  # pandas' ParserError is one
        raise InputError("LOADS", str(path), f"not a readable CSV ({exc})") from None
    df.columns = [c.strip() for c in df.columns]
    for col in LOAD_COLUMNS:
        if col not in df.columns:
            raise InputError(col, "<missing>", f"column required in {p.name} (have "
                             f"{', '.join(header) or 'none'})")
    return df.loc[:, ~df.columns.duplicated()][list(LOAD_COLUMNS)].fillna("")


def read_load_table(path: str | Path) -> tuple[NDArray, NDArray]:
    """Read a load table (CSV with a header; ``#`` lines are comments).

    Returns
    -------
    deg, force
        Strictly increasing crank angles spanning less than one revolution [deg], shape
        (n,), and the load (W_X, W_Y) on the journal [N], shape (n, 2). A closing row at
        the first angle + 360 deg must repeat the first row and is dropped.

    Raises
    ------
    InputError
        Naming the file or the column, the offending value and what is allowed.
    """
    import pandas as pd

    name = Path(path).name
    cells = _load_cells(path)
    text = cells.apply(lambda col: col.str.strip())
    data = text.apply(pd.to_numeric, errors="coerce").to_numpy(float)
    bad_cells = np.argwhere(~np.isfinite(data))  # row-major: the first row, then column
    if bad_cells.size:
        r, k = bad_cells[0]
        raise InputError(LOAD_COLUMNS[k], text.iat[r, k] or "<empty>",
                         f"row {r + 2} of {name}: must be a finite number")
    if data.shape[0] < 2:
        raise InputError("LOADS", str(path), f"has {data.shape[0]} data row(s); needs at least 2")
    deg, force = data[:, 0], data[:, 1:]
    if np.any(np.diff(deg) <= 0.0):
        r = int(np.flatnonzero(np.diff(deg) <= 0.0)[0]) + 3
        raise InputError("crank_angle_deg", f"{deg[r - 2]:g}",
                         f"row {r} of {name}: crank angles must increase strictly")
    span = deg[-1] - deg[0]
    if np.isclose(span, 360.0, rtol=0.0, atol=1e-9):
        # A closing row at first + 360 deg repeats the first: it must agree with it.
        if not np.allclose(force[-1], force[0], rtol=1e-6, atol=1e-9):
            raise InputError("F_x_N, F_y_N", f"{force[-1, 0]:g}, {force[-1, 1]:g}",
                             f"the row at {deg[-1]:g} deg closes the cycle and must equal the "
                             f"row at {deg[0]:g} deg ({force[0, 0]:g}, {force[0, 1]:g})")
        deg, force = deg[:-1], force[:-1]
    elif span > 360.0:
        raise InputError("crank_angle_deg", f"{deg[0]:g} to {deg[-1]:g}",
                         "must span one revolution at most (360 deg)")
    return deg.copy(), force.copy()
