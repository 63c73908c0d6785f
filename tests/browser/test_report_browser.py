"""The combined report rendered by headless Chromium (Debian's ``chromium`` package) at 1400 px: a
screenshot is taken, the page logs nothing to the console, every figure's SVG is laid out with a size,
what an engineer reads first is on screen (the headline with the ISO 8608 class labels, the table of
the paper's numbers beside ours, a seat acceleration time history and the absorbed power), and what
can be checked mechanically of the layout holds: no element wider than the page or hidden behind a
scroll bar, every figure and table with a caption, figures the page's width, no legend on the data
(matplotlib's own extents, written into each SVG by study.report.plotting).

Skipped only when /usr/bin/chromium is absent (``apt-get install -y chromium``).
"""
from __future__ import annotations

import html
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "unit"))  # the synthetic study writers
from test_report_data import write_road_study, write_trench_study, write_wall_study  # noqa: E402

from study.report.build import build_report  # noqa: E402

CHROMIUM = Path("/usr/bin/chromium")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync", "--hide-scrollbars"]
WINDOW = (1400, 4000)
#: Appended to a copy of the report: records every SVG or image that did not get a size.
CHECK_SCRIPT = """<script>
(function () {
  var bad = [], svgs = document.querySelectorAll("figure.figure-block > svg");
  svgs.forEach(function (s) { var r = s.getBoundingClientRect(); if (!(r.width > 100 && r.height > 100)) bad.push(s.id); });
  document.querySelectorAll("img").forEach(function (i) { if (!i.complete || i.naturalWidth === 0) bad.push(i.src); });
  var out = document.createElement("pre");
  out.id = "render-check";
  out.textContent = JSON.stringify({svg: svgs.length, bad: bad,
                                    overflow: document.documentElement.scrollWidth > window.innerWidth});
  document.body.appendChild(out);
})();
</script>"""

#: Appended to a copy of the report: where the headline, side-by-side table and run figures are laid out.
CONTENT_SCRIPT = """<script>
(function () {
  function box(el) { if (!el) return null; var r = el.getBoundingClientRect();
                     return {top: r.top + window.scrollY, width: r.width, height: r.height}; }
  function svgOf(prefix) { var s = document.querySelector('figure[id^="' + prefix + '"] > svg'); return box(s); }
  var headline = document.getElementById("section-headline");
  var heads = Array.prototype.map.call(document.querySelectorAll('figure[id^="headline-"] td'),
                                       function (td) { return td.textContent; });
  var side = document.getElementById("paper-side-by-side");
  var out = document.createElement("pre");
  out.id = "content-check";
  out.textContent = JSON.stringify({
    headline: box(headline), comfort: box(document.getElementById("section-comfort")),
    classes: heads.filter(function (t) { return /^[A-H]( \\(mean\\))?$/.test(t); }),
    side_rows: side ? side.querySelectorAll("tbody tr").length : 0, side: box(side),
    seat: svgOf("figure-run-seat-"), power: svgOf("figure-run-absorbed-power-")});
  document.body.appendChild(out);
})();
</script>"""

#: Appended to a copy of the report: what of the layout can be checked mechanically.
LAYOUT_SCRIPT = """<script>
(function () {
  var page = document.documentElement.clientWidth, wide = [], hidden = [], uncaptioned = [], narrow = [];
  document.querySelectorAll("main *").forEach(function (el) {
    var r = el.getBoundingClientRect();
    if (r.width > 0 && r.right > page + 0.5) wide.push((el.id || el.tagName) + " " + Math.round(r.right));
  });
  document.querySelectorAll("div.scroll").forEach(function (el) {
    if (el.scrollWidth > el.clientWidth + 1) hidden.push(el.closest("figure").id + " " + el.scrollWidth + ">" + el.clientWidth);
  });
  document.querySelectorAll("figure").forEach(function (f) {
    var c = f.querySelector("figcaption");
    if (!c || c.textContent.trim().length < 20) uncaptioned.push(f.id);
  });
  var main = document.querySelector("main").getBoundingClientRect().width, svgs = [];
  document.querySelectorAll("figure.figure-block > svg").forEach(function (s) {
    var w = s.getBoundingClientRect().width;
    svgs.push({id: s.id, overlaps: s.getAttribute("data-legend-overlaps"), width: w});
    if (w < 0.45 * main) narrow.push(s.id + " " + Math.round(w));
  });
  var out = document.createElement("pre");
  out.id = "layout-check";
  out.textContent = JSON.stringify({page: page, main: main, wide: wide, hidden: hidden, uncaptioned: uncaptioned,
                                    narrow: narrow, svgs: svgs, tables: document.querySelectorAll("figure.table-block").length});
  document.body.appendChild(out);
})();
</script>"""

pytestmark = [pytest.mark.browser,
              pytest.mark.skipif(not CHROMIUM.exists(), reason="headless Chromium (/usr/bin/chromium) is not installed; "
                                                               "apt-get install -y chromium")]


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("browser-studies")
    dirs = [write_road_study(root), write_trench_study(root), write_wall_study(root)]
    return build_report(dirs, root / "combined")["html"]


def _chromium(profile: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(CHROMIUM), *FLAGS, f"--user-data-dir={profile}", *args],
                          capture_output=True, text=True, timeout=120)


def test_screenshot_without_console_errors(report, tmp_path):
    png = tmp_path / "report.png"
    done = _chromium(tmp_path / "profile", "--enable-logging=stderr", "--v=0", f"--screenshot={png}",
                     f"--window-size={WINDOW[0]},{WINDOW[1]}", report.as_uri())
    assert png.is_file(), done.stderr[-2000:]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 50_000
    console = [line for line in done.stderr.splitlines() if "CONSOLE" in line or "Uncaught" in line]
    assert console == []
    print(f"screenshot: {png}")


def test_every_figure_renders(report, tmp_path):
    text = report.read_text(encoding="utf-8")
    checked = tmp_path / "checked.html"
    checked.write_text(text.replace("</body>", CHECK_SCRIPT + "\n</body>"), encoding="utf-8")
    done = _chromium(tmp_path / "profile", "--dump-dom", "--virtual-time-budget=10000",
                     f"--window-size={WINDOW[0]},{WINDOW[1]}", checked.as_uri())
    found = re.search(r'<pre id="render-check">(.*?)</pre>', done.stdout, re.S)
    assert found, done.stderr[-2000:]
    result = json.loads(html.unescape(found.group(1)))
    assert result["svg"] == text.count('<figure class="figure-block"') >= 13
    assert result["bad"] == []
    assert result["overflow"] is False


def test_headline_classes_paper_table_and_run_figures_are_on_screen(report, tmp_path):
    text = report.read_text(encoding="utf-8")
    checked = tmp_path / "content.html"
    checked.write_text(text.replace("</body>", CONTENT_SCRIPT + "\n</body>"), encoding="utf-8")
    done = _chromium(tmp_path / "profile", "--dump-dom", "--virtual-time-budget=10000",
                     f"--window-size={WINDOW[0]},{WINDOW[1]}", checked.as_uri())
    found = re.search(r'<pre id="content-check">(.*?)</pre>', done.stdout, re.S)
    assert found, done.stderr[-2000:]
    result = json.loads(html.unescape(found.group(1)))
    # the headline is laid out before the first of the detail sections
    assert result["headline"]["height"] > 100 and result["headline"]["top"] < result["comfort"]["top"]
    assert {"B (mean)", "C (mean)", "D (mean)"} <= set(result["classes"])
    assert result["side_rows"] >= 30 and result["side"]["height"] > 300
    for figure in ("seat", "power"):
        assert result[figure] is not None and result[figure]["width"] > 300 and result[figure]["height"] > 150, figure


def _checked(report: Path, tmp_path: Path, script: str, out_id: str) -> dict:
    """``script`` run on a copy of the report in Chromium at the test's window; its JSON result."""
    checked = tmp_path / f"{out_id}.html"
    checked.write_text(report.read_text(encoding="utf-8").replace("</body>", script + "\n</body>"), encoding="utf-8")
    done = _chromium(tmp_path / "profile", "--dump-dom", "--virtual-time-budget=10000",
                     f"--window-size={WINDOW[0]},{WINDOW[1]}", checked.as_uri())
    found = re.search(rf'<pre id="{out_id}">(.*?)</pre>', done.stdout, re.S)
    assert found, done.stderr[-2000:]
    return json.loads(html.unescape(found.group(1)))


def test_at_1400_px_nothing_is_wider_than_the_page_and_every_figure_is_captioned_and_clear(report, tmp_path):
    result = _checked(report, tmp_path, LAYOUT_SCRIPT, "layout-check")
    assert result["page"] == WINDOW[0] and result["main"] > 1000
    assert result["wide"] == [] and result["hidden"] == []  # no table cut off behind a scroll bar
    assert result["uncaptioned"] == [] and result["tables"] >= 30
    assert len(result["svgs"]) >= 13 and result["narrow"] == []
    assert {s["overlaps"] for s in result["svgs"]} == {"0"}, [s["id"] for s in result["svgs"] if s["overlaps"] != "0"]
    # the page-wide figures fill the page (the report's 1180 px column less the figure frame)
    assert max(s["width"] for s in result["svgs"]) > 0.9 * result["main"]


def test_the_figures_screenshot_at_1400_px(report, tmp_path):
    """The whole page at 1400 px wide, as tall as it is: a PNG of that width (its header's size)."""
    height = _checked(report, tmp_path, """<script>(function () { var o = document.createElement("pre");
      o.id = "height"; o.textContent = JSON.stringify(document.documentElement.scrollHeight);
      document.body.appendChild(o); })();</script>""", "height")
    png = tmp_path / "figures.png"
    done = _chromium(tmp_path / "profile", f"--screenshot={png}", f"--window-size={WINDOW[0]},{height}",
                     report.as_uri())
    assert png.is_file(), done.stderr[-2000:]
    header = png.read_bytes()[:24]
    assert header[:8] == b"\x89PNG\r\n\x1a\n"
    assert int.from_bytes(header[16:20], "big") == WINDOW[0] and int.from_bytes(header[20:24], "big") == height
    print(f"screenshot: {png}")
