"""The trajectory as NumPy arrays: shapes, dtypes and units checked against the summary."""

from __future__ import annotations

import math

import numpy as np
import pytest

import glidersim
from conftest import BASELINE


@pytest.fixture(scope="module")
def flight():
    return glidersim.fly(BASELINE, energy=8.0)


def test_shapes_and_dtypes(flight):
    n = len(flight)
    assert n > 10
    for name in ["time", "alpha", "beta", "airspeed", "height"]:
        a = getattr(flight, name)
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (n,), name
        assert a.flags.writeable
    assert flight.states.shape == (n, 13)
    assert flight.state_names == glidersim.STATE_NAMES and len(flight.state_names) == 13


def test_units_against_the_summary(flight):
    t, h, v, alpha, states = flight.time, flight.height, flight.airspeed, flight.alpha, flight.states
    # Time [s] from launch to touchdown.
    assert t[0] == 0.0 and t[-1] == flight.flight_time_s and np.all(np.diff(t) > 0)
    # Height [ft] above the ground: the 50 ft platform at launch, the located touchdown at the end.
    assert h[0] == pytest.approx(50.0, abs=1e-9) and abs(h[-1]) < 1e-6
    assert h.max() == pytest.approx(flight.max_height_agl_ft, abs=1e-6)
    # Airspeed [ft/s]: the launch speed of the energy, E = W V^2 / (2 g).
    assert v[0] == pytest.approx(flight.launch_airspeed_ft_s, rel=1e-12)
    assert flight.launch_airspeed_ft_s == pytest.approx(math.sqrt(2 * 8.0 * glidersim.G_STANDARD / glidersim.load(BASELINE).weight), rel=1e-12)
    assert v.min() >= flight.min_airspeed_ft_s - 1e-9
    # Alpha [deg] (not rad): 0 deg at launch, its largest |value| is the summary's max_alpha_deg.
    assert alpha[0] == pytest.approx(0.0, abs=1e-9)
    assert np.abs(alpha).max() == pytest.approx(flight.max_alpha_deg, rel=1e-9)
    # States: north/east [ft] at touchdown give the range; down = -(height + ground altitude).
    north, east, down = states[-1, 6], states[-1, 7], states[:, 8]
    assert math.hypot(north, east) == pytest.approx(flight.range_ft, rel=1e-12)
    np.testing.assert_allclose(-down - glidersim.load(BASELINE).ground_altitude, h, atol=1e-9)
    # Body velocity [ft/s] has the airspeed's magnitude in calm air; the quaternion is unit.
    np.testing.assert_allclose(np.linalg.norm(states[:, 0:3], axis=1), v, rtol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(states[:, 9:13], axis=1), 1.0, atol=1e-9)


def test_samples_at_a_fixed_rate(flight):
    s = flight.samples(rate=20.0)
    time = s["time[s]"]
    # 0, 0.05, ... before touchdown, then touchdown itself.
    assert time[-1] == flight.flight_time_s
    assert len(time) == len([k for k in range(int(flight.flight_time_s * 20.0) + 1) if k / 20.0 < flight.flight_time_s - 1e-12]) + 1
    np.testing.assert_allclose(np.diff(time[:-1]), 0.05, rtol=1e-9)
    assert all(a.shape == time.shape for a in s.values())
    assert s["alpha[deg]"][0] == pytest.approx(0.0, abs=1e-9)
    assert s["height_agl[ft]"][0] == pytest.approx(50.0)


def test_summary_object(flight):
    s = flight.summary
    assert isinstance(s, glidersim.FlightSummary)
    assert s.range_ft == flight.range_ft
    assert "range_ft" in dir(s) and "time" in dir(flight)
    assert repr(s).startswith("FlightSummary(name=\"baseline\", range_ft=")
    assert repr(flight).startswith("Flight(\"baseline\", range_ft=")
    with pytest.raises(AttributeError):
        s.no_such_field
    # to_dict() is a fresh copy: changing it changes nothing.
    d = flight.to_dict()
    d["range_ft"] = 0.0
    assert flight.to_dict()["range_ft"] == s.range_ft


def test_sweep_arrays():
    sw = glidersim.sweep(BASELINE, energy=(2.0, 6.0, 1.0))
    np.testing.assert_array_equal(sw.energy, [2.0, 3.0, 4.0, 5.0, 6.0])
    assert sw.range.shape == sw.flight_time.shape == (5,)
    assert sw.range[2] == glidersim.fly(BASELINE, energy=4.0).range_ft
