"""The combined report rendered by headless Chromium (Debian's ``chromium`` package): a screenshot
is taken, the page logs nothing to the console, and every figure's SVG is laid out with a size.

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
WINDOW = (1280, 4000)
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
