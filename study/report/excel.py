"""Write a report as an Excel workbook (openpyxl): a ``Notes`` sheet, then one sheet per table.

Every table sheet has the same layout: row 1 the title, row 2 the caption, row 3 the header (units
in brackets; for a grid, the row variable and the column levels as numbers), the data from row 4
(:data:`FIRST_DATA_ROW`), then after one blank row the footnotes. A table with warnings (the
headline of a smoke test) has them in red at the start of its caption row. The rows above the data are
frozen (and the row labels of a grid). Numbers keep their number format; a run that did not
complete is filled (red: failed, amber: did not pass), its text cells carry the footnote mark and
its value cells a comment with the reason. Tables with a plot get a native scatter chart.
"""
from __future__ import annotations

from pathlib import Path

from study.report.tables import Table

TITLE_ROW, CAPTION_ROW, HEADER_ROW, FIRST_DATA_ROW = 1, 2, 3, 4
FILLS = {"run-failed": "FBE1E1", "run-not_passed": "FDF0D2", "missing": "F1F3F6", "no-run": "F1F3F6"}
HEADER_FILL = "E3E8F0"
WARNING_COLOUR = "B3261E"


def write_workbook(report, path: Path) -> Path:
    """Write ``report`` to ``path`` (.xlsx); return the path."""
    from openpyxl import Workbook

    wb = Workbook()
    _notes_sheet(wb.active, report)
    for table in report.tables:
        _table_sheet(wb.create_sheet(table.sheet), table)
    path = Path(path)
    wb.save(path)
    return path


def _notes_sheet(ws, report) -> None:
    from openpyxl.styles import Font

    ws.title = "Notes"
    lines = [(report.title, True), (f"Generated {report.generated} by tracked-ride-workbench {report.version}", False)]
    for banner in report.banners:  # a smoke test says so on the first sheet too
        lines += [("", False), (f"{banner.title.upper()}: {banner.text}", True)]
        lines += [(f"- {r}", False) for r in banner.reasons]
    lines += [("", False)] + [(text, True) for text in report.answers]
    lines += [("", False), ("Studies", True)]
    lines += [(f"{d.name} ({d.study_type}): {d.directory}", False) for d in report.studies]
    lines += [("", False), ("Sheet layout", True),
              ("Row 1: title; row 2: caption; row 3: header with units; data from row 4; "
               "footnotes below the data.", False),
              ("Runs that did not complete: red fill = failed, amber fill = did not pass the obstacle; the footnote "
               "mark and a cell comment give the recorded reason. Empty cell: no value.", False),
              ("", False), ("Sheets", True)]
    lines += [(f"{t.sheet}: {t.title}", False) for t in report.tables]
    if report.notes:
        lines += [("", False), ("Missing data", True)] + [(n, False) for n in report.notes]
    for row, (text, bold) in enumerate(lines, start=1):
        ws.cell(row=row, column=1, value=text).font = Font(bold=bold, size=13 if row == 1 else 11)
    ws.column_dimensions["A"].width = 120


def _table_sheet(ws, table: Table) -> None:
    from openpyxl.comments import Comment
    from openpyxl.styles import Alignment, Font, PatternFill

    grid = bool(table.group_header)
    ws.cell(row=TITLE_ROW, column=1, value=table.title).font = Font(bold=True, size=12)
    if table.warnings:  # a smoke test's headline says so on its own sheet
        ws.cell(row=CAPTION_ROW, column=1, value=" ".join(table.warnings) + " " + table.caption).font = Font(
            bold=True, color=WARNING_COLOUR)
    else:
        ws.cell(row=CAPTION_ROW, column=1, value=table.caption).font = Font(italic=True)
    for j, col in enumerate(table.columns, start=1):
        header = col.header
        if grid:
            header = f"{col.header} \\ {table.group_header}" if j == 1 else col.level
        c = ws.cell(row=HEADER_ROW, column=j, value=header)
        c.font = Font(bold=True)
        c.fill = PatternFill("solid", fgColor=HEADER_FILL)
        c.alignment = Alignment(wrap_text=True, horizontal="center", vertical="center")
    for i, (row, row_css) in enumerate(zip(table.rows, table.row_css)):
        r = FIRST_DATA_ROW + i
        for j, (cell, col) in enumerate(zip(row, table.columns), start=1):
            numeric = isinstance(cell.value, (int, float)) and not isinstance(cell.value, bool)
            value = cell.value if numeric or cell.value is None else str(cell.value)
            if cell.mark and not numeric and value is not None:
                value = f"{value} ({cell.mark})"
            c = ws.cell(row=r, column=j, value=value)
            if numeric:
                c.number_format = col.excel_format
            css = cell.css or row_css
            fill = next((FILLS[k] for k in css.split() if k in FILLS), None)
            if fill:
                c.fill = PatternFill("solid", fgColor=fill)
            if "best" in cell.css.split():
                c.font = Font(bold=True)
            if cell.comment or (cell.mark and numeric):
                c.comment = Comment(" ".join(filter(None, [f"({cell.mark})" if cell.mark else "", cell.comment])),
                                    "run-study report")
    foot = FIRST_DATA_ROW + len(table.rows) + 1
    for k, (mark, text) in enumerate(table.footnotes):
        ws.cell(row=foot + k, column=1, value=f"{mark}: {text}")
    ws.freeze_panes = ws.cell(row=FIRST_DATA_ROW, column=2 if grid else 1)
    _widths(ws, table)
    if table.chart is not None and table.rows:
        _chart(ws, table)


def _widths(ws, table: Table) -> None:
    from openpyxl.utils import get_column_letter

    for j, col in enumerate(table.columns, start=1):
        header = col.header if not table.group_header or j == 1 else col.label
        texts = [header] + [row[j - 1].text for row in table.rows]
        ws.column_dimensions[get_column_letter(j)].width = min(60, max(8, max(len(t) for t in texts) + 2))


def _chart(ws, table: Table) -> None:
    """A native scatter chart right of the table: per grid row, or per y column against the x column."""
    from openpyxl.chart import Reference, ScatterChart, Series
    from openpyxl.utils import get_column_letter

    spec = table.chart
    last = FIRST_DATA_ROW + len(table.rows) - 1
    chart = ScatterChart()
    chart.title, chart.style = spec.title, 13
    chart.x_axis.title, chart.y_axis.title = spec.x_title, spec.y_title
    chart.x_axis.delete = chart.y_axis.delete = False
    chart.height, chart.width = 9, 16
    if spec.x_column is None:
        first_col, last_col = spec.y_columns[0] + 1, spec.y_columns[-1] + 1
        x = Reference(ws, min_col=first_col, max_col=last_col, min_row=HEADER_ROW)
        for i, row in enumerate(table.rows):
            y = Reference(ws, min_col=first_col, max_col=last_col, min_row=FIRST_DATA_ROW + i)
            chart.series.append(Series(y, x, title=f"{row[0].text} {table.columns[0].unit}".strip()))
    else:
        x = Reference(ws, min_col=spec.x_column + 1, min_row=FIRST_DATA_ROW, max_row=last)
        for j in spec.y_columns:
            y = Reference(ws, min_col=j + 1, min_row=FIRST_DATA_ROW, max_row=last)
            chart.series.append(Series(y, x, title=table.columns[j].label))
    for series in chart.series:
        series.marker.symbol = "circle"
    if spec.x_log:
        chart.x_axis.scaling.logBase = 10
    ws.add_chart(chart, f"{get_column_letter(len(table.columns) + 2)}{HEADER_ROW}")
