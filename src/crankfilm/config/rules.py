"""The rules that tie case fields together: geometry, clearances, surfaces, the shaft, sizes,
the gas.

Each rule is a validator ``rule(c: Checker) -> None`` over the SI values of the fields
that passed their own checks (:class:`Checker`): it reads them with :meth:`Checker.get`
(None when a field is absent or already wrong, so one mistake is reported once) and
reports with :meth:`Checker.blame`. They run after the per-field validation, also when
some fields failed it, so that every problem of a case is listed at once; that is why
they are not pydantic model validators (those run only once every field is valid).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from crankfilm.config import limits
from crankfilm.config.feeds import FeedList, placement_problems, short_problem
from crankfilm.config.tables import read_pressure_table
from crankfilm.constants import MAX_CLEARANCE_RATIO
from crankfilm.errors import InputError
from crankfilm.mechanism.kinematics import stroke

__all__ = ["FILMS", "MAX_PROFILE_RATIO", "RULES", "Checker", "check", "clearance_problem",
           "feed_kind"]


@dataclass
class Checker:
    """What the rules read and where they report.

    Attributes
    ----------
    values
        ``section -> field -> SI value`` of the fields that passed their own checks;
        ``eccentric_masses`` is a list of such mappings.
    bad
        Dotted fields (``piston.clearance``) that already have a problem.
    shown
        Dotted field -> the value as the user wrote it.
    problems
        What the rules found.
    """

    values: Mapping[str, Any]
    bad: set[str]
    shown: Mapping[str, str]
    problems: list[InputError] = field(default_factory=list)

    def get(self, *paths: str) -> list[Any] | None:
        """Values at ``section.field`` paths, or None if any is absent or already wrong."""
        out = []
        for p in paths:
            section, name = p.split(".")
            v = self.values.get(section, {}).get(name)
            if v is None or p in self.bad:
                return None
            out.append(v)
        return out

    def show(self, where: str, value: Any) -> str:
        """The value at ``where`` as the user wrote it (``value`` if not written)."""
        return self.shown.get(where, str(value))

    def blame(self, where: str, value: Any, why: str) -> None:
        """Report ``where = value: why``."""
        self.problems.append(InputError(where, self.show(where, value), why))


def clearance_problem(clearance: float, radius: float) -> str | None:
    """Why a radial clearance is too large for thin-film theory at ``radius``, or None.

    The one rule for every film (piston, bearings) in case files and on the command line:
    C / R <= :data:`~crankfilm.constants.MAX_CLEARANCE_RATIO`. Both in [m].
    """
    if clearance / radius > MAX_CLEARANCE_RATIO:
        return (f"must be small against the radius: C/R = {clearance / radius:.3g} > "
                f"{MAX_CLEARANCE_RATIO:g}")
    return None


def _mm(x: float) -> str:
    return f"{x * 1e3:.4g} mm"


def slider_crank(c: Checker) -> None:
    """The rod outreaches crank and offset; the bore outreaches the stroke and the skirt."""
    if not (v := c.get("crank.radius", "rod.length", "crank.pin_offset")):
        return
    r, l_rod, delta = v
    if l_rod <= r + abs(delta):
        c.blame("rod.length", l_rod,
                f"must exceed crank radius + |pin offset| = {_mm(r + abs(delta))} (l > r)")
    elif v2 := c.get("piston.bore_length"):
        s_max = stroke(r, l_rod, delta)
        if v2[0] <= s_max:
            c.blame("piston.bore_length", v2[0],
                    f"must be longer than the stroke {_mm(s_max)}, or the piston top "
                    "leaves the bore")
        elif (v3 := c.get("piston.skirt_length")) and v3[0] > v2[0]:
            # bore_length is measured from the piston top at TDC: a longer skirt sticks
            # out of the bore even at TDC, its lower end swinging free of any film.
            c.blame("piston.skirt_length", v3[0],
                    f"must fit in the bore: longer than bore_length = {_mm(v2[0])}")


def clearances(c: Checker) -> None:
    """Every film's clearance is small against its radius (thin-film theory)."""
    if (v := c.get("piston.clearance", "piston.diameter")) and (
            why := clearance_problem(v[0], 0.5 * v[1])):
        c.blame("piston.clearance", v[0], why)
    for b in ("main_bearing", "sub_bearing"):
        if (v := c.get(f"{b}.clearance", f"{b}.radius")) and (why := clearance_problem(*v)):
            c.blame(f"{b}.clearance", v[0], why)


#: Largest skirt profile (crown height, ``|taper|``, ovality) in clearances [-]: a profile
#: several clearances deep leaves a film only near the crown (a typo, or a unit mistake).
MAX_PROFILE_RATIO = 5.0
#: The films whose surfaces a case describes.
FILMS = ("piston", "main_bearing", "sub_bearing")


def _um(x: float) -> str:
    return f"{x * 1e6:.4g} um"


def surfaces(c: Checker) -> None:
    """Each film's roughness is below its clearance; the skirt profile is a few clearances
    deep at most, and its crown lies on the skirt."""
    for film in FILMS:
        if (v := c.get(f"{film}.roughness", f"{film}.clearance")) and v[0] >= v[1]:
            c.blame(f"{film}.roughness", v[0], f"must be below the clearance: {film}.clearance "
                    f"= {_um(v[1])} (at σ >= C the surfaces touch all round even when centred)")
    if v := c.get("piston.clearance"):
        most = MAX_PROFILE_RATIO * v[0]
        for name in ("crown_height", "taper", "ovality"):
            # a relative margin: the bound in other units may be off in the last bit
            if (w := c.get(f"piston.{name}")) and abs(w[0]) > most * (1.0 + 1e-12):
                size = "|taper|" if name == "taper" else name.replace("_", " ")
                c.blame(f"piston.{name}", w[0], f"too deep: {size} must be at most "
                        f"{MAX_PROFILE_RATIO:g} x piston.clearance = {_um(most)}")
    if (v := c.get("piston.crown_position", "piston.skirt_length")) and v[0] > v[1]:
        c.blame("piston.crown_position", v[0],
                f"must lie on the skirt, within skirt_length = {_mm(v[1])}")


def parts_in_place(c: Checker) -> None:
    """Centres of mass and the pin lie on their parts; discharge is above suction."""
    for name in ("com_below_top", "pin_below_top"):
        if (v := c.get(f"piston.{name}", "piston.skirt_length")) and v[0] > v[1]:
            c.blame(f"piston.{name}", v[0],
                    f"must lie on the skirt, within skirt_length = {_mm(v[1])}")
    if (v := c.get("rod.com_from_crank_pin", "rod.length")) and v[0] > v[1]:
        c.blame("rod.com_from_crank_pin", v[0],
                f"must lie on the rod, within length = {_mm(v[1])}")
    if (v := c.get("operating.discharge_pressure", "operating.suction_pressure")) and \
            v[0] <= v[1]:
        c.blame("operating.discharge_pressure", v[0],
                f"must exceed suction_pressure = {v[1] / 1e6:.4g} MPa")


def shaft(c: Checker) -> None:
    """The two bearings do not overlap along the shaft; the crank pin lies outside both."""
    spans = {}
    for b in ("main_bearing", "sub_bearing"):
        if v := c.get(f"{b}.height", f"{b}.length"):
            spans[b] = (v[0] - 0.5 * v[1], v[0] + 0.5 * v[1])

    def text(span: tuple[float, float]) -> str:
        return f"{_mm(span[0])} to {_mm(span[1])}"

    if len(spans) == 2:
        (a0, a1), (b0, b1) = spans["main_bearing"], spans["sub_bearing"]
        if a0 < b1 and b0 < a1:
            c.blame("sub_bearing.height", c.get("sub_bearing.height")[0],
                    f"sub bearing (z = {text(spans['sub_bearing'])}) overlaps the main bearing "
                    f"(z = {text(spans['main_bearing'])})")
    if v := c.get("crankshaft.pin_height"):
        for b, (lo, hi) in spans.items():
            if lo <= v[0] <= hi:
                c.blame("crankshaft.pin_height", v[0],
                        f"lies inside the {b.replace('_', ' ')} (z = {text((lo, hi))})")


def sizes(c: Checker) -> None:
    """Grids and step counts whose memory or time is beyond :mod:`crankfilm.config.limits`."""
    v = c.get("numerics.piston_grid", "numerics.bearing_grid", "numerics.steps_per_cycle",
              "numerics.max_cycles")
    if v is None:
        return
    pg, bg, steps, cycles = v
    for where, grid, films in (("numerics.piston_grid", pg, 1),
                               ("numerics.bearing_grid", bg, 2)):
        est = limits.Estimate(films * limits.film_memory(grid), 0.0)
        if (p := limits.size_problem(where, c.show(where, grid), est)) is not None:
            c.problems.append(p)
            return
    # Blame the field whose cost term dominates the estimate.
    name = limits.run_culprit(pg, bg, steps, cycles)
    value = v[("piston_grid", "bearing_grid", "steps_per_cycle", "max_cycles").index(name)]
    where = f"numerics.{name}"
    shown = c.show(where, f"{value[0]}x{value[1]}" if isinstance(value, tuple) else value)
    if (p := limits.size_problem(where, shown, limits.run_estimate(*v))) is not None:
        c.problems.append(p)


def _fluid(c: Checker) -> str | None:
    """The refrigerant if CoolProp knows it, else None (after a blame)."""
    # Only the real-gas model uses the refrigerant; importing CoolProp costs ~2 s, so
    # polytropic and table cases do not pay for it.
    if not (v := c.get("gas.refrigerant")):
        return None
    import CoolProp.CoolProp as CP

    try:
        CP.get_fluid_param_string(v[0], "CAS")
    except ValueError:
        c.blame("gas.refrigerant", v[0], "not a fluid CoolProp knows (e.g. R134a, R600a, R290)")
        return None
    return v[0]


def _isentrope_ratio(c: Checker, fluid: str, p_s: float, p_d: float) -> float | None:
    """ρ_d/ρ_s along the isentrope of ``fluid`` from the suction state, or None (blamed)."""
    import CoolProp.CoolProp as CP

    if not (v := c.get("gas.suction_temperature")):
        return None
    t_s = v[0]
    t_min, t_max = CP.PropsSI("Tmin", fluid), CP.PropsSI("Tmax", fluid)
    if not t_min < t_s < t_max:
        c.blame("gas.suction_temperature", t_s,
                f"outside CoolProp's range for {fluid}: {t_min - 273.15:.4g} to "
                f"{t_max - 273.15:.4g} degC")
        return None
    if p_s < CP.PropsSI("pcrit", fluid):
        t_sat = CP.PropsSI("T", "P", p_s, "Q", 1, fluid)
        if t_s <= t_sat:
            c.blame("gas.suction_temperature", t_s,
                    f"suction gas must be superheated vapour: above the saturation "
                    f"temperature {t_sat - 273.15:.4g} degC of {fluid} at p_s")
            return None
    try:
        rho_s = CP.PropsSI("D", "P", p_s, "T", t_s, fluid)
        s_1 = CP.PropsSI("S", "P", p_s, "T", t_s, fluid)
        return CP.PropsSI("D", "P", p_d, "S", s_1, fluid) / rho_s
    except ValueError as exc:
        c.blame("operating.discharge_pressure", p_d,
                f"CoolProp cannot follow the isentrope of {fluid} to it: {exc}")
        return None


def _pressure_table(c: Checker) -> None:
    if c.values.get("gas", {}).get("table") is None and "gas.table" not in c.bad:
        c.blame("gas.table", "<missing>", "required by the table model: a p-phi CSV file")
    elif v := c.get("gas.table"):
        try:
            read_pressure_table(v[0])
        except InputError as exc:
            c.blame("gas.table", exc.value, exc.why)


def gas(c: Checker) -> None:
    """The gas model's inputs: the table, the fluid, and gas delivered at all."""
    model = c.values.get("gas", {}).get("model")
    if model == "table":
        _pressure_table(c)
        return
    fluid = _fluid(c) if model == "real-gas" else None
    p = c.get("operating.suction_pressure", "operating.discharge_pressure")
    if p is None or p[1] <= p[0]:
        return
    p_s, p_d = p
    ratio = None  # rho_d / rho_s of the compression curve
    if model == "polytropic" and (v := c.get("gas.polytropic_exponent")):
        ratio = (p_d / p_s) ** (1.0 / v[0])
    elif fluid is not None:
        ratio = _isentrope_ratio(c, fluid, p_s, p_d)
    # The clearance gas must re-expand to p_s before BDC, or nothing is delivered.
    if ratio is not None and (v := c.get("gas.clearance_volume_ratio")):
        c_v = v[0]
        if c_v * ratio >= 1.0 + c_v:
            c.blame("gas.clearance_volume_ratio", c_v,
                    f"too large: the clearance gas re-expands past BDC and no gas is "
                    f"delivered (needs c_v < {1.0 / (ratio - 1.0):.3g} at p_d/p_s = "
                    f"{p_d / p_s:.3g})")


def feed_kind(feed: str, cavitation: str) -> str:
    """The feed a bearing's film is solved with: ``feed``, with ``"auto"`` resolved.

    ``"auto"`` is the bearing's groove under ``"jfo"`` (a mass-conserving film must be fed;
    a groove fixed in the bearing, not the line at h_max, whose jumps from node to node as
    the journal moves make the cycle map non-smooth) and no feed under ``"reynolds"`` and
    ``"gumbel"`` (films open only at their edges).
    """
    if feed != "auto":
        return feed
    return "groove" if cavitation == "jfo" else "none"


def feeds(c: Checker) -> None:
    """jfo needs the finite model and a fed film; a supply pressure needs a feed; a groove
    leaves some of the circumference to the film; a feeds list as :func:`_feed_list`."""
    cav = c.values.get("numerics", {}).get("cavitation")
    if cav == "jfo" and (v := c.get("numerics.bearing_model")) and v[0] != "finite":
        c.blame("numerics.cavitation", cav, "needs numerics.bearing_model = finite (the short "
                "model has no circumferential flow to carry the film content)")
    for b in ("main_bearing", "sub_bearing"):
        if f"{b}.feeds" in c.bad:
            continue
        if (fl := c.values.get(b, {}).get("feeds")) is not None:
            _feed_list(c, b, fl, cav)
            continue
        if not (v := c.get(f"{b}.feed")) or cav is None:
            continue
        kind = feed_kind(v[0], cav)
        if cav == "jfo" and kind == "none":
            c.blame(f"{b}.feed", v[0], "a mass-conserving film (numerics.cavitation = jfo) "
                    "needs an oil feed: hmax or groove")
        elif (p := c.get(f"{b}.supply_pressure")) and p[0] > 0.0 and kind == "none":
            c.blame(f"{b}.supply_pressure", p[0],
                    f"needs an oil feed, but {b}.feed = {v[0]} feeds none under {cav} "
                    "cavitation: set feed = hmax or groove")
        if (m := c.get("numerics.bearing_model")) and m[0] == "short" and (
                kind == "groove" or (p := c.get(f"{b}.supply_pressure")) and p[0] > 0.0):
            where = f"{b}.feed" if kind == "groove" else f"{b}.supply_pressure"
            c.blame(where, c.values[b][where.split(".")[1]], "the short bearing model takes "
                    "no groove or supply pressure (its film is open at its edges only): use "
                    "numerics.bearing_model = finite")
        if kind == "groove" and (w := c.get(f"{b}.groove_width")) and w[0] >= 2 * math.pi:
            c.blame(f"{b}.groove_width", w[0], "must be below 360 deg (the groove leaves "
                    "some of the circumference to the film)")


def _feed_list(c: Checker, b: str, fl: FeedList, cav: str | None) -> None:
    """The rules of a bearing's feeds list: alone (not with feed or supply_pressure), fed
    under jfo, taken by the model, inside the bearing."""
    if (v := c.get(f"{b}.feed")) and v[0] != "auto":
        c.blame(f"{b}.feed", v[0], f"give the oil feed either as {b}.feeds or as feed, "
                "groove_* and supply_pressure, not both: remove feed (or set it to auto)")
    if (p := c.get(f"{b}.supply_pressure")) and p[0] > 0.0:
        c.blame(f"{b}.supply_pressure", p[0], f"with {b}.feeds each feed has its own "
                "pressure: remove supply_pressure and give the feeds a pressure")
    where = f"{b}.feeds"
    if cav == "jfo" and not fl.items:
        c.blame(where, fl, "a mass-conserving film (numerics.cavitation = jfo) needs an oil "
                "feed: list at least one")
    if (m := c.get("numerics.bearing_model")) and m[0] == "short" and (
            bad := short_problem(fl)) is not None:
        c.blame(f"{where}[{bad[0]}]", fl.items[bad[0]].text(),
                f"{bad[1]}: use numerics.bearing_model = finite")
    if v := c.get(f"{b}.length", f"{b}.radius"):
        for at, shown, why in placement_problems(fl, *v):
            c.blame(where + at, shown, why)


def mass_names(c: Checker) -> None:
    """The eccentric masses have distinct names (``--set`` picks them by name)."""
    names = [e.get("name") for e in c.values.get("eccentric_masses", [])]
    for i, n in enumerate(names):
        if n is not None and n in names[:i]:
            c.blame(f"eccentric_masses.{i}.name", n, "duplicate name; names must be unique")


#: Every rule, in the order its problems are listed.
RULES: tuple[Callable[[Checker], None], ...] = (slider_crank, clearances, surfaces,
                                                 parts_in_place, shaft, sizes, gas, feeds,
                                                 mass_names)


def check(values: Mapping[str, Any], bad: set[str], shown: Mapping[str, str]
          ) -> list[InputError]:
    """The problems :data:`RULES` find in ``values`` (see :class:`Checker`)."""
    c = Checker(values, bad, shown)
    for rule in RULES:
        rule(c)
    return c.problems
