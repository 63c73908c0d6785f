"""The HTML report, parsed with the standard library: every table and figure present by id, inline
SVG figures, no external resource, runs that did not complete marked, missing data stated,
escaping, and reproducible output."""
from __future__ import annotations

import json
import re
from html.parser import HTMLParser

import pytest
from test_report_data import (ROAD_FAILED, ROAD_RESPONSES, built_reports, read_table_csv, write_road_study,
                              write_wall_study)

from study.report.build import build_report


class Page(HTMLParser):
    """Collects elements by id, the ids inside each figure, classes of rows and cells, links."""

    def __init__(self, text: str):
        super().__init__()
        self.html = text
        self.ids: list[str] = []
        self.tags: dict[str, str] = {}
        self.svg_in: dict[str, int] = {}
        self.classes: list[tuple[str, str, str]] = []   # (table id, tag, class)
        self.links: list[str] = []
        self.resources: list[tuple[str, str]] = []
        self.text: list[str] = []
        self._figure: list[str] = []
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.append(a["id"])
            self.tags[a["id"]] = tag
        if tag == "figure":
            self._figure.append(a.get("id", ""))
        if tag == "svg" and self._figure:
            self.svg_in[self._figure[-1]] = self.svg_in.get(self._figure[-1], 0) + 1
        if "class" in a and self._figure and tag in ("tr", "td"):
            self.classes.append((self._figure[-1], tag, a["class"]))
        if tag == "a" and "href" in a:
            self.links.append(a["href"])
        if tag in ("script", "link", "img", "iframe", "object", "embed") or (tag in ("image", "use") and (
                a.get("href") or a.get("xlink:href") or "").startswith(("http", "//", "file"))):
            self.resources.append((tag, str(a)))

    def handle_endtag(self, tag):
        if tag == "figure" and self._figure:
            self._figure.pop()

    def handle_data(self, data):
        self.text.append(data)

    @property
    def all_text(self) -> str:
        return " ".join(self.text)


@pytest.fixture(scope="module")
def reports(tmp_path_factory):
    return built_reports(tmp_path_factory)


@pytest.fixture(scope="module")
def pages(reports):
    return {name: Page(r["html"].read_text(encoding="utf-8")) for name, r in reports.items()}


def test_road_report_has_every_table_and_figure(pages):
    page = pages["road"]
    for table in ("table-1", "table-6", "table-7", "table-8", "table-11", "table-12", "table-13", "table-14",
                  "table-15", "threshold-speeds", "threshold-speeds-by-surrogate", "test-points", "runs",
                  "model-summary", "assumptions", "provenance", "headline-uneven_road", "fidelity-uneven_road",
                  "paper-side-by-side", "passability-results"):
        assert page.tags.get(table) == "figure", table
    surfaces = {f"figure-surfaces-uneven_road-{r}" for r in ROAD_RESPONSES}
    run = {f"figure-run-{what}-uneven_road-point-3" for what in ("seat", "psd", "wheel-loads", "absorbed-power")}
    figures = surfaces | run | {"figure-threshold-uneven_road", "figure-threshold-models-uneven_road",
                                "figure-predicted-uneven_road", "figure-psd-uneven_road-gear-3-road"}
    for fig in figures:
        assert page.svg_in.get(fig) == 1, fig
    assert {i for i in page.ids if i.startswith("figure-surfaces") and page.tags[i] == "figure"} == surfaces


def test_figures_are_numbered_once_in_reading_order(pages):
    for page in pages.values():
        numbers = [int(n) for n in re.findall(r"<strong>Figure (\d+)\. ", page.html)]
        assert numbers == list(range(1, len(numbers) + 1)) and numbers


def test_headline_comes_first_with_classes_surrogate_and_fidelity(pages):
    page = pages["road"]
    assert page.html.index('id="section-headline"') < page.html.index('id="section-comfort"')
    headline = page.html[page.html.index('id="headline-uneven_road"'):page.html.index('id="fidelity-uneven_road"')]
    for text in ("B (mean)", "C (mean)", "D (mean)", "Kriging alone", "Limiting index", "Surrogate used"):
        assert text in headline, text
    answer = re.search(r'<p class="answer" id="answer-uneven_road">(.*?)</p>', page.html).group(1)
    assert answer.startswith("uneven_road: On an ISO 8608 class C road (Gd(n0) = 0.000256 m³) the speed is ")
    assert "limited by y1 from the RBF network surrogate; the three surrogates alone give" in answer
    fidelity = page.html[page.html.index('id="fidelity-uneven_road"'):]
    assert "8 s" in fidelity and "0.3333 ms (1/3000 s)" in fidelity and "3 (1, 2, 3)" in fidelity
    # 40 training points, 15 test points, 8 s runs: not a smoke test
    assert 'class="banner"' not in page.html


def test_a_short_study_is_flagged_as_a_smoke_test(tmp_path):
    d = write_road_study(tmp_path)
    for scenario in (d / "runs").glob("*/scenario.json"):
        doc = json.loads(scenario.read_text())
        scenario.write_text(json.dumps(dict(doc, duration_s=1.5)))
    (d / "test.csv").write_text("\n".join((d / "test.csv").read_text().splitlines()[:4]) + "\n")
    written = build_report([d], tmp_path / "out")
    html = written["html"].read_text()
    banner = html[html.index('<div class="banner"'):]
    banner = banner[:banner.index("</div>")]
    assert "Smoke test: uneven_road" in banner and "1.5 s driven" in banner and "3 test points" in banner
    assert "R² and relative RMSE are taken on 3 test points" in html
    # every sheet and CSV that carries the headline numbers carries the warning too
    import openpyxl

    book = openpyxl.load_workbook(written["excel"])
    for sheet in ("Headline", "Threshold speeds"):
        assert book[sheet].cell(row=2, column=1).value.startswith("SMOKE TEST: UNEVEN_ROAD: This study checks"), sheet
        assert "1.5 s driven" in book[sheet].cell(row=2, column=1).value
    assert "Smoke test" not in str(book["Table 6"].cell(row=2, column=1).value)
    for name in ("headline-uneven_road.csv", "threshold-speeds.csv"):
        assert "\n# warning: SMOKE TEST: UNEVEN_ROAD" in (written["tables"] / name).read_text(), name


def test_obstacle_reports_have_their_tables_and_figures(pages):
    trench, wall = pages["trench"], pages["wall"]
    for fig in ("figure-surfaces-trench-y5_shock_peak_mps2", "figure-y5-speed-trench", "figure-threshold-trench",
                "figure-pass-fail-trench"):
        assert trench.svg_in.get(fig) == 1, fig
    assert {"table-9", "table-16", "threshold-speeds", "headline-trench"} <= set(trench.ids)
    assert "table-6" not in trench.ids
    assert wall.svg_in.get("figure-surfaces-wall-y5_shock_peak_mps2") == 1
    assert wall.svg_in.get("figure-pass-fail-wall") == 1 and "no geometric limits drawn" in wall.all_text
    assert {"table-10", "table-17"} <= set(wall.ids)


def test_side_by_side_gives_the_papers_numbers_and_ours(reports):
    rows = {(r["topic"], r["quantity"]): r for r in read_table_csv(reports["combined"]["tables"] / "paper-side-by-side.csv")}
    second = rows[("Passability", "Wall height, second stage (trim angle)")]
    assert (float(second["paper"]), float(second["this_model"]), float(second["difference"])) == (1.09, 1.09, 0)
    bodies = rows[("Model", "Rigid bodies")]
    assert (float(bodies["paper"]), float(bodies["this_model"]), float(bodies["difference"])) == (231, 231, 0)
    # 1,386 coordinates of 231 bodies: 6 each, a node with a rotation vector (study/vehicle/assembly.py)
    dof = rows[("Model", "Degrees of freedom (ours: ODE2 coordinates, 6 per rigid body: position and rotation vector)")]
    assert float(dof["this_model"]) == 1386
    trench_runs = rows[("Design (trench)", "Training runs")]
    assert float(trench_runs["this_model"]) == 64 and float(trench_runs["difference"]) == 0
    peak = rows[("Peaks", "Hull CoM vertical acceleration peak, 2.7 m trench")]
    assert float(peak["paper"]) == 20.0 and float(peak["this_model"]) > 0 and "2.7 m" in peak["where"]
    assert rows[("Surrogates (wall)", "Most accurate on the test points")]["difference"] == "same"
    # the synthetic wall rises with speed at every height, as the paper's; the trench peaks inside
    # the speed range at one of its four widths above 2.3 m (trench_value), unlike the paper's
    wall = rows[("Response shape (wall)", "Wall heights whose y5 rises monotonically with speed")]
    assert (wall["this_model"], wall["difference"]) == ("all (6 of 6 heights)", "same")
    trench = rows[("Response shape (trench)", "Trench widths above 2.3 m whose y5 rises then falls with speed")]
    assert (trench["this_model"], trench["difference"]) == ("1 of 4 widths", "differs")


def test_combined_report_has_all_studies_and_unique_ids(pages):
    page = pages["combined"]
    for table in ("table-6", "table-9", "table-10", "table-14", "table-15", "table-16", "table-17",
                  "threshold-speeds-uneven_road", "threshold-speeds-trench", "threshold-speeds-wall"):
        assert table in page.ids, table
    assert len(page.ids) == len(set(page.ids))
    assert all(link.startswith("#") and link[1:] in page.ids for link in page.links)


def test_report_is_self_contained(pages):
    for page in pages.values():
        assert page.resources == []
        assert all(link.startswith("#") for link in page.links)


def test_failed_and_not_passed_runs_are_marked(pages):
    road = pages["road"]
    failed_rows = [c for t, tag, c in road.classes if t == "table-6" and tag == "tr" and "run-failed" in c]
    assert len(failed_rows) == len(ROAD_FAILED)
    assert all(reason in road.all_text for reason in ROAD_FAILED.values())
    trench = [c for t, tag, c in pages["trench"].classes if t == "table-9" and tag == "td"]
    assert sum("run-not_passed" in c for c in trench) == 2 and sum("run-failed" in c for c in trench) == 1
    assert "did not pass the obstacle" in pages["trench"].all_text


def test_missing_data_is_stated_not_invented(pages):
    trench = pages["trench"].all_text
    for number in ("6", "7", "8", "10", "11", "14", "15", "17"):
        assert f"Table {number} is not shown" in trench
    assert "Table 9 is not shown" not in trench
    road = pages["road"].all_text
    assert "no measurement was supplied" in road


def test_rel_rmse_formula_is_in_the_captions(pages):
    assert "RMSE / mean(y)" in pages["road"].all_text and "RMSE / mean(y)" in pages["wall"].all_text


def test_table_6_shows_the_values_of_table_csv(reports, pages):
    rows = (reports["road"]["dir"] / "table.csv").read_text().splitlines()
    assert len(rows) == 41
    text = pages["road"].all_text
    first = dict(zip(rows[0].split(","), rows[1].split(",")))
    assert f"{float(first['speed_kmh']):.1f}" in text
    assert all(f"{float(first[r]):.3f}" in text for r in ROAD_RESPONSES if r != "y3_travel_rms_m")
    assert f"{1000 * float(first['y3_travel_rms_m']):.1f}" in text  # y3 in mm


def test_text_from_the_study_is_escaped(tmp_path):
    d = write_wall_study(tmp_path)
    meta = json.loads((d / "study.json").read_text())
    meta["name"] = "<b>wall & co</b>"
    (d / "study.json").write_text(json.dumps(meta))
    html = build_report([d], tmp_path / "out")["html"].read_text()
    assert "<b>wall" not in html and "&lt;b&gt;wall &amp; co&lt;/b&gt;" in html


def test_output_is_reproducible(tmp_path, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    d = write_wall_study(tmp_path)
    first = build_report([d], tmp_path / "a")["html"].read_text()
    second = build_report([d], tmp_path / "b")["html"].read_text()
    assert first == second and "2023-11-14T22:13:20+00:00" in first
