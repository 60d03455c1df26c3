"""A study's configuration: its air, conditions, trims, mass cases, angles, controls and
fidelities, read from a study file (YAML, TOML or JSON; ``tailless study --config FILE``).

The paper's study (Park et al. 2017, Sec. V, on the ICE 101) is one such file shipped with
the package, ``park2017.yaml`` (:data:`PAPER_STUDY_FILE`), and the default of
:func:`~.run.run_study`. Units: angles in degrees, speeds m/s, altitudes m (ISA), density
kg/m^3, temperature K, pressure Pa, masses kg, inertias kg m^2, lengths m.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BeforeValidator, Field, model_validator

from ..conditions import FlightCondition
from ..geometry.aircraft import MassProperties, Vector3
from ..io.files import read_mapping
from ..schema import FrozenModel, build

PAPER_STUDY_FILE = Path(__file__).with_name("park2017.yaml")
MAX_GRID = 181          # values in one of a study's alpha lists (a 0.5-deg sweep over 90 deg)
AIR_GROUPS = (("mach", "speed"), ("altitude", "density", "temperature", "pressure"))


def _grid(value):
    """A list of numbers, or 'START:STOP:STEP' (stop included) for one."""
    if not isinstance(value, str):
        return value
    try:
        start, stop, step = (float(v) for v in value.split(":"))
    except ValueError:
        raise ValueError("expected a list of numbers or 'START:STOP:STEP'") from None
    if not all(map(math.isfinite, (start, stop, step))) or step <= 0 or stop < start:
        raise ValueError("expected START:STOP:STEP with STEP > 0 and STOP >= START")
    count = round((stop - start) / step) + 1
    if count > MAX_GRID:
        raise ValueError(f"{count:,} values; a study's list takes at most {MAX_GRID}")
    return [round(start + k * step, 12) for k in range(count)]


Degrees = Annotated[float, Field(ge=-90, le=90)]
Grid = Annotated[tuple[Degrees, ...], BeforeValidator(_grid), Field(max_length=MAX_GRID)]


class Air(FrozenModel):
    """The speed (``mach``, or ``speed`` [m/s]) and the atmosphere (ISA ``altitude`` [m], or
    ``density`` [kg/m^3], ``temperature`` [K], ``pressure`` [Pa]) of a flight condition."""

    mach: float | None = None
    speed: float | None = None
    altitude: float | None = None
    density: float | None = None
    temperature: float | None = None
    pressure: float | None = None

    def given(self) -> dict:
        return {k: getattr(self, k) for k in Air.model_fields if getattr(self, k) is not None}

    def over(self, base: "Air") -> dict:
        """The ``base`` air with what this one gives replacing it, group by group (a speed
        replaces the base's Mach number, an altitude its density and temperature)."""
        mine = self.given()
        out = {}
        for group in AIR_GROUPS:
            source = mine if any(k in mine for k in group) else base.given()
            out.update({k: source[k] for k in group if k in source})
        return out

    def words(self, base: "Air | None" = None) -> str:
        """As the report prints it: 'M 0.3, rho 1.106 kg/m^3, T 287.4 K'."""
        units = {"mach": ("M", ""), "speed": ("V", " m/s"), "altitude": ("h", " m"),
                 "density": ("rho", " kg/m^3"), "temperature": ("T", " K"),
                 "pressure": ("p", " Pa")}
        air = self.over(base) if base is not None else self.given()
        return ", ".join(f"{units[k][0]} {v:g}{units[k][1]}" for k, v in air.items())


class Point(Air):
    """A named condition of the study, where its derivative set (every control) and its
    linear model are computed: ``alpha_deg``, ``beta_deg``, its air where it differs from the
    study's, and the ``mass`` of its linear model: a mass case's name, "aircraft" (the
    aircraft's own) or "balanced" (the aircraft's mass and inertias scaled by one factor so
    that weight equals lift there: the paper gives no mass)."""

    alpha_deg: Degrees = 0.0
    beta_deg: Degrees = 0.0
    mass: str = "aircraft"


class TrimPoint(Air):
    """A trim (symmetric pitch controls, level flight) of a ``mass`` case ("aircraft": the
    aircraft's own) at the study's air, or where this differs; the derivative set and the
    modes at its trimmed alpha and deflections follow."""

    mass: str = "aircraft"


class MassCase(FrozenModel):
    """A mass case: the aircraft's mass properties with mass and inertias multiplied by
    ``scale``, then any of ``mass`` [kg], ``Ixx`` ... ``Ixz`` [kg m^2] and ``cg`` [m] replaced."""

    scale: Annotated[float, Field(gt=0, le=1e6)] = 1.0
    mass: float | None = None
    Ixx: float | None = None
    Iyy: float | None = None
    Izz: float | None = None
    Ixz: float | None = None
    cg: Vector3 | None = None

    def of(self, base: MassProperties) -> MassProperties:
        scaled = {k: getattr(base, k) * self.scale for k in ("mass", "Ixx", "Iyy", "Izz",
                                                             "Ixz")}
        given = {k: getattr(self, k) for k in MassCase.model_fields
                 if k != "scale" and getattr(self, k) is not None}
        return MassProperties(**{**scaled, "cg": base.cg, **given})


class Dynamic(FrozenModel):
    """The dynamic (alpha-dot, beta-dot) derivatives by forced oscillation: at reduced
    frequency ``k`` (w c / 2V) at every condition and trim, and along ``sweep_k`` at the
    condition ``at`` (default: the first)."""

    k: Annotated[float, Field(gt=0, le=10)] = 0.05
    sweep_k: tuple[Annotated[float, Field(gt=0, le=10)], ...] = (0.02, 0.05, 0.1, 0.2, 0.5,
                                                                 1.0)
    at: str | None = None


class StudyConfig(FrozenModel):
    """A study: its ``title``; the ``aircraft`` (a file, relative to the study file, or a
    built-in name; the command line's ``--aircraft`` replaces it); whether the ``paper``'s
    published numbers stand beside ours (the ICE 101 only); the ``fidelity`` and MIL-F-8785C
    ``category``; the study's ``air``; the ``alpha_sweep_deg``; the alpha whose solve keeps its
    surface for the pictures (``surface_alpha_deg``, default the first condition's); the named
    ``conditions`` and ``trims``; the ``mass_cases`` they name; the flow derivatives along
    ``derivative_sweep_deg``; the ``effectors`` deflected by ``effector_deflection_deg`` along
    that sweep; the cheaper fidelities beside the study's (``levels``, at the surface alpha
    and, clean and with each effector, at ``levels_alpha_deg``); the other fidelity's flow
    derivatives at ``cross_check_at`` (``cross_check``); the lattice's ``vortex_lift`` sweep;
    the ``dynamic`` derivatives (null: none)."""

    title: str = "study"
    aircraft: str | None = None
    paper: bool = False
    fidelity: str = "panel"
    category: Literal["A", "B", "C"] = "A"
    air: Air
    alpha_sweep_deg: Grid = Field(min_length=1)
    surface_alpha_deg: Degrees | None = None
    conditions: dict[str, Point] = Field(min_length=1)
    trims: dict[str, TrimPoint] = {"our trim": TrimPoint()}
    mass_cases: dict[str, MassCase] = {}
    derivative_sweep_deg: Grid = ()
    effectors: tuple[str, ...] = ()
    effector_deflection_deg: Annotated[float, Field(ge=-90, le=90)] = 30.0
    levels: bool = True
    levels_alpha_deg: Degrees | None = None
    cross_check: bool = True
    cross_check_at: str | None = None
    vortex_lift: bool = True
    dynamic: Dynamic | None = Dynamic()

    @model_validator(mode="after")
    def _consistent(self):
        clash = set(self.conditions) & set(self.trims)
        if clash:
            raise ValueError(f"conditions and trims share the names {sorted(clash)}; each "
                             "names one linear model")
        masses = set(self.mass_cases) | {"aircraft"}
        for kind, points, allowed in (("conditions", self.conditions, masses | {"balanced"}),
                                      ("trims", self.trims, masses)):
            for name, point in points.items():
                if point.mass not in allowed:
                    raise ValueError(f"{kind}.{name}.mass: got {point.mass!r}; expected one "
                                     f"of {sorted(allowed)}")
                FlightCondition(**point.over(self.air))   # a consistent air, said here
        for field, name in (("cross_check_at", self.cross_check_at),
                            ("dynamic.at", self.dynamic.at if self.dynamic else None)):
            if name is not None and name not in self.conditions:
                raise ValueError(f"{field}: got {name!r}; expected one of the conditions "
                                 f"{sorted(self.conditions)}")
        if self.paper:
            missing = {"trim", "climb", "sideslip"} - set(self.conditions)
            if missing:
                raise ValueError(f"paper: the paper's numbers stand beside the conditions "
                                 f"'trim', 'climb' and 'sideslip'; missing {sorted(missing)}")
        return self

    @property
    def surface_alpha(self) -> float:
        """[deg] The alpha whose solve keeps its surface."""
        if self.surface_alpha_deg is not None:
            return self.surface_alpha_deg
        return next(iter(self.conditions.values())).alpha_deg

    @property
    def levels_alpha(self) -> float:
        """[deg] Where the cheaper levels' clean and effector solves are set beside ours."""
        return self.surface_alpha if self.levels_alpha_deg is None else self.levels_alpha_deg

    @property
    def cross_check_condition(self) -> str:
        return self.cross_check_at or next(iter(self.conditions))

    @property
    def dynamic_sweep_condition(self) -> str:
        return (self.dynamic.at if self.dynamic and self.dynamic.at
                else next(iter(self.conditions)))

    def flight_condition(self, alpha_deg: float, beta_deg: float = 0.0, air: Air | None = None,
                         **changes) -> FlightCondition:
        """A condition at the study's air (or ``air`` over it)."""
        given = air.over(self.air) if air is not None else self.air.given()
        return FlightCondition(alpha_deg=alpha_deg, beta_deg=beta_deg, **given, **changes)

    def point_condition(self, name: str) -> FlightCondition:
        """The named condition ``name`` (its alpha, beta and air over the study's)."""
        p = self.conditions[name]
        return self.flight_condition(p.alpha_deg, p.beta_deg, p)

    def mass_of(self, name: str, own: MassProperties) -> MassProperties:
        """The mass case ``name`` ("aircraft": ``own``)."""
        return own if name == "aircraft" else self.mass_cases[name].of(own)


def load_study(path: str | Path) -> StudyConfig:
    """Read and check a study file; its ``aircraft``, where it is a file, is made relative
    to the study file's folder."""
    path = Path(path)
    config = build(StudyConfig, read_mapping(path), source=str(path))
    if config.aircraft is not None and (path.parent / config.aircraft).exists():
        config = config.replace(aircraft=str((path.parent / config.aircraft).resolve()))
    return config


def paper_study() -> StudyConfig:
    """The paper's study (:data:`PAPER_STUDY_FILE`)."""
    return load_study(PAPER_STUDY_FILE)
