"""The examples of ``bad_inputs.py``: bad inputs of every kind, by category.

Each generator returns :class:`Example` objects; files they need are written under the
temporary directory given. Every example is an input that validation can refuse.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from pathlib import Path

from crankfilm.config import SECTIONS, baseline_text

COARSE = ["--set", "numerics.piston_grid=16x4", "--set", "numerics.bearing_grid=16x4",
          "--set", "numerics.steps_per_cycle=36", "--set", "numerics.max_cycles=2"]
SIZES = {"--radius": "8mm", "--length": "19.5mm", "--clearance": "11um",
         "--viscosity": "5 mPa*s", "--speed": "3570rpm"}
SWEEP_SET = ('[set]\n"numerics.piston_grid" = "16x4"\n"numerics.steps_per_cycle" = 36\n'
             '"numerics.max_cycles" = 2\n')


@dataclass
class Example:
    """One bad input: its category, the arguments, and what the error must name."""

    category: str
    args: list[str]
    expect: tuple[str, ...]
    physical: bool = False
    label: str = field(default="")


# --------------------------------------------------------------------------------------
# generators


def _quantity_fields() -> list[tuple[str, str, bool, bool]]:
    """(dotted field, show unit, signed, may be zero) of every quantity field."""
    out = []
    for section, cls in SECTIONS.items():
        prefix = "eccentric_masses.balancer" if section == "eccentric_masses" else section
        if section == "sub_bearing":
            continue  # the same fields as main_bearing
        for f in cls.__dataclass_fields__.values():
            md = f.metadata
            if md.get("kind") != "quantity" or not md.get("show"):
                continue
            check = md["check"] or (lambda v: None)  # no check: any sign is valid
            signed = check(-1e-3) is None or f.name in ("suction_temperature",)
            zero = check(0.0) is None
            out.append((f"{prefix}.{f.name}", md["show"], signed, zero))
    return out


def case_field_examples() -> list[Example]:
    ex = []
    for name, u, signed, zero in _quantity_fields():
        bad = [f"nan {u}", f"inf {u}", f"-inf {u}", f"∞ {u}", f"{{'a': 1}} {u}",
               f"1e400 {u}", f"{u}*10**400", f"(19.5 {u}", f"5 {u}" * 2000, f"1e300 {u}",
               "thick", f"5 {u} {u}x", "4 furlong", f"5,5 {u}", f"0x10 {u}", "", "5 Hz"]
        if not signed:
            bad += [f"-1 {u}", f"-1e-300 {u}"]
        if not signed and not zero:
            bad += [f"0 {u}", f"1e-300 {u}"]
        if u not in ("kg",):
            bad.append("4 kg" if "g" not in u else "4 m")
        if "rad" not in u and u not in ("degC",):
            bad.append("5")
        ex += [Example("case field (--set)", ["case", "show", "--set", f"{name}={v}"],
                       (name,)) for v in bad]
    ex += [Example("case field (--set)", ["case", "show", "--set", f"operating.speed={v}"],
                   ("operating.speed",))
           for v in ("60 Hz", "60 1/s", "60 s^-1", "3570", "1e9 rpm")]
    ex += [Example("case field (--set)", ["case", "show", "--set",
                                          f"eccentric_masses.crank.angle={v}"],
                   ("eccentric_masses.crank.angle",)) for v in ("180", "3.14", "1e9 deg")]
    numerics = {
        "steps_per_cycle": ["1e9", "1000000000", "-5", "0", "12", "360.5", "abc",
                            str(10**30), "200000"],
        "piston_grid": ["6x4", "0x0", "100000x100000", "72x24x3", "-8x4", "٧٢x24", "7x24",
                        "72x", "x", "72 by 24", "1e3x24", "36x2"],
        "bearing_grid": ["6x4", "100000x100000", "1000x400", "9x24", "72x1"],
        "max_cycles": ["0", "-1", "1e12", "2.5"],
        "orbit_tolerance": ["nan", "inf", "0", "1", "-0.1", "1e400"],
        "collapse_fraction": ["nan", "0", "1", "2"],
        "bearing_model": ["long", ""], "cavitation": ["jfo", "5"],
    }
    for k, values in numerics.items():
        ex += [Example("case field (--set)", ["case", "show", "--set", f"numerics.{k}={v}"],
                       (f"numerics.{k}",)) for v in values]
    # the dimensionless fields of the rough surfaces (the dimensional ones are above)
    surfaces = {
        "asperity_density_radius": ["0", "-0.04", "2", "nan", "0.04 um", "1e400"],
        "asperity_ratio": ["0", "1", "0.5", "inf", "0.001 m"],
        "pattern_ratio": ["0", "0.1", "10", "-1", "1/9", "nan"],
        "skirt_poisson_ratio": ["0.5", "-0.1", "1", "0.3 GPa"],
        "boundary_friction": ["1", "-0.1", "2", "inf", "0.1 N"],
    }
    for k, values in surfaces.items():
        for section in ("piston", "main_bearing"):
            name = k.replace("skirt", "journal") if section != "piston" else k
            ex += [Example("case field (--set)", ["case", "show", "--set",
                                                  f"{section}.{name}={v}"],
                           (f"{section}.{name}",)) for v in values]
    cross = {"piston.skirt_length=200 mm": "piston.skirt_length",
             "piston.clearance=0.5 mm": "piston.clearance",
             "main_bearing.clearance=0.2 mm": "main_bearing.clearance",
             "rod.length=9 mm": "rod.length", "piston.bore_length=10 mm": "piston.bore_length",
             "operating.discharge_pressure=0.1 MPa": "operating.discharge_pressure",
             "crankshaft.pin_height=54 mm": "crankshaft.pin_height",
             "sub_bearing.height=54 mm": "sub_bearing.height",
             "piston.com_below_top=25 mm": "piston.com_below_top",
             "gas.polytropic_exponent=nan": "gas.polytropic_exponent",
             "gas.clearance_volume_ratio=inf": "gas.clearance_volume_ratio",
             "gas.model=table": "gas.table",
             "piston.roughness=4 um": "piston.roughness",
             "piston.crown_height=30 um": "piston.crown_height",
             "piston.taper=-30 um": "piston.taper", "piston.ovality=0.1 mm": "piston.ovality",
             "piston.crown_position=25 mm": "piston.crown_position"}
    ex += [Example("case rule (--set)", ["case", "show", "--set", s], (f,))
           for s, f in cross.items()]
    return ex


def set_syntax_examples() -> list[Example]:
    texts = ["piston", "=5", "piston.clearance", "a.b.c.d=1", "nosuch.field=1",
             "piston.nosuch=1 mm", "eccentric_masses.nope.angle=1 deg",
             "eccentric_masses.angle=1 deg", "..=1", "piston..clearance=1",
             "piston.clearance==5 um", "piston.clearance=5 um=6", "piston.clearance=",
             "oil.viscosity=5 mPa*s*", " . = ", "piston.clearance=5 um\n6 um",
             "numerics=5", "name=x"]
    return [Example("--set syntax", ["case", "show", "--set", t],
                    ("--set", "piston.", "eccentric_masses.", "oil.", "numerics", "nosuch",
                     "a.b", "name")) for t in texts]


def case_file_examples(tmp: Path, rng: random.Random) -> list[Example]:
    base = baseline_text()
    files: dict[str, bytes | None] = {
        "utf16.toml": base.encode("utf-16"),
        "latin1.toml": ("# café\n" + base).encode("latin-1"),
        "garbage.toml": bytes(rng.randrange(256) for _ in range(4000)),
        "empty.toml": b"", "nul.toml": base.encode()[:200] + b"\x00" + base.encode()[200:],
        "unclosed.toml": b"[oil\nviscosity = '5 mPa*s'\n",
        "dupkey.toml": (base + '\n[oil]\nviscosity = "6 mPa*s"\n').encode(),
        "deep.toml": ("a = " + "[" * 5000 + "]" * 5000 + "\n").encode(),
    }
    edits = {
        "oil_value.toml": ('[oil]\nviscosity = "5 mPa*s"', "oil = 5"),
        "ecc_num.toml": (None, "eccentric_masses = 5"),
        "list_value.toml": ('clearance = "4 um"', "clearance = [1, 2]"),
        "table_value.toml": ('clearance = "4 um"', "clearance = {a = 1}"),
        "bool_value.toml": ('clearance = "4 um"', "clearance = true"),
        "inf_value.toml": ('clearance = "4 um"', "clearance = inf"),
        "nan_value.toml": ('viscosity = "5 mPa*s"', "viscosity = nan"),
        "float_steps.toml": ("steps_per_cycle = 360", "steps_per_cycle = 1e9"),
        "int_steps.toml": ("steps_per_cycle = 360", "steps_per_cycle = 1000000000"),
        "int_grid.toml": ('piston_grid = "36x20"', "piston_grid = 72"),
        "date_value.toml": ('clearance = "4 um"', "clearance = 1979-05-27"),
        "unknown_section.toml": ("[oil]", '[valves]\nlift = "1 mm"\n\n[oil]'),
        "missing_section.toml": ('[oil]\nviscosity = "5 mPa*s"', ""),
        "missing_field.toml": ('clearance = "4 um"', ""),
        "skirt.toml": ('skirt_length = "20.0 mm"', 'skirt_length = "200 mm"'),
        "grid_small.toml": ('piston_grid = "36x20"', 'piston_grid = "6x4"'),
        "shaft_mass.toml": ('mass = "0.80 kg"', 'mass = "inf kg"'),
        "speed_hz.toml": ('speed = "3570 rpm"', 'speed = "60 Hz"'),
        "name_num.toml": ('name = "baseline"', "name = 5"),
        "ecc_list_num.toml": (None, "eccentric_masses = [5]"),
    }
    expect = {"empty.toml": ("operating",), "oil_value.toml": ("oil",),
              "ecc_num.toml": ("eccentric_masses",),
              "ecc_list_num.toml": ("eccentric_masses",),
              "list_value.toml": ("piston.clearance",), "table_value.toml": ("clearance",),
              "bool_value.toml": ("clearance",), "inf_value.toml": ("clearance",),
              "nan_value.toml": ("oil.viscosity",), "float_steps.toml": ("steps_per_cycle",),
              "int_steps.toml": ("steps_per_cycle",), "int_grid.toml": ("piston_grid",),
              "date_value.toml": ("clearance",), "unknown_section.toml": ("valves",),
              "missing_section.toml": ("oil",), "missing_field.toml": ("piston.clearance",),
              "skirt.toml": ("skirt_length",), "grid_small.toml": ("piston_grid",),
              "shaft_mass.toml": ("crankshaft.mass",), "speed_hz.toml": ("operating.speed",),
              "name_num.toml": ("name",)}
    for name, (old, new) in edits.items():
        if old is None:
            text = base.replace("[[eccentric_masses]]", "[[drop]]", 1)
            text = text[:text.index("[[drop]]")] + new + "\n"
        else:
            assert old in base, old
            text = base.replace(old, new, 1)
        files[name] = text.encode()
    ex = []
    for name, data in files.items():
        p = tmp / "cases" / name
        p.parent.mkdir(exist_ok=True)
        p.write_bytes(data)
        for cmd in (["case", "show"], ["loads", "--out", str(tmp / "o" / name)]):
            ex.append(Example("case file", [*cmd, str(p)], ("CASE", *expect.get(name, ()))))
    (tmp / "cases" / "adir.toml").mkdir(exist_ok=True)
    for p in (tmp / "cases" / "adir.toml", tmp / ("x" * 300 + ".toml"), tmp / "none.toml",
              tmp / "cases" / "utf16.toml" / "under.toml"):
        ex.append(Example("case file", ["case", "show", str(p)], ("CASE",)))
    return ex


def bearing_examples() -> list[Example]:
    ex = []
    for v in ("nan", "inf", "-inf", "1e-9", "0", "-1", "5", "1e300", "abc"):
        ex.append(Example("bearing (dimensionless)",
                          ["bearing", "--l-over-d", v, "--eccentricity", "0.5", "--json"],
                          ("--l-over-d",)))
    for v in ("1e-300", "nan", "inf", "1", "1.5", "-0.1", "0", "1e-9"):
        ex.append(Example("bearing (dimensionless)",
                          ["bearing", "--l-over-d", "0.5", "--eccentricity", v, "--json"],
                          ("--eccentricity",)))
    for opt, values in (("--grid", ("6x4", "100000x100000", "72by24", "0x0", "7x24",
                                    "1e9x1e9", "٧٢x24", "72x24" * 20)),
                        ("--model", ("long",)), ("--cavitation", ("swift",)),
                        ("--feed", ("both",))):
        ex += [Example("bearing (dimensionless)", ["bearing", "--l-over-d", "0.5",
                                                   "--eccentricity", "0.5", opt, v],
                       (opt,)) for v in values]
    dims = {**SIZES, "--load": "800N"}
    bad = {
        "--radius": ("1e300 mm", "1e-300 mm", "nan mm", "inf mm", "-8 mm", "8", "8 kg",
                     "8 mm*10**400", "(8 mm", "0.1 mm"),
        "--length": ("1e300 mm", "1e-300 mm", "nan mm", "0 mm", "19.5", "19.5 s"),
        "--clearance": ("11 mm", "1e-300 um", "nan um", "-11 um", "11", "0.2 mm"),
        "--viscosity": ("1e300 mPa*s", "1e-300 mPa*s", "nan mPa*s", "5", "5 Pa", "5 mPa*s*"),
        "--speed": ("60 Hz", "3570", "nan rpm", "1e300 rpm", "0 rpm", "3570 m", "60 1/s"),
        "--load": ("1e300 N", "nan N", "0 N", "-800 N", "800", "800 kg", "inf N"),
    }
    for opt, values in bad.items():
        for v in values:
            args = {**dims, opt: v}
            ex.append(Example("bearing (dimensional)",
                              ["bearing", *[x for kv in args.items() for x in kv],
                               "--grid", "36x12", "--json"], (opt,)))
    for opt in dims:
        args = {k: v for k, v in dims.items() if k != opt}
        ex.append(Example("bearing (dimensional)",
                          ["bearing", *[x for kv in args.items() for x in kv], "--json"],
                          (opt, "--load")))
    ex.append(Example("bearing (dimensional)", ["bearing", "--l-over-d", "0.5", "--radius",
                                                "8mm"], ("--radius", "--l-over-d")))
    return ex


def orbit_examples(tmp: Path, rng: random.Random) -> list[Example]:
    good = "crank_angle_deg,F_x_N,F_y_N\n" + "".join(f"{a},{100},{-500}\n"
                                                      for a in range(0, 360, 30))
    tables = {
        "no_column.csv": ("crank_angle_deg,F_x_N\n0,1\n90,2\n", ("F_y_N",)),
        "header_only.csv": ("crank_angle_deg,F_x_N,F_y_N\n", ("LOADS",)),
        "one_row.csv": ("crank_angle_deg,F_x_N,F_y_N\n0,1,2\n", ("LOADS",)),
        "nan.csv": (good.replace("100,-500", "nan,-500", 1), ("F_x_N",)),
        "inf.csv": (good.replace("100,-500", "100,inf", 1), ("F_y_N",)),
        "text.csv": (good.replace("100,-500", "heavy,-500", 1), ("F_x_N",)),
        "decreasing.csv": ("crank_angle_deg,F_x_N,F_y_N\n0,1,2\n90,1,2\n45,1,2\n",
                           ("crank_angle_deg",)),
        "span.csv": ("crank_angle_deg,F_x_N,F_y_N\n0,1,2\n400,1,2\n", ("crank_angle_deg",)),
        "closing.csv": ("crank_angle_deg,F_x_N,F_y_N\n0,1,2\n180,1,2\n360,5,2\n",
                        ("F_x_N",)),
        "empty.csv": ("", ("LOADS",)),
        "short_row.csv": ("crank_angle_deg,F_x_N,F_y_N\n0,1\n90,1,2\n", ("F_y_N",)),
        "huge_angle.csv": ("crank_angle_deg,F_x_N,F_y_N\n0,1,2\n1e400,1,2\n",
                           ("crank_angle_deg",)),
    }
    ex = []
    args_ok = [x for kv in SIZES.items() for x in kv] + ["--grid", "36x12", "--steps", "90"]
    for name, (text, expect) in tables.items():
        p = tmp / "tables" / name
        p.parent.mkdir(exist_ok=True)
        p.write_text(text)
        ex.append(Example("orbit load table", ["orbit", str(p), *args_ok, "--json"], expect))
    raw = {"garbage.csv": bytes(rng.randrange(256) for _ in range(3000)),
           "utf16.csv": good.encode("utf-16"), "latin1.csv": ("# é\n" + good).encode("latin-1")}
    for name, data in raw.items():
        p = tmp / "tables" / name
        p.write_bytes(data)
        ex.append(Example("orbit load table", ["orbit", str(p), *args_ok, "--json"],
                          ("LOADS",)))
    p = tmp / "tables" / "heavy.csv"
    p.write_text(good.replace("-500", "-1e300"))
    ex.append(Example("orbit load table", ["orbit", str(p), *args_ok, "--json"],
                      ("F_x_N", "F_y_N"), physical=True))
    for missing in (tmp / "none.csv", tmp / "tables", tmp / ("y" * 300 + ".csv")):
        ex.append(Example("orbit load table", ["orbit", str(missing), *args_ok], ("LOADS",)))
    good_p = tmp / "tables" / "good.csv"
    good_p.write_text(good)
    for opt, values in (("--steps", ("10", "1e9", "abc", "100001", "")),
                        ("--max-cycles", ("0", "1e9", "x")),
                        ("--tolerance", ("nan", "0", "2", "-1", "inf")),
                        ("--mass", ("-1 kg", "nan kg", "1e300 kg", "5", "5 m")),
                        ("--grid", ("6x4", "100000x100000", "36by12")),
                        ("--speed", ("60 Hz", "3570")), ("--viscosity", ("1e300 mPa*s",)),
                        ("--model", ("long",)), ("--feed", ("x",))):
        for v in values:
            a = [x for x in args_ok]
            if opt in a:
                a[a.index(opt) + 1] = v
            else:
                a += [opt, v]
            ex.append(Example("orbit options", ["orbit", str(good_p), *a], (opt,)))
    return ex


def sweep_examples(tmp: Path, rng: random.Random) -> list[Example]:
    d = tmp / "sweeps"
    d.mkdir(exist_ok=True)
    files = {
        "unknown_key.toml": ('cases = 5\n[vary]\n"oil.viscosity" = ["5 mPa*s"]\n', ("cases",)),
        "vary_value.toml": ("vary = 5\n", ("vary",)),
        "vary_empty.toml": ('[vary]\n"oil.viscosity" = []\n', ("vary.oil.viscosity",)),
        "vary_nan.toml": ('[vary]\n"piston.clearance" = ["nan um", "4 um"]\n',
                          ("vary.piston.clearance",)),
        "vary_table.toml": ('[vary]\n"piston.clearance" = [{a = 1}]\n',
                            ("vary.piston.clearance",)),
        "vary_field.toml": ('[vary]\n"piston.nosuch" = ["4 um"]\n', ("vary.piston.nosuch",)),
        "vary_model.toml": ('[vary]\n"numerics.bearing_model" = ["short"]\n',
                            ("vary.numerics.bearing_model",)),
        "vary_dup.toml": ('[vary]\n"piston.clearance" = ["4 um", "0.004 mm"]\n',
                          ("vary.piston.clearance",)),
        "set_bad.toml": ('[vary]\n"oil.viscosity" = ["5 mPa*s"]\n[set]\n'
                         '"piston.clearance" = "inf um"\n', ("set.piston.clearance",)),
        "models.toml": ('bearing_models = ["long"]\n', ("bearing_models",)),
        "models_num.toml": ("bearing_models = 5\n", ("bearing_models",)),
        "together.toml": ('[vary_together]\n"piston.mass" = ["24 g", "35 g"]\n'
                          '"rod.mass" = ["21 g"]\n', ("vary_together",)),
        "million.toml": ('[vary]\n' + "".join(
            f'"{k}" = [{", ".join(repr(f"{1 + i * 0.01:.2f} {u}") for i in range(100))}]\n'
            for k, u in (("oil.viscosity", "mPa*s"), ("piston.mass", "g"),
                         ("rod.mass", "g"))).replace("'", '"'), ("vary",)),
        "base_missing.toml": ('base = "nope.toml"\n', ("base",)),
        "base_num.toml": ("base = 5\n", ("base",)),
        "skirt.toml": ('[vary]\n"piston.skirt_length" = ["20 mm", "200 mm"]\n',
                       ("piston.skirt_length",)),
        "not_toml.toml": ("[vary\n", ("SWEEP",)),
        "deep.toml": ("vary = " + "[" * 5000 + "]" * 5000 + "\n", ("SWEEP",)),
    }
    ex = []
    for name, (text, expect) in files.items():
        p = d / name
        body = text if "[set]" in text or "vary_together" in text else text + SWEEP_SET
        p.write_text(body)
        ex.append(Example("sweep file", ["sweep", str(p), "--out", str(tmp / "so" / name),
                                         "--job", "piston"], expect))
    (d / "garbage_base.toml").write_bytes(bytes(rng.randrange(256) for _ in range(2000)))
    (d / "utf16_base.toml").write_bytes(baseline_text().encode("utf-16"))
    for base in ("garbage_base.toml", "utf16_base.toml"):
        p = d / f"uses_{base}"
        p.write_text(f'base = "{base}"\n[vary]\n"oil.viscosity" = ["5 mPa*s"]\n')
        ex.append(Example("sweep file", ["sweep", str(p), "--out", str(tmp / "so" / base)],
                          ("base",)))
    for name, data in (("garbage.toml", bytes(rng.randrange(256) for _ in range(2000))),
                       ("utf16.toml", '[vary]\n"oil.viscosity" = ["5 mPa*s"]\n'.encode(
                           "utf-16"))):
        (d / name).write_bytes(data)
        ex.append(Example("sweep file", ["sweep", str(d / name)], ("SWEEP",)))
    ex.append(Example("sweep file", ["sweep", str(tmp / "nope.toml")], ("SWEEP",)))
    ok = d / "ok.toml"
    ok.write_text('[vary]\n"oil.viscosity" = ["5 mPa*s"]\n' + SWEEP_SET)
    for opts, expect in ((["--scheduler", "ucx://host:8786"], "--scheduler"),
                         (["--scheduler", "nonsense"], "--scheduler"),
                         (["--scheduler", "tcp://"], "--scheduler"),
                         (["--scheduler", "tcp://host:99999"], "--scheduler"),
                         (["--workers", "0"], "--workers"), (["--workers", "-1"], "--workers"),
                         (["--workers", "2", "--scheduler", "tcp://x:1"], "--workers"),
                         (["--job", "nope"], "--job"), (["--workers", "1e9"], "--workers")):
        ex.append(Example("sweep options", ["sweep", str(ok), "--out", str(tmp / "so" / "ok"),
                                            *opts], (expect,)))
    return ex


def out_dir_examples(tmp: Path) -> list[Example]:
    f = tmp / "a_file"
    f.write_text("x")
    sweep = tmp / "outs_sweep.toml"
    sweep.write_text('[vary]\n"oil.viscosity" = ["5 mPa*s"]\n' + SWEEP_SET)
    outs = [str(f), str(f / "sub"), "/dev/null", str(tmp / ("z" * 300)),
            "/proc/crankfilm-out"]
    ex = []
    for out in outs:
        for cmd in (["loads"], ["piston", *COARSE], ["run", *COARSE],
                    ["sweep", str(sweep), "--job", "piston"], ["reproduce", "--quick"]):
            ex.append(Example("output directory", [*cmd, "--out", out], ("--out",)))
    (tmp / "d.toml").mkdir(exist_ok=True)
    for name in (str(tmp / "d.toml"), str(f / "c.toml"), "/proc/c.toml",
                 str(tmp / ("w" * 300 + ".toml")), "/dev/null", str(tmp / "c.txt")):
        ex.append(Example("output directory", ["case", "new", name, "--force"], ("NAME",)))
    return ex
