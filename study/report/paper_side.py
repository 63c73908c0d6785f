"""The paper and this model side by side: every number that survives in the paper's text (its
tables and figures are lost) beside this report's value, with the difference.

Sources of the paper's numbers: its text (/work/shared/reference/paper.txt, sections 1, 2.1, 5.1,
5.2, 7) as collected in the reference notes (standards.md, section 5). A value this report cannot
give says what it needs (a trench study, passability.json ...).
"""
from __future__ import annotations

from collections import Counter

from study.report.annex_tables import PAPER_PASSABILITY, PASSABILITY_LABELS
from study.report.inputs import StudyData
from study.report.tables import Cell, Column, Table, cell, text_column
from study.shared.responses import RESPONSES, SHOCK
from study.shared.study_kinds import KINDS, PAPER_KINDS
from study.surrogates.registry import short_label as model_short_label

#: What the ODE2 coordinates of one rigid body are, by their number (study/vehicle/assembly.py: a
#: node with a rotation vector has 6, one with Euler parameters 7).
COORDINATES_PER_BODY = {6: "position and rotation vector", 7: "position and Euler parameters"}
#: The size variables of the paper's obstacle studies, as its trench and wall numbers name them.
TRENCH_WIDTH, WALL_HEIGHT = KINDS["trench"].size, KINDS["wall"].size


def side_by_side_table(studies: list[StudyData]) -> Table:
    """One row per number of the paper: topic, quantity, the paper's value, ours, the difference."""
    cols = [text_column("topic", "Topic"), text_column("quantity", "Quantity"), text_column("unit", "Unit"),
            Column("paper", "Paper"), Column("this_model", "This model"),
            Column("difference", "Difference (this − paper)"), Column("difference_pct", "Difference", "%", ".0f", "0"),
            text_column("where", "Ours from")]
    table = Table("paper-side-by-side", "Paper side by side", "The paper and this model side by side",
                  "Every number that survives in the paper's text beside this report's value; difference = this model "
                  "− paper (and in % of the paper's). Where this report lacks the study a number needs, it says which.",
                  cols)
    rows: list[tuple] = []
    rows += _model_rows(studies)
    rows += _limit_rows(studies)
    rows += _design_rows(studies)
    rows += _passability_rows(studies)
    rows += _peak_rows(studies)
    rows += _ranking_rows(studies)
    rows += _shape_rows(studies)
    for topic, quantity, unit, paper, ours, where in rows:
        diff = ours - paper if _number(ours) and _number(paper) else None
        pct = 100.0 * diff / paper if diff is not None and paper else None
        if diff is None and ours is not None and paper is not None and not _number(ours):
            diff = "same" if str(ours).split(" (")[0] == str(paper) else "differs"
        table.add_row([cell(topic, cols[0]), cell(quantity, cols[1]), cell(unit or "—", cols[2]), _value(paper),
                       _value(ours, where if ours is None else ""), _value(diff, "", signed=True),
                       cell(pct, cols[6]), cell(where if ours is not None else None, cols[7])])
    return table


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _value(v, missing: str = "", signed: bool = False) -> Cell:
    if v is None:
        return Cell(None, f"— ({missing})" if missing else "—", css="missing" if missing else "")
    if _number(v):
        return Cell(v, format(v, "+.4g" if signed else ".4g"))
    return Cell(str(v), str(v))


def _of(studies, kind) -> list[StudyData]:
    return [d for d in studies if d.study_type == kind]


def _model_rows(studies) -> list[tuple]:
    summaries = [s for d in studies for s in d.summaries.values()]
    bodies = sorted({s["bodies"] for s in summaries if _number(s.get("bodies"))})
    coords = sorted({s["coordinates"] for s in summaries if _number(s.get("coordinates"))})
    why = "needs runs/<key>/summary.json"
    per_body = coords[0] / bodies[0] if len(coords) == 1 and len(bodies) == 1 and bodies[0] else None
    what = (f", {per_body:g} per rigid body: {COORDINATES_PER_BODY.get(per_body, 'its coordinates')}"
            if per_body is not None and per_body == int(per_body) else "")
    return [("Model", "Rigid bodies", "", 231, bodies[0] if len(bodies) == 1 else None,
             "summary.json" if bodies else why),
            ("Model", f"Degrees of freedom (ours: ODE2 coordinates{what})", "", 1182,
             coords[0] if len(coords) == 1 else None, "summary.json" if coords else why)]


def _limit_rows(studies) -> list[tuple]:
    rows = []
    for response in RESPONSES:  # the paper's limits (section 1), in the unit of the response's name
        name = response.name
        ours = next((d.meta["thresholds"][name] for d in studies if name in (d.meta.get("thresholds") or {})), None)
        rows.append(("Limits", f"{response.label} limit", response.unit, response.threshold, ours,
                     "study.json thresholds" if ours is not None else
                     "no study records it"))
    return rows


def _design_rows(studies) -> list[tuple]:
    rows = []
    for study_kind in PAPER_KINDS:  # the paper's designs (sections 4, 5.2, 7)
        kind, design = study_kind.name, study_kind.paper
        train, test, ranges = design.training_runs, design.test_points, design.ranges
        found = _of(studies, kind)
        why = f"needs a {kind} study"
        d = found[0] if found else None
        rows.append((f"Design ({kind})", "Training runs", "", train, len(d.train) if d else None, d.name if d else why))
        rows.append((f"Design ({kind})", "Test points", "", test, len(d.test) if d else None, d.name if d else why))
        for var, (lo, hi) in ranges.items():
            v = next((v for v in d.meta["variables"] if v.get("name") == var), None) if d else None
            unit = "km/h" if var == "speed_kmh" else "m"
            label = var.replace("_kmh", "").replace("_m", "")
            for end, paper in (("from", lo), ("to", hi)):
                ours = (v.get("min") if end == "from" else v.get("max")) if v else None
                rows.append((f"Design ({kind})", f"{label} {end}", unit, paper, ours, d.name if d else why))
    return rows


def _passability_rows(studies) -> list[tuple]:
    p = next((d.passability for d in studies if d.passability), None)
    rows = []
    dims = (p or {}).get("vehicle") or {}
    rows.append(("Passability", "Idler axle above ground", "m", 0.74, dims.get("idler_axle_height_m"),
                 "passability.json" if p else "needs passability.json"))
    for (group, key), paper in PAPER_PASSABILITY.items():
        values = dict((p or {}).get(group) or {})
        verification = values.get("verification")
        if isinstance(verification, dict):
            values["failed_m"] = verification.get("failed_m")
        ours = values.get(key)
        why = ("needs passability.json" if not p else
               "not simulated (run-study passability --verify)" if key in ("simulated_limit_m", "failed_m") else
               "not in passability.json")
        rows.append(("Passability", PASSABILITY_LABELS[(group, key)], "m", paper, ours if _number(ours) else None,
                     "passability.json" if _number(ours) else why))
    return rows


def _peak_rows(studies) -> list[tuple]:
    """Hull and wheel-load peaks of the crossing runs nearest the paper's (6 km/h): the study run at the
    lowest speed and the widest trench up to 2.7 m or the highest wall up to 0.9 m."""
    rows = []
    for kind, size, target, peaks in (
            ("trench", TRENCH_WIDTH, 2.7, (("hull_com_peak_az_mps2", "Hull CoM vertical acceleration peak, 2.7 m trench",
                                             "m/s²", 20.0),)),
            ("wall", WALL_HEIGHT, 0.9, (("hull_com_peak_az_mps2", "Hull CoM vertical acceleration peak, wall", "m/s²",
                                         19.5),
                                        ("wheel_load_peak_n", "Road-wheel vertical load peak, wall (paper 0.75-1.5e5)",
                                         "N", 1.5e5)))):
        run, d = _nearest_run(_of(studies, kind), size, target)
        for key, label, unit, paper in peaks:
            value = (d.responses_json.get(run.run_key, {}).get("responses") or {}).get(key) if run else None
            where = (f"{d.name} point {run.point}: {run.values.get(size):g} m at {run.values.get('speed_kmh'):g} km/h"
                     if run else f"needs a {kind} study with runs/<key>/responses.json")
            rows.append(("Peaks", label, unit, paper, value if _number(value) else None,
                         where if _number(value) else f"needs a {kind} study with runs/<key>/responses.json"))
    return rows


def _nearest_run(studies, size: str, target: float):
    for d in studies:
        runs = [r for r in d.train if r.completed and r.run_key in d.responses_json
                and _number(r.values.get(size)) and r.values[size] <= target + 1e-9 and _number(r.values.get("speed_kmh"))]
        if runs:
            return min(runs, key=lambda r: (-r.values[size], r.values["speed_kmh"])), d
    return None, None


def _ranking_rows(studies) -> list[tuple]:
    rows = []
    for study_kind in PAPER_KINDS:  # the paper's best surrogate per study (section 7), its worst on the road
        kind, paper = study_kind.name, study_kind.paper
        best, worst = paper.best_surrogate, paper.worst_surrogate
        found = [d for d in _of(studies, kind) if d.fit]
        why = f"needs a {kind} study with fit.json"
        picks = Counter(e.get("best_by_test") for d in found for e in _study_fits(d)
                        if isinstance(e, dict) and e.get("best_by_test"))
        ours = model_short_label(picks.most_common(1)[0][0]) if picks else None
        rows.append((f"Surrogates ({kind})", "Most accurate on the test points", "", model_short_label(best),
                     ours and f"{ours} ({picks.most_common(1)[0][1]} of {sum(picks.values())} responses)",
                     found[0].name if found else why))
        if worst:
            r2 = [e[worst]["r2"] for d in found for e in _study_fits(d)
                  if isinstance(e, dict) and _number((e.get(worst) or {}).get("r2"))]
            rows.append((f"Surrogates ({kind})", f"{model_short_label(worst)} test R² (mean over responses; the paper's "
                         "worst)", "", paper.worst_surrogate_r2,
                         sum(r2) / len(r2) if r2 else None, found[0].name if r2 else why))
    return rows


def _study_fits(d: StudyData) -> list:
    """fit.json entries of the study's own responses (the paper's indices; not the companions a road
    study fits beside them)."""
    return [entry for name, entry in d.fit["responses"].items() if name in d.responses]


#: Rank correlation of y5 with speed above which a size's response counts as rising with speed.
RISING_SPEARMAN = 0.8


def _shape_rows(studies) -> list[tuple]:
    """The paper's shapes of y5 against speed (section 7.3): trench widths above 2.3 m rise then fall,
    below 2.3 m rise about monotonically; wall heights rise monotonically. Ours: how many sizes do."""
    rows = []
    for kind, size, label, test in (
            ("trench", TRENCH_WIDTH, "Trench widths above 2.3 m whose y5 rises then falls with speed",
             lambda w, speeds, y5: w > 2.3 + 1e-9 and 0 < int(max(range(len(y5)), key=y5.__getitem__)) < len(y5) - 1),
            ("trench", TRENCH_WIDTH, "Trench widths below 2.3 m whose y5 rises about monotonically with speed",
             lambda w, speeds, y5: w < 2.3 - 1e-9 and _rising(speeds, y5)),
            ("wall", WALL_HEIGHT, "Wall heights whose y5 rises monotonically with speed",
             lambda h, speeds, y5: _rising(speeds, y5))):
        curves = _curves(_of(studies, kind), size)
        considered = [(v, sp, y) for v, sp, y in curves if kind == "wall" or ("above" in label) == (v > 2.3 + 1e-9)
                      and abs(v - 2.3) > 1e-9]
        ours = None
        if considered:
            n = sum(bool(test(v, sp, y)) for v, sp, y in considered)
            unit = "widths" if kind == "trench" else "heights"
            ours = f"all ({n} of {len(considered)} {unit})" if n == len(considered) else f"{n} of {len(considered)} {unit}"
        rows.append((f"Response shape ({kind})", label, "", "all", ours,
                     _of(studies, kind)[0].name if ours else f"needs a {kind} study with y5 at 3 or more speeds per size"))
    return rows


def _curves(studies, size: str) -> list[tuple]:
    """Per size level of the first study: (size, speeds, y5) of its completed runs, by speed."""
    for d in studies:
        by_size: dict = {}
        for r in d.train:
            v, speed, y5 = r.values.get(size), r.values.get("speed_kmh"), r.values.get(SHOCK)
            if r.completed and None not in (v, speed, y5):
                by_size.setdefault(round(v, 9), []).append((speed, y5))
        curves = [(v, [p[0] for p in sorted(pts)], [p[1] for p in sorted(pts)]) for v, pts in sorted(by_size.items())
                  if len(pts) >= 3]
        if curves:
            return curves
    return []


def _rising(speeds: list[float], y5: list[float]) -> bool:
    from scipy.stats import spearmanr

    return bool(spearmanr(speeds, y5).statistic >= RISING_SPEARMAN)
