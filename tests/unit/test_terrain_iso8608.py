"""ISO 8608 synthesis: spectrum per octave band, RMS, seeds, left/right coherence, lead-in.

Statistics are taken on 4000 m profiles at dx = 0.1 m (Welch segments of 2000 m: frequency
resolution 0.0005 cycles/m, 22 bins in the lowest octave 0.011-0.022 cycles/m). Scatter from seed to
seed, measured over 64 seeds: mean square 2.1 % (1 sigma; 1.05 % on the RMS), octave-band power at most 7.6 % (the two
lowest octaves, whose ~8-16 harmonics have wavelengths of 45-90 m), left/right coherency (isotropic) at most
0.042 per octave. Six seeds per class divide these by
sqrt(6) = 2.45: the 5 % RMS bound is then 11 sigma, the 20 % band bound 5.9 sigma beyond the 1.6 %
Welch leakage bias at n_min, the coherence bound 0.1 is 5.8 sigma.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.signal import coherence, csd, welch

from study.config.terrain import Iso8608Terrain
from study.terrain import build_terrain, classify_gd, road_class_gd
from study.terrain.iso8608 import (ROAD_CLASS_GD_N0_M3, band_variance, displacement_psd, isotropic_coherence,
                                   ramp_in_weight, track_harmonics)

DX_M = 0.1
LENGTH_M = 4000.0
SEGMENT_M = 2000.0
SEEDS = 6
N_MIN, N_MAX = 0.011, 2.83
OCTAVE_EDGES = N_MIN * 2.0 ** np.arange(9)          # 0.011 .. 2.816 cycles/m, inside the band
SAMPLES = int(LENGTH_M / DX_M)


def _band_sums(frequencies, density, edges=OCTAVE_EDGES):
    """Integral of a one-sided density over each band [edges[k], edges[k+1])."""
    df = frequencies[1] - frequencies[0]
    return np.array([density[(frequencies >= lo) & (frequencies < hi)].sum() * df
                     for lo, hi in zip(edges[:-1], edges[1:])])


def _spectra(z_left, z_right):
    nperseg = int(SEGMENT_M / DX_M)
    f, p_left = welch(z_left, fs=1 / DX_M, nperseg=nperseg)
    _, p_right = welch(z_right, fs=1 / DX_M, nperseg=nperseg)
    _, p_cross = csd(z_left, z_right, fs=1 / DX_M, nperseg=nperseg)
    return f, p_left, p_right, p_cross


def test_class_table_and_classification():
    assert road_class_gd("A") == 16e-6 and road_class_gd("H") == 262144e-6
    for road_class, gd in ROAD_CLASS_GD_N0_M3.items():
        assert classify_gd(gd) == road_class
        assert classify_gd(gd * 1.99) == road_class        # below the upper boundary 2 x mean
    assert classify_gd(32e-6) == "B" and classify_gd(31.99e-6) == "A"
    assert classify_gd(1.0) == "H"
    with pytest.raises(ValueError, match="positive"):
        classify_gd(0.0)
    with pytest.raises(ValueError, match="A-H"):
        road_class_gd("Z")


def test_band_variance_is_the_iso_formula():
    gd = 256e-6
    assert band_variance(gd, N_MIN, N_MAX) == pytest.approx(gd * 0.1 ** 2 * (1 / N_MIN - 1 / N_MAX), rel=1e-12)
    numeric, _ = quad(lambda n: displacement_psd(n, gd, 2.5), 0.05, 0.5)
    assert band_variance(gd, 0.05, 0.5, 2.5) == pytest.approx(numeric, rel=1e-9)


@pytest.mark.parametrize("class_index, road_class", enumerate("ABCDEFGH"))
def test_psd_per_octave_and_rms_match_iso(class_index, road_class):
    gd = road_class_gd(road_class)
    band_power, mean_square = np.zeros(8), 0.0
    for seed in range(100 * class_index, 100 * class_index + SEEDS):   # other seeds for every class
        z_left, _ = track_harmonics(gd, seed=seed, coherence="identical").profiles(0.0, DX_M, SAMPLES)
        f, p_left = welch(z_left, fs=1 / DX_M, nperseg=int(SEGMENT_M / DX_M))
        band_power += _band_sums(f, p_left) / SEEDS
        mean_square += np.mean(z_left ** 2) / SEEDS
    analytic_bands = band_variance(gd, OCTAVE_EDGES[:-1], OCTAVE_EDGES[1:])
    np.testing.assert_array_less(np.abs(band_power / analytic_bands - 1), 0.20)
    sigma_squared = gd * 0.1 ** 2 * (1 / N_MIN - 1 / N_MAX)
    assert np.sqrt(mean_square) == pytest.approx(np.sqrt(sigma_squared), rel=0.05)


def _road(**changes):
    fields = dict(road_class="C", length_m=200.0, lead_in_m=10.0, ramp_in_m=5.0, seed=3)
    return Iso8608Terrain(**(fields | changes))


def test_same_seed_same_profile_other_seed_other_profile():
    first, again, other = (build_terrain(_road(seed=s)) for s in (3, 3, 4))
    np.testing.assert_array_equal(first.z_left_m, again.z_left_m)
    np.testing.assert_array_equal(first.z_right_m, again.z_right_m)
    rough = first.x_m > 15.0
    difference = np.std(first.z_left_m[rough] - other.z_left_m[rough])
    assert difference > 0.5 * np.std(first.z_left_m[rough])


def test_left_track_is_the_same_under_every_coherence_model():
    lefts = [build_terrain(_road(coherence=c)).z_left_m for c in ("identical", "independent", "isotropic")]
    np.testing.assert_array_equal(lefts[0], lefts[1])
    np.testing.assert_array_equal(lefts[0], lefts[2])


def test_identical_tracks_are_equal():
    terrain = build_terrain(_road(coherence="identical"))
    np.testing.assert_array_equal(terrain.z_left_m, terrain.z_right_m)


def test_isotropic_coherency_matches_the_model_per_octave():
    gauge = 2.8
    left_power, right_power, cross = np.zeros(8), np.zeros(8), np.zeros(8)
    for seed in range(SEEDS):
        harmonics = track_harmonics(1e-3, seed=seed, coherence="isotropic", track_gauge_m=gauge)
        f, p_left, p_right, p_cross = _spectra(*harmonics.profiles(0.0, DX_M, SAMPLES))
        left_power += _band_sums(f, p_left)
        right_power += _band_sums(f, p_right)
        cross += _band_sums(f, p_cross.real)
    measured = cross / np.sqrt(left_power * right_power)
    expected = np.array([quad(lambda n: isotropic_coherence(n, gauge) * n ** -2.0, lo, hi)[0]
                         / quad(lambda n: n ** -2.0, lo, hi)[0]          # gamma weighted by Gd per octave
                         for lo, hi in zip(OCTAVE_EDGES[:-1], OCTAVE_EDGES[1:])])
    np.testing.assert_allclose(measured, expected, atol=0.1)
    assert expected[0] > 0.9 and expected[-1] < 0.01   # coherent long waves, independent short ones


def test_independent_tracks_have_sample_coherence_near_zero():
    """Welch magnitude-squared coherence over 0.05-2.83 cycles/m with 200 m segments (39 half-overlapping
    Hann segments on 4000 m): two independent signals give about 1/(effective segments), measured
    0.027 +- 0.002 over 16 seeds; 0.05 is far below any coherent pair (identical tracks give 1)."""
    for seed in range(3):
        z_left, z_right = track_harmonics(1e-3, seed=seed, coherence="independent").profiles(0.0, DX_M, SAMPLES)
        f, msc = coherence(z_left, z_right, fs=1 / DX_M, nperseg=int(200 / DX_M))
        assert msc[(f >= 0.05) & (f <= N_MAX)].mean() < 0.05


@pytest.mark.parametrize("waviness", [2.0, 2.5, 3.0])
def test_isotropic_coherence_is_the_cross_road_integral_of_the_2d_spectrum(waviness):
    """gamma(n) = int S2(sqrt(n^2 + m^2)) cos(2 pi m B) dm / int S2(...) dm with S2(k) = k^-(w+1)."""
    gauge = 2.8
    for n in (0.01, 0.05, 0.1, 0.3):
        def spectrum(m):
            return (n * n + m * m) ** (-(waviness + 1) / 2)
        cross, _ = quad(spectrum, 0, np.inf, weight="cos", wvar=2 * np.pi * gauge)
        auto, _ = quad(spectrum, 0, np.inf)
        assert isotropic_coherence(n, gauge, waviness) == pytest.approx(cross / auto, rel=1e-6)
    assert isotropic_coherence(0.0, gauge) == 1.0


def test_lead_in_is_flat_and_the_roughness_fades_in_smoothly():
    terrain = build_terrain(_road(lead_in_m=10.0, ramp_in_m=5.0, coherence="independent"))
    x = terrain.x_m
    for z in (terrain.z_left_m, terrain.z_right_m):
        assert np.all(z[x <= 10.0] == 0.0)
        assert np.std(z[x > 15.0]) > 0.005
    weight = ramp_in_weight(x, 10.0, 5.0)
    assert weight[x <= 10.0].max() == 0.0 and weight[x >= 15.0].min() == 1.0
    assert np.max(np.abs(np.diff(weight))) < 1.1 * np.pi / 2 * (x[1] - x[0]) / 5.0   # slope of the raised cosine


def test_road_profile_is_the_synthesis_times_the_ramp():
    spec = _road(coherence="isotropic")
    terrain = build_terrain(spec, max_dx_m=0.1)
    harmonics = track_harmonics(road_class_gd("C"), seed=spec.seed, coherence="isotropic",
                                track_gauge_m=spec.track_gauge_m)
    z_left, z_right = harmonics.profiles(0.0, terrain.x_m[1], len(terrain.x_m))
    weight = ramp_in_weight(terrain.x_m, spec.lead_in_m, spec.ramp_in_m)
    np.testing.assert_allclose(terrain.z_left_m, z_left * weight, atol=1e-12)
    np.testing.assert_allclose(terrain.z_right_m, z_right * weight, atol=1e-12)


def test_explicit_gd_equals_the_class_mean():
    by_class = build_terrain(_road(road_class="D"))
    by_value = build_terrain(_road(road_class=None, gd_n0_m3=1024e-6))
    np.testing.assert_array_equal(by_class.z_left_m, by_value.z_left_m)


def test_harmonic_sum_equals_the_cosine_sum():
    harmonics = track_harmonics(1e-3, harmonic_count=64, seed=5, coherence="independent")
    x = 3.0 + 0.07 * np.arange(1001)
    series = harmonics.right
    direct = np.abs(series.coefficients) * np.cos(2 * np.pi * np.outer(x, series.frequencies_cpm)
                                                  + np.angle(series.coefficients))
    np.testing.assert_allclose(series.evaluate(3.0, 0.07, 1001), direct.sum(axis=1), atol=1e-13)


def test_grid_too_coarse_for_the_band_is_refused():
    with pytest.raises(ValueError, match="too coarse"):
        build_terrain(_road(), max_dx_m=0.2)   # 1 / (2 * 2.83) = 0.177 m
