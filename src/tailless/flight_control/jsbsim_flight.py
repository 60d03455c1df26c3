"""Flying an exported aircraft (:mod:`.jsbsim_export`) in JSBSim itself (the ``jsbsim`` package):
JSBSim's own longitudinal trim (alpha, throttle and pitch trim) from the ``reset00``
initialization, then a step or doublet on one control, the result in the linear model's terms
(:func:`~.simulation.perturbations`) beside :func:`~.responses.linear_response` and
:func:`~.simulation.nonlinear_response`.

JSBSim integrates by multi-step methods whose new state uses the accelerations of the frame
before (the propagation runs first in each frame), so an input set before a frame acts from the
next: each frame's command is the signal one frame ahead, and the frames are SUBSTEPS to the
response's 1 / STEPS_PER_SECOND s (measured on a model flying wing with a 35 rad/s short period,
a 0.1 deg elevon doublet: q within 28 % of tailless's linear model at JSBSim's 10 ms frame, 2.3 %
at 1 ms, 1.3 % at 0.5 ms). Gravity is JSBSim's standard model (GM / r^2) at 45 deg latitude;
the Earth turns (its rate, 7.3e-5 rad/s, is the floor of what the comparison sees).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..errors import InputError, TaillessError
from .jsbsim_export import FT, property_name
from .responses import STEPS_PER_SECOND, Response, check_response_input, input_signal
from .simulation import perturbations

SUBSTEPS = 20      # JSBSim frames per response step (0.5 ms)


def _body_state(fdm) -> np.ndarray:
    return np.array([fdm["velocities/u-fps"] / FT, fdm["velocities/v-fps"] / FT,
                     fdm["velocities/w-fps"] / FT, fdm["velocities/p-rad_sec"],
                     fdm["velocities/q-rad_sec"], fdm["velocities/r-rad_sec"],
                     fdm["attitude/phi-rad"], fdm["attitude/theta-rad"],
                     fdm["attitude/psi-rad"]])


def jsbsim_response(folder: str | Path, name: str, kind: str = "doublet",
                    control: str | None = None, amplitude: float = math.radians(1.0),
                    width: float = 1.0, duration: float = 20.0,
                    substeps: int = SUBSTEPS) -> Response:
    """JSBSim's response of the model ``name`` under the root ``folder`` to a ``kind`` (step or
    doublet) of input on ``control`` [rad], from its own trim (module docstring); the notes
    give that trim (alpha, the pitch controls' deflections, the throttle)."""
    try:
        import jsbsim
    except ImportError:   # pragma: no cover - jsbsim is a test dependency
        raise TaillessError("JSBSim is not installed: pip install jsbsim") from None
    if kind not in ("step", "doublet"):
        raise InputError("kind", kind, "step or doublet for a JSBSim response")
    aircraft = Path(folder) / "aircraft" / name / f"{name}.xml"
    if not aircraft.is_file():
        raise InputError("name", name, f"a model exported under {folder} (no {aircraft})")
    fdm = jsbsim.FGFDMExec(root_dir=str(folder))
    fdm.set_debug_level(0)
    fdm.load_model(name)
    stem = property_name(control or "")
    controls = [line.split()[0][len("fcs/"):-len("-cmd-rad")] for line in
                fdm.query_property_catalog("-cmd-rad").splitlines()
                if line.startswith("fcs/") and line.split()[0].endswith("-cmd-rad")]
    check_response_input(kind, stem, duration, width, None, controls)
    if not (isinstance(substeps, int) and substeps >= 1):
        raise InputError("substeps", substeps, "a whole number of frames from 1")
    fdm.load_ic("reset00", True)
    fdm.set_dt(1.0 / (STEPS_PER_SECOND * substeps))
    fdm["simulation/gravity-model"] = 0
    fdm.run_ic()
    try:
        fdm.do_trim(0)
    except jsbsim.TrimFailureError as failure:
        raise TaillessError(f"JSBSim could not trim {name}: {failure}") from None
    x0 = _body_state(fdm)
    alpha0 = math.atan2(x0[2], x0[0])
    notes = (f"JSBSim trim: alpha {math.degrees(alpha0):.4f} deg, throttle "
             f"{fdm['fcs/throttle-cmd-norm']:.4f}, pitch trim "
             f"{fdm['fcs/pitch-trim-cmd-norm']:+.4f}",)
    time = np.linspace(0.0, duration, int(round(duration * STEPS_PER_SECOND)) + 1)
    signal = input_signal(kind, time, float(amplitude), width)
    dt = 1.0 / (STEPS_PER_SECOND * substeps)
    rows = [perturbations(x0, x0, alpha0)]
    for n in range(len(time) - 1):
        for k in range(substeps):
            ahead = time[n] + (k + 1.5) * dt      # the frame's command acts from the next
            fdm[f"fcs/{stem}-cmd-rad"] = float(np.interp(ahead, time, signal))
            fdm.run()
        rows.append(perturbations(_body_state(fdm), x0, alpha0))
    states = {s: np.array([row[s] for row in rows]) for s in rows[0]}
    return Response(time, states, signal, control, kind, False, notes)
