"""Channels: exact values and derivatives for floats and arrays, their properties, and
channels built in code (from_points, from_keys) with the loader's validation."""
import json
import math

import numpy as np
import pytest

import animcurve


def ramp(**options):
    # θ(t) = 2t on [0, 2].
    return animcurve.Channel.from_points("linear", [[0, 0], [2, 4]], **options)


def test_value_float_and_array_shapes():
    c = ramp(post="linear")
    assert isinstance(c.value(0.5), float)
    assert c.value(0.5) == 1.0
    assert c.value(1) == 2.0  # ints are times too
    assert c.value(np.float32(0.25)) == 0.5
    t = np.array([[0.0, 0.5], [1.5, 3.0]])
    v = c.value(t)
    assert isinstance(v, np.ndarray) and v.dtype == np.float64 and v.shape == (2, 2)
    np.testing.assert_allclose(v, 2 * t, rtol=1e-15, atol=0)
    np.testing.assert_array_equal(c.value([0.0, 1.0]), [0.0, 2.0])
    assert c.value(np.array(1.0)).shape == ()
    assert c.value(np.arange(10, dtype=np.int32)).shape == (10,)
    assert c.value(np.array([])).shape == (0,)


def test_value_strided_array_input():
    c = ramp()
    t = np.linspace(0, 2, 20)[::3]
    np.testing.assert_array_equal(c.value(t), c.value(t.copy()))
    np.testing.assert_allclose(c.value(t), 2 * t, rtol=1e-15, atol=0)


def test_extrapolation_hold_and_linear():
    c = ramp(pre="hold", post="linear")
    assert c.value(-5.0) == 0.0
    assert c.value(5.0) == 10.0
    assert (c.pre, c.post, c.wraps) == ("hold", "linear", False)


def test_derivatives_of_the_hermite_basis():
    # Slopes 0 at (0, 0) and (1, 1): θ = 3t² − 2t³, θ' = 6t − 6t², θ'' = 6 − 12t.
    c = animcurve.Channel.from_points("hermite", [[0, 0], [1, 1]], slopes=[0, 0])
    t = np.linspace(0.0, 0.999, 37)
    np.testing.assert_allclose(c.value(t), 3 * t**2 - 2 * t**3, rtol=0, atol=1e-14)
    np.testing.assert_allclose(c.derivative(t), 6 * t - 6 * t**2, rtol=0, atol=1e-12)
    np.testing.assert_allclose(c.derivative(t, order=2), 6 - 12 * t, rtol=0, atol=1e-11)
    assert math.isclose(c.derivative(0.5), 1.5, abs_tol=1e-14)
    assert math.isclose(c.derivative(0.25, 2), 3.0, abs_tol=1e-12)


@pytest.mark.parametrize("order", [0, 3, -1])
def test_derivative_other_orders_raise(order):
    with pytest.raises(ValueError, match="order"):
        ramp().derivative(0.5, order=order)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_non_finite_times_raise(bad):
    c = ramp()
    with pytest.raises(ValueError, match="finite"):
        c.value(bad)
    with pytest.raises(ValueError, match=r"t\[1\]"):
        c.value(np.array([0.0, bad]))
    with pytest.raises(ValueError, match="finite"):
        c.derivative([bad])


@pytest.mark.parametrize("bad", ["0.5", None, b"1", [["a"]], {"t": 1}, np.array(["x"])])
def test_wrong_time_types_raise_type_error(bad):
    with pytest.raises(TypeError):
        ramp().value(bad)


def test_properties():
    # The last point repeats the first one period later: the closing key, dropped.
    c = animcurve.Channel.from_points("catmull-rom", [[0, 0], [0.5, 1], [1, 0]], name="a.b",
                                      wrap=True, period=1.0, tension=0.25)
    assert c.name == "a.b"
    assert c.curve == "catmull-rom"
    assert not c.key_form
    assert c.wraps and c.period == 1.0
    assert (c.start, c.end) == (0.0, 1.0)
    assert c.keys.dtype == np.float64
    np.testing.assert_array_equal(c.keys, [[0, 0], [0.5, 1]])
    assert c.points.shape[1] == 2
    assert "a.b" in repr(c)
    # A wrapped channel repeats with its period.
    assert c.value(0.25) == c.value(1.25) == c.value(-0.75)


def test_default_name_and_period():
    c = ramp()
    assert c.name == "channel"
    assert c.period == 1.0


def test_from_keys_interpolations_against_their_formulas():
    lin = animcurve.Channel.from_keys([{"t": 0, "v": 0, "interp": "linear"}, {"t": 1, "v": 10}])
    assert lin.key_form and lin.curve == "keys"
    np.testing.assert_allclose(lin.value([0.0, 0.3, 1.0]), [0.0, 3.0, 10.0], atol=1e-14)

    # Penner's sine ease-in: θ = c·(1 − cos(π/2·t/d)) + b.
    sine = animcurve.Channel.from_keys(
        [{"t": 0, "v": 0, "interp": "sine", "ease": "in"}, {"t": 2, "v": 10}], period=2)
    t = np.linspace(0, 2, 21)
    np.testing.assert_allclose(sine.value(t), 10 * (1 - np.cos(np.pi / 2 * t / 2)), atol=1e-12)
    np.testing.assert_allclose(sine.derivative(t[1:-1]),
                               10 * np.pi / 4 * np.sin(np.pi / 4 * t[1:-1]), atol=1e-10)

    held = animcurve.Channel.from_keys(
        [{"t": 0, "v": 1, "interp": "held"}, {"t": 1, "v": 5}, {"t": 2, "v": 5}], period=2)
    np.testing.assert_array_equal(held.value([0.0, 0.999, 1.0, 1.5]), [1, 1, 5, 5])

    # Explicit tangents, widths a third of the interval: t(u) is linear and the segment is the
    # cubic Hermite with slopes 3 and 0 from (0, 0) to (1, 1), 3·(t³ − 2t² + t) + (3t² − 2t³).
    bez = animcurve.Channel.from_keys([
        {"t": 0, "v": 0, "out": {"slope": 3}},
        {"t": 1, "v": 1, "in": {"slope": 0}}])
    t = np.linspace(0, 1, 11)
    np.testing.assert_allclose(bez.value(t), 3 * (t**3 - 2 * t**2 + t) + (-2 * t**3 + 3 * t**2),
                               atol=1e-12)


def test_from_keys_numpy_values_are_accepted():
    c = animcurve.Channel.from_keys([{"t": np.float64(0), "v": np.int64(2), "interp": "linear"},
                                     {"t": np.float32(1), "v": 4.0}], name="n")
    assert c.value(0.5) == 3.0
    p = animcurve.Channel.from_points("linear", np.array([[0.0, 0.0], [1.0, 1.0]]))
    assert p.value(0.25) == 0.25


def _loader_errors(channel):
    text = json.dumps({"animcurve": 2, "duration": 1, "fps": 30, "channels": [channel]})
    with pytest.raises(animcurve.SceneError) as info:
        animcurve.loads(text)
    return [(e.kind, e.where.removeprefix("/channels/0"), e.message) for e in info.value.errors]


BAD_KEYS = [
    [{"t": 0, "v": 0, "ease": "in"}, {"t": 1, "v": 1}],            # ease on bezier
    [{"t": 0, "v": 0, "interp": "lineer"}, {"t": 1, "v": 1}],       # unknown interp
    [{"t": 1, "v": 0}, {"t": 0, "v": 1}],                            # unsorted
    [{"t": 0, "v": 0, "interp": "elastic", "amplitude": -1}, {"t": 1, "v": 1}],
    [{"t": 0, "vv": 0}],                                             # misspelled member
    [{"t": 0, "v": 0, "out": {"slope": "steep"}}, {"t": 1, "v": 1}],
    [],
]


@pytest.mark.parametrize("keys", BAD_KEYS)
def test_from_keys_errors_are_the_loaders(keys):
    with pytest.raises(animcurve.SceneError) as info:
        animcurve.Channel.from_keys(keys)
    got = [(e.kind, e.where, e.message) for e in info.value.errors]
    assert got == _loader_errors({"keys": keys, "name": "channel"})
    assert all(e.file == "<from_keys>" for e in info.value.errors)
    assert str(info.value).startswith("<from_keys>: ")


BAD_POINTS = [
    ("linaer", [[0, 0], [1, 1]], {}),
    ("linear", [[0, 0], [0, 1]], {}),
    ("linear", [[0, 0], [1, 1]], {"tension": 0.5}),
    ("catmull-rom", [[0, 0], [1, 1]], {"tension": 2}),
    ("hermite", [[0, 0], [1, 1]], {"slopes": [1]}),
    ("step", [], {}),
    ("linear", [[0, 0], [1, 1]], {"pre": "cycel"}),
    ("linear", [[0, 0], [1, 1]], {"wrap": "yes"}),
    ("linear", [[0, 0], [1, 1]], {"colour": "red"}),
    ("linear", [[0, 0], [1, 1]], {"name": ""}),
    ("linear", [[0, 0], [1, 1]], {"regression": "keep"}),
]


@pytest.mark.parametrize("curve,points,options", BAD_POINTS)
def test_from_points_errors_are_the_loaders(curve, points, options):
    with pytest.raises(animcurve.SceneError) as info:
        animcurve.Channel.from_points(curve, points, **options)
    got = [(e.kind, e.where, e.message) for e in info.value.errors]
    channel = {"curve": curve, "points": points, **options}
    channel.setdefault("name", "channel")
    assert got == _loader_errors(channel)


def test_from_points_non_finite_and_bad_options():
    with pytest.raises(animcurve.SceneError) as info:
        animcurve.Channel.from_points("linear", [[0, 0], [1, float("nan")]])
    assert [(e.kind, e.where) for e in info.value.errors] == [("range", "/points/1/1")]
    with pytest.raises(animcurve.SceneError) as info:
        animcurve.Channel.from_points("linear", [[0, 0], [1, 1]], period=0)
    assert [(e.kind, e.where) for e in info.value.errors] == [("range", "/period")]
    with pytest.raises(animcurve.SceneError) as info:
        animcurve.Channel.from_points("linear", [[0, 0], [1, 1]], fps="fast")
    assert [(e.kind, e.where) for e in info.value.errors] == [("type", "/fps")]


# One bad option per kind a channel built in code can meet, with the kind it must report.
KIND_OF_BAD_POINTS = [
    ("type", "/points/1", "linear", [[0, 0], 1], {}),
    ("missing", "/points", "step", [], {}),
    ("unknown_name", "/curve", "linaer", [[0, 0], [1, 1]], {}),
    ("range", "/tension", "catmull-rom", [[0, 0], [1, 1]], {"tension": 2}),
    ("order", "/points/1", "linear", [[0, 0], [0, 1]], {}),
    ("conflict", "/tension", "linear", [[0, 0], [1, 1]], {"tension": 0.5}),
    ("mismatch", "/slopes", "hermite", [[0, 0], [1, 1]], {"slopes": [1]}),
    ("regression", "/points/1", "bezier", [[0, 0], [2, 1], [-1, 1], [1, 0]],
     {"regression": "error"}),
]


@pytest.mark.parametrize("kind,where,curve,points,options", KIND_OF_BAD_POINTS,
                         ids=[c[0] for c in KIND_OF_BAD_POINTS])
def test_from_points_error_kinds(kind, where, curve, points, options):
    with pytest.raises(animcurve.SceneError) as info:
        animcurve.Channel.from_points(curve, points, **options)
    assert (kind, where) in [(e.kind, e.where) for e in info.value.errors], \
        [(e.kind, e.format()) for e in info.value.errors]
    with pytest.raises(TypeError):
        animcurve.Channel.from_points("linear", [[0, 0], [1, object()]])
    with pytest.raises(TypeError):
        animcurve.Channel.from_keys([{1: 0}])


def test_from_points_wrap_and_period():
    c = animcurve.Channel.from_points("linear", [[0, 0], [1, 1], [2, 0]], wrap=True, period=2)
    assert c.wraps and c.period == 2.0
    assert c.value(2.5) == c.value(0.5) == 0.5


def test_frames_time_unit_option():
    # With time "frames" key times are frames at fps: key 12 at 24 fps is t = 0.5 s.
    c = animcurve.Channel.from_keys([{"t": 0, "v": 0, "interp": "linear"}, {"t": 12, "v": 1}],
                                    time="frames", fps=24)
    assert c.end == 0.5
    assert c.value(0.25) == 0.5


def test_knots_are_the_built_model_of_both_authoring_forms():
    # A bezier curve's points: a key every third point, the two between are its handles.
    pts = [[0, 0], [0.25, 1], [0.75, 1], [1, 0], [1.5, -1], [1.75, -1], [2, 0]]
    knots = animcurve.Channel.from_points("bezier", pts).knots
    assert [(k["t"], k["value"], k["value_in"]) for k in knots] == [(0, 0, 0), (1, 0, 0),
                                                                     (2, 0, 0)]
    assert [k["next"] for k in knots] == ["bezier", "bezier", None]
    assert [k["out_handle"] for k in knots] == [(0.25, 1), (1.5, -1), None]
    assert [k["in_handle"] for k in knots] == [None, (0.75, 1), (1.75, -1)]
    # A catmull-rom's inner control points are derived, not handles.
    cr = animcurve.Channel.from_points("catmull-rom", [[0, 0], [1, 1], [2, 0]])
    assert [k["next"] for k in cr.knots] == ["bezier", "bezier", None]
    assert all(k["in_handle"] is None and k["out_handle"] is None for k in cr.knots)

    # Keys with explicit tangents: a handle at (t ± width, v ± slope·width); a dual-valued,
    # held key; linear extrapolation along the end tangents.
    keys = animcurve.Channel.from_keys([
        {"t": 0, "v": 0, "in": {"slope": -0.5}, "out": {"slope": 2, "width": 0.25}},
        {"t": 1, "v": 1, "v_in": 0.5, "in": {"slope": -1, "width": 0.5}, "interp": "held"},
        {"t": 2, "v": 3, "interp": "linear"}], pre="linear", post="linear")
    knots = keys.knots
    assert knots[0]["out_handle"] == (0.25, 0.5)
    assert knots[1]["in_handle"] == (0.5, 1.0)
    assert (knots[1]["value_in"], knots[1]["value"]) == (0.5, 1.0)
    assert [k["next"] for k in knots] == ["bezier", "held", None]
    assert knots[1]["out_handle"] is None and knots[2]["in_handle"] is None
    assert keys.pre_slope == -0.5  # before the first key: its in tangent
    # The last key's interp is linear: the line through the two end keys' values.
    assert keys.post_slope == 2.0
    assert keys.value(3.0) == 5.0 and keys.value(-1.0) == 0.5
    assert not keys.control_points
    assert animcurve.Channel.from_points("b-spline", [[0, 0], [1, 1], [2, 0]]).control_points
