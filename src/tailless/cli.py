"""The ``tailless`` command line.

Angles on the command line are degrees; everything is converted to SI/radians at once.
"""

from __future__ import annotations

import cmath
import inspect
import json
import math
import signal
import typing
import warnings
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Literal, Optional

import numpy as np
import typer
from pydantic import ValidationError
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from .aero.motion import Oscillation, SteadyFlight
from .aero.registry import fidelities, get_fidelity
from .aero.solve import solve as solve_case
from .aero.panel.unsteady import WAKES as PANEL_WAKES
from .aero.panel.unsteady import time_march as panel_time_march
from .aero.vlm.unsteady import HISTORY, WAKES, time_march
from .atomic import json_safe
from .derivatives.avl_st import write_st
from .derivatives.compute import derivatives as compute_derivatives
from .derivatives.database import database as tl_database
from .derivatives.harmonics import first_harmonic
from .dynamics.analysis import analyse
from .dynamics.avl_compatible import CHOICES as AVL_CHOICES
from .dynamics.avl_compatible import avl_compatible_analysis
from .dynamics.handling import check_category
from .dynamics.linear import linearize as tl_linearize
from .dynamics.modes import mode_shape
from .dynamics.trim import trim as trim_aircraft
from .conditions import FlightCondition
from .errors import InputError, TaillessError
from .flight_control.allocation import allocate as tl_allocate
from .flight_control.allocation import attainable_moments as tl_attainable
from .flight_control.allocation import effectors as tl_effectors
from .flight_control.augmentation import design_sas as tl_design_sas
from .flight_control.jsbsim_export import export_jsbsim
from .geometry.aircraft import Aircraft, symmetric_pitch_controls
from .geometry.ice101 import ice101
from .io.mesh_files import write_mesh
from .io.avl_mass import read_avl_mass
from .io.files import aircraft_schema, load_aircraft, save_aircraft
from .geometry.meshing import panel_mesh, vortex_lattice
from .schema import validation_problems
from .tables import write_csv
from .units import deg, to_deg
from .version import __version__

app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  help="Stability and control of tailless aircraft at variable fidelity.")
console = Console()
err_console = Console(stderr=True)


def _show_version(given: bool) -> None:
    if given:
        print(f"tailless {__version__}")
        raise typer.Exit()


@app.callback()
def _main(version: Annotated[bool, typer.Option(
        "--version", callback=_show_version, is_eager=True,
        help="Print the version and exit.")] = False) -> None:
    """Stability and control of tailless aircraft at variable fidelity."""


BUILT_IN = {"ice101": lambda: ice101(), "ice101-reference": lambda: ice101("reference")}

AircraftOption = Annotated[str, typer.Option(
    "--aircraft", "-a", help="'ice101', 'ice101-reference' (the triangle), or an aircraft file "
    "(.yaml, .toml, .json, .avl).")]

RollRateOption = Annotated[float, typer.Option("--p", help="Roll rate [deg/s].")]
PitchRateOption = Annotated[float, typer.Option("--q", help="Pitch rate [deg/s].")]
YawRateOption = Annotated[float, typer.Option("--r", help="Yaw rate [deg/s].")]
CsvOption = Annotated[Optional[Path], typer.Option("--csv", help="Also write a CSV table.")]
MassOption = Annotated[Optional[Path], typer.Option(
    "--mass", help="An AVL mass file whose mass, c.g. and inertia replace the aircraft's (for "
    "an .avl aircraft its Lunit also scales the lengths, as AVL reads it).")]

FIDELITY_HELP = "; ".join(f"{f.name}: {f.title}" for f in fidelities())
FidelityName = Literal[tuple(f.name for f in fidelities())]   # the registered ones
FidelityOption = Annotated[FidelityName, typer.Option(
    help=f"Fidelity ({FIDELITY_HELP}; tailless fidelities lists their options).")]
SURFACE_FIDELITIES = ("panel", "euler", "rans")  # those whose results carry Cp on panels
MachOption = Annotated[Optional[float], typer.Option(
    help="Mach number (default 0.3; or give --speed).")]
SpeedOption = Annotated[Optional[float], typer.Option(
    help="True airspeed [m/s] (instead of --mach).")]
GammaOption = Annotated[float, typer.Option(help="Flight-path angle [deg].")]
PitchOption = Annotated[list[str], typer.Option(
    help="Pitch control NAME=GAIN for the trim; repeat for several (default: every "
         "symmetric trailing-edge flap, else the left and right ones, gain 1).")]
AlphaOption = Annotated[float, typer.Option(help="Angle of attack [deg].")]
BetaOption = Annotated[float, typer.Option(help="Sideslip [deg].")]
DensityOption = Annotated[Optional[float], typer.Option(help="Density [kg/m^3].")]
TemperatureOption = Annotated[Optional[float], typer.Option(help="Temperature [K].")]
AltitudeOption = Annotated[Optional[float], typer.Option(help="ISA altitude [m] (default 0).")]
MethodOption = Annotated[Optional[Literal["linear", "fd"]], typer.Option(
    help="linear (exact sensitivities) or fd (central differences); default: linear where "
         "the fidelity has exact sensitivities, else fd.")]
JsonOption = Annotated[bool, typer.Option("--json", help="Print JSON only.")]
DynamicOption = Annotated[Optional[float], typer.Option(
    "--dynamic", help="Reduced frequency k = w c / 2V at which the alpha-dot and beta-dot "
                      "derivatives come from forced oscillation (vlm's frequency-domain solve); "
                      "default none.")]


def _category(value: str) -> str:
    """The --category value, checked before any computation."""
    try:
        check_category(value)
    except InputError as exc:
        raise typer.BadParameter(f"got {value!r}; expected {exc.expected}") from None
    return value


CategoryOption = Annotated[str, typer.Option(
    callback=_category, help="MIL-F-8785C flight-phase category A, B or C.")]
DeflectOption = Annotated[list[str], typer.Option(
    help="Control deflection NAME=DEGREES; repeat for several.")]
NChordOption = Annotated[Optional[int], typer.Option(help="Chordwise panels per side "
                                                          "(default: the aircraft's).")]
NSpanOption = Annotated[Optional[int], typer.Option(help="Panels per half span "
                                                         "(default: the aircraft's).")]


def _solver_parameters() -> list[inspect.Parameter]:
    """One command-line option per solver option of the registered fidelities (one option
    where several fidelities share a name), each unset by default, so that the fidelity's own
    default holds; the commands pass on those given (:func:`_given`)."""
    found: dict[str, tuple] = {}
    for fid in fidelities():
        hints = typing.get_type_hints(fid.Options)
        for f in fid.Options.fields():
            entry = found.setdefault(f.name, (f, hints[f.name], []))
            entry[2].append(fid.name)
    out = []
    for name, (f, hint, names) in found.items():
        kind = f.metadata.get("type") or next(t for t in typing.get_args(hint) or (hint,)
                                                if t is not type(None))
        flag = "--" + f.metadata.get("flag", name).replace("_", "-")
        decls = (f"{flag}/--no-{flag[2:]}",) if kind is bool else (flag,)
        choices = f.metadata.get("choices")
        kind = Literal[tuple(choices)] if choices else kind
        text = f.metadata.get("flag_help", f.metadata["help"])
        default = "" if "flag_help" in f.metadata else f"; default {f.default}"
        help_text = f"{text[0].upper()}{text[1:]} ({', '.join(names)}{default})."
        option = typer.Option(*decls, help=help_text, show_default=False)
        out.append(inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=None,
                                     annotation=Annotated[Optional[kind], option]))
    return out


SOLVER_PARAMETERS = _solver_parameters()


def solver_options(command):
    """Give ``command`` the solver options of every fidelity (:func:`_solver_parameters`);
    it receives them in its ``**settings``."""
    signature = inspect.signature(command, eval_str=True)
    own = [p for p in signature.parameters.values() if p.kind is not p.VAR_KEYWORD]
    command.__signature__ = signature.replace(parameters=own + SOLVER_PARAMETERS)
    return command


def _given(settings: dict) -> dict:
    """The solver options given on the command line (those left unset take the fidelity's
    defaults)."""
    return {k: v for k, v in settings.items() if v is not None}


def load(spec: str, mass: Path | None = None) -> Aircraft:
    """A built-in aircraft by name, or one read from a file; ``mass``: an AVL mass file whose
    mass properties replace its own."""
    if mass is not None and not mass.is_file():
        raise typer.BadParameter(f"'{mass}' is not a file", param_hint="--mass")
    if spec.lower() in BUILT_IN:
        ac = BUILT_IN[spec.lower()]()
        return ac if mass is None else ac.model_copy(update={"mass": read_avl_mass(mass)[0]})
    path = Path(spec)
    if not path.exists():
        raise typer.BadParameter(f"'{spec}' is neither a built-in aircraft "
                                 f"({', '.join(BUILT_IN)}) nor an existing file",
                                 param_hint="--aircraft")
    return load_aircraft(path, mass)


def named_values(items: list[str], option: str, form: str, default: float | None = None
                 ) -> dict[str, float]:
    """'name=value' items of the command-line ``option`` -> {name: value}; a bare name takes
    ``default`` (refused when None). ``form``: the expected form, e.g. 'NAME=DEGREES, e.g.
    amt_right=30'."""
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        try:
            if not sep and default is None:
                raise ValueError
            out[name.strip()] = float(value) if sep else default
        except ValueError:
            raise typer.BadParameter(f"got '{item}'; expected {form}",
                                     param_hint=option) from None
    return out


def parse_deflections(items: list[str]) -> dict[str, float]:
    """'name=degrees' items -> {name: radians}."""
    values = named_values(items, "--deflect", "NAME=DEGREES, e.g. amt_right=30")
    return {name: deg(value) for name, value in values.items()}


_SAID: set[str] = set()   # warnings printed by this command (each once)


def _warn(text: str, where: str = "") -> None:
    """Print a warning on stderr once per command, ``where`` (e.g. the alpha) before it."""
    if text not in _SAID:
        _SAID.add(text)
        err_console.print(f"warning: {where}{escape(text)}")


def _run(fn):
    """Run a command body; a tailless or validation error, or a file that cannot be read or
    written, is printed as a message (no traceback), exit status 2. Python warnings raised
    meanwhile (file imports, solvers, the linear model) are printed as ``warning:`` lines,
    each once, after the output; not Python's file-and-line form."""
    _SAID.clear()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)
        try:
            return _fail_cleanly(fn)
        finally:
            for w in caught:
                _warn(str(w.message))


def _fail_cleanly(fn):
    try:
        return fn()
    except (TaillessError, ValidationError, OSError) as exc:
        if isinstance(exc, ValidationError):
            text = "\n".join(validation_problems(exc))
        elif isinstance(exc, OSError) and exc.filename is not None:
            text = f"cannot read or write '{exc.filename}': {exc.strerror}"
        else:
            text = str(exc)
        console.print(f"[red]error:[/red] {escape(text)}", highlight=False, soft_wrap=True)
        raise typer.Exit(2) from None


@app.command()
def mesh(aircraft: AircraftOption = "ice101",
         out: Annotated[Optional[Path], typer.Option(
             help="Write the panel mesh: .vtp, .vtu, .vtk or .stl.")] = None,
         picture: Annotated[Optional[Path], typer.Option(help="Write a PNG picture.")] = None,
         n_chord: NChordOption = None, n_span: NSpanOption = None,
         deflect: DeflectOption = [], as_json: JsonOption = False):
    """Build the closed panel mesh (and the vortex lattice) of an aircraft; print reference
    values and mesh statistics; optionally write it for ParaView and as a picture."""
    def body():
        _check_picture(picture)
        ac = load(aircraft)
        deflections = parse_deflections(deflect)
        m = panel_mesh(ac, n_chord, n_span, deflections)
        lat = vortex_lattice(ac, n_chord, n_span, deflections)
        report = {"aircraft": ac.name, "reference": ac.reference.model_dump(),
                  "planform (from the lattice)": lat.planform(),
                  "panel mesh": m.summary(), "lattice panels": lat.n_panels,
                  "deflections [deg]": {k: to_deg(v) for k, v in deflections.items()}}
        if out is not None:
            report["written"] = [str(write_mesh(m, out))]
        if picture is not None:
            from .report.render import render_mesh
            title = f"{ac.name}: {m.n_panels} panels"
            report.setdefault("written", []).append(str(render_mesh(m, picture, title=title)))
        if as_json:
            _print_json(report)
        else:
            _print_report(report)
    _run(body)


def _print_report(report: dict) -> None:
    console.print(f"[bold]{report['aircraft']}[/bold]")
    for section in ("reference", "planform (from the lattice)", "panel mesh"):
        table = Table(title=section, show_header=False, title_justify="left")
        for key, value in report[section].items():
            text = f"{value:.6g}" if isinstance(value, float) else str(value)
            table.add_row(escape(key), escape(text))
        console.print(table)
    console.print(f"vortex lattice: {report['lattice panels']} panels")
    for path in report.get("written", []):
        console.print(f"wrote {path}")


def _check_picture(picture: Path | None) -> None:
    """Refuse a --picture that does not name a .png, before any work."""
    if picture is not None:
        from .report.render import check_picture_path
        check_picture_path(picture)


DEFAULT_MACH = 0.3
MAX_SWEEP = 1000   # alphas in one sweep


def condition_from_options(mach, speed, alpha, beta, p, q, r, altitude, density, temperature,
                           deflections) -> FlightCondition:
    """A FlightCondition from command-line values (angles in degrees, rates in deg/s; Mach 0.3
    where neither the Mach number nor the speed is given)."""
    if mach is not None and speed is not None:
        raise typer.BadParameter(f"got --mach {mach:g} and --speed {speed:g}; give one of the "
                                 "two", param_hint="--mach/--speed")
    if mach is None and speed is None:
        mach = DEFAULT_MACH
    atmosphere = (dict(density=density, temperature=temperature) if density is not None
                  else dict(altitude=altitude if altitude is not None else 0.0))
    return FlightCondition(mach=mach if speed is None else None, speed=speed, alpha=deg(alpha),
                           beta=deg(beta), p=deg(p), q=deg(q), r=deg(r),
                           deflections=deflections, **atmosphere)


@app.command()
@solver_options
def solve(aircraft: AircraftOption = "ice101",
          fidelity: FidelityOption = "vlm", mach: MachOption = None,
          speed: SpeedOption = None,
          alpha: AlphaOption = 0.0, beta: BetaOption = 0.0,
          p: RollRateOption = 0.0, q: PitchRateOption = 0.0, r: YawRateOption = 0.0,
          altitude: AltitudeOption = None, density: DensityOption = None,
          temperature: TemperatureOption = None, deflect: DeflectOption = [],
          out: Annotated[Optional[Path], typer.Option(
              help="Write the surface with Cp (.vtp/.vtu/.vtk; panel method).")] = None,
          picture: Annotated[Optional[Path], typer.Option(
              help="Write a PNG of the surface coloured by Cp (panel method).")] = None,
          loading: Annotated[Optional[Path], typer.Option(
              help="Write the spanwise loading (y, chord, Gamma, c*cl, cl per wake strip) "
                   "as CSV.")] = None,
          as_json: JsonOption = False, **settings):
    """Solve one flight condition and print the coefficients (body, wind, moments) and the
    Trefftz-plane lift CL_trefftz (AVL's CLff)."""
    def body():
        if (out is not None or picture is not None) and fidelity not in SURFACE_FIDELITIES:
            raise typer.BadParameter(f"surface output needs --fidelity "
                                     f"{' or '.join(SURFACE_FIDELITIES)}",
                                     param_hint="--out/--picture")
        _check_picture(picture)
        ac = load(aircraft)
        cond = condition_from_options(mach, speed, alpha, beta, p, q, r, altitude, density,
                                      temperature, parse_deflections(deflect))
        res = solve_case(ac, cond, fidelity, **_given(settings))
        if loading is not None and res.loading is None:
            raise typer.BadParameter(f"fidelity {fidelity} gives no span loading (a "
                                     "potential-flow fidelity does)", param_hint="--loading")
        coefficients = res.coefficients.to_dict()
        if res.loading is not None:
            coefficients["CL_trefftz"] = res.loading.CL
        count = res.settings.get("panels", res.settings.get("cells"))
        elements = get_fidelity(fidelity).elements
        report = {"aircraft": ac.name, "fidelity": fidelity,
                  "condition": cond.to_file_dict(), "coefficients": coefficients,
                  "settings": res.settings, "diagnostics": res.diagnostics.to_dict(),
                  "timings [s]": res.timings}
        written = []
        if loading is not None:
            written.append(str(res.loading.to_csv(loading)))
        if out is not None:
            written.append(str(write_mesh(res.mesh, out, {"Cp": res.surface["cp"]})))
        if picture is not None:
            from .report.render import render_mesh
            title = (f"{ac.name}: Cp, {get_fidelity(fidelity).title}, {count} {elements}, "
                     f"M {cond.M:.2f}, alpha {alpha:g} deg, beta {beta:g} deg")
            written.append(str(render_mesh(res.mesh, picture, res.surface["cp"], "Cp", title)))
        if written:
            report["written"] = written
        if as_json:
            _print_json(report)
            return
        table = Table(title=f"{ac.name}: {fidelity}, {count} {elements}, "
                            f"M {cond.M:.3f}, alpha {alpha:g} deg, beta {beta:g} deg")
        for name in ("coefficient", "value"):
            table.add_column(name)
        for key, value in coefficients.items():
            table.add_row(key, f"{value:+.6f}")
        console.print(table)
        for warning in res.warnings:
            _warn(warning.message)
        for path in report.get("written", []):
            console.print(f"wrote {path}")
    _run(body)


@contextmanager
def _progress_bar(what: str):
    """A progress bar with counts on stderr; yields ``progress(done, total, step)``."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, \
        TimeElapsedColumn
    columns = (TextColumn(f"{what}: {{task.fields[step]}}"), BarColumn(),
               MofNCompleteColumn(), TimeElapsedColumn())
    with Progress(*columns, console=err_console, transient=True) as bar:
        task = bar.add_task(what, total=None, step="")

        def progress(done, total, step):
            bar.update(task, completed=done, total=total, step=step)
        yield progress


def _print_json(value, default=float) -> None:
    """Print ``value`` as JSON: non-finite numbers as null (json_safe), never 'Infinity'."""
    print(json.dumps(json_safe(value), indent=2, default=default, allow_nan=False))


def _derivatives_at(ac, cond, fidelity, method, settings, dynamic=None):
    """The derivatives at ``cond`` (``dynamic``: the alpha-dot and beta-dot terms' reduced
    frequency), with a progress bar on stderr."""
    with _progress_bar("derivatives") as progress:
        return compute_derivatives(ac, cond, fidelity, method, progress=progress,
                                   dynamic=dynamic, **_given(settings))


def _with_mass(aircraft: str, mass: Path | None = None) -> Aircraft:
    """The aircraft (with the mass file ``mass`` where given) with its moments about its
    c.g.; refused at once without mass properties."""
    ac = load(aircraft, mass)
    if ac.mass is None:
        raise typer.BadParameter("the aircraft has no mass properties (give them in its file, "
                                 "or an AVL .mass file beside its .avl)", param_hint="--aircraft")
    return ac.about_cg()


def _pitch(ac: Aircraft, items: list[str]) -> dict[str, float]:
    """'name=gain' items, or the aircraft's symmetric pitch controls."""
    if not items:
        pitch = symmetric_pitch_controls(ac)
        if pitch is None:
            raise typer.BadParameter("the aircraft has no trailing-edge flap to trim with; name "
                                     "the controls with --pitch NAME=GAIN", param_hint="--pitch")
        return pitch
    return named_values(items, "--pitch", "NAME=GAIN, e.g. elevator=1", default=1.0)


def _trimmed_flight(ac, cond, fidelity, pitch_items, gamma, settings):
    """:func:`_trimmed`'s trim, refused where it is infeasible (for the commands that go on
    from a trimmed flight)."""
    result = _trimmed(ac, cond, fidelity, pitch_items, gamma, settings)
    if not result.feasible:
        raise InputError("trim", "infeasible", f"a trimmed flight ({result.reason})")
    return result


def _trimmed(ac, cond, fidelity, pitch_items, gamma, settings):
    """The trim (dynamics.trim) of ``ac`` at the speed and atmosphere of ``cond``."""
    pitch = _pitch(ac, pitch_items)
    with _progress_bar("trim") as progress:
        return trim_aircraft(ac, cond, pitch=pitch, gamma=deg(gamma), fidelity=fidelity,
                             progress=progress, **_given(settings))


@app.command()
@solver_options
def trim(aircraft: AircraftOption = "ice101", mass: MassOption = None,
         fidelity: FidelityOption = "vlm",
         mach: MachOption = None, speed: SpeedOption = None, altitude: AltitudeOption = None,
         density: DensityOption = None, temperature: TemperatureOption = None,
         gamma: GammaOption = 0.0, pitch: PitchOption = [], as_json: JsonOption = False,
         **settings):
    """Trim the aircraft's mass in steady symmetric flight (level, or climbing at --gamma) at
    the speed and atmosphere given: alpha and the pitch command for lift = weight cos(gamma)
    and zero pitching moment about the c.g. Exit status 1 where no trim exists."""
    def body():
        ac = _with_mass(aircraft, mass)
        cond = condition_from_options(mach, speed, 0.0, 0.0, 0.0, 0.0, 0.0, altitude, density,
                                      temperature, {})
        result = _trimmed(ac, cond, fidelity, pitch, gamma, settings)
        summary = {"feasible": result.feasible, "alpha_deg": to_deg(result.alpha),
                   "deflections_deg": {k: to_deg(v) for k, v in result.deflections.items()},
                   "CL": result.CL, "Cm": result.Cm, "iterations": result.iterations,
                   "reason": result.reason, "speed": cond.V, "mach": cond.M}
        if as_json:
            _print_json(summary)
        elif result.feasible:
            print(f"{ac.name}: trimmed at V {cond.V:.4g} m/s (M {cond.M:.4f}), gamma "
                  f"{gamma:g} deg: alpha {summary['alpha_deg']:+.4f} deg, CL {result.CL:.5f}, "
                  f"Cm {result.Cm:+.2e} ({result.iterations} iterations)")
            for name, value in summary["deflections_deg"].items():
                print(f"  {name:<20} {value:+.4f} deg")
        else:
            print(f"{ac.name}: no trim at V {cond.V:.4g} m/s: {result.reason}")
        if not result.feasible:
            raise typer.Exit(1)
    _run(body)


@app.command()
@solver_options
def derivatives(aircraft: AircraftOption = "ice101", fidelity: FidelityOption = "vlm",
                mach: MachOption = None, speed: SpeedOption = None, alpha: AlphaOption = 0.0,
                beta: BetaOption = 0.0, p: RollRateOption = 0.0, q: PitchRateOption = 0.0,
                r: YawRateOption = 0.0, altitude: AltitudeOption = None,
                density: DensityOption = None, temperature: TemperatureOption = None,
                deflect: DeflectOption = [], method: MethodOption = None,
                dynamic: DynamicOption = None, as_json: JsonOption = False,
                st: Annotated[Optional[Path], typer.Option(
                    help="Also write them as an AVL stability-derivative file (the layout of "
                         "AVL's ST output; controls per degree).")] = None,
                csv_out: CsvOption = None, **settings):
    """Stability and control derivatives (stability axes, per rad) at one condition."""
    def body():
        ac = load(aircraft)
        cond = condition_from_options(mach, speed, alpha, beta, p, q, r, altitude,
                                      density, temperature, parse_deflections(deflect))
        der = _derivatives_at(ac, cond, fidelity, method, settings, dynamic)
        if st is not None:
            write_st(der, st, ac.name)
        if csv_out is not None:    # one row a derivative: its axes, name and value (per rad)
            write_csv(csv_out, ("axes", "derivative", "value"),
                      [("base", k, v) for k, v in der.base.items()] +
                      [(axes, k, v) for axes, table in (("stability", der.stability),
                                                        ("body", der.body))
                       for k, v in table.items()])
        if as_json:
            _print_json(der.to_dict())
        else:
            print(der.table())
    _run(body)


@app.command()
@solver_options
def allocate(aircraft: AircraftOption = "ice101", fidelity: FidelityOption = "vlm",
             mach: MachOption = None, alpha: AlphaOption = 0.0, beta: BetaOption = 0.0,
             altitude: AltitudeOption = None, density: DensityOption = None,
             temperature: TemperatureOption = None,
             roll: Annotated[float, typer.Option(help="Commanded Cl increment (stability "
                                                      "axes).")] = 0.0,
             pitch: Annotated[float, typer.Option(help="Commanded Cm increment.")] = 0.0,
             yaw: Annotated[float, typer.Option(help="Commanded Cn increment.")] = 0.0,
             allocator: Annotated[str, typer.Option(
                 "--allocator", help="wls (bounded weighted least squares) or pinv (weighted "
                                     "pseudo-inverse, blind to the limits).")] = "wls",
             as_json: JsonOption = False, **settings):
    """Deflections of every control for a commanded moment (Cl, Cm, Cn increments about the
    controls at zero), and the moments the controls can reach at this condition."""
    def body():
        ac = load(aircraft)
        ac = ac.about_cg() if ac.mass is not None else ac     # moments about its c.g.
        cond = condition_from_options(mach, None, alpha, beta, 0.0, 0.0, 0.0, altitude,
                                      density, temperature, {})
        eff = tl_effectors(_derivatives_at(ac, cond, fidelity, None, settings), ac)
        done = tl_allocate(eff, {"Cl": roll, "Cm": pitch, "Cn": yaw}, allocator)
        reach = tl_attainable(eff)
        if as_json:
            _print_json({"deflections_deg": {k: math.degrees(v)
                                             for k, v in done.deflections.items()},
                         "commanded": done.commanded, "achieved": done.achieved,
                         "saturated": list(done.saturated),
                         "beyond_limits": list(done.beyond_limits), "method": done.method,
                         "pure_moments": reach.pure, "attainable_volume": reach.volume})
            return
        print(f"{ac.name}, {fidelity}, alpha {alpha:g} deg: allocation by {done.method}")
        for name, value in done.deflections.items():
            flag = (" (at a limit)" if name in done.saturated else
                    " (past its limit)" if name in done.beyond_limits else "")
            print(f"  {name:<20} {math.degrees(value):+8.3f} deg{flag}")
        print("  moment      commanded    achieved")
        for axis in ("Cl", "Cm", "Cn"):
            print(f"  {axis:<8} {done.commanded[axis]:+12.6f} {done.achieved[axis]:+11.6f}")
        print("largest pure moments (the other two at zero): " + ", ".join(
            f"{k} {v:.5f}" for k, v in reach.pure.items()))
    _run(body)


@app.command()
@solver_options
def sas(aircraft: AircraftOption = "ice101", mass: MassOption = None,
        fidelity: FidelityOption = "vlm",
        mach: MachOption = None, speed: SpeedOption = None, altitude: AltitudeOption = None,
        density: DensityOption = None, temperature: TemperatureOption = None,
        design: Annotated[str, typer.Option(help="lqr (Bryson-weighted regulators) or dampers "
                                                 "(pitch, roll and yaw rate loops).")] = "lqr",
        pitch: PitchOption = [], category: CategoryOption = "A", **settings):
    """Stability augmentation at the aircraft's trim: the loops and gains through the allocated
    controls, the open- and closed-loop modes, MIL-F-8785C levels and the margins at the
    actuators."""
    def body():
        ac = _with_mass(aircraft, mass)
        cond = condition_from_options(mach, speed, 0.0, 0.0, 0.0, 0.0, 0.0, altitude,
                                      density, temperature, {})
        trimmed = _trimmed_flight(ac, cond, fidelity, pitch, 0.0, settings)
        der = _derivatives_at(ac, trimmed.condition, fidelity, None, settings)
        lin = tl_linearize(der, ac.mass, trimmed.condition)
        done = tl_design_sas(lin, tl_effectors(der, ac, trimmed.deflections), design,
                             category)
        print(f"{ac.name}, {fidelity}, trimmed at alpha {to_deg(trimmed.alpha):+.3f} deg: "
              f"{done.method} design")
        for loop in done.loops:
            print(f"  {loop.state:>6} -> {loop.axis}: gain {loop.gain:+.5g}")
        for note in done.notes:
            print(f"  note: {note}")
        print("modes (open loop | closed loop):")
        for label, found in (("open", done.open_modes), ("closed", done.closed_modes)):
            for mode in found:
                print(f"  {label:<6} {mode.name:<30} {_eigen(mode.eigenvalue)}")
        for verdict in done.levels:
            print(f"  closed-loop {verdict}")
        for margin in done.margins:
            print(f"  margins at the {margin.axis} actuator: gain {margin.gain_db:.1f} dB, "
                  f"phase {margin.phase_deg:.1f} deg")
    _run(body)


@app.command()
@solver_options
def jsbsim(aircraft: AircraftOption = "ice101", mass: MassOption = None,
           fidelity: FidelityOption = "vlm",
           mach: MachOption = None, speed: SpeedOption = None, altitude: AltitudeOption = None,
           density: DensityOption = None, temperature: TemperatureOption = None,
           pitch: PitchOption = [],
           alphas: Annotated[str, typer.Option(
               "--alpha", help="The database's alpha grid, START:STOP:STEP in degrees (stop "
                               "included).")] = "-4:16:2",
           betas: Annotated[str, typer.Option(
               "--beta", help="Its beta grid, START:STOP:STEP in degrees.")] = "-6:6:3",
           out: Annotated[Path, typer.Option(help="The JSBSim root folder to write.")
                          ] = Path("jsbsim"),
           name: Annotated[str, typer.Option(help="The model's name (letters, digits, _).")
                           ] = "tailless", **settings):
    """Export the aircraft trimmed at the speed and atmosphere given as a JSBSim model: the
    aerodynamic database at the fidelity (the grids, every control about its trimmed
    deflection, rate and Mach slopes), its mass, a constant thrust, the controls as flight
    controls; under OUT: aircraft/NAME/NAME.xml, its reset00.xml (the trimmed flight), engine/
    and the database as NAME-database.json. Fly it with the jsbsim package:
    jsbsim.FGFDMExec(root_dir=OUT).load_model(NAME)."""
    def body():
        ac = _with_mass(aircraft, mass)
        grid_alpha = np.radians(_grid(alphas, "--alpha"))
        grid_beta = np.radians(_grid(betas, "--beta"))
        cond = condition_from_options(mach, speed, 0.0, 0.0, 0.0, 0.0, 0.0, altitude,
                                      density, temperature, {})
        trimmed = _trimmed_flight(ac, cond, fidelity, pitch, 0.0, settings)
        if not grid_alpha[0] <= trimmed.alpha <= grid_alpha[-1]:
            raise typer.BadParameter(f"the trim's alpha {to_deg(trimmed.alpha):.3f} deg is "
                                     "outside the grid", param_hint="--alpha")
        with _progress_bar("database") as progress:
            db = tl_database(ac, trimmed.condition, fidelity, grid_alpha, grid_beta,
                             pitch=_pitch(ac, pitch), progress=progress, **_given(settings))
        path = export_jsbsim(db, ac.mass, trimmed.condition, out, name)
        db.save(out / f"{name}-database.json")
        print(f"{ac.name}: trimmed at alpha {to_deg(trimmed.alpha):+.3f} deg, "
              f"{len(db.alpha)} x {len(db.beta)} alpha-beta points, {len(db.controls)} "
              f"controls -> {path}")
    _run(body)


@app.command()
@solver_options
def loci(aircraft: AircraftOption = "ice101", mass: MassOption = None,
         fidelity: FidelityOption = "vlm",
         mach: MachOption = None, speed: SpeedOption = None, altitude: AltitudeOption = None,
         density: DensityOption = None, temperature: TemperatureOption = None,
         vary: Annotated[Literal["speed", "cg_x"], typer.Option(
             help="What varies: the speed [m/s] or the c.g.'s x [m] (geometry axes, aft).")
                         ] = "speed",
         values: Annotated[str, typer.Option(
             help="Its values, START:STOP:STEP (stop included).")] = "",
         pitch: PitchOption = [],
         plot: Annotated[Optional[Path], typer.Option(help="Write the locus as a PNG.")
                         ] = None, as_json: JsonOption = False, **settings):
    """Root loci of the modes against the speed or the centre of gravity's position, the
    aircraft trimmed at every value (its mass, its symmetric pitch controls)."""
    def body():
        from .dynamics.loci import root_locus_of
        from .report.loci_figure import locus_figure
        from .report.render import check_picture_path
        ac = _with_mass(aircraft, mass)
        if not values:
            raise typer.BadParameter("give the values, START:STOP:STEP", param_hint="--values")
        grid = _grid(values, "--values", "m/s or m")
        if plot is not None:
            check_picture_path(plot)
        cond = condition_from_options(mach, speed, 0.0, 0.0, 0.0, 0.0, 0.0, altitude,
                                      density, temperature, {})
        with _progress_bar("loci") as progress:
            points = root_locus_of(ac, cond, vary, grid, fidelity,
                                   pitch=_pitch(ac, pitch), progress=progress,
                                   **_given(settings))
        if plot is not None:
            locus_figure(points, vary, plot, f"{ac.name}, {fidelity}")
        if as_json:
            _print_json([{"value": p.value, "alpha_deg": to_deg(p.alpha), "reason": p.reason,
                          "modes": [m.row() for m in p.modes] if p.modes else None}
                         for p in points], default=str)
            return
        for p in points:
            head = f"{vary} {p.value:g}: "
            if p.modes is None:
                print(head + f"no trim ({p.reason})")
                continue
            print(head + f"alpha {to_deg(p.alpha):+.3f} deg; " + "; ".join(
                f"{m.name} {_eigen(m.eigenvalue)}" for m in p.modes if m.name != "heading"))
    _run(body)


@app.command()
@solver_options
def database(aircraft: AircraftOption = "ice101", mass: MassOption = None,
             fidelity: FidelityOption = "vlm", mach: MachOption = None,
             speed: SpeedOption = None, altitude: AltitudeOption = None,
             density: DensityOption = None, temperature: TemperatureOption = None,
             deflect: DeflectOption = [],
             trim_first: Annotated[bool, typer.Option(
                 "--trim", help="Tabulate about the trim (its deflections the base; needs the "
                                "mass).")] = False, pitch: PitchOption = [],
             alphas: Annotated[str, typer.Option(
                 "--alpha", help="The alpha grid, START:STOP:STEP in degrees.")] = "-4:16:2",
             betas: Annotated[str, typer.Option(
                 "--beta", help="The beta grid, START:STOP:STEP in degrees.")] = "-6:6:3",
             dynamic: Annotated[list[float], typer.Option(
                 help="A reduced frequency k = w c / 2V at which to tabulate the alpha-dot "
                      "and beta-dot derivatives too; repeat for several.")] = [],
             out: Annotated[Path, typer.Option(help="The folder: the results store (the "
                                                    "cases, resumable), database.json and "
                                                    "the CSV tables.")] = Path("database"),
             workers: Annotated[int, typer.Option(help="Local processes.")] = 1,
             scheduler: Annotated[Optional[str], typer.Option(
                 help="A Dask scheduler's address to run the cases on.")] = None,
             fuse_with: Annotated[Optional[FidelityName], typer.Option(
                 help="A dearer fidelity whose solves at a few alpha-beta points correct the "
                      "static table (co-kriging); its solver options go to it.")] = None,
             budget: Annotated[int, typer.Option(
                 min=3, help="The most points of --fuse-with (at least 3).")] = 6,
             max_hours: Annotated[Optional[float], typer.Option(
                 help="Stop adding points of --fuse-with once they took this many CPU "
                      "hours.")] = None,
             hold_out: Annotated[list[str], typer.Option(
                 help="ALPHA or ALPHA,BETA [deg]: a point of --fuse-with left out of the fit "
                      "to measure it; repeat for several.")] = [],
             rate_budget: Annotated[int, typer.Option(
                 min=0, help="Derivative sets of --fuse-with (0, or at least 3) that correct "
                             "the rate and Mach tables too.")] = 0,
             modes_at: Annotated[list[str], typer.Option(
                 help="ALPHA or ALPHA,BETA [deg]: put the points of --fuse-with where the "
                      "table's uncertainty moves the modes there most (needs the mass); "
                      "repeat for several.")] = [],
             **settings):
    """The aerodynamic database of the aircraft at the fidelity: coefficients over the alpha
    and beta grids, every control's increments, rate and Mach slopes, each solve a stored case
    (an interrupted build resumes), written as database.json and CSV tables; with
    --fuse-with, its static table fused with a dearer fidelity's points (static_std.csv: the
    fused table's standard deviations; --modes-at: the modes there, of the cheap table and the
    fused)."""
    def body():
        from .study.aero_database import stored_database
        ac = _with_mass(aircraft, mass) if trim_first or modes_at else load(aircraft, mass)
        given = _given(settings)
        dear = get_fidelity(fuse_with) if fuse_with else None
        dear_settings = {k: v for k, v in given.items()
                         if dear is not None and k in {f.name for f in dear.Options.fields()}}
        given = {k: v for k, v in given.items() if k not in dear_settings}
        held = [_angles_deg(text, "--hold-out") for text in hold_out]
        cond = condition_from_options(mach, speed, 0.0, 0.0, 0.0, 0.0, 0.0, altitude,
                                      density, temperature, parse_deflections(deflect))
        modal = [cond.replace(alpha=a, beta=b) for a, b in
                 (_angles_deg(text, "--modes-at") for text in modes_at)]
        if trim_first:
            trimmed = _trimmed_flight(ac, cond, fidelity, pitch, 0.0, settings)
            cond = trimmed.condition
        db = stored_database(ac, cond, out, fidelity, np.radians(_grid(alphas, "--alpha")),
                             np.radians(_grid(betas, "--beta")),
                             pitch=_pitch(ac, pitch) if pitch else None,
                             dynamic=tuple(dynamic), workers=workers,
                             scheduler=scheduler, **given)
        if dear is not None:
            from .study.fused_database import fused_database
            db = fused_database(db, ac, cond, out, dear.name, budget, max_hours, held,
                                modes_at=modal, mass=ac.mass, rate_budget=rate_budget,
                                **dear_settings)
            _print_fusion(db.notes["fusion"])
        db.save(out / "database.json")
        files = db.to_csv(out)
        print(f"{ac.name}: {len(db.alpha)} x {len(db.beta)} alpha-beta points, "
              f"{len(db.controls)} controls, {db.notes['cases']} cases "
              f"({db.notes['reused']} from the store) -> {out / 'database.json'}, "
              f"{len(files)} CSV tables")
    _run(body)


def _angles_deg(text: str, option: str) -> tuple[float, float]:
    """A point of the ``option``, 'ALPHA' or 'ALPHA,BETA' [deg], as (alpha, beta) [rad]."""
    try:
        values = [float(v) for v in text.split(",")]
        if len(values) not in (1, 2) or not all(map(math.isfinite, values)):
            raise ValueError
    except ValueError:
        raise typer.BadParameter(f"got '{text[:80]}'; expected ALPHA or ALPHA,BETA in "
                                 "degrees", param_hint=option) from None
    return math.radians(values[0]), math.radians(values[1] if len(values) > 1 else 0.0)


def _print_fusion(fusion: dict) -> None:
    """The fused table's points, cost, held-out errors and modes, a line each."""
    points = ", ".join(f"({a:.4g}, {b:.4g})" for a, b in fusion["points_deg"])
    rates = ", ".join(f"{a:.4g}" for a in fusion["rate_points_deg"])
    print(f"fused with {fusion['expensive']} at {len(fusion['points_deg'])} alpha-beta points "
          f"[deg] chosen by {fusion['chosen_by']}: {points}"
          + (f"; rates from its derivative sets at alpha {rates} deg" if rates else "")
          + f"; {fusion['cpu_hours'] * 3600:.1f} CPU s")
    for k, check in fusion["held_out"].items():
        print(f"  held out ({len(check['expensive'])} points): {k} largest error "
              f"{check['max_abs_error']:.4g}")
    for at in fusion["modes"]:
        print(f"  modes at alpha {at['condition']['alpha_deg']:.4g} deg, beta "
              f"{at['condition']['beta_deg']:.4g} deg, cheap -> fused [1/s]:")
        fused = {name: (re, im) for name, re, im in at["fused"]}
        for name, re0, im0 in at["cheap"]:
            re1, im1 = fused.get(name, (math.nan, math.nan))
            print(f"    {name:<18} {re0:+.4f} {im0:+.4f}j -> {re1:+.4f} {im1:+.4f}j")


def _complex(name: str, value: complex) -> dict:
    """A complex number as JSON numbers: {name_real, name_imag}."""
    return {f"{name}_real": float(value.real), f"{name}_imag": float(value.imag)}


def _eigen(value: complex) -> str:
    return f"{value.real:+.4f} {'+-' if value.imag else '  '} {abs(value.imag):.4f}i"


@app.command()
@solver_options
def modes(aircraft: AircraftOption = "ice101", mass: MassOption = None,
          fidelity: FidelityOption = "vlm",
          mach: MachOption = None, speed: SpeedOption = None, alpha: AlphaOption = 0.0,
          beta: BetaOption = 0.0, altitude: AltitudeOption = None,
          density: DensityOption = None, temperature: TemperatureOption = None,
          method: MethodOption = None, gamma: GammaOption = 0.0,
          trim_first: Annotated[bool, typer.Option(
              "--trim", help="Trim first (as 'tailless trim'; --alpha is then its result).")
          ] = False,
          pitch: PitchOption = [], category: CategoryOption = "A", dynamic: DynamicOption = None,
          avl_compatible: Annotated[bool, typer.Option(
              "--avl-compatible", help="AVL's modelling (vortex lattice): no trailing-leg "
              "forces, no speed terms, AVL's apparent mass of the air.")] = False,
          as_json: JsonOption = False, csv_out: CsvOption = None, **settings):
    """Linear model, modes, static criteria and handling qualities at one condition (the
    aircraft's mass properties, moments about its c.g.): the trimmed one with --trim, else
    give the trimmed alpha (a condition out of trim is warned of). With the vortex lattice,
    the modelling choices that differ from AVL's are listed with the modes AVL's would give."""
    def body():
        if avl_compatible and fidelity != "vlm":
            raise typer.BadParameter("AVL's modelling is the vortex lattice's: give "
                                     "--fidelity vlm", param_hint="--avl-compatible")
        if avl_compatible:
            settings["trailing_legs"] = False
        ac = _with_mass(aircraft, mass)
        cond = condition_from_options(mach, speed, alpha, beta, 0.0, 0.0, 0.0, altitude,
                                      density, temperature, {})
        if trim_first:
            if beta:
                raise typer.BadParameter("the trim is symmetric: give no --beta with --trim",
                                         param_hint="--beta")
            result = _trimmed_flight(ac, cond, fidelity, pitch, gamma, settings)
            cond = result.condition
            err_console.print(f"trimmed: alpha {to_deg(result.alpha):+.4f} deg, " + ", ".join(
                f"{k} {to_deg(v):+.4f} deg" for k, v in result.deflections.items()))
        der = _derivatives_at(ac, cond, fidelity, method, settings, dynamic)
        if avl_compatible:
            found = avl_compatible_analysis(ac, der, cond, gamma=deg(gamma), category=category)
            avl = None
        else:
            found = analyse(der, ac.mass, cond, gamma=deg(gamma), category=category)
            avl = (avl_compatible_analysis(ac, _derivatives_at(
                ac, cond, fidelity, method, {**settings, "trailing_legs": False}), cond,
                gamma=deg(gamma), category=category) if fidelity == "vlm" else None)
        static = found.static
        if csv_out is not None:    # one row a mode, the columns of Mode.row()
            rows = [m.row() for m in found.modes]
            header = list(dict.fromkeys(k for r in rows for k in r))
            write_csv(csv_out, header, [[r.get(k, "") for k in header] for r in rows])
        if as_json:
            lon, lat = found.linear.longitudinal, found.linear.lateral
            _print_json({"modes": [{**m.row(), **_complex("eigenvalue", m.eigenvalue),
                                    "shape": mode_shape(m, found.linear)}
                                   for m in found.modes],
                         "static": [{**c.__dict__, "verdict": c.verdict}
                                    for c in static.criteria],
                         "neutral_point_x": static.neutral_point_x,
                         "static_margin": static.static_margin,
                         "handling_qualities": [{**v.__dict__, "level_text": v.level_text}
                                                for v in found.handling],
                         "longitudinal": lon.to_dict(), "lateral": lat.to_dict(),
                         "avl_compatible": avl_compatible,
                         **({"differences_from_avl": list(AVL_CHOICES),
                             "avl_compatible_modes": [m.row() for m in avl.modes]}
                            if avl is not None else {})}, default=str)
            return
        print(found.modes.table())
        print("\nmode shapes (nondimensional states: magnitude / phase deg, of the largest):")
        for mode in found.modes:
            shape = mode_shape(mode, found.linear)
            print(f"  {mode.name:<30} " + "  ".join(f"{k} {m:.3f}/{ph:+.0f}"
                                                     for k, (m, ph) in shape.items()))
        print()
        print(static.table())
        print()
        print(f"MIL-F-8785C, Class IV, category {category}:")
        for v in found.handling:
            print(v)
        if avl_compatible:
            print("\nAVL's modelling (--avl-compatible): " + "; ".join(AVL_CHOICES) + ".")
        elif avl is not None:
            print("\nWhere this differs from AVL (--avl-compatible gives AVL's): "
                  + "; ".join(AVL_CHOICES) + ". AVL's modelling would give:")
            for mode in avl.modes:
                if not mode.neutral:
                    print(f"  {mode.name:<30} {_eigen(mode.eigenvalue)}"
                          + (f"  and {mode.partner.real:+.4f}" if mode.partner is not None
                             else ""))
    _run(body)


MOTIONS = ("start",) + Oscillation.KINDS
MARCHING = ("vlm", "panel")                      # the fidelities that march in time
MARCH_WAKES = tuple(dict.fromkeys(WAKES + PANEL_WAKES))


@app.command()
@solver_options
def march(aircraft: AircraftOption = "ice101", mach: MachOption = None,
          speed: SpeedOption = None, alpha: AlphaOption = 0.0, beta: BetaOption = 0.0,
          altitude: AltitudeOption = None, density: DensityOption = None,
          temperature: TemperatureOption = None, deflect: DeflectOption = [],
          motion: Annotated[Literal[MOTIONS], typer.Option(
              help="start: an impulsive start into steady flight; or a harmonic oscillation "
                   "from t = 0: pitch, roll, yaw (about the body axes through the moment "
                   "reference point), plunge, sideslip (normal to the flight path).")] = "start",
          amplitude: Annotated[float, typer.Option(
              help="The oscillation's amplitude: [deg] for pitch, roll, yaw; [% of the "
                   "reference chord] for plunge, sideslip.")] = 1.0,
          k: Annotated[float, typer.Option(
              help="The oscillation's reduced frequency w c / 2V.")] = 0.1,
          steps: Annotated[int, typer.Option(help="Time steps.")] = 200,
          dt: Annotated[Optional[float], typer.Option(
              help="Time step [s] (default: the flight of 1/16 reference chord).")] = None,
          fidelity: Annotated[Literal[MARCHING], typer.Option(
              help="What marches: the vortex lattice's rings (vlm) or the panel method's "
                   "doublet panels (panel).")] = "vlm",
          wake_model: Annotated[Optional[Literal[MARCH_WAKES]], typer.Option(
              help="The wake: freestream or x (vlm; prescribed, rigid along that direction), "
                   "prescribed (panel; along the freestream), or free (both; moving with the "
                   "local flow). Default: the fidelity's prescribed wake.")] = None,
          out: Annotated[Optional[Path], typer.Option(
              help="Folder of the run: its state and ParaView snapshots (run.pvd) every 50 "
                   "steps; a rerun with the same folder resumes.")] = None,
          csv_out: Annotated[Optional[Path], typer.Option(
              "--csv", help="Write the coefficients at every step as CSV.")] = None,
          as_json: JsonOption = False, **settings):
    """March the vortex lattice's rings or the panel method in time (an impulsive start or a
    forced oscillation) and print the last step's coefficients and, for an oscillation of two
    periods or more, their first harmonics over the last period."""
    def body():
        own = {f.name for f in get_fidelity(fidelity).Options.fields()}
        foreign = sorted(k for k in _given(settings) if k not in own)
        if foreign:
            raise typer.BadParameter(f"got {', '.join(foreign)}: options of another fidelity; "
                                     f"the march is {fidelity}'s (tailless fidelities lists "
                                     "its options)", param_hint="march")
        wake = wake_model or ("freestream" if fidelity == "vlm" else "prescribed")
        march_of = time_march if fidelity == "vlm" else panel_time_march
        if wake not in (WAKES if fidelity == "vlm" else PANEL_WAKES):
            raise typer.BadParameter(f"got {wake!r} for --fidelity {fidelity}: one of "
                                     f"{', '.join(WAKES if fidelity == 'vlm' else PANEL_WAKES)}",
                                     param_hint="--wake-model")
        ac = load(aircraft)
        cond = condition_from_options(mach, speed, alpha, beta, 0.0, 0.0, 0.0, altitude,
                                      density, temperature, parse_deflections(deflect))
        if motion == "start":
            moving = SteadyFlight(cond, ac.reference)
        else:
            size = (deg(amplitude) if motion in Oscillation.ROTATIONS
                    else amplitude / 100.0 * ac.reference.chord)
            moving = Oscillation(cond, ac.reference, motion, size, k)
        with _progress_bar("march") as progress:
            run = march_of(ac, moving, cond, steps, dt, wake=wake, progress=progress,
                           folder=out, **_given(settings))
        if csv_out is not None:
            write_csv(csv_out, ("time_s",) + HISTORY,
                      zip(run.time, *(run[name] for name in HISTORY)))
        report = {"aircraft": ac.name, "condition": cond.to_file_dict(), "motion": motion,
                  "settings": run.settings,
                  "last": {name: float(run[name][-1]) for name in HISTORY}}
        period = None if motion == "start" else 2 * math.pi / moving.omega
        if period is not None and run.time[-1] >= 2 * period:
            report["first harmonic"] = {}
            for name in HISTORY:
                c, change = first_harmonic(run.time, run[name], moving.omega)
                report["first harmonic"][name] = {"amplitude": abs(c), "phase_deg":
                                                  math.degrees(cmath.phase(c)),
                                                  "change": change}
        if as_json:
            _print_json(report)
            return
        elements = "vortex rings" if fidelity == "vlm" else "panel method"
        table = Table(title=f"{ac.name}: {elements}, {run.settings['panels']} "
                            f"{'vortices' if fidelity == 'vlm' else 'panels'}, {motion}, "
                            f"{steps} steps of {run.settings['dt']:.4g} s, {wake} wake")
        harmonics = report.get("first harmonic")
        for name in ("coefficient", "last step") + (
                ("1st harmonic", "phase deg", "change") if harmonics else ()):
            table.add_column(name, justify="right")
        for name in HISTORY:
            row = [name, f"{report['last'][name]:+.6f}"]
            if harmonics:
                h = harmonics[name]
                row += [f"{h['amplitude']:.6f}", f"{h['phase_deg']:+.2f}", f"{h['change']:.1e}"]
            table.add_row(*row)
        console.print(table)
    _run(body)


def _grid(text: str, option: str, unit: str = "degrees") -> list[float]:
    """The values of 'START:STOP:STEP' (stop included), at most MAX_SWEEP of them."""
    try:
        start, stop, step = (float(v) for v in text.split(":"))
        if not all(map(math.isfinite, (start, stop, step))) or step <= 0 or stop < start:
            raise ValueError
    except ValueError:
        raise typer.BadParameter(f"got '{text[:80]}'; expected START:STOP:STEP with STEP > 0 "
                                 f"and STOP >= START ({unit})", param_hint=option) from None
    count = round((stop - start) / step) + 1
    if count > MAX_SWEEP:
        raise typer.BadParameter(f"got '{text}': {count:,.0f} values; a sweep takes at "
                                 f"most {MAX_SWEEP:,}", param_hint=option)
    return [start + k * step for k in range(int(count))]


@app.command()
@solver_options
def sweep(aircraft: AircraftOption = "ice101", fidelity: FidelityOption = "vlm",
          mach: Annotated[Optional[str], typer.Option(
              help="Mach number, or START:STOP:STEP to sweep it (default 0.3).")] = None,
          speed: Annotated[Optional[str], typer.Option(
              help="True airspeed [m/s], or START:STOP:STEP (instead of --mach).")] = None,
          alphas: Annotated[str, typer.Option(
              "--alpha", help="Alpha [deg], or START:STOP:STEP, stop included.")] = "-4:30:2",
          beta: Annotated[str, typer.Option(
              help="Sideslip [deg], or START:STOP:STEP.")] = "0",
          altitude: AltitudeOption = None,
          density: DensityOption = None, temperature: TemperatureOption = None,
          deflect: Annotated[list[str], typer.Option(
              help="Control deflection NAME=DEGREES, or NAME=START:STOP:STEP to sweep it; "
                   "repeat for several.")] = [],
          csv_out: CsvOption = None, as_json: JsonOption = False, **settings):
    """A sweep of one variable (alpha by default; or beta, the Mach number, the speed or a
    control's deflection, the one given as START:STOP:STEP): CL, CD, CN, CA, Cm, Cl, Cn at
    each value (on one factorization where the fidelity shares one)."""
    def body():
        fixed = [item for item in deflect if ":" not in item.partition("=")[2]]
        swept = {f"{name}_deg": (f"--deflect {name}", value) for name, _, value in
                 (item.partition("=") for item in deflect if item not in fixed)}
        given = {"beta_deg": ("--beta", beta), "mach": ("--mach", mach),
                 "speed_m_s": ("--speed", speed), **swept}
        ranged = [k for k, (_, text) in given.items() if text is not None and ":" in text]
        if ":" in alphas and not (ranged and alphas == "-4:30:2"):
            ranged = ["alpha_deg"] + ranged
        if len(ranged) != 1:
            raise typer.BadParameter(f"got ranges for {', '.join(ranged) or 'nothing'}; give "
                                     "one variable as START:STOP:STEP",
                                     param_hint="--alpha/--beta/--mach/--speed/--deflect")
        (column,) = ranged
        option, text = ("--alpha", alphas) if column == "alpha_deg" else given[column]
        values = _grid(text, option, "deg, Mach or m/s")
        scalar = {k: _number(t, o) for k, (o, t) in given.items() if k != column and
                  t is not None and k not in swept}
        alpha = 0.0 if ":" in alphas else _number(alphas, "--alpha")   # when not swept
        ac = load(aircraft)
        deflections = parse_deflections(fixed)

        def condition_at(value):
            at = {**scalar, column: value}
            turned = dict(deflections)
            if column.endswith("_deg") and column not in ("alpha_deg", "beta_deg"):
                turned[column[:-len("_deg")]] = deg(value)
            return condition_from_options(at.get("mach"), at.get("speed_m_s"),
                                          value if column == "alpha_deg" else alpha,
                                          at.get("beta_deg", 0.0), 0.0, 0.0, 0.0, altitude,
                                          density, temperature, turned)
        conds = [condition_at(v) for v in values]
        with _progress_bar("sweep") as progress:
            results = solve_case(ac, conds, fidelity, progress=progress, **_given(settings))
        keys = ("CL", "CD", "CN", "CA", "Cm", "Cl", "Cn")
        rows = [[v] + [getattr(r, k) for k in keys] for v, r in zip(values, results)]
        if csv_out is not None:
            write_csv(csv_out, (column,) + keys, rows)
        if as_json:
            _print_json([{**dict(zip((column,) + keys, r)),
                          "warnings": [w.to_dict() for w in res.warnings]}
                         for r, res in zip(rows, results)])
            return
        table = Table(title=f"{ac.name}: {fidelity}, {results[0].settings['panels']} panels, "
                            f"{column} sweep, M {conds[0].M:.3f}")
        for name in (column,) + keys:
            table.add_column(name, no_wrap=True, justify="right")
        for r in rows:
            table.add_row(f"{r[0]:g}", *(f"{v:+.4f}" for v in r[1:]))
        console.print(table)
        for v, res in zip(values, results):
            for warning in res.warnings:
                _warn(warning.message, f"{column} {v:g}: ")
    _run(body)


BATCH_FIELDS = ("alpha", "beta", "mach", "speed", "altitude", "density", "temperature", "p",
                "q", "r")    # a batch file's condition columns (deg, m/s, m, kg/m^3, K, deg/s)
BATCH_RESULTS = ("CL", "CD", "CY", "CN", "CA", "Cm", "Cl", "Cn")


@app.command()
@solver_options
def batch(case_file: Annotated[Path, typer.Argument(
              metavar="CASES",
              help="A CSV file, a case a row: columns among alpha, beta [deg], mach or speed "
                   "[m/s], altitude [m] or density [kg/m^3] and temperature [K], p, q, r "
                   "[deg/s], and deflect:NAME [deg] for a control; an empty cell takes the "
                   "default.")],
          aircraft: AircraftOption = "ice101", fidelity: FidelityOption = "vlm",
          out: Annotated[Optional[Path], typer.Option(
              help="Write the cases and their coefficients as CSV.")] = None,
          as_json: JsonOption = False, **settings):
    """Solve every case of a CSV file (those that share a solver on one factorization) and
    give the coefficients of each, in the file's order."""
    def body():
        import csv
        if not case_file.is_file():
            raise typer.BadParameter(f"'{case_file}' is not a file", param_hint="CASES")
        with case_file.open(newline="") as f:
            rows = list(csv.DictReader(f))
        if not rows:
            raise typer.BadParameter(f"'{case_file}' has no cases (a header row, then a row a "
                                     "case)", param_hint="CASES")
        columns = list(rows[0])
        unknown = [c for c in columns if c not in BATCH_FIELDS and not c.startswith("deflect:")]
        if unknown:
            raise typer.BadParameter(f"{case_file}: unknown column '{unknown[0]}'; expected "
                                     f"{', '.join(BATCH_FIELDS)} or deflect:NAME",
                                     param_hint="CASES")
        ac = load(aircraft)
        given = [_batch_values(row, k + 2, case_file) for k, row in enumerate(rows)]
        conds = [_batch_condition(v, k + 2, case_file) for k, v in enumerate(given)]
        with _progress_bar("batch") as progress:
            results = solve_case(ac, conds, fidelity, progress=progress, **_given(settings))
        table = [[row[c] for c in columns] + [getattr(r, k) for k in BATCH_RESULTS]
                 for row, r in zip(rows, results)]
        if out is not None:
            write_csv(out, columns + list(BATCH_RESULTS), table)
        if as_json:
            _print_json([{**{c: v.get(c) for c in columns},
                          **{k: getattr(r, k) for k in BATCH_RESULTS}}
                         for v, r in zip(given, results)])
            return
        shown = Table(title=f"{ac.name}: {fidelity}, {len(rows)} cases from {case_file.name}")
        for name in columns + list(BATCH_RESULTS):
            shown.add_column(name, no_wrap=True, justify="right")
        for line in table:
            shown.add_row(*line[:len(columns)], *(f"{v:+.4f}" for v in line[len(columns):]))
        console.print(shown)
    _run(body)


def _batch_values(row: dict, line: int, path: Path) -> dict[str, float]:
    """The numbers of one batch row (``line`` of the file, for errors); empty cells left
    out."""
    values = {}
    for key, text in row.items():
        if text is None or not text.strip():
            continue
        try:
            values[key] = float(text)
        except ValueError:
            raise typer.BadParameter(f"{path}: line {line}, column {key}: got '{text[:40]}'; "
                                     "expected a number", param_hint="CASES") from None
    return values


def _batch_condition(values: dict, line: int, path: Path) -> FlightCondition:
    """The condition of one batch row's ``values`` (``line`` of the file, for errors)."""
    deflections = {k[len("deflect:"):]: deg(v) for k, v in values.items()
                   if k.startswith("deflect:")}
    try:
        return condition_from_options(values.get("mach"), values.get("speed"),
                                      values.get("alpha", 0.0), values.get("beta", 0.0),
                                      values.get("p", 0.0), values.get("q", 0.0),
                                      values.get("r", 0.0), values.get("altitude"),
                                      values.get("density"), values.get("temperature"),
                                      deflections)
    except (typer.BadParameter, InputError, ValidationError) as problem:
        raise typer.BadParameter(f"{path}: line {line}: {problem}", param_hint="CASES") from None


def _number(text: str, option: str) -> float:
    """A single value of a sweep's option."""
    try:
        value = float(text)
    except ValueError:
        raise typer.BadParameter(f"got '{text[:80]}'; expected a number or START:STOP:STEP",
                                 param_hint=option) from None
    if not math.isfinite(value):
        raise typer.BadParameter(f"got '{text}'; expected a finite number", param_hint=option)
    return value


def _category_given(value: str | None) -> str | None:
    return None if value is None else _category(value)


@app.command()
@solver_options
def study(aircraft: Annotated[Optional[str], typer.Option(
              "--aircraft", "-a", help="'ice101', 'ice101-reference', or an aircraft file "
              "(default: the study file's aircraft).")] = None,
          config: Annotated[Optional[Path], typer.Option(
              help="A study file (YAML, TOML or JSON: conditions, trims, mass cases, angles, "
                   "controls, fidelities; docs/study-files.md). Default: the paper's, "
                   "tailless/study/park2017.yaml.")] = None,
          mass: MassOption = None,
          fidelity: Annotated[Optional[FidelityName], typer.Option(
              help=f"Fidelity ({FIDELITY_HELP}; default: the study file's).")] = None,
          out: Annotated[Path, typer.Option(help="Report folder.")] = Path("study"),
          workers: Annotated[int, typer.Option(help="Local worker processes.")] = 2,
          scheduler: Annotated[Optional[str], typer.Option(
              help="Dask scheduler address (tcp://host:port) instead of local workers.")] = None,
          quick: Annotated[bool, typer.Option(help="Coarse mesh (about 800 panels).")] = False,
          category: Annotated[Optional[str], typer.Option(
              callback=_category_given, help="MIL-F-8785C flight-phase category A, B or C "
                                             "(default: the study file's).")] = None,
          **settings):
    """A study of an aircraft (the paper's, or a study file's): cases (stored, resumable, in
    parallel), trims, derivatives, modes and handling qualities, and a report in
    OUT/index.html. Solver options apply to every case of the study's fidelity (a mesh count
    replaces the study's default)."""
    def body():
        from .report.study_report import write_study_report
        from .study.config import load_study, paper_study
        from .study.run import run_study
        if config is not None and not config.is_file():
            raise typer.BadParameter(f"'{config}' is not a file", param_hint="--config")
        plan = load_study(config) if config is not None else None
        spec = aircraft or (plan or paper_study()).aircraft
        if spec is None:
            raise typer.BadParameter("the study file names no aircraft; give one",
                                     param_hint="--aircraft")
        ac = load(spec, mass)
        result = run_study(ac, out, fidelity, workers, scheduler, quick, True, category,
                           plan, **_given(settings))
        page = write_study_report(result, out)
        console.print(f"{result.cases} cases ({result.reused} from the store) in "
                      f"{result.elapsed_s:.1f} s; report: {page}")
    _run(body)


@app.command(name="fidelities")
def list_fidelities():
    """The registered fidelities: what each is, what it can do, and its solver options with
    their defaults."""
    for fid in fidelities():
        print(f"{fid.name}: {fid.title} (mesh counted in {fid.elements}; "
              f"{', '.join(fid.capabilities.words())})")
        for f in fid.Options.fields():
            print(f"  {f.name:<14} default {f.default!s:<6} {f.metadata['help']}")


@app.command()
def convert(source: Annotated[str, typer.Argument(help="Aircraft: built-in name or file "
                                                       "(.avl, .yaml, .toml, .json).")],
            target: Annotated[Path, typer.Argument(help="Output .yaml, .toml, .json or .avl.")]):
    """Convert an aircraft (an AVL file, with the .mass file beside it, or a built-in one) to
    a tailless aircraft file, or to an AVL file (and its .mass file)."""
    def body():
        aircraft = load(source)
        written = save_aircraft(aircraft, target)
        console.print(f"wrote {written}", soft_wrap=True)
        if written.suffix.lower() == ".avl" and aircraft.mass is not None:
            console.print(f"wrote {written.with_suffix('.mass')} (the mass properties)",
                          soft_wrap=True)
    _run(body)


@app.command()
def schema():
    """Print the JSON schema of aircraft files."""
    print(json.dumps(aircraft_schema(), indent=2))


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def main():  # console-script entry point
    """SIGTERM (a scheduler's or the system's stop) ends a command as Ctrl-C does: finished
    study cases are in the store, workers are stopped."""
    signal.signal(signal.SIGTERM, _interrupt)
    app()


if __name__ == "__main__":
    main()
