"""The crank-angle CSV tables (crankfilm.config.tables): the load table of ``orbit`` and
the measured pressure of the ``table`` gas model, read with pandas; every bad table is one
InputError naming the file or the column."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import settings

from crankfilm.config.tables import read_load_table, read_pressure_table
from crankfilm.errors import InputError

FUZZ = settings(deadline=None, derandomize=True, database=None, max_examples=100)


def write_table(path, deg, fx, fy, header="crank_angle_deg,F_x_N,F_y_N"):
    rows = [header] + [f"{a:g},{x:.10g},{y:.10g}" for a, x, y in zip(deg, fx, fy, strict=True)]
    path.write_text("\n".join(rows) + "\n")
    return path


def test_load_table_keeps_its_rows_and_accepts_a_closing_row(tmp_path):
    p = write_table(tmp_path / "t.csv", [-90, 0, 90, 180, 270], [0, 10, 20, 30, 0],
                    [1, 1, 1, 1, 1])
    deg, force = read_load_table(p)  # 270 deg closes onto -90
    assert deg.tolist() == [-90, 0, 90, 180]
    assert force.tolist() == [[0, 1], [10, 1], [20, 1], [30, 1]]
    closed = write_table(tmp_path / "c.csv", [0, 120, 240, 360], [1, 2, 3, 1], [0, 0, 0, 0])
    assert read_load_table(closed)[0].tolist() == [0, 120, 240]
    bad = write_table(tmp_path / "b.csv", [0, 120, 240, 360], [1, 2, 3, 4], [0, 0, 0, 0])
    with pytest.raises(InputError, match="closes the cycle and must equal the row at 0 deg"):
        read_load_table(bad)


def test_load_table_comments_columns_in_any_order_and_extra_columns(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("# loads\nF_y_N, note ,crank_angle_deg,F_x_N\n\n1,a,0,2\n  # mid\n3,b,90,4,9\n")
    deg, force = read_load_table(p)
    assert deg.tolist() == [0, 90] and force.tolist() == [[2, 1], [4, 3]]


@pytest.mark.parametrize(("text", "field", "words"), [
    ("", "LOADS", "is empty"),
    ("# only a comment\n", "LOADS", "is empty"),
    ("crank_angle_deg,F_x_N\n0,1\n90,2\n", "F_y_N", "column required in t.csv (have "
                                                     "crank_angle_deg, F_x_N)"),
    ("crank_angle_deg,F_x_N,F_y_N\n", "LOADS", "has 0 data row(s); needs at least 2"),
    ("crank_angle_deg,F_x_N,F_y_N\n0,1,2\n", "LOADS", "has 1 data row(s)"),
    ("crank_angle_deg,F_x_N,F_y_N\n0,1,2\n90,nan,2\n", "F_x_N", "row 3 of t.csv: must be a "
                                                                "finite number"),
    ("crank_angle_deg,F_x_N,F_y_N\n0,1,inf\n90,heavy,2\n", "F_y_N", "row 2 of t.csv"),
    ("crank_angle_deg,F_x_N,F_y_N\n0,1\n90,1,2\n", "F_y_N", "row 2 of t.csv"),
    ("crank_angle_deg,F_x_N,F_y_N\n0,1,2\n90,1,2\n45,1,2\n", "crank_angle_deg",
     "row 4 of t.csv: crank angles must increase strictly"),
    ("crank_angle_deg,F_x_N,F_y_N\n0,1,2\n400,1,2\n", "crank_angle_deg",
     "must span one revolution at most"),
    ("crank_angle_deg,F_x_N,F_y_N\n0,1,2\n1e400,1,2\n", "crank_angle_deg", "row 3"),
    ("crank_angle_deg,F_x_N,F_y_N\n0,1,2\n180,1,2\n360,5,2\n", "F_x_N, F_y_N",
     "closes the cycle"),
])
def test_bad_load_tables_name_the_file_or_the_column(tmp_path, text, field, words):
    p = tmp_path / "t.csv"
    p.write_text(text)
    with pytest.raises(InputError) as info:
        read_load_table(p)
    assert info.value.field == field and words in info.value.why, info.value


def test_load_table_that_is_not_utf8_text(tmp_path):
    p = tmp_path / "t.csv"
    p.write_bytes("crank_angle_deg,F_x_N,F_y_N\n0,1,2\n90,1,2\n".encode("utf-16"))
    with pytest.raises(InputError, match="UTF-16") as info:
        read_load_table(p)
    assert info.value.field == "LOADS"
    with pytest.raises(InputError, match="no such file"):
        read_load_table(tmp_path / "none.csv")


def test_pressure_table_is_sorted_by_crank_angle(tmp_path):
    p = tmp_path / "p.csv"
    p.write_text("# measured\np_cyl_Pa,crank_angle_deg,T\n2e5,90,1\n1e6,0,1\n5e5,270,1\n"
                 "1e5,180,1\n")
    deg, pr = read_pressure_table(p)
    np.testing.assert_array_equal(deg, [0, 90, 180, 270])
    np.testing.assert_array_equal(pr, [1e6, 2e5, 1e5, 5e5])


@pytest.mark.parametrize(("text", "words"), [
    ("", "needs columns crank_angle_deg, p_cyl_Pa; has ()"),
    ("angle,p\n0,1e6\n90,2e5\n180,1e5\n270,5e5\n", "needs columns crank_angle_deg, p_cyl_Pa; "
                                                  "has ('angle', 'p')"),
    ("crank_angle_deg,p_cyl_Pa\n0,1e6\n90,2e5\n180,1e5\n", "needs at least 4 rows, has 3"),
    ("crank_angle_deg,p_cyl_Pa\n0,1e6\n90,x\n180,1e5\n270,5e5\n", "empty or non-numeric"),
    ("crank_angle_deg,p_cyl_Pa\n0,1e6\n90,\n180,1e5\n270,5e5\n", "empty or non-numeric"),
    ("crank_angle_deg,p_cyl_Pa\n0,1e6\n90,-5\n180,1e5\n270,5e5\n", "must be positive"),
    ("crank_angle_deg,p_cyl_Pa\n0,1e6\n90,2e5\n180,1e5\n360,5e5\n", "must lie in [0, 360)"),
    ("crank_angle_deg,p_cyl_Pa\n0,1e6\n90,2e5\n90,1e5\n270,5e5\n", "must be distinct"),
    ("crank_angle_deg,p_cyl_Pa\n0,1e6,1\n90,2e5\n180,1e5\n270,5e5\n", "not a readable CSV"),
    ("crank_angle_deg,p_cyl_Pa\n0,1e6\n90,2e5,1\n180,1e5\n270,5e5\n", "not a readable CSV"),
])
def test_bad_pressure_tables_name_the_field(tmp_path, text, words):
    p = tmp_path / "p.csv"
    p.write_text(text)
    with pytest.raises(InputError) as info:
        read_pressure_table(p, "gas.table")
    assert info.value.field == "gas.table" and info.value.value == str(p)
    assert words in info.value.why, info.value.why
    with pytest.raises(InputError, match="no such file"):
        read_pressure_table(tmp_path / "none.csv")
