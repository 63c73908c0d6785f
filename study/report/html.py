"""Render a report to one self-contained HTML file from the jinja2 templates.

The templates live in the repository's ``templates/`` folder (``report.html.j2`` and
``templates/partials/``), found relative to this file as ``Path(__file__).parents[2] /
"templates"``: the package is meant to be used from its checkout (an editable install). The
output has inline CSS and inline SVG figures and loads nothing: no script, no web font, no CDN,
so it works offline and prints.
"""
from __future__ import annotations

from pathlib import Path

TEMPLATES_DIR = Path(__file__).resolve().parents[2] / "templates"
TEMPLATE = "report.html.j2"


def environment():
    """The jinja2 environment: StrictUndefined (a missing field is an error), autoescaping on."""
    import jinja2

    if not (TEMPLATES_DIR / TEMPLATE).is_file():
        raise FileNotFoundError(f"report template not found: {TEMPLATES_DIR / TEMPLATE} "
                                "(the report needs the repository's templates/ folder)")
    return jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES_DIR)),
                              undefined=jinja2.StrictUndefined, autoescape=True,
                              trim_blocks=True, lstrip_blocks=True)


def render_html(report) -> str:
    """The report as an HTML document."""
    return environment().get_template(TEMPLATE).render(report=report)


def write_html(report, path: Path) -> Path:
    """Write the report's HTML to ``path``; return it."""
    path = Path(path)
    path.write_text(render_html(report), encoding="utf-8")
    return path
