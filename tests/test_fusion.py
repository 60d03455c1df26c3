"""Variable-fidelity fusion (issue 21 point 3's analytic two-level problem): Forrester's
function and its cheap model (Forrester, Sobester & Keane, "Multi-fidelity optimization via
surrogate modelling", Proc. R. Soc. A 463, 2007), y_e = (6x - 2)^2 sin(12x - 4), y_c = 0.5 y_e
+ 10 (x - 0.5) - 5 on [0, 1]: a quarter of the expensive points, chosen where the fused model
is least certain, against the exact expensive function."""

import numpy as np
import pytest

import tailless as tl
from tailless.derivatives.fusion import fuse, fuse_adaptively


def expensive(x):
    x = np.asarray(x, dtype=float)
    return (6 * x - 2) ** 2 * np.sin(12 * x - 4)


def cheap(x):
    return 0.5 * expensive(x) + 10 * (np.asarray(x, dtype=float) - 0.5) - 5


def test_a_quarter_of_the_expensive_points_give_the_expensive_function():
    # 21 cheap candidates, 5 expensive (the ends, the middle, then two where the model was
    # least certain): held out over 201 points, within 0.1 % of the function's range
    # (measured 1.5e-4 of 21.8) and inside three standard deviations everywhere
    candidates = np.linspace(0.0, 1.0, 21)
    calls = []
    (model,), chosen = fuse_adaptively(candidates, lambda x: cheap(x[:, 0]),
                                       lambda x: calls.append(x[0]) or expensive(x[0]), 5)
    assert len(chosen) == len(calls) == 5 and chosen[:3] == [0, 10, 20]
    x = np.linspace(0.0, 1.0, 201)
    mean, std = model.predict(x)
    error = np.abs(mean - expensive(x))
    assert error.max() < 1e-3 * np.ptp(expensive(x))
    assert np.all(error <= 3 * std + 1e-9)


def test_each_choice_is_where_the_model_was_least_certain():
    candidates = np.linspace(0.0, 1.0, 21)[:, None]
    start = [0, 10, 20]
    model = fuse(candidates, cheap(candidates[:, 0]), candidates[start],
                 expensive(candidates[start, 0]))
    _, std = model.predict(candidates)
    std[start] = -np.inf
    _, chosen = fuse_adaptively(candidates, lambda x: cheap(x[:, 0]),
                                lambda x: expensive(x[0]), 4)
    assert chosen[3] == int(np.argmax(std))


def test_fusion_refuses_too_few_points():
    x = np.linspace(0.0, 1.0, 5)
    with pytest.raises(tl.InputError, match="at least 3 expensive points"):
        fuse(x, cheap(x), x[:2], expensive(x[:2]))
    with pytest.raises(tl.InputError, match="budget"):
        fuse_adaptively(x, cheap, expensive, 2)


def test_several_outputs_share_the_expensive_points_and_a_time_budget_stops_them():
    # two outputs (Forrester's, and a straight line the cheap level has exactly): the choices
    # follow the output the model is least certain of, and ``spent`` ends the choice early
    candidates = np.linspace(0.0, 1.0, 21)
    both = lambda x: np.column_stack([cheap(x[:, 0]), 2 * x[:, 0]])   # noqa: E731
    models, chosen = fuse_adaptively(candidates, both,
                                     lambda x: [expensive(x[0]), 2 * x[0]], 6)
    alone, first = fuse_adaptively(candidates, lambda x: cheap(x[:, 0]),
                                   lambda x: expensive(x[0]), 6)
    assert len(models) == 2 and chosen == first
    mean, _ = models[1].predict(candidates)
    assert np.allclose(mean, 2 * candidates, atol=1e-4)   # measured 1.4e-5: the NUGGET
    calls = []
    _, stopped = fuse_adaptively(candidates, lambda x: cheap(x[:, 0]),
                                 lambda x: calls.append(1) or expensive(x[0]), 10,
                                 spent=lambda: len(calls) >= 4)
    assert len(stopped) == len(calls) == 4


def test_a_cheap_level_that_does_not_vary_is_refused():
    # CY of a flat lattice is zero everywhere: nothing to fuse (the database keeps it)
    x = np.linspace(0.0, 1.0, 9)
    with pytest.raises(tl.InputError, match="cheap_y: got 'values from 0 to 0'; expected "
                                            "values that vary"):
        fuse(x, np.zeros(9), x[[0, 4, 8]], [0.1, -0.2, 0.3])


def test_derivative_sweeps_fuse_into_one_set():
    # a cheap sweep of derivative sets over alpha 0-14 deg and an expensive one that is a
    # linear bridge of it (y_e = 1.2 y_c - 0.1, as a thickness correction might be): three
    # expensive sets give every derivative and base coefficient at 7 deg (between the
    # points) within 1e-4 of the expensive level's; a derivative zero by symmetry stays zero,
    # the controls are the given set's, and so is what is not asked for
    from tailless.derivatives.fusion import fuse_sweeps
    ref = tl.Reference(area=1.0, chord=1.0, span=2.0)

    def sweep_set(alpha, bridge, controls=()):
        a = np.radians(alpha)
        raw = {("CZ", "alpha"): -(3.0 + 2.0 * a * a), ("Cm", "q"): -(1.0 + 0.5 * np.sin(a)),
               ("Cl", "p"): -0.3 - 0.2 * a, ("CY", "alpha"): 0.0}
        base = {"CL": 3.0 * a + a ** 3, "Cm": 0.01 - 0.2 * a}
        values = {k: v if k[1] == "alpha" and k[0] == "CY" else bridge(v)
                  for k, v in raw.items()}
        values.update({("Cm", c): -0.4 for c in controls})
        return tl.StabilityDerivatives(values, {k: bridge(v) for k, v in base.items()}, ref,
                                       a, tuple(controls), (), "given", "table")

    alphas = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0]
    cheap = {a: sweep_set(a, lambda v: v) for a in alphas}
    dear = {a: sweep_set(a, lambda v: 1.2 * v - 0.1) for a in alphas}
    fused, points = fuse_sweeps(cheap, dear, 7.0, 3,
                                sweep_set(7.0, lambda v: v, ("elevon",)))
    truth = sweep_set(7.0, lambda v: 1.2 * v - 0.1)
    assert points == [0.0, 6.0, 14.0]   # the ends and the alpha nearest 7 deg
    for key in (("CZ", "alpha"), ("Cm", "q"), ("Cl", "p")):
        assert fused.values[key] == pytest.approx(truth.values[key], abs=1e-4), key
    for key in ("CL", "Cm"):
        assert fused.base[key] == pytest.approx(truth.base[key], abs=1e-4), key
    assert fused.values[("CY", "alpha")] == 0.0
    assert fused.controls == ("elevon",) and fused["Cm_elevon"] == -0.4
    assert fused.alpha0 == pytest.approx(np.radians(7.0)) and fused.fidelity == "table+table"
    some, _ = fuse_sweeps(cheap, dear, 7.0, 3, sweep_set(7.0, lambda v: v), [("Cm", "q")],
                          ["CL"])
    assert some.values[("Cm", "q")] == pytest.approx(truth.values[("Cm", "q")], abs=1e-4)
    assert some.values[("CZ", "alpha")] == sweep_set(7.0, lambda v: v).values[("CZ", "alpha")]
    assert some.base["Cm"] == sweep_set(7.0, lambda v: v).base["Cm"]
