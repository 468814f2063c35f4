"""Quantities of the wrong dimension for ``bad_inputs.py``: issue 21's examples.

pint counts radians as dimensionless, so a unit with one angle too many or too few
(``3570 rpm*deg``, ``4 um*rad``, ``30 deg^2``, ``0.26 deg`` for a ratio) converts without
complaint; each example here must be refused as not of its field's dimension, naming the
field and the value, by every path a quantity enters: ``--set``, case files, sweep files
(``vary`` lists and ``[set]``) and the options of ``bearing`` and ``orbit``.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from bad_input_examples import SIZES, SWEEP_SET, Example

from crankfilm.config import SECTIONS, baseline_text

#: The angle factors appended to a field's own value: each changes its power of angle.
ANGLE_FACTORS = ("*rad", "/deg", "*deg^2", " rev^-1")


def _baseline_values() -> dict[str, object]:
    """Each field's value in the baseline case, by dotted name (eccentric masses by name)."""
    raw = tomllib.loads(baseline_text())
    out: dict[str, object] = {}
    for section, body in raw.items():
        tables = body if isinstance(body, list) else [body] if isinstance(body, dict) else []
        for t in tables:
            prefix = f"{section}.{t['name']}" if section == "eccentric_masses" else section
            out.update({f"{prefix}.{k}": v for k, v in t.items()})
    return out


def quantity_values() -> list[tuple[str, str, str]]:
    """(dotted field, number, unit) of every quantity field, in a valid value of its unit.

    The baseline's value where it has one (else 1 in the field's unit); temperatures in
    kelvin (an offset unit such as degC takes no factor at all).
    """
    base = _baseline_values()
    out = []
    for section, cls in SECTIONS.items():
        prefix = "eccentric_masses.balancer" if section == "eccentric_masses" else section
        for f in cls.__dataclass_fields__.values():
            md = f.metadata
            if md.get("kind") != "quantity":
                continue
            name = f"{prefix}.{f.name}"
            v = base.get(name, f"1 {md['show']}")
            number, _, unit = str(v).partition(" ")
            if md["show"] == "degC":
                number, unit = "300", "K"
            out.append((name, number, unit))
    return out


def wrong_values() -> list[tuple[str, str]]:
    """(dotted field, value) pairs: every quantity field with each angle factor."""
    out = []
    for name, number, unit in quantity_values():
        for k, factor in enumerate(ANGLE_FACTORS):
            if not unit:  # a pure number: an angle of any power is wrong
                out.append((name, f"{number} {('deg', 'rad^2', 'rev^-1', 'arcmin')[k]}"))
            else:
                out.append((name, f"{number} {unit}{factor}"))
    return out


def _refused(category: str, args: list[str], name: str, value: str) -> Example:
    # The error must read "name = value: not ..." (not of the field's dimension), or for a
    # speed or an angle with no angle left, "needs an angular unit".
    return Example(category, args, (f"{name} = {value}: not ",
                                    f"{name} = {value}: needs an angular unit"))


def set_examples() -> list[Example]:
    return [_refused("dimension (--set)", ["case", "show", "--set", f"{n}={v}"], n, v)
            for n, v in wrong_values()]


def case_file_examples(tmp: Path) -> list[Example]:
    base = baseline_text()
    edits = {"speed_rpm_deg.toml": ("operating.speed", 'speed = "3570 rpm"', "3570 rpm*deg"),
             "clearance_rad.toml": ("piston.clearance", 'clearance = "4 um"', "4 um*rad"),
             "viscosity_deg.toml": ("oil.viscosity", 'viscosity = "5 mPa*s"', "5 mPa*s/deg"),
             "angle_deg2.toml": ("eccentric_masses.crank.angle", 'angle = "0 deg"', "0 deg^2"),
             "ratio_deg.toml": ("gas.polytropic_exponent", "polytropic_exponent = 1.10",
                                "1.10 deg"),
             "inertia_rad.toml": ("rod.inertia", 'inertia = "5.0e-6 kg*m^2"',
                                  "5.0e-6 kg*m^2/rad^2")}
    ex = []
    for fname, (field, old, value) in edits.items():
        assert old in base, old
        key = old.split(" = ")[0]
        p = tmp / "dimension_cases" / fname
        p.parent.mkdir(exist_ok=True)
        p.write_text(base.replace(old, f'{key} = "{value}"', 1))
        ex.append(_refused("dimension (case file)", ["case", "show", str(p)], field, value))
        ex.append(_refused("dimension (case file)",
                           ["loads", str(p), "--out", str(tmp / "do" / fname)], field, value))
    return ex


def sweep_examples(tmp: Path) -> list[Example]:
    d = tmp / "dimension_sweeps"
    d.mkdir(exist_ok=True)
    vary = {"speed.toml": ("operating.speed", ["3570 rpm", "3570 rpm*deg"]),
            "clearance.toml": ("main_bearing.clearance", ["11 um", "11 um/rad"]),
            "mass.toml": ("piston.mass", ["35 g*rad"]),
            "pressure.toml": ("operating.discharge_pressure", ["1.352 MPa*deg"]),
            "angle.toml": ("eccentric_masses.balancer.angle", ["180 deg", "180 deg*rev"]),
            "ratio.toml": ("piston.asperity_ratio", ["0.001", "0.001 deg"])}
    ex = []
    for fname, (field, values) in vary.items():
        p = d / fname
        items = ", ".join(f'"{v}"' for v in values)
        p.write_text(f'[vary]\n"{field}" = [{items}]\n' + SWEEP_SET)
        ex.append(_refused("dimension (sweep file)", ["sweep", str(p), "--out",
                                                      str(tmp / "dso" / fname), "--job",
                                                      "piston"], f"vary.{field}", values[-1]))
    p = d / "set.toml"
    p.write_text('[vary]\n"oil.viscosity" = ["5 mPa*s"]\n[set]\n'
                 '"piston.clearance" = "4 um*deg"\n')
    ex.append(_refused("dimension (sweep file)", ["sweep", str(p), "--out", str(tmp / "dso" / "s"),
                                                  "--job", "piston"],
                       "set.piston.clearance", "4 um*deg"))
    return ex


def option_examples(tmp: Path) -> list[Example]:
    dims = {**SIZES, "--load": "800N"}
    bad = {"--speed": "3570 rpm*deg", "--radius": "8 mm*rad", "--length": "19.5 mm/deg",
           "--clearance": "11 um*deg^2", "--viscosity": "5 mPa*s*rev", "--load": "800 N*rad"}
    ex = []
    for opt, v in bad.items():
        args = [x for kv in {**dims, opt: v}.items() for x in kv]
        ex.append(_refused("dimension (options)", ["bearing", *args, "--grid", "36x12",
                                                   "--json"], opt, v))
    args = [x for kv in dims.items() for x in kv] + ["--grid", "36x12", "--json"]
    for opt, v in (("--groove-angle", "75 deg^2"), ("--groove-width", "10 deg*rad"),
                   ("--supply-pressure", "0.1 MPa*deg"), ("--roughness", "0.3 um*rad"),
                   ("--composite-modulus", "100 GPa/deg"),
                   ("--speed-range", "1000rpm*deg:6000rpm:3")):
        extra = ["--feed", "groove"] if opt.startswith("--groove") else []
        if opt == "--composite-modulus":
            extra = ["--roughness", "0.3um"]
        if opt == "--speed-range":
            extra = ["--table", str(tmp / "dimension_coefficients.csv")]
        shown = v.split(":")[0] if opt == "--speed-range" else v
        ex.append(Example("dimension (options)", ["bearing", *args, *extra, opt, v],
                          (f"{opt} = {shown}: not ", f"{opt} = {v}: not ")))
    table = tmp / "dimension_loads.csv"
    table.write_text("crank_angle_deg,F_x_N,F_y_N\n" + "".join(f"{a},100,-500\n"
                                                               for a in range(0, 360, 30)))
    fast = [x for kv in SIZES.items() for x in kv] + ["--grid", "36x12", "--steps", "90"]
    for opt, v in (("--mass", "0.2 kg*rad"), ("--speed", "3570 rpm/deg"),
                   ("--viscosity", "5 mPa*s*deg")):
        a = list(fast)
        if opt in a:
            a[a.index(opt) + 1] = v
        else:
            a += [opt, v]
        ex.append(_refused("dimension (options)", ["orbit", str(table), *a, "--json"], opt, v))
    return ex


def dimension_examples(tmp: Path) -> list[Example]:
    """The wrong-dimension examples of every path but ``--set``: case files, sweep files
    and the options of ``bearing`` and ``orbit`` (``--set``: :func:`set_examples`)."""
    return [*case_file_examples(tmp), *sweep_examples(tmp), *option_examples(tmp)]
