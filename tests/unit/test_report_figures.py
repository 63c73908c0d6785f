"""What the report's figures draw, read off the matplotlib figures themselves (each figure's
``svg_markup`` call is recorded): frequency axes, envelopes, limits off the scale, marker rows for
speeds outside the studied range, surrogate predictions outside physics, legends off the data."""
from __future__ import annotations

import json
import re

import numpy as np
import pytest
from test_report_data import built_reports, write_road_study, write_timeseries

from study.report import figures, plotting, run_figures, threshold_figures
from study.report.inputs import load_study_dir
from study.shared.tables import read_timeseries


@pytest.fixture
def drawn(monkeypatch) -> dict:
    """key -> the matplotlib figure of every figure made while the test runs."""
    found = {}

    def record(fig, key, label):
        found[key] = fig
        return plotting.svg_markup(fig, key, label)

    for module in (figures, run_figures, threshold_figures):
        monkeypatch.setattr(module, "svg_markup", record)
    return found


@pytest.fixture
def series(tmp_path) -> dict[str, np.ndarray]:
    """The synthetic run of the report tests: 4 s at 500 Hz, wheel loads around 35 kN."""
    write_timeseries(tmp_path / "timeseries.csv", seed=4)
    return read_timeseries(tmp_path / "timeseries.csv")


def _by_name(found: dict, part: str):
    return next(fig for key, fig in found.items() if part in key)


def test_the_psd_is_on_log_axes_over_the_iso_band_clipped_to_the_signal(series, drawn):
    made = {f.key: f for f in run_figures.run_figures(series, "r")}
    ax = _by_name(drawn, "psd").axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert ax.get_xlim() == pytest.approx((0.5, 80.0))
    levels = np.concatenate([line.get_ydata() for line in ax.get_lines() if len(line.get_ydata())])
    low, high = ax.get_ylim()
    assert high == pytest.approx(2.0 * levels.max())
    assert low == pytest.approx(max(levels.min(), levels.max() * 1e-5) / 1.5)  # not the old floor of 1e-12
    # 2 s Welch segments at 500 Hz: 0.5 Hz apart, as the caption says
    assert "frequency resolution 0.5 Hz" in made["figure-run-psd-r"].caption


def test_wheel_loads_are_an_envelope_per_side_and_a_pull_below_zero_is_said(series, drawn):
    caption = {f.key: f.caption for f in run_figures.run_figures(series, "r")}["figure-run-wheel-loads-r"]
    assert "No load goes below zero" in caption
    fig = _by_name(drawn, "wheel-loads")
    assert [len([line for line in ax.get_lines() if len(line.get_xdata())]) for ax in fig.axes] == [2, 2]  # not 6
    series["load_wheel3_right_n"] = np.where(series["time_s"] > 2.0, -7.0e3, series["load_wheel3_right_n"])
    caption = {f.key: f.caption for f in run_figures.run_figures(series, "s")}["figure-run-wheel-loads-s"]
    assert "1 wheel load goes below zero, the lowest wheel 3 right at -7.0 kN" in caption
    right = _by_name(drawn, "wheel-loads-s").axes[1]
    assert any("wheel 3: -7.0 kN" in text.get_text() for text in right.get_legend().get_texts())


def test_a_limit_far_above_the_absorbed_power_is_written_not_drawn(series, drawn):
    made = {f.key: f for f in run_figures.run_figures(series, "small")}
    ax = _by_name(drawn, "absorbed-power-small").axes[0]
    assert ax.get_ylim()[1] < 1.0  # the 0.2 W signal fills the axis
    assert "The limit 6 W is 28 times the index and is not drawn" in made["figure-run-absorbed-power-small"].caption
    loud = dict(series, driver_az_mps2=series["driver_az_mps2"] * 5.0)  # 25 times the power: 5.3 W
    made = {f.key: f for f in run_figures.run_figures(loud, "loud")}
    ax = _by_name(drawn, "absorbed-power-loud").axes[0]
    assert any(list(line.get_ydata()) == [6.0, 6.0] for line in ax.get_lines()) and ax.get_ylim()[1] >= 6.0
    assert "The limit 6 W is drawn dashed" in made["figure-run-absorbed-power-loud"].caption


def test_each_seat_has_its_own_panel_with_the_hull_behind_it(series, drawn):
    run_figures.run_figures(series, "r")
    fig = _by_name(drawn, "seat")
    labels = [[text.get_text().split(" (")[0] for text in ax.get_legend().get_texts()] for ax in fig.axes]
    assert labels == [["hull CoM z", "driver seat z"], ["hull CoM z", "gunner seat z"],
                      ["driver seat x", "driver seat y"]]
    assert fig.axes[0].get_ylim() == fig.axes[1].get_ylim()  # the seats on one scale


def test_a_surface_below_zero_is_flagged_and_does_not_stretch_the_scale(tmp_path, drawn):
    d = write_road_study(tmp_path)
    fit = json.loads((d / "fit.json").read_text())
    surface = fit["responses"]["y1_driver_av_mps2"]["surface"]  # y1's PRSM surface (its RBF network's beside it)
    surface["z"] = [[v - 0.2 for v in row] for row in surface["z"]]
    (d / "fit.json").write_text(json.dumps(fit))
    made = {f.key: f for f in figures.surface_figures(load_study_dir(d))}
    lowest = min(min(row) for row in surface["z"])
    assert lowest < 0
    caption = made["figure-surfaces-uneven_road-y1_driver_av_mps2"].caption
    assert f"PRSM (quadratic response surface) predicts down to {lowest:.3g} m/s²" in caption
    fig = _by_name(drawn, "y1_driver")
    assert "below zero" in fig.axes[0].get_title() and "below zero" not in fig.axes[1].get_title()
    ticks = fig.axes[-1].get_yticks()  # the colour bar: its ticks are the levels the caption states
    step = ticks[1] - ticks[0]
    assert ticks[0] == 0.0 and f"levels every {step:g} m/s² from 0 to {ticks[-1]:g} m/s²" in caption
    assert "below zero" not in made["figure-surfaces-uneven_road-y4_gunner_av_mps2"].caption


def test_speeds_outside_the_studied_range_stand_on_marker_rows_not_on_the_speed_axis(tmp_path, drawn):
    d = write_road_study(tmp_path)
    thresholds = json.loads((d / "thresholds.json").read_text())
    clipped = thresholds["rows"][2]["limits"]["y3_travel_rms_m"]  # a band the range top cuts off
    clipped["speed_high_kmh"] = 60.0
    (d / "thresholds.json").write_text(json.dumps(thresholds))
    figure = threshold_figures.threshold_figure(load_study_dir(d))
    fig = _by_name(drawn, "figure-threshold-uneven_road")
    strip, main = fig.axes[0], fig.axes[1]
    assert [t.get_text() for t in strip.get_yticklabels()] == ["ride-limited", "y1", "y2", "y3", "y4"]
    assert "not reached up to 60 km/h" in " ".join(t.get_text() for t in strip.texts)
    speeds = np.concatenate([np.asarray(line.get_ydata(), float) for line in main.get_lines()
                             if line.get_transform() is main.transData])  # the data (not the class lines)
    speeds = speeds[np.isfinite(speeds)]
    assert speeds.min() >= 10.0 and speeds.max() <= 60.0  # nothing drawn above the range top as a speed
    assert [t.get_text() for t in main.texts] == []  # the range ends are labelled on the axis, not in the data
    heads = [line for line in main.get_lines() if line.get_marker() == "^"]
    assert any(list(line.get_ydata()) == [60.0] for line in heads)
    assert "ending in an arrowhead is cut off" in figure.caption


def test_no_legend_lies_on_the_data_of_any_report_figure(tmp_path_factory):
    for name, built in built_reports(tmp_path_factory).items():
        text = built["html"].read_text(encoding="utf-8")
        counts = re.findall(r'data-legend-overlaps="(\d+)"', text)
        assert counts and len(counts) == text.count('<figure class="figure-block"'), name
        assert set(counts) == {"0"}, name


def test_the_overlap_check_sees_a_legend_on_the_data():
    with plotting.rc("x"):
        fig, ax = plotting.new_figure(3.0, right_in=plotting.LEGEND_WIDTH_IN)
        ax.plot([0, 1], [0, 1], label="a line")
        plotting.legend_beside(ax)
        assert plotting.legend_overlaps(fig) == []
        ax.legend(loc="center")
        assert plotting.legend_overlaps(fig) == [(0, 0)]
