"""Roads (ISO 8608), manoeuvre schedules and their names, drive cycles."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import scipy.signal
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers import MANEUVERS, fmvss126_amplitudes, maneuver, sine_with_dwell_shape
from vdc.maneuvers.cycles import CYCLES, cycle_speed, drive_cycle
from vdc.maneuvers.roads import (
    ISO8608_BAND,
    bump,
    iso8608_band_rms,
    iso8608_profile,
    iso8608_psd,
    pothole,
    wheel_road_inputs,
)
from vdc.plants import HydraulicBrake, PlanarVehicle, series

DATA = Path(__file__).resolve().parent / "data"  # public reference data, sources in SOURCES.md
RMS_TOLERANCE = 0.03    # acceptance: class RMS within 3 % over the band
PSD_TOLERANCE_DB = 1.5  # acceptance: Welch PSD within 1.5 dB of the class line


def test_iso8608_class_values_are_the_geometric_means_of_the_standard():
    table = json.loads((DATA / "iso8608_classes.json").read_text())
    for name, entry in table["classes"].items():
        assert iso8608_psd(name, 0.1) == pytest.approx(entry["Gd_n0_geometric_mean"] * 1e-6)


def test_class_c_road_has_the_class_rms_and_follows_the_class_line():
    profile = iso8608_profile("C", length=5000.0, spacing=0.05, seed=3)
    rms = np.sqrt(np.mean(profile.height**2))
    assert rms == pytest.approx(iso8608_band_rms("C", ISO8608_BAND), rel=RMS_TOLERANCE)
    frequency, psd = scipy.signal.welch(profile.height, fs=1 / 0.05, nperseg=2048)
    inside = (frequency > 0.05) & (frequency < 2.5)
    deviation = 10 * np.log10(psd[inside] / iso8608_psd("C", frequency[inside]))
    assert np.max(np.abs(deviation)) < PSD_TOLERANCE_DB


def test_rougher_classes_are_twice_as_rough_in_rms():
    assert iso8608_band_rms("D") / iso8608_band_rms("C") == pytest.approx(2.0)


def test_bump_pothole_and_wheel_delays():
    road = bump(height=0.05, length=0.5, position=10.0) + pothole(depth=0.03, position=20.0)
    assert road(10.25) == pytest.approx(0.05) and road(20.3) == pytest.approx(-0.03)
    assert road(5.0) == 0.0 and road(50.0) == 0.0
    inputs = wheel_road_inputs(road, speed=10.0, wheelbase=2.7)
    t = np.array([1.025, 1.025 + 0.27])
    assert inputs["road_displacement_fl"](t)[0] == pytest.approx(0.05)
    assert inputs["road_displacement_rl"](t)[1] == pytest.approx(0.05)  # L / v later
    assert set(wheel_road_inputs(road, 10.0, 0.0, corners=("",))) == {"road_displacement"}


def test_road_errors_name_the_problem():
    assert iso8608_band_rms("c") == iso8608_band_rms("C")
    with pytest.raises(ConfigError, match="Did you mean 'C'"):
        iso8608_profile("CC")
    with pytest.raises(ConfigError, match="band"):
        iso8608_profile("A", spacing=0.5)
    with pytest.raises(ParameterError, match="length"):
        iso8608_profile("A", length=-1.0)


def test_sine_with_dwell_shape_is_the_reference_profile():
    table = np.loadtxt(DATA / "fmvss126_swd_profile_normalized.csv",
                       delimiter=",", skiprows=1)
    np.testing.assert_allclose(sine_with_dwell_shape(table[:, 0], 1.0, start=0.0), table[:, 1],
                               atol=1e-8)
    test = maneuver("sine_with_dwell", amplitude_deg=100.0)
    assert test.info["completion_of_steer"] - 0.5 == pytest.approx(1 / 0.7 + 0.5)


def test_fmvss126_amplitude_series():
    assert fmvss126_amplitudes(20.0)[:3] == [30.0, 40.0, 50.0]
    assert fmvss126_amplitudes(20.0)[-1] == 270.0  # max(6.5 A = 130, 270)
    assert fmvss126_amplitudes(50.0)[-1] == 300.0  # 6.5 A = 325, capped


@pytest.mark.parametrize("name", sorted(MANEUVERS))
def test_every_maneuver_drives_only_planar_vehicle_inputs(name):
    """Inputs of the planar vehicle, with the hydraulic brake in front of it (pedal braking)."""
    test = maneuver(name)
    braked = series(HydraulicBrake(), PlanarVehicle())
    assert set(test.signals) <= set(PlanarVehicle().input_names) | set(braked.input_names)
    assert test.duration > 0 and test.initial_speed >= 0
    time = np.linspace(0.0, test.duration, 101)
    for schedule in test.signals.values():
        values = schedule(time) if callable(schedule) else np.full(time.shape, schedule)
        assert np.all(np.isfinite(values))


def test_unknown_maneuver_suggests_the_nearest():
    with pytest.raises(ConfigError, match="Did you mean 'fishhook'"):
        maneuver("fish_hook")


def test_fishhook_steers_out_and_back():
    test = maneuver("fishhook", amplitude_deg=200.0)
    steer = np.degrees(test.signals["steer_front"](np.linspace(0, test.duration, 2001))) * 16
    assert steer.max() == pytest.approx(200.0) and steer.min() == pytest.approx(-200.0)


def test_drive_cycles_match_their_published_summary():
    summary = json.loads((DATA / "cycles_summary.json").read_text())
    for name in CYCLES:
        time, speed = cycle_speed(name)
        assert time[-1] == summary[name]["duration_s"]
        assert np.max(speed) * 3.6 == pytest.approx(summary[name]["v_max_kmh"])
    assert drive_cycle("NEDC").info["distance_m"] == pytest.approx(11013.2, abs=1.0)
    with pytest.raises(ConfigError, match="Did you mean 'NEDC'"):
        drive_cycle("NEDc")


BAND_RMS_EXACT = 1e-9
"""The bins tile the band and the record is periodic: the RMS is the band's to round-off."""


@pytest.mark.parametrize(("band", "spacing"), [((0.05, 5.0), 0.1 * 0.2), ((0.02, 2.0), 0.1 * 0.3)])
def test_iso8608_rms_is_the_band_value_when_an_edge_lies_on_a_bin_boundary(band, spacing):
    """Both cases dropped the edge bin through rounding (RMS 0.5 % and 2.4 % low)."""
    profile = iso8608_profile("C", length=1000.0, spacing=spacing, band=band, seed=4)
    rms = np.sqrt(np.mean(profile.height**2))
    assert rms == pytest.approx(iso8608_band_rms("C", band), rel=BAND_RMS_EXACT)


@settings(max_examples=40, deadline=None)
@given(low=st.floats(0.005, 0.5), ratio=st.floats(1.5, 100.0), spacing=st.floats(0.01, 0.1),
       length=st.floats(50.0, 2000.0))
def test_iso8608_rms_is_the_band_value_for_any_band_and_spacing(low, ratio, spacing, length):
    samples = round(length / spacing)
    resolution = 1 / (samples * spacing)
    high = min(low * ratio, (samples // 2 - 0.5) * resolution)  # below the Nyquist bin
    assume(high > low * 1.01 and low >= 2 * resolution)  # a band the record resolves
    profile = iso8608_profile("B", length=length, spacing=spacing, band=(low, high), seed=1)
    rms = np.sqrt(np.mean(profile.height**2))
    assert rms == pytest.approx(iso8608_band_rms("B", (low, high)), rel=BAND_RMS_EXACT)
