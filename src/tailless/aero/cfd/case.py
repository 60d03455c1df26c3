"""An OpenFOAM case of an aircraft in one flight condition, written by tailless in a folder of
its own, to be run by :mod:`.engine` and opened, edited or rerun by its user (``./Allrun``).

The body is tailless's closed panel mesh with the condition's deflections, as a triangulated
STL (``constant/triSurface/body.stl``). The mesh: a cube of side 2 ``domain`` body lengths
(the body's largest extent) around it, of cells half the body long (blockMesh), refined to
the body by snappyHexMesh: the surface to the options' level (cells 2^-level of the background
cell), its feature edges (leading and trailing edges, tips: surfaceFeatureExtract, edges whose
faces turn more than 30 deg) one level more, a box around the body and a body length behind
it to two levels less, then snapped to the surface; checkMesh checks it. The flow: rhoSimpleFoam,
steady compressible, an Euler proxy on a pressure-based solver: slip walls (no boundary layer)
and laminar flow with the air's viscosity, whose diffusion on these cells is far below the
scheme's own (with none, a cell that carries no flux at the start has no diagonal: the delta at
20 deg stops in its first iteration on the fine mesh); SIMPLE with the relaxation of OpenFOAM's
rhoSimpleFoam aerofoil example, the temperature bounded while it settles. The freestream by
OpenFOAM's freestream conditions on the far field, air as a perfect gas with the condition's
density, temperature and pressure. Forces and moments about the reference point by the
``forces`` function object, every iteration, in geometry axes (tailless's: x aft, y right, z
up), as the case itself is; the body's face pressures at the end by the ``surfaces`` function
object (``postProcessing/surface/<time>/p_body.raw``).

RANS (options of the model "rans"): no-slip walls, Spalart-Allmaras with nuTilda three
kinematic viscosities in the freestream (fully turbulent), nut and alphat by wall functions
(Spalding's law, valid at any first-cell height: these meshes do not resolve the viscous
sublayer), and the options' prism layers added by snappyHexMesh (how many it managed is in
the result).
"""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np

from ...conditions import GAMMA, R_AIR, FlightCondition, sutherland_viscosity
from ...errors import CaseFailed
from ...geometry.aircraft import Aircraft
from ...geometry.meshing import panel_mesh
from ...io.mesh_files import write_mesh
from ..motion import freestream_geometry, rates_geometry
from .dictionary import write_dictionary
from .options import MESH_LEVELS, EulerOptions

SOLVER = "rhoSimpleFoam"
UNIVERSAL_GAS = 8314.462618     # J / (kmol K): OpenFOAM's molWeight gives R = this / molWeight
RESIDUAL = 1e-5     # the solver's residual control: every field's initial residual below it
FREESTREAM_NU_TILDA = 3.0   # Spalart-Allmaras' freestream nuTilda, in kinematic viscosities
                            # (Spalart & Rumsey's 3 to 5: fully turbulent)
LIMIT_T = (100.0, 1000.0)   # [K] the temperature's bounds while the solution settles (without
                            # them the delta at 20 deg diverges in 2 iterations from the
                            # uniform start: a negative temperature)
RELAXATION = {"fields": {"p": 0.7, "rho": 0.01},        # SIMPLE's (OpenFOAM's rhoSimpleFoam
              "equations": {"U": 0.3, "e": 0.7, "nuTilda": 0.7}}   # aerofoil example's)
TOOLS = ("blockMesh", "surfaceFeatureExtract", "snappyHexMesh", "checkMesh", "topoSet",
         "decomposePar", SOLVER, "reconstructPar")


def write_case(folder: Path, aircraft: Aircraft, condition: FlightCondition,
               options: EulerOptions, mesh_from: Path | None = None,
               start_from: Path | None = None, relaxation: float = 1.0) -> Path:
    """Write the case of ``aircraft`` at ``condition`` into ``folder`` (made if missing);
    ``mesh_from``: a finished case of the same geometry whose mesh it takes
    (``constant/polyMesh``; :func:`.engine.run_case` then does not mesh); ``start_from``: a
    finished case on that mesh whose final flow starts this one (:func:`restart_fields`);
    ``relaxation``: its relaxation factors' fraction of the usual (RELAXATION)."""
    folder.mkdir(parents=True, exist_ok=True)
    if mesh_from is not None:
        shutil.copytree(mesh_from / "constant" / "polyMesh", folder / "constant" / "polyMesh",
                        dirs_exist_ok=True)
    mesh = panel_mesh(aircraft, deflections=condition.deflections)
    write_mesh(mesh, folder / "constant" / "triSurface" / "body.stl")
    low, high = mesh.nodes.min(axis=0), mesh.nodes.max(axis=0)
    length = float(np.max(high - low))
    centre = 0.5 * (low + high)
    _write_mesh_dictionaries(folder, centre, length, options)
    frame = rotating_frame(aircraft, condition)
    _write_flow(folder, aircraft, condition, options, relaxation, frame)
    if frame is not None:
        _write_rotation(folder, *frame[:2])
    if start_from is not None:
        restart_fields(start_from, folder)
    (folder / "Allrun").write_text(_allrun(options.rank_count, frame is not None))
    (folder / "Allrun").chmod(0o755)
    return folder


def _write_mesh_dictionaries(folder: Path, centre, length: float, options: EulerOptions):
    system = folder / "system"
    half = options.domain * length
    low, high = centre - half, centre + half
    cells = int(math.ceil(2 * half / (0.5 * length)))
    corners = [(low[0], low[1], low[2]), (high[0], low[1], low[2]), (high[0], high[1], low[2]),
               (low[0], high[1], low[2]), (low[0], low[1], high[2]), (high[0], low[1], high[2]),
               (high[0], high[1], high[2]), (low[0], high[1], high[2])]
    vertices = "\n".join("    (%r %r %r)" % tuple(map(float, c)) for c in corners)
    block = (f"scale 1;\nvertices\n(\n{vertices}\n);\nblocks\n(\n    hex (0 1 2 3 4 5 6 7) "
             f"({cells} {cells} {cells}) simpleGrading (1 1 1)\n);\nboundary\n(\n    farfield\n"
             "    {\n        type patch;\n        faces ((0 3 2 1) (4 5 6 7) (0 4 7 3) (1 2 6 5) "
             "(0 1 5 4) (3 7 6 2));\n    }\n);\n")
    write_dictionary(system / "blockMeshDict", "dictionary", {}, block)
    write_dictionary(system / "surfaceFeatureExtractDict", "dictionary", {"body.stl": {
        "extractionMethod": "extractFromSurface", "includedAngle": 150,
        "subsetFeatures": {"nonManifoldEdges": "no", "openEdges": "yes"}, "writeObj": "no"}})
    level = MESH_LEVELS[options.mesh_level]
    inside = (centre[0] - 0.5 * length, centre[1] - 0.6 * length, centre[2] - 0.4 * length)
    behind = (centre[0] + 1.5 * length, centre[1] + 0.6 * length, centre[2] + 0.4 * length)
    seed = low + np.array([0.1031, 0.1137, 0.1193]) * (high - low)   # in the fluid, off faces
    write_dictionary(system / "snappyHexMeshDict", "dictionary", {
        "castellatedMesh": True, "snap": True, "addLayers": options.model == "rans",
        "geometry": {"body.stl": {"type": "triSurfaceMesh", "name": "body"},
                     "near": {"type": "box", "min": inside, "max": behind}},
        "castellatedMeshControls": {
            "maxLocalCells": 5_000_000, "maxGlobalCells": 20_000_000, "minRefinementCells": 0,
            "maxLoadUnbalance": 0.1, "nCellsBetweenLevels": 2,
            "features": '( { file "body.eMesh"; level %d; } )' % (level + 1),
            "refinementSurfaces": {"body": {"level": (level, level), "patchInfo": {
                "type": "wall"}}},
            "resolveFeatureAngle": 30,
            "refinementRegions": {"near": {"mode": "inside",
                                           "levels": "((1e15 %d))" % max(level - 2, 1)}},
            "locationInMesh": tuple(map(float, seed)), "allowFreeStandingZoneFaces": True},
        "snapControls": {"nSmoothPatch": 3, "tolerance": 2.0, "nSolveIter": 50,
                         "nRelaxIter": 5, "nFeatureSnapIter": 10, "implicitFeatureSnap": True,
                         "explicitFeatureSnap": False, "multiRegionFeatureSnap": False},
        "addLayersControls": {"relativeSizes": True, "layers": {"body": {
                                  "nSurfaceLayers": getattr(options, "layers", 0)}},
                              "expansionRatio": 1.2, "finalLayerThickness": 0.5,
                              "minThickness": 0.1, "nGrow": 0,
                              "featureAngle": 60, "nRelaxIter": 3, "nSmoothSurfaceNormals": 1,
                              "nSmoothNormals": 3, "nSmoothThickness": 10,
                              "maxFaceThicknessRatio": 0.5, "maxThicknessToMedialRatio": 0.3,
                              "minMedialAxisAngle": 90, "nBufferCellsNoExtrude": 0,
                              "nLayerIter": 50},
        "meshQualityControls": {"maxNonOrtho": 65, "maxBoundarySkewness": 20,
                                "maxInternalSkewness": 4, "maxConcave": 80, "minVol": 1e-13,
                                "minTetQuality": 1e-15, "minArea": -1, "minTwist": 0.02,
                                "minDeterminant": 0.001, "minFaceWeight": 0.05,
                                "minVolRatio": 0.01, "minTriangleTwist": -1,
                                "nSmoothScale": 4, "errorReduction": 0.75},
        "mergeTolerance": 1e-6})
    write_dictionary(system / "decomposeParDict", "dictionary", {
        "numberOfSubdomains": options.rank_count, "method": "hierarchical",
        "hierarchicalCoeffs": {"n": (options.rank_count, 1, 1), "order": "xyz"}})


def _write_flow(folder: Path, aircraft: Aircraft, condition: FlightCondition,
                options: EulerOptions, relaxation: float, frame):
    """The flow's dictionaries and starting fields; ``frame``: the :func:`rotating_frame`
    (None: at rest)."""
    system, constant, start = folder / "system", folder / "constant", folder / "0"
    density, temperature, pressure = condition.atmosphere
    far = freestream_geometry(condition) if frame is None else frame[2]
    wind = "uniform (%r %r %r)" % tuple(map(float, far))
    rans = options.model == "rans"
    fields = "(U p e nuTilda)" if rans else "(U p e)"
    write_dictionary(system / "controlDict", "dictionary", {
        "application": SOLVER, "startFrom": "latestTime", "startTime": 0, "stopAt": "endTime",
        "endTime": options.iterations, "deltaT": 1, "writeControl": "timeStep",
        "writeInterval": options.iterations, "purgeWrite": 1, "writeFormat": "ascii",
        "writePrecision": 10, "timeFormat": "general", "runTimeModifiable": True,
        "OptimisationSwitches": {"fileModificationSkew": 0},   # a stop request read at once
        "functions": {
            "forces": {"type": "forces", "libs": '("libforces.so")', "writeControl": "timeStep",
                       "writeInterval": 1, "patches": "(body)", "rho": "rho",
                       "CofR": tuple(map(float, aircraft.reference.point)), "log": False},
            "residuals": {"type": "solverInfo", "libs": '("libutilityFunctionObjects.so")',
                          "fields": fields},
            "surface": {"type": "surfaces", "libs": '("libsampling.so")',
                        "writeControl": "writeTime", "surfaceFormat": "raw", "fields": "(p)",
                        "interpolationScheme": "cellPoint", "surfaces": {"body": {
                            "type": "patch", "patches": "(body)", "interpolate": False}}}}})
    write_dictionary(system / "fvSchemes", "dictionary", {
        "ddtSchemes": {"default": "steadyState"},
        "gradSchemes": {"default": "Gauss linear", "limited": "cellLimited Gauss linear 1",
                        "grad(U)": "$limited", "grad(e)": "$limited"},
        "divSchemes": {"default": "none", "div(phi,U)": "bounded Gauss linearUpwind limited",
                       "energy": "bounded Gauss linearUpwind limited", "div(phi,e)": "$energy",
                       "div(phi,K)": "$energy", "div(phi,Ekp)": "$energy",
                       "div(phid,p)": "Gauss upwind", "div(phi,nuTilda)": "bounded Gauss upwind",
                       "div(((rho*nuEff)*dev2(T(grad(U)))))": "Gauss linear"},
        "laplacianSchemes": {"default": "Gauss linear limited corrected 0.5"},
        "interpolationSchemes": {"default": "linear"},
        "snGradSchemes": {"default": "limited corrected 0.5"},
        "wallDist": {"method": "meshWave"}})
    write_dictionary(system / "fvSolution", "dictionary", {
        "solvers": {"p": {"solver": "GAMG", "smoother": "GaussSeidel", "tolerance": 1e-8,
                          "relTol": 0.01},
                    '"(U|e|nuTilda)"': {"solver": "PBiCGStab", "preconditioner": "DILU",
                                        "tolerance": 1e-8, "relTol": 0.1}},
        "SIMPLE": {"nNonOrthogonalCorrectors": 0, "pMinFactor": 0.5, "pMaxFactor": 2.0,
                   "transonic": "no", "consistent": "no",
                   "residualControl": {"p": RESIDUAL, "U": RESIDUAL, "e": RESIDUAL,
                                       "nuTilda": RESIDUAL}},
        "relaxationFactors": {
            kind: {name: relaxation * factor for name, factor in factors.items()}
            for kind, factors in RELAXATION.items()}})
    write_dictionary(system / "fvOptions", "dictionary", {"limitT": {
        "type": "limitTemperature", "min": LIMIT_T[0], "max": LIMIT_T[1],
        "selectionMode": "all"}})
    write_dictionary(constant / "thermophysicalProperties", "dictionary", {
        "thermoType": {"type": "hePsiThermo", "mixture": "pureMixture", "transport": "const",
                       "thermo": "hConst", "equationOfState": "perfectGas",
                       "specie": "specie", "energy": "sensibleInternalEnergy"},
        "mixture": {"specie": {"molWeight": UNIVERSAL_GAS / R_AIR},
                    "thermodynamics": {"Cp": GAMMA * R_AIR / (GAMMA - 1.0), "Hf": 0},
                    "transport": {"mu": sutherland_viscosity(temperature), "Pr": 0.71}}})
    write_dictionary(constant / "turbulenceProperties", "dictionary", {
        "simulationType": "RAS", "RAS": {"RASModel": "SpalartAllmaras", "turbulence": "on",
                                         "printCoeffs": "off"}} if rans else
        {"simulationType": "laminar"})
    # the far field: OpenFOAM's freestream conditions; in a rotating frame, whose far-field
    # velocity may be zero (freestreamVelocity divides by it), inflow at the stream's velocity
    # and outflow at its pressure, by the relative flux's direction
    far_u, far_p = ({"type": "freestreamVelocity", "freestreamValue": wind, "value": wind},
                    {"type": "freestreamPressure", "freestreamValue": f"uniform {pressure!r}"})
    if frame is not None:
        far_u = {"type": "inletOutlet", "inletValue": wind, "value": wind}
        far_p = {"type": "outletInlet", "outletValue": f"uniform {pressure!r}",
                 "value": f"uniform {pressure!r}"}
    write_dictionary(start / "U", "volVectorField", {
        "dimensions": "[0 1 -1 0 0 0 0]", "internalField": wind, "boundaryField": {
            "farfield": far_u, "body": {"type": "noSlip" if rans else "slip"}}})
    if rans:
        _write_turbulence(start, FREESTREAM_NU_TILDA * sutherland_viscosity(temperature)
                          / density)
    write_dictionary(start / "p", "volScalarField", {
        "dimensions": "[1 -1 -2 0 0 0 0]", "internalField": f"uniform {pressure!r}",
        "boundaryField": {"farfield": far_p, "body": {"type": "zeroGradient"}}})
    write_dictionary(start / "T", "volScalarField", {
        "dimensions": "[0 0 0 1 0 0 0]", "internalField": f"uniform {temperature!r}",
        "boundaryField": {"farfield": {"type": "inletOutlet",
                                       "inletValue": f"uniform {temperature!r}",
                                       "value": f"uniform {temperature!r}"},
                          "body": {"type": "zeroGradient"}}})


def rotating_frame(aircraft: Aircraft, condition: FlightCondition):
    """(origin [m], omega [rad/s], far-field velocity [m/s]), geometry axes, of the steady
    rotating frame in which the body is at rest while it turns at the condition's rates
    (None without rates): the body's motion, the flight velocity V and the rotation omega
    about the reference point, is a screw, a rotation about the axis through origin = r_ref -
    (V_perp x omega) / |omega|^2 (V_perp: V less its part along omega) and a translation
    V_par along it. In the frame that moves with V_par the air streams at -V_par along the
    axis, a uniform flow the frame's rotation leaves steady; relative to the body it is the
    freestream less omega x (r - r_ref), the potential-flow methods' quasi-steady rotation."""
    omega = rates_geometry(condition)
    spin = float(omega @ omega)
    if spin == 0.0:
        return None
    wind = freestream_geometry(condition)       # = -V
    along = (wind @ omega) / spin * omega
    origin = np.asarray(aircraft.reference.point, dtype=float) + np.cross(wind - along,
                                                                            omega) / spin
    return origin, omega, along


def _write_rotation(folder: Path, origin: np.ndarray, omega: np.ndarray) -> None:
    """The whole mesh as one frame turning at ``omega`` [rad/s] about ``origin`` [m]
    (:func:`rotating_frame`; OpenFOAM's MRF, ``constant/MRFProperties``, absolute velocities,
    its cell zone ``all`` made by topoSet), the far field not turning (its velocity the
    stream along the axis), the body's faces turning with the frame (no flux through them)."""
    speed = float(np.linalg.norm(omega))
    write_dictionary(folder / "system" / "topoSetDict", "dictionary", {"actions": (
        {"name": "all", "type": "cellSet", "action": "new", "source": "boxToCell",
         "sourceInfo": {"box": "(-1e30 -1e30 -1e30) (1e30 1e30 1e30)"}},
        {"name": "all", "type": "cellZoneSet", "action": "new", "source": "setToCellZone",
         "sourceInfo": {"set": "all"}})})
    write_dictionary(folder / "constant" / "MRFProperties", "dictionary", {"body": {
        "cellZone": "all", "active": True, "nonRotatingPatches": ("farfield",),
        "origin": tuple(map(float, origin)), "axis": tuple(map(float, omega / speed)),
        "omega": speed}})


def restart_fields(source: Path, folder: Path) -> None:
    """Start the case in ``folder`` from the final flow of the finished case ``source`` on the
    same mesh: each field's internal values from ``source``'s latest time, its boundary
    conditions (the new freestream) its own."""
    times = sorted((t for t in source.iterdir() if re.fullmatch(r"[0-9.eE+-]+", t.name)
                    and t.name != "0" and t.is_dir()), key=lambda t: float(t.name))
    if not times:
        raise CaseFailed(source, "no final flow written to restart from")
    for path in sorted((folder / "0").iterdir()):
        final = times[-1] / path.name
        if not final.exists():
            continue
        internal = _internal_field(final.read_text())
        text = path.read_text()
        start, end = _internal_span(text)
        path.write_text(text[:start] + internal + text[end:])


def _internal_span(text: str) -> tuple[int, int]:
    """Where the ``internalField`` entry of an ASCII field file starts and ends."""
    start = text.index("internalField")
    return start, text.index("boundaryField", start)


def _internal_field(text: str) -> str:
    start, end = _internal_span(text)
    return text[start:end]


def _write_turbulence(start: Path, nu_tilda: float) -> None:
    """The Spalart-Allmaras fields: nuTilda ``nu_tilda`` [m^2/s] in the freestream and 0 on
    the wall, nut and alphat by wall functions (Spalding's law: any first-cell height)."""
    zero = "uniform 0"
    write_dictionary(start / "nuTilda", "volScalarField", {
        "dimensions": "[0 2 -1 0 0 0 0]", "internalField": f"uniform {nu_tilda!r}",
        "boundaryField": {"farfield": {"type": "inletOutlet",
                                       "inletValue": f"uniform {nu_tilda!r}",
                                       "value": f"uniform {nu_tilda!r}"},
                          "body": {"type": "fixedValue", "value": zero}}})
    write_dictionary(start / "nut", "volScalarField", {
        "dimensions": "[0 2 -1 0 0 0 0]", "internalField": zero, "boundaryField": {
            "farfield": {"type": "calculated", "value": zero},
            "body": {"type": "nutUSpaldingWallFunction", "value": zero}}})
    write_dictionary(start / "alphat", "volScalarField", {
        "dimensions": "[1 -1 -1 0 0 0 0]", "internalField": zero, "boundaryField": {
            "farfield": {"type": "calculated", "value": zero},
            "body": {"type": "compressible::alphatWallFunction", "value": zero}}})


def _allrun(ranks: int, rotating: bool) -> str:
    """The shell script that meshes and runs the case as tailless does."""
    run = (f"mpirun --allow-run-as-root -np {ranks} {SOLVER} -parallel > log.{SOLVER} 2>&1\n"
           "reconstructPar -latestTime > log.reconstructPar 2>&1\n" if ranks > 1
           else f"{SOLVER} > log.{SOLVER} 2>&1\n")
    decompose = "decomposePar -force > log.decomposePar 2>&1\n" if ranks > 1 else ""
    return ("#!/bin/sh\n# Written by tailless: mesh and run this case (OpenFOAM v1912, "
            "Debian).\ncd \"${0%/*}\" || exit 1\nexport WM_PROJECT_DIR=${WM_PROJECT_DIR:-"
            "/usr/share/openfoam}\nblockMesh > log.blockMesh 2>&1\nsurfaceFeatureExtract > "
            "log.surfaceFeatureExtract 2>&1\nsnappyHexMesh -overwrite > log.snappyHexMesh 2>&1\n"
            "checkMesh > log.checkMesh 2>&1\n" + ("topoSet > log.topoSet 2>&1\n" if rotating
                                                   else "") + decompose + run)
