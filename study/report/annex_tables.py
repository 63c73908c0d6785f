"""Tables beside the study results: passability (Tables 7 and 8), model verification (Tables 11-13),
runs and model summary, assumptions and provenance."""
from __future__ import annotations

import statistics

from study.report.inputs import StudyData
from study.report.study_tables import rel_rmse_formula
from study.report.tables import (Cell, Column, Table, cell, label_of, point_cell, point_column, quantity_column,
                                 text_column, unit_of, variable_column)

#: Passability numbers the paper states (section 5.1), m, by (group, key) of passability.json.
PAPER_PASSABILITY = {
    ("trench", "static_method_m"): 2.68, ("trench", "kuhner_m"): 2.76, ("trench", "simulated_limit_m"): 2.70,
    ("wall", "stage1_m"): 0.9, ("wall", "stage2_m"): 1.09, ("wall", "simulated_limit_m"): 0.9,
    ("trench", "failed_m"): 2.75, ("wall", "failed_m"): 1.0,
}
PASSABILITY_LABELS = {
    ("trench", "static_method_m"): "Trench width, static method (min. CoM-to-axle distance)",
    ("trench", "kuhner_m"): "Trench width, Kuhner's empirical formula",
    ("trench", "simulated_limit_m"): "Trench width, largest passed in simulation",
    ("wall", "stage1_m"): "Wall height, first stage (track friction lifts the front wheel, quasi-static)",
    ("wall", "stage1_bound_m"): "Wall height, first stage bound (no lift above it)",
    ("wall", "stage2_m"): "Wall height, second stage (trim angle)",
    ("wall", "simulated_limit_m"): "Wall height, largest passed in simulation",
    ("trench", "failed_m"): "Trench width, smallest failed in simulation",
    ("wall", "failed_m"): "Wall height, smallest failed in simulation",
}
FORMULA_22 = "H = (l - (h_g + r) tan a) sin a + r (1 - cos a) (the paper's formula (22), reconstructed)"
#: Terrain types (study.config.terrain) of obstacle cases, shown in Table 13 rather than 11 and 12.
OBSTACLE_TERRAINS = ("platform", "trench", "wall", "trapezoid", "half_round", "obstacle")
CHANNEL_LABELS = {"ax_mps2": "a_x (longitudinal)", "ay_mps2": "a_y (lateral)", "az_mps2": "a_z (vertical)"}
NO_MEASUREMENT = "no measurement was supplied: simulated values only"
#: The model size the paper states (section 2.1).
PAPER_MODEL = {"bodies": "231", "coordinates": "1,182 degrees of freedom"}

#: Reconstructed or assumed choices built into the workbench, always listed with the assumptions.
BUILT_IN_ASSUMPTIONS = (
    ("Roughness coefficient -> Gd(n0)",
     "the paper's 'pavement roughness coefficient' is the ISO 8608 displacement PSD Gd(n0) [m³] at "
     "n0 = 0.1 cycles/m, waviness w = 2", "assumed",
     "the paper does not define its coefficient; class means A..H are 16e-6 * 4^k m³"),
    ("Absorbed power vs vertical weighted RMS", "P ≈ 1.4 a_wz² (W, a_wz in m/s²): 6 W ↔ 2.07 m/s², "
     "y2 limit 2.07 / 3 = 0.69 m/s²", "reconstructed",
     "the paper's empirical relation is lost; 2.07 = sqrt(6 / 1.4) fits its numbers"),
    ("Comfort-class rule", "upper-bound rule: each class of Table 1 ends at the upper bound of its "
     "range (0.315, 0.63, 1.0, 1.6, 2.5 m/s²); a value on a bound belongs to the higher class", "assumed",
     "ISO 2631-1 Annex C ranges overlap"),
    ("Wall first-stage formula", "H1 = h_i + R_i sin(theta) at the largest theta with mu (mu cos theta - "
     "sin theta) l_c >= (cos theta + mu sin theta) (l_r - mu H1); bound h_i + R_i sin(atan(mu))", "derived",
     "the paper gives only its value (about 0.9 m, idler axle 0.74 m 'plus track slip'); quasi-static force "
     "and moment balance of the vehicle pivoting on its rearmost road wheel, traction mu times its load, "
     "the edge's friction mu; momentum and suspension left out, so a crossing at speed may exceed H1; above "
     "the bound only momentum and the pads' give can carry the idler"),
    ("Wall second-stage formula", "H = (l - (h_g + r) tan a) sin a + r (1 - cos a)", "reconstructed",
     "l: CoM to sprocket axle horizontally, h_g: CoM above the sprocket axle, r: sprocket radius (with a rear "
     "idler: its axle and pin-circle radius), a: trim angle; the paper's formula (22) is lost"),
    ("Driver at the power limit", "the speed controller keeps the left/right torque difference of its yaw "
     "and lane correction and lowers the common torque when the engine power is reached (steering "
     "priority): a power-limited run loses speed, not its line", "assumed",
     "runs above about 45 km/h on the roughest roads are power-limited (1.1 MW) and end 1-10 % below "
     "their target speed; the tables show the target speed"),
    ("Integration step and the seat indices", "velocity Verlet at h = 1/3000 s, the largest stable step of "
     "model 0.6.0 (1/2500 s is not); y1-y3 within 1 % and y4 within 2.1 % of their values at 1/6000 s",
     "numerical",
     "class C road, 30 km/h, model 0.6.0 (benchmarks/step_convergence.py, benchmarks/RESULTS.md); model 0.4.0, "
     "with the friction regularised at 0.1 m/s, moved 8 % and did not converge down to 1/12000 s"),
    ("Friction regularisation", "Coulomb friction of every contact linear below a slip of 0.5 m/s: a stand-in "
     "for the rubber pads' tangential compliance, which the contact law lacks; a longitudinal slip stiffness "
     "of about 15 times the load at 30 km/h, a tyre's order", "assumed",
     "set by the explicit step (at 0.1 m/s the pads' friction chattered at h = 1/3000 s); the seat indices "
     "depend on it: class C, 30 km/h, y1 0.46 m/s² at 0.5 m/s against 0.49-0.55 at 0.1 m/s (h = 1/3000 to "
     "1/12000 s, not converged)"),
    ("Sprocket and idler placement", "vehicle CoM -> idler axle 2.68 m (the paper's static trench width), "
     "-> sprocket axle 2.83 m: the front sets the static limit", "reconstructed",
     "the paper's 2.75 m trench fails at the front; the hull nose (assumed) decides the simulated trench "
     "and wall limits (model 0.3.0: 5 cm of glacis foot moved the trench limit from below 2.775 m to above "
     "2.95 m); model 0.4.0 at 6 km/h: trench [2.75, 2.78) m, wall [0.95, 1.00) m; model 0.6.0: trench "
     "[2.886, 2.905) m, the 1.0 m wall climbed; model 0.7.0: trench [2.868, 2.905) m, wall [0.987, 1.016) m; "
     "model 0.8.0: trench [2.868, 2.905) m, wall [1.016, 1.045) m. The trench's shift since 0.5.0 is the track's "
     "tension: 0.5.0 closed its chain unstretched (3.8-4.2 kN static), 0.6.0 stretches the pins to the tensioner's "
     "27-30 kN, the taut track holds the front wheels up and the idler meets the far wall above its edge; the 2.78 m "
     "trench flips between 8.7 and 14.4 kN (benchmarks/RESULTS.md, model 0.8.0)"),
    ("Hull contact", "the hull meets the ground and obstacles through 0.1 m spheres: along the belly in rows 0.1 m "
     "apart (0.45 m across), up the glacis every 0.1 m; steel on the ground, 5e7 N/m and a restitution of 0.3 each",
     "assumed", "with rows 0.5 m apart (model 0.6.1) an obstacle's edge passed between two; with closed rows the "
     "belly lands on a wall's top or edge wherever the wall stands: at 0.7-0.8 m walls y5 is then set by whether "
     "the belly or road wheel 1's bump stop catches the hull's front first (the 0.8 m wall at 14.4 km/h: about "
     "57 or 128-160 m/s² as the face moves by a quarter of a shoe pitch, benchmarks/RESULTS.md)"),
    ("Contact laws", "every pair F = k d^n (1 + alpha d'), clipped at zero (Hunt-Crossley: no pull at "
     "separation, and a coefficient of restitution e of an impact at speed v set by alpha v alone, whatever the "
     "mass it stops); alpha from each pair's e at 1 m/s (rubber pad and tyre 0.8 from the rubber's loss factor, "
     "steel pin/tooth 0.6, steel hull on concrete 0.3, elastomer bump stop 0.5); the rims Hertzian, n = 1.5, "
     "their tangent stiffness 3e6 N/m at a pad's static load; the pads' ground friction mu_s exp(-c v) with "
     "c = 0.02 s/m", "assumed",
     "the paper names a Hertz-type law with damping and a slip-dependent friction; e, c and the stiffnesses "
     "are assumed (vehicle file); a linear law damped against a pad's mass (model 0.5.0) returned hull-scale "
     "landings nearly elastically (the front idler at 0.87 over a 2.0 m trench; now 0.09, "
     "benchmarks/nose_landing.py)"),
    ("Idler crank and tensioner", "the idler on a 0.4 m crank at 45 deg, held by a hydraulic cylinder on a gas "
     "accumulator (100 mm bore, 0.1 L charged to 3.1 MPa: 2.7e6 N/m, 24.4 kN) with a 9.5 mm orifice (5.6e4 N s/m "
     "as the secant at 0.5 m/s); static track tension 32.8 kN in the design, its pins stretched to it while "
     "the vehicle settles", "assumed",
     "an idler arm with a hydraulic tensioner as in high-speed tracked vehicles (Wang et al. 2020, J. Vib. "
     "Control 26); the values are not the paper's vehicle's; the orifice is linearised and the relief valve "
     "of a real tensioner is not modelled; a vehicle file may put the idler on a carrier sliding along x "
     "instead (idler.mount: carrier, the M113's as Chrono models it)"),
    ("Sprocket teeth and the ground", "the sprocket's teeth touch the track's pins only; the sprocket meets "
     "the ground through the track wrapped round it (no tooth/ground contact, model 0.6.1)", "assumed",
     "the model's sphere teeth reach 5 cm beyond the shoes' ground face (the reference vehicle's to 0.379 m "
     "from the axle, its shoes' face 0.330 m), where a real tooth ends inside the track; with a tooth/ground "
     "contact (model 0.6.0) they struck through it: 0.7 MN at the 0.8 m wall, 0.51 MN on the M113's front "
     "sprocket over a 0.2 m half-round (y5 127.6 against 31.8 m/s² without it); the reference path "
     "(GeneralContact) keeps the contact"),
    ("Contact damping cap", "each pair's damping (Hunt-Crossley's alpha F) and its regularised friction "
     "(mu F / v_reg) stop growing at 0.5 m / h of the lightest body share they act on (a pad's 5.5 kg: "
     "8.3e3 N s/m at h = 1/3000 s), so that the explicit step holds them", "numerical",
     "the cap binds above about 22 kN on a pad (5 times its static load): in a strike that loads the pads "
     "beyond that (a wall's edge, the rear sprocket landing) the contacts dissipate less than their "
     "restitution says, and the cap halves with the step (h c / m < 2 is velocity Verlet's limit; at 1 each "
     "a pad squeezed between a rim and a wall's edge chattered at half the step rate); a fixed pair (the bump "
     "stops) is also held at 0.5 m_p / h of its bodies' free point mass m_p along its normal: the stop's damping "
     "reaches it 2.2 mm into the stop (the arm's 106 kg at the stop: 158 kN s/m), so a wheel's strike on its stop "
     "returns more than its restitution of 0.5 (at model 0.6.1 the stop went on and off at every step, up to "
     "7.5 MN, at the 0.8 m wall)"),
    ("Track pins and their pretension", "each pin a bushing between two points fixed in its shoes (stiff in "
     "translation and tilt, free or sprung about the pin); the static track tension is set by moving the two "
     "points apart by T / k along their shoes' chords while the vehicle settles; the sprocket hub seats the "
     "track where tooth roots would, with the wheels' friction unless the vehicle file gives its own "
     "(the M113: none, as Chrono's gear seats its pins)", "assumed",
     "model 0.7.0 held the stretch as the spring's offset in one shoe's frame, a force without its torque that "
     "took 24 kW from the M113's tracks at 3 m/s and about 5 kW from the reference vehicle's; with the wheels' "
     "0.4 on its hub the M113's shoes creeping on it took 67 kW at 7.7 m/s (benchmarks/RESULTS.md, model 0.8.0)"),
    ("Obstacle run outcome", "completed only when the rear of the track is past the obstacle's last edge "
     "and the vehicle moves; bounced or rolled back 1 m, or not across at twice the nominal driving time "
     "plus the stuck time: not passed", "assumed",
     "the rules of study/run/end_rules.py; the clock alone never completes an obstacle run"),
    ("Road run length needed", "7 s evaluated (8 s driven, from 1 s; the paper's study files): y1, y2 within "
     "1.5 % and y4 within 4 % of a 10 s window; the suspension travel y3 scatters by up to 15 % between windows",
     "numerical",
     "one class C run at 30 km/h evaluated on windows of 2-10 s (benchmarks/road_duration.py)"),
)


def passability_tables(data: StudyData) -> list[Table]:
    """Table 7 (vehicle dimensions), Table 8 (the inputs of the wall formula, as the paper's Table 8)
    and the passability results beside the paper's, or [] without passability.json."""
    p = data.passability
    if not p:
        return []
    tables = []
    vehicle = p.get("vehicle") or {}
    numeric = {k: v for k, v in vehicle.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}
    if numeric:
        cols = [text_column("dimension", "Dimension"), quantity_column("value", "Value"), text_column("unit", "Unit")]
        named = f" ({vehicle['name']})" if isinstance(vehicle.get("name"), str) else ""
        t7 = Table("table-7", "Table 7", f"Table 7. Key dimensions of the vehicle{named}",
                   "The vehicle dimensions the passability formulas use (passability.json), in the design static "
                   "position on level ground.", cols, study=data.name)
        for key, value in numeric.items():
            unit = unit_of(key)
            fmt = ",.0f" if unit == "kg" else ".3f" if unit == "m" else ".3g"
            t7.add_row([cell(label_of(key), cols[0]), Cell(value, format(value, fmt)), cell(unit or "—", cols[2])])
        tables.append(t7)
    t8 = wall_formula_table(data, numeric, p)
    if t8 is not None:
        tables.append(t8)
    results = passability_results_table(data, p)
    if results.rows:
        tables.append(results)
    return tables


def wall_formula_table(data: StudyData, dims: dict, p: dict) -> Table | None:
    """Table 8 as in the paper: the parameters of the wall's second-stage formula and its result; the rear
    wheel of the track is the sprocket, or the idler of a vehicle with a front sprocket."""
    rear = "idler" if (p.get("vehicle") or {}).get("front_wheel") == "sprocket" else "sprocket"
    radius_key, radius_label = (("idler_pin_radius_m", "Idler radius (pin circle)") if rear == "idler"
                                else ("sprocket_pitch_radius_m", "Sprocket radius (pitch circle)"))
    needed = ("com_height_m", f"{rear}_axle_height_m", f"com_to_{rear}_m", radius_key)
    if not all(k in dims for k in needed):
        return None
    cols = [text_column("symbol", "Symbol"), text_column("quantity", "Quantity"), text_column("unit", "Unit"),
            Column("this_model", "This model", "", ".4g", "General"), Column("paper", "Paper", "", ".4g", "General")]
    t8 = Table("table-8", "Table 8", "Table 8. Parameters of the wall formula (second climbing stage)",
               f"The inputs of {FORMULA_22}, from the vehicle's dimensions (Table 7). The paper's values of h_g, l and "
               "r are lost with its Table 8; only the trim angle and the result survive in its text.", cols,
               study=data.name)
    stage2 = (p.get("wall") or {}).get("stage2_m")
    for symbol, label, unit, value, paper in (
            ("h_g", f"Height of the CoM above the {rear} axle", "m", dims["com_height_m"] - dims[f"{rear}_axle_height_m"],
             None),
            ("l", f"CoM to {rear} axle, horizontal (vehicle on flat ground)", "m", dims[f"com_to_{rear}_m"], None),
            ("r", radius_label, "m", dims[radius_key], None),
            ("h", "Height of the CoM above the ground (vehicle level)", "m", dims["com_height_m"], None),
            ("a", "Trim angle", "°", 30.0, 30.0),
            ("H", "Highest wall of the second stage", "m", stage2, 1.09)):
        t8.add_row([cell(symbol, cols[0]), cell(label, cols[1]), cell(unit, cols[2]), cell(value, cols[3]),
                    cell(paper, cols[4]) if paper is not None else Cell(None, "— (lost)")])
    return t8


def passability_results_table(data: StudyData, p: dict) -> Table:
    """Trench widths and wall heights by formula and by simulation beside the paper's values."""
    cols = [text_column("quantity", "Quantity"), quantity_column("value_m", "This model"),
            quantity_column("paper_m", "Paper"), quantity_column("difference_m", "Difference (this − paper)")]
    table = Table("passability-results", "Passability", "Geometric passability: largest trench width and wall height",
                  "Trench width by the static method and Kuhner's formula, wall height by the first and second "
                  "climbing stages, and the limits found by simulation at 6 km/h, beside the paper's values.",
                  cols, study=data.name)
    for group in ("trench", "wall"):
        values = dict(p.get(group) or {})
        verification = values.pop("verification", None)  # passability --verify: the bracket and its runs
        if isinstance(verification, dict):
            values["failed_m"] = verification.get("failed_m")
            runs = ", ".join(f"{size:.3f} m {'passes' if ok else 'fails'}" for size, ok in verification.get("runs", []))
            table.footnotes.append((f"{group} search", f"{verification.get('status', '')}: {runs}"))
        for key, value in values.items():
            label = PASSABILITY_LABELS.get((group, key), f"{group}: {label_of(key)}")
            paper = PAPER_PASSABILITY.get((group, key))
            shown = cell(value, cols[1]) if value is not None else Cell(None, "— (not simulated)")
            diff = value - paper if isinstance(value, (int, float)) and paper is not None else None
            table.add_row([cell(label, cols[0]), shown, cell(paper, cols[2]), cell(diff, cols[3])])
    table.footnotes += [(name, str(text)) for name, text in (p.get("formulas") or {}).items()]
    return table


def verification_tables(data: StudyData) -> list[Table]:
    """Tables 11 (road RMS), 12 (road dominant frequencies), 13 (obstacle platform), and the indices
    of the measured and simulated records, or [] without verification.json."""
    cases = [c for c in data.verification or [] if isinstance(c, dict)]
    if not cases:
        return []
    obstacle = [c for c in cases if _is_obstacle(c)]
    road = [c for c in cases if not _is_obstacle(c)]
    tables = []
    if road:
        tables.append(_verification_table(data, road, "11", "RMS acceleration, uneven road", ("rms",)))
        tables.append(_verification_table(data, road, "12", "dominant vibration frequency, uneven road", ("hz",)))
    if obstacle:
        tables.append(_verification_table(data, obstacle, "13", "RMS acceleration and dominant frequency, "
                                          "obstacle platform", ("rms", "hz")))
    indices = _indices_table(data, cases)
    if indices is not None:
        tables.append(indices)
    return tables


def _is_obstacle(case: dict) -> bool:
    return case.get("kind") == "obstacle" or case.get("terrain") in OBSTACLE_TERRAINS


def _verification_table(data: StudyData, cases: list[dict], number: str, what: str, parts: tuple) -> Table:
    cols = [text_column("case", "Case"), text_column("channel", "Channel"), text_column("unit", "Unit")]
    specs = {"rms": ("rms", "RMS", "sim_rms", "meas_rms"),
             "hz": ("dominant_hz", "dominant frequency", "sim_dominant_hz", "meas_dominant_hz")}
    for part in parts:
        key, label, _, _ = specs[part]
        cols += [quantity_column(f"sim_{key}", f"Simulated {label}"),
                 quantity_column(f"meas_{key}", f"Measured {label}"),
                 Column(f"diff_{key}_pct", f"Difference {label}", "%", ".1f", "0.0")]
        if part == "rms":
            for c in cols[-3:-1]:
                c.fmt, c.excel_format = ".3f", "0.000"
    measured = any(ch.get("meas_rms") is not None or ch.get("meas_dominant_hz") is not None
                   for c in cases for ch in c["channels"].values() if isinstance(ch, dict))
    table = Table(f"table-{number}", f"Table {number}", f"Table {number}. Model verification: {what}",
                  "Simulated and measured values at the driver's seat, difference = (simulated - measured) / "
                  "measured." + ("" if measured else f" For every case {NO_MEASUREMENT}."), cols, study=data.name)
    for case in cases:
        for channel, ch in case["channels"].items():
            ch = ch if isinstance(ch, dict) else {}
            row = [cell(str(case.get("case", "")), cols[0]), cell(CHANNEL_LABELS.get(channel, channel), cols[1]),
                   cell(unit_of(channel) or "—", cols[2])]
            for part in parts:
                _, _, sim_key, meas_key = specs[part]
                sim, meas = ch.get(sim_key), ch.get(meas_key)
                i = len(row)
                mark = "n" if meas is None else ""
                row += [cell(sim, cols[i]), cell(meas, cols[i + 1], mark=mark, css="missing" if mark else ""),
                        cell(_difference_pct(sim, meas), cols[i + 2])]
            table.add_row(row)
    if any(c.mark == "n" for row in table.rows for c in row):
        table.footnotes.append(("n", NO_MEASUREMENT))
    return table


def _indices_table(data: StudyData, cases: list[dict]) -> Table | None:
    with_indices = [c for c in cases if isinstance(c.get("indices"), dict) and c["indices"]]
    if not with_indices:
        return None
    cols = [text_column("case", "Case"), text_column("index", "Index"), text_column("unit", "Unit"),
            quantity_column("sim", "Simulated"), quantity_column("meas", "Measured"),
            Column("diff_pct", "Difference", "%", ".1f", "0.0")]
    table = Table("verification-indices", "Verification indices", "Ride and shock indices, simulated and measured",
                  "The indices of run-study compare: weighted RMS per axis (Wd on x and y, Wk on z), total value, "
                  "absorbed power and 30 Hz shock peak of the measured record and of the matching simulation.",
                  cols, study=data.name)
    for case in with_indices:
        for name, pair in case["indices"].items():
            pair = pair if isinstance(pair, dict) else {}
            sim, meas = pair.get("sim"), pair.get("meas")
            table.add_row([cell(str(case.get("case", "")), cols[0]), cell(label_of(name), cols[1]),
                           cell(unit_of(name) or "—", cols[2]), cell(sim, cols[3]),
                           cell(meas, cols[4], mark="n" if meas is None else "", css="missing" if meas is None else ""),
                           cell(_difference_pct(sim, meas), cols[5])])
    if any(c.mark == "n" for row in table.rows for c in row):
        table.footnotes.append(("n", NO_MEASUREMENT))
    return table


def _difference_pct(sim, meas) -> float | None:
    if not isinstance(sim, (int, float)) or not isinstance(meas, (int, float)) or meas == 0:
        return None
    return 100.0 * (sim - meas) / meas


def runs_table(data: StudyData) -> Table:
    """Every run of the study: outcome, reason, wall time, real-time factor and its cache key."""
    cols = [text_column("set", "Set"), point_column(),
            *(variable_column(data, v) for v in data.variables), text_column("outcome", "Outcome"),
            text_column("reason", "Reason"), quantity_column("wall_time_s", "Wall time"),
            quantity_column("real_time_factor", "Real-time factor"), text_column("run_key", "Run key (scenario hash)")]
    cols[-2].fmt, cols[-2].excel_format = ".3g", "0.000"
    table = Table("runs", "Runs", f"Runs of {data.name}",
                  "Every training and test run with its outcome, wall time and run key (the SHA-256 of the run's "
                  "canonical scenario and the model version, the name of its folder runs/<key>/). Runs that did "
                  "not complete are highlighted.", cols, study=data.name, collapsed=True)
    for which, runs in (("training", data.train), ("test", data.test)):
        for run in runs:
            summary = data.summaries.get(run.run_key, {})
            css = "" if run.completed else f"run-{run.outcome}"
            table.add_row([cell(which, cols[0]), point_cell(run),
                           *(cell(run.values.get(v), cols[2 + i]) for i, v in enumerate(data.variables)),
                           cell(run.outcome, cols[-5], css=css), cell(run.reason or None, cols[-4]),
                           cell(run.values.get("wall_time_s"), cols[-3]),
                           cell(_number(summary.get("real_time_factor")), cols[-2]),
                           cell(run.run_key or None, cols[-1])], css)
    return table


def model_summary_table(data: StudyData) -> Table | None:
    """Model size and speed from the runs' summary.json files, each a number with its unit, or None
    when none was found."""
    summaries = list(data.summaries.values())
    if not summaries:
        return None
    cols = [text_column("quantity", "Quantity"), Column("value", "This model", "", ".4g", "General"),
            text_column("unit", "Unit"), text_column("paper", "Paper")]
    table = Table("model-summary", "Model summary", f"Model summary, {data.name}",
                  f"Model size and speed from the summary.json of {len(summaries)} run(s); wall times from "
                  "table.csv and test.csv.", cols, study=data.name)
    rows: list[tuple] = []
    for key, label in (("bodies", "Rigid bodies"), ("coordinates", "Coordinates")):
        values = sorted({s[key] for s in summaries if _number(s.get(key)) is not None})
        rows += [(label if len(values) == 1 else f"{label} (one of {len(values)} models)", v, "", PAPER_MODEL[key])
                 for v in values]
    rtf = [v for v in (_number(s.get("real_time_factor")) for s in summaries) if v is not None]
    if rtf:
        rows += [("Real-time factor (simulated time / wall time), median", statistics.median(rtf), "", None),
                 ("Real-time factor, lowest", min(rtf), "", None), ("Real-time factor, highest", max(rtf), "", None)]
    walls = [r.values.get("wall_time_s") for r in [*data.train, *data.test] if r.values.get("wall_time_s") is not None]
    if walls:
        rows.append(("Total wall time of the runs", round(sum(walls), 1), "s", None))
    for label, value, unit, paper in rows:
        table.add_row([cell(label, cols[0]), Cell(value, format(value, ".4g")), cell(unit or "—", cols[2]),
                       cell(paper, cols[3])])
    return table if table.rows else None


def assumptions_table(studies: list[StudyData]) -> Table:
    """Every reconstructed formula and assumed value: the built-in ones, the relative-RMSE choice
    of each study, and each study's assumptions.json."""
    cols = [text_column("name", "Name"), text_column("value", "Value"), text_column("source", "Source"),
            text_column("note", "Note"), text_column("from", "Listed by")]
    table = Table("assumptions", "Assumptions", "Assumptions and reconstructed formulas",
                  "Source: paper (stated in the paper), derived (computed from stated values), assumed (a choice "
                  "made here), reconstructed (a lost formula rebuilt from the paper's numbers).", cols)
    entries = [(*a, "workbench") for a in BUILT_IN_ASSUMPTIONS]
    for data in studies:
        entries.append(_runs_assumption(data))
        if data.fit:
            entries.append(("Relative RMSE formula", rel_rmse_formula(data), "assumed",
                            "the paper's formula is lost; named options: rmse_over_mean = RMSE / mean(y), "
                            "mean_relative = sqrt(mean(((y - yhat) / y)²))", data.name))
        for item in data.assumptions or []:
            entries.append((str(item.get("name", "")), readable(item.get("value")), str(item.get("source", "")),
                            str(item.get("note", "")), data.name))
    seen = set()
    for entry in entries:
        if entry[:4] in seen:
            continue
        seen.add(entry[:4])
        table.add_row([cell(v or None, c) for v, c in zip(entry, cols)])
    return table


def _runs_assumption(data: StudyData) -> tuple:
    """The runs of this study as simulated (from their scenario.json), as an assumptions entry."""
    from study.report.fidelity import study_fidelity, values_text

    f = study_fidelity(data)
    start = f"{f.evaluation_start_s:g} s" if f.evaluation_start_s is not None else "not recorded"
    text = (f"{values_text(f.driven_s, unit='s')} driven after {values_text(f.settle_s, unit='s')} of settling, indices "
            f"from {start}; step {values_text(f.step_s, 1e3, '.4g', 'ms')} ({values_text(f.integrators)}), swing-arm "
            f"tilt inertia scale {values_text(f.arm_inertia_scale)}"
            + (f"; {len(f.road_seeds)} road profile seed(s)" if f.road_seeds else ""))
    reasons = f.smoke_reasons()
    return ("Runs of this study", text, "this study",
            "smoke test: " + "; ".join(reasons) if reasons else "full-length runs at the tested step", data.name)


#: study.json fields the provenance table names, in its order after the fixed rows, with their labels.
PROVENANCE_LABELS = {
    "description": "Description", "base": "Base run file (as the study file names it)", "base_file": "Base run file",
    "base_sha256": "Base run file SHA-256", "seeds": "Seeds", "test_points": "Test points (study file)",
    "evaluation": "Evaluation of the indices", "executor": "Executor", "command": "Command", "status": "Status",
    "finished": "Finished", "wall_time_s": "Wall time of the study [s]", "runs": "Runs",
    "tables": "Tables", "platform": "Platform", "processor": "Processor",
}


def provenance_table(data: StudyData, generated: str, workbench_version: str) -> Table:
    """Where the study's numbers come from: study file and hash, model and package versions, dates,
    input file hashes, run counts; every other study.json field too, each labelled and written out
    in words (a number stays a number)."""
    cols = [text_column("item", "Item"), Column("value", "Value", "", "", "General")]
    table = Table("provenance", "Provenance", f"Provenance of {data.name}",
                  "Versions, dates and SHA-256 hashes of the study's inputs; the run keys are in the runs table.",
                  cols, study=data.name)
    meta = data.meta
    rows = [("Study", data.name), ("Study type", data.study_type), ("Folder", str(data.directory)),
            ("Study file", meta.get("study_file")), ("Study file SHA-256", meta.get("study_sha256")),
            ("Created", meta.get("created")), ("Model version", meta.get("model_version")),
            ("Report generated", generated), ("Report written by", f"tracked-ride-workbench {workbench_version}"),
            ("Design", readable(meta["design"]) if "design" in meta else None),
            ("Variables", "; ".join(_variable_text(v) for v in meta["variables"])),
            ("Surrogates", ", ".join(map(str, meta.get("surrogates") or [])) or None)]
    counts = {o: sum(r.outcome == o for r in data.train) for o in ("completed", "failed", "not_passed")}
    rows.append(("Training runs", f"{len(data.train)} ({', '.join(f'{n} {o}' for o, n in counts.items())})"))
    rows.append(("Test runs", len(data.test)))
    rows += [(label, meta[key]) for key, label in PROVENANCE_LABELS.items() if meta.get(key) is not None]
    rows += [(f"Package {name}", version) for name, version in sorted((meta.get("package_versions") or {}).items())]
    rows += [(f"SHA-256 of {name}", digest) for name, digest in data.file_hashes.items()]
    known = {"name", "study_type", "variables", "responses", "design", "thresholds", "surrogates",
             "package_versions", "model_version", "created", "study_file", "study_sha256", "report", *PROVENANCE_LABELS}
    rows += [(key.replace("_", " ").capitalize(), value) for key, value in meta.items()
             if key not in known and value is not None]
    for item, value in rows:
        shown = value if _number(value) is not None else (readable(value) if value is not None else None)
        table.add_row([cell(item, cols[0]), Cell(shown, "—" if shown is None else format(shown, ",.6g")
                                                  if _number(shown) is not None else str(shown))])
    return table


def readable(value) -> str:
    """A study.json value in words: a mapping as ``key value unit, ...`` (empty entries left out, the
    unit from the key's suffix: ``start_s`` -> ``start 0 s``), a list comma-separated, a command
    line as typed, a number as printed."""
    if isinstance(value, dict):
        return ", ".join(" ".join(filter(None, [label_of(str(k)), readable(v), unit_of(str(k))]))
                         for k, v in value.items() if v is not None)
    if isinstance(value, (list, tuple)):
        return " ".join(map(readable, value)) if all(isinstance(v, str) for v in value) else \
            ", ".join(map(readable, value))
    if isinstance(value, bool):
        return "yes" if value else "no"
    if _number(value) is not None:
        return format(value, "g")
    return str(value)


def _variable_text(var: dict) -> str:
    levels = f", {var['levels']} levels" if var.get("levels") else ""
    return f"{var.get('name')} = {var.get('path', '?')} in [{var.get('min', '?')}, {var.get('max', '?')}]{levels}"


def _number(value) -> float | None:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None

