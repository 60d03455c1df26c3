"""Polhamus' measured lift of sharp-edged flat deltas (NASA TN D-3767, 1966, Fig. 12: the
points in data/polhamus_1966_fig12.json), and what the tests and benchmarks read off them."""

import json
import math
from pathlib import Path

import numpy as np

DATA = json.loads((Path(__file__).parent / "data" / "polhamus_1966_fig12.json").read_text())


def lift_slope_at_5_deg() -> float:
    """dCL/dalpha [1/rad] at 5 deg of the A = 1 delta: the slope of the least-squares parabola
    through Polhamus' points from 0 to 10 deg (1.735: 11 points; a straight line through those
    from 2 to 8 deg gives 1.794)."""
    points = [(math.radians(p["alpha_deg"]), p["CL"]) for p in DATA["by_aspect_ratio"]["1.0"]
              if p["alpha_deg"] <= 10.1]
    a, b, _ = np.polyfit(*zip(*points), 2)
    return 2 * a * math.radians(5.0) + b
