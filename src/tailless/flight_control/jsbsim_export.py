"""An aircraft that JSBSim (jsbsim.org; the ``jsbsim`` package) loads, trims and flies: the
database's tables (:class:`~tailless.derivatives.database.AeroDatabase`) as its aerodynamics,
the mass properties, the reference data, the controls as flight controls, and a constant thrust.

Written as a JSBSim root folder (``aircraft/<name>/<name>.xml``, ``aircraft/<name>/reset00.xml``,
``engine/``), in JSBSim's units (ft, lbf, slug ft^2) and its structural frame (x aft, y right, z
up: tailless's geometry axes, ``VRP`` at their origin, ``AERORP`` at the c.g.):

- aerodynamics: body-axis forces (axes ``X``, ``Y``, ``Z``: CX, CY, CZ times q_bar S) and
  moments (``ROLL``, ``PITCH``, ``YAW``: Cl, Cm, Cn times q_bar S b or c), each the sum the
  database makes (its module docstring): the static table over ``aero/alpha-rad`` and
  ``aero/beta-rad``, each control's increment over alpha and ``fcs/<control>-pos-rad``, the rate
  slopes times ``velocities/p-aero-rad_sec`` ``aero/bi2vel`` (p^) and so on, the Mach slope
  times ``velocities/mach`` less the database's Mach number. JSBSim holds a table's end values
  beyond it (tailless refuses): keep the flight within the tables.
- flight controls: ``fcs/<control>-pos-rad`` = base deflection + ``fcs/<control>-cmd-rad`` (an
  input, rad) + for the pitch controls their gain times PITCH_AUTHORITY times
  ``fcs/elevator-cmd-norm`` + ``fcs/pitch-trim-cmd-norm`` (what JSBSim's trim moves), held
  within the control's position limits; no actuator lag.
- thrust: one electric engine on JSBSim's ``direct`` thruster (thrust = the engine's power in
  ft lbf/s as lbf, so proportional to the throttle and independent of speed: the linear model's
  constant thrust), at the c.g., along the reference stability axis, THRUST_TO_WEIGHT times
  the weight at full throttle, for JSBSim's trim to size.
- mass: ``emptywt`` and the body-axis inertia (JSBSim's ``negated_crossproduct_inertia``
  false: ``ixz`` is the integral of x z dm, as tailless's Ixz).
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ..conditions import G0, FlightCondition, isa
from ..derivatives.database import AeroDatabase
from ..derivatives.table import COEFFICIENTS
from ..errors import InputError
from ..geometry.aircraft import MassProperties

FT = 1.0 / 0.3048                 # ft per m
LBS = 1.0 / 0.45359237            # lb per kg
SLUG_FT2 = 1.0 / 1.3558179483314  # slug ft^2 per kg m^2
LBF = 1.0 / 4.4482216152605       # lbf per N
HP_WATTS, HP_FT_LBF_S = 745.7, 550.0   # JSBSim's horsepower in W and in ft lbf/s
THRUST_TO_WEIGHT = 1.0            # full-throttle thrust / weight (a choice: trim needs ~L/D^-1)
PITCH_AUTHORITY = math.radians(10.0)   # [rad] pitch travel per unit elevator command (a choice)
AXES = {"CX": ("X", "metrics/Sw-sqft"), "CY": ("Y", "metrics/Sw-sqft"),
        "CZ": ("Z", "metrics/Sw-sqft"), "Cl": ("ROLL", "metrics/bw-ft"),
        "Cm": ("PITCH", "metrics/cbarw-ft"), "Cn": ("YAW", "metrics/bw-ft")}
RATE_PROPERTIES = {"p": ("velocities/p-aero-rad_sec", "aero/bi2vel"),
                   "q": ("velocities/q-aero-rad_sec", "aero/ci2vel"),
                   "r": ("velocities/r-aero-rad_sec", "aero/bi2vel")}


def property_name(control: str) -> str:
    """The JSBSim property stem of a control's name (letters, digits and _ kept)."""
    return re.sub(r"[^A-Za-z0-9_]", "_", control)


def _num(x: float) -> str:
    return f"{float(x):.10g}"


def _sub(parent, tag: str, text: str | None = None, **attrs) -> ET.Element:
    node = ET.SubElement(parent, tag, {k: str(v) for k, v in attrs.items()})
    if text is not None:
        node.text = f" {text} "
    return node


def _location(parent, name: str | None, point_ft) -> None:
    node = _sub(parent, "location", unit="FT", **({"name": name} if name else {}))
    for axis, value in zip("xyz", point_ft):
        _sub(node, axis, _num(value))


def _table(parent, rows: np.ndarray, row_property: str, values: np.ndarray,
           columns: np.ndarray | None = None, column_property: str | None = None) -> None:
    """A JSBSim table of ``values`` (R,) over ``rows``, or (R, C) over rows and ``columns``."""
    table = _sub(parent, "table")
    if columns is None or len(columns) < 2:
        _sub(table, "independentVar", row_property)
        data = np.asarray(values).reshape(len(rows), -1)[:, 0]
        lines = [f"{_num(r)} {_num(v)}" for r, v in zip(rows, data)]
    else:
        _sub(table, "independentVar", row_property, lookup="row")
        _sub(table, "independentVar", column_property, lookup="column")
        lines = ["  ".join(_num(c) for c in columns)]
        lines += [f"{_num(r)} " + " ".join(_num(v) for v in row) for r, row in zip(rows, values)]
    _sub(table, "tableData").text = "\n" + "\n".join(lines) + "\n"


def _coefficient(parent, db: AeroDatabase, k: str) -> None:
    """The sum of the database's terms of coefficient ``k`` as JSBSim function elements."""
    total = _sub(parent, "sum")
    _table(total, db.alpha, "aero/alpha-rad", db.static[k], db.beta, "aero/beta-rad")
    for name, (grid, table) in db.controls.items():
        _table(total, db.alpha, "aero/alpha-rad", table[k], grid,
               f"fcs/{property_name(name)}-pos-rad")
    for rate, (omega, length) in RATE_PROPERTIES.items():
        term = _sub(total, "product")
        _sub(term, "property", omega)
        _sub(term, "property", length)
        _table(term, db.alpha, "aero/alpha-rad", db.rates[rate][k])
    term = _sub(total, "product")
    offset = _sub(term, "difference")
    _sub(offset, "property", "velocities/mach")
    _sub(offset, "value", _num(db.mach))
    _table(term, db.alpha, "aero/alpha-rad", db.rates["mach"][k])


def _aerodynamics(root, db: AeroDatabase) -> None:
    aero = _sub(root, "aerodynamics")
    for k in COEFFICIENTS:
        axis_name, length = AXES[k]
        axis = _sub(aero, "axis", name=axis_name)
        function = _sub(axis, "function", name=f"aero/tailless/{k}")
        _sub(function, "description", f"{k} (tailless {db.fidelity} database) times q S"
             + ("" if length == "metrics/Sw-sqft" else " and its length"))
        product = _sub(function, "product")
        _sub(product, "property", "aero/qbar-psf")
        _sub(product, "property", "metrics/Sw-sqft")
        if length != "metrics/Sw-sqft":
            _sub(product, "property", length)
        _coefficient(product, db, k)


def _flight_controls(root, db: AeroDatabase) -> None:
    fcs = _sub(root, "flight_control", name="tailless")
    for name in db.controls:
        _sub(fcs, "property", f"fcs/{property_name(name)}-cmd-rad", value="0")
    pitch = _sub(fcs, "channel", name="pitch")
    summer = _sub(pitch, "summer", name="fcs/pitch-command-norm")
    _sub(summer, "input", "fcs/elevator-cmd-norm")
    _sub(summer, "input", "fcs/pitch-trim-cmd-norm")
    for name, gain in db.pitch_controls.items():
        stem = property_name(name)
        scaled = _sub(pitch, "pure_gain", name=f"fcs/{stem}-pitch-rad")
        _sub(scaled, "input", "fcs/pitch-command-norm")
        _sub(scaled, "gain", _num(gain * PITCH_AUTHORITY))
    for name in db.controls:
        stem = property_name(name)
        channel = _sub(fcs, "channel", name=stem)
        position = _sub(channel, "summer", name=f"fcs/{stem}-position")
        _sub(position, "input", f"fcs/{stem}-cmd-rad")
        if name in db.pitch_controls:
            _sub(position, "input", f"fcs/{stem}-pitch-rad")
        _sub(position, "bias", _num(db.base_deflections.get(name, 0.0)))
        lo, hi = db.limits.get(name, (-math.pi, math.pi))
        clip = _sub(position, "clipto")
        _sub(clip, "min", _num(lo))
        _sub(clip, "max", _num(hi))
        _sub(position, "output", f"fcs/{stem}-pos-rad")


def _propulsion(root, cg_ft, alpha0: float) -> None:
    propulsion = _sub(root, "propulsion")
    engine = _sub(propulsion, "engine", file="tailless_thrust")
    _sub(engine, "feed", "0")
    thruster = _sub(engine, "thruster", file="direct")
    _location(thruster, None, cg_ft)
    orient = _sub(thruster, "orient", unit="DEG")
    _sub(orient, "pitch", _num(-math.degrees(alpha0)))   # along the stability x: nose down
    _sub(orient, "roll", "0")
    _sub(orient, "yaw", "0")


def export_jsbsim(database: AeroDatabase, mass: MassProperties, condition: FlightCondition,
                  folder: str | Path, name: str = "tailless") -> Path:
    """Write the JSBSim model (module docstring) of the aircraft of ``database`` with ``mass``
    under the root ``folder`` (created), its thrust along the stability axis of
    ``condition`` (the reference flight, whose speed, alpha and air the ``reset00``
    initialization gives, at the standard atmosphere's altitude of its density); returns the
    aircraft file. Moments must be about the c.g. (the database's reference point)."""
    if not re.fullmatch(r"[A-Za-z0-9_]+", name):
        raise InputError("name", name, "letters, digits and _ (a JSBSim model name)")
    ref = database.reference
    gap = float(np.linalg.norm(np.subtract(ref.point, mass.cg)))
    if gap > 1e-6 * ref.chord:
        raise InputError("mass.cg", tuple(mass.cg), f"the database's moment reference point "
                         f"{tuple(ref.point)}: JSBSim's AERORP is put at the c.g.")
    folder = Path(folder)
    aircraft = folder / "aircraft" / name
    aircraft.mkdir(parents=True, exist_ok=True)
    (folder / "engine").mkdir(exist_ok=True)
    cg_ft = np.asarray(mass.cg) * FT
    root = ET.Element("fdm_config", name=name, version="2.0", release="BETA")
    header = _sub(root, "fileheader")
    _sub(header, "author", "tailless")
    _sub(header, "description", f"{name}: tailless {database.fidelity} database at M "
         f"{database.mach:.4g}, alpha {math.degrees(database.alpha[0]):.4g} to "
         f"{math.degrees(database.alpha[-1]):.4g} deg")
    metrics = _sub(root, "metrics")
    _sub(metrics, "wingarea", _num(ref.area * FT * FT), unit="FT2")
    _sub(metrics, "wingspan", _num(ref.span * FT), unit="FT")
    _sub(metrics, "chord", _num(ref.chord * FT), unit="FT")
    _location(metrics, "AERORP", cg_ft)
    _location(metrics, "EYEPOINT", cg_ft)
    _location(metrics, "VRP", (0.0, 0.0, 0.0))
    balance = _sub(root, "mass_balance", negated_crossproduct_inertia="false")
    for tag, value in (("ixx", mass.Ixx), ("iyy", mass.Iyy), ("izz", mass.Izz),
                       ("ixy", 0.0), ("ixz", mass.Ixz), ("iyz", 0.0)):
        _sub(balance, tag, _num(value * SLUG_FT2), unit="SLUG*FT2")
    _sub(balance, "emptywt", _num(mass.mass * LBS), unit="LBS")
    _location(balance, "CG", cg_ft)
    _sub(root, "ground_reactions")
    _propulsion(root, cg_ft, condition.alpha)
    _flight_controls(root, database)
    _aerodynamics(root, database)
    ET.indent(root)
    path = aircraft / f"{name}.xml"
    path.write_text('<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n")
    weight_lbf = mass.mass * G0 * LBF
    engine = ET.Element("electric_engine", name="tailless_thrust")
    power = THRUST_TO_WEIGHT * weight_lbf / HP_FT_LBF_S * HP_WATTS   # thrust = hp * 550 lbf
    _sub(engine, "power", _num(power), unit="WATTS")
    (folder / "engine" / "tailless_thrust.xml").write_text(
        '<?xml version="1.0"?>\n' + ET.tostring(engine, encoding="unicode") + "\n")
    (folder / "engine" / "direct.xml").write_text(
        '<?xml version="1.0"?>\n<direct name="Direct"/>\n')
    _reset(aircraft, condition)
    return path


def standard_altitude(density: float) -> float:
    """[m]: the altitude of the standard atmosphere (:func:`~tailless.conditions.isa`, -500 m
    to 20 km) where the density is ``density`` [kg/m^3]."""
    from scipy.optimize import brentq
    low, high = isa(20000.0)[0], isa(-500.0)[0]
    if not low <= density <= high:
        raise InputError("condition.density", density, f"a density of the standard "
                         f"atmosphere from -500 m to 20 km ({low:.4g} to {high:.4g} kg/m^3)")
    return float(brentq(lambda h: isa(h)[0] - density, -500.0, 20000.0, xtol=1e-6))


def _reset(aircraft: Path, condition: FlightCondition) -> None:
    """``reset00.xml``: the reference flight as JSBSim's initial condition (wings level)."""
    init = ET.Element("initialize", name="reset00")
    _sub(init, "vt", _num(condition.V * FT), unit="FT/SEC")
    _sub(init, "altitude", _num(standard_altitude(condition.rho) * FT), unit="FT")
    _sub(init, "alpha", _num(math.degrees(condition.alpha)), unit="DEG")
    _sub(init, "beta", "0", unit="DEG")
    _sub(init, "gamma", "0", unit="DEG")
    _sub(init, "latitude", "45", unit="DEG")
    _sub(init, "longitude", "0", unit="DEG")
    _sub(init, "psi", "0", unit="DEG")
    ET.indent(init)
    (aircraft / "reset00.xml").write_text('<?xml version="1.0"?>\n'
                                          + ET.tostring(init, encoding="unicode") + "\n")
