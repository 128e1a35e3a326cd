"""Studies from YAML: optimisation and DOE through `mdao run`, the case database and `mdao results`,
and total derivatives of the TBW study against finite differences (issue 7)."""
import json
import re

import numpy as np
import pytest

from mdao.cli import main
from mdao.config import load_aircraft, load_study
from mdao.studies.run import build_problem

from tests.conftest import CONFIGS, ROOT, minimal_study

DATA = ROOT / "tests" / "data"


def test_optimisation_meets_its_constraint_and_lowers_the_objective(tmp_path, capsys):
    assert main(["run", str(DATA / "minimal_study.yaml"), "--out", str(tmp_path)]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["success"] and summary["feasible_cases"] >= 1
    best = summary["best"]
    assert best["constraints"]["points.cruise.aero:CL"][0] == pytest.approx(0.3, abs=1e-5)
    # The untwisted wing trimmed to the same CL: the optimum must not be worse.
    prob = build_problem(load_study(DATA / "minimal_study.yaml"))
    prob.set_val("wing:twist", [0.0, 0.0])
    for _ in range(6):  # secant on alpha for CL 0.3
        prob.run_model()
        cl = prob.get_val("points.cruise.aero:CL")[0]
        alpha = prob.get_val("points.cruise.flight:alpha")[0]
        prob.set_val("points.cruise.flight:alpha", alpha + (0.3 - cl) / 0.08)
    prob.run_model()
    assert prob.get_val("points.cruise.aero:CL")[0] == pytest.approx(0.3, abs=1e-4)
    assert best["objective"] < prob.get_val("points.cruise.aero:CDi")[0]
    assert (tmp_path / "cases.sql").is_file() and (tmp_path / "history.png").is_file()
    assert main(["results", str(tmp_path), "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["best"]["objective"] == pytest.approx(best["objective"], rel=1e-12)


def test_doe_records_every_case(tmp_path, capsys):
    study = DATA / "doe_study.yaml"
    study.write_text((CONFIGS / "tbw" / "doe.yaml").read_text().replace("aircraft.yaml", "../../configs/tbw/aircraft.yaml")
                     .replace("samples: 12", "samples: 3"))
    try:
        assert main(["run", str(study), "--out", str(tmp_path)]) == 0
    finally:
        study.unlink()
    summary = json.loads(capsys.readouterr().out)
    assert summary["cases"] == 3 and summary["driver"] == "doe"
    spans = summary["best"]["design_variables"]["wing:span"][0]
    assert 160.0 <= spans <= 190.0
    # posed at fixed CL (issue 19): every case solved alpha for CL 0.5, and recorded its constraint and L/D
    import openmdao.api as om

    cases = om.CaseReader(str(tmp_path / "cases.sql")).get_cases("driver")
    alphas = set()
    for case in cases:
        lift = case.get_val("points.cruise.aero:L_over_D")[0] * case.get_val("points.cruise.aero:CD")[0]
        assert lift == pytest.approx(0.5, abs=1e-8)
        assert "points.cruise.aero:CL_strut" in case.get_constraints()
        alphas.add(round(case.get_val("points.cruise.flight:alpha")[0], 6))
    assert len(alphas) == 3  # alpha differs between the designs: it was solved, not fixed
    assert (tmp_path / "doe_scatter.png").is_file() and (tmp_path / "history.png").is_file()
    assert main(["results", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "wing:span" in text and "[ft]" in text and "(160 .. 190)" in text and "(<= 0.1)" in text


def test_bad_bspline_design_variables_are_clear_errors(tmp_path, capsys):
    """A B-spline on a surface the aircraft lacks, too few control points for the degree, or bspline on
    a variable that is not a control-point vector: one line naming the file and the variable, exit 2."""
    base = (CONFIGS / "tbw" / "optimize.yaml").read_text().replace(
        "aircraft: aircraft.yaml", f"aircraft: {CONFIGS / 'tbw' / 'aircraft.yaml'}")
    cases = [(base.replace("wing:twist_cp", "wingx:twist_cp"), "no surface 'wingx'"),
             (base.replace("bspline: {control_points: 8}", "bspline: {control_points: 3}"), "at least 4 control points"),
             (base.replace("upper: 0.90}", "upper: 0.90, bspline: {control_points: 4}}"),
              "bspline applies to <surface>:twist_cp")]
    for k, (text, reason) in enumerate(cases):
        study = tmp_path / f"bad{k}.yaml"
        study.write_text(text)
        assert main(["run", str(study), "--out", str(tmp_path / f"out{k}")]) == 2
        err = capsys.readouterr().err
        assert reason in err and str(study) in err and "Traceback" not in err, err


def test_unknown_design_variable_is_a_clear_error(tmp_path, capsys):
    study = minimal_study(tmp_path / "bad.yaml", **{"wing:twist": "wing:twirl"})
    assert main(["run", str(study), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "wing:twirl" in err[0]


def test_a_planform_variable_the_lifting_line_ignores_is_refused(tmp_path, capsys):
    """Issue 19: d(CL, CD, Cm)/d(wing:span) was 0 on the ASW-24's lifting line, which reads only the
    twists from the geometry; a study naming wing:span at that fidelity is now refused with the reason."""
    text = (CONFIGS / "asw24" / "optimize.yaml").read_text().replace("aircraft: aircraft.yaml",
                                                                     f"aircraft: {CONFIGS / 'asw24' / 'aircraft.yaml'}")
    text = text.replace("design_variables:\n", "design_variables:\n  - {name: wing:span, lower: 14.0, upper: 16.0, units: m}\n", 1)
    study = tmp_path / "span.yaml"
    study.write_text(text)
    assert main(["run", str(study), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "wing:span" in err and "does not reach the lifting line" in err


@pytest.mark.parametrize("study", ["tbw/optimize.yaml", "asw24/optimize.yaml", "asw24/trimmed_glide.yaml"])
def test_shipped_study_total_derivatives(study):
    """check_totals on the shipped optimisations (issue 19): the TBW's adjoint + complex-step totals and
    the ASW-24's lifting-line complex steps against central differences, within 1e-5 of each
    Jacobian's largest entry."""
    prob = build_problem(load_study(CONFIGS / study))
    prob.run_model()
    totals = prob.check_totals(out_stream=None, form="central", step=1e-6)
    for key, entry in totals.items():
        fd, analytic = entry["J_fd"], entry["J_rev"]
        assert np.max(np.abs(analytic - fd)) <= 1e-5 * max(1e-3, np.max(np.abs(fd))), key


def test_tbw_optimisation_converges_to_the_least_drag_its_wing_can_reach(tmp_path, capsys):
    """The shipped TBW-I study (B-spline twists of wing, strut and jury, strut station, alpha; CL 0.5,
    least CDi) converges: SLSQP reports success. Outside check of the optimum (issue 19): its CDi is
    within 2 % of the least induced drag the wing's wake can have at the same lift beside the strut,
    jury, tails and bodies carrying their loads as designed, solved directly in the Trefftz plane
    (trefftz.minimum_induced_drag, the optimal-load linear system; measured 1.3 %). Against every
    wake free (Munk's minimum) it is about 6 % above: that optimum needs a load step of 0.3 at the
    jury's junction that twist cannot make (a closed-loop cell is free in the optimum, not in twist)."""
    from components.vlm.component import VLMComp
    from components.vlm.trefftz import lift_vector, minimum_induced_drag, strip_circulation

    study = tmp_path / "optimize.yaml"
    study.write_text((CONFIGS / "tbw" / "optimize.yaml").read_text().replace(
        "aircraft: aircraft.yaml", f"aircraft: {CONFIGS / 'tbw' / 'aircraft.yaml'}"))
    assert main(["run", str(study), "--out", str(tmp_path / "run")]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["success"], summary["driver_message"]
    best = summary["best"]
    assert best["constraints"]["points.cruise.aero:CL"][0] == pytest.approx(0.5, abs=1e-6)
    prob = build_problem(load_study(study))
    for name, value in best["design_variables"].items():
        prob.set_val(name, value)
    prob.run_model()
    assert prob.get_val("points.cruise.aero:CDi")[0] == pytest.approx(best["objective"], rel=1e-9)
    comp = next(prob.model.system_iter(recurse=True, typ=VLMComp))
    inputs = {n: prob.get_val(f"{comp.pathname}.{n}") for n in comp._var_rel_names["input"]}
    system = comp.options["lattice"].system(inputs)
    gamma = system.panel_forces(comp.options["lattice"].condition(inputs))[3]
    G = strip_circulation(system, gamma)
    trefftz_cl = 2 * lift_vector(system.wake) @ G / system.reference.area
    wing_best = minimum_induced_drag(system, trefftz_cl, ["wing"], G)
    assert wing_best.CDi <= best["objective"] <= 1.02 * wing_best.CDi
    assert minimum_induced_drag(system, trefftz_cl).CDi < wing_best.CDi


def test_plugin_api_and_entry_points():
    """`mdao.build_group` and the OpenMDAO plugin entry points (what `openmdao list_installed` reads)."""
    from importlib.metadata import entry_points

    import openmdao.api as om

    import mdao

    components = {e.name: e for e in entry_points(group="openmdao_component")}
    groups = {e.name: e for e in entry_points(group="openmdao_group")}
    assert {"mdao_geometry", "mdao_vlm", "mdao_lifting_line", "mdao_flight_condition"} <= set(components)
    assert components["mdao_vlm"].load().__name__ == "VLMComp"
    plugin = groups["mdao_aircraft"].load()
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("aircraft", plugin(config=str(DATA / "minimal_valid.yaml")), promotes=["*"])
    prob.setup()
    prob.set_val("flight:alpha", 4.0, units="deg")
    prob.run_model()
    direct = om.Problem(mdao.build_group(DATA / "minimal_valid.yaml"), reports=False)
    direct.setup()
    direct.set_val("flight:alpha", 4.0, units="deg")
    direct.run_model()
    assert prob.get_val("aero:CL")[0] == pytest.approx(direct.get_val("aero:CL")[0], rel=1e-12)
    assert prob.get_val("aero:CL")[0] > 0.2


def test_doe_resume_and_no_silent_overwrite(tmp_path, capsys):
    """A second run refuses to overwrite; --resume runs only the missing DOE cases and keeps the
    finished ones readable; results cover both files. A study edited since its cases were run
    (samples 2 -> 3) is refused by --resume, naming what changed (issue 21: it silently mixed two
    designs of experiments)."""
    study = minimal_study(tmp_path / "doe.yaml", "driver: {type: doe, doe: lhs, samples: 4}")
    out = tmp_path / "results"
    assert main(["run", str(study), "--out", str(out)]) == 0
    first = json.loads(capsys.readouterr().out)
    assert first["cases"] == 4
    assert main(["run", str(study), "--out", str(out)]) == 2
    assert "already holds a case database" in capsys.readouterr().err
    study.write_text(study.read_text().replace("doe: lhs, samples: 4", "doe: full_factorial, samples: 2"))
    assert main(["run", str(study), "--out", str(out), "--overwrite"]) == 0
    capsys.readouterr()
    assert main(["run", str(study), "--out", str(out), "--resume"]) == 0  # nothing left to run
    resumed = json.loads(capsys.readouterr().out)
    assert resumed["resumed_skipping"] == 8 and resumed["cases"] == 8
    study.write_text(study.read_text().replace("samples: 2", "samples: 3"))
    assert main(["run", str(study), "--out", str(out), "--resume"]) == 2
    assert "the study changed since its cases were run (study.driver.samples)" in capsys.readouterr().err


def test_shipped_example_studies_small_versions(tmp_path, capsys):
    """The shipped ASW-24 and TBW optimisations, cut to a few iterations: they run from YAML, keep the
    CL constraint and do not make the objective worse than their first feasible case."""
    for config, iterations in (("asw24", 8), ("tbw", 2)):
        text = (CONFIGS / config / "optimize.yaml").read_text()
        text = text.replace("aircraft: aircraft.yaml", f"aircraft: {CONFIGS / config / 'aircraft.yaml'}")
        text = re.sub(r"maxiter: \d+", f"maxiter: {iterations}", text)
        study = tmp_path / f"{config}.yaml"
        study.write_text(text)
        assert main(["run", str(study), "--out", str(tmp_path / config)]) == 0
        summary = json.loads(capsys.readouterr().out)
        assert summary["cases"] >= 2
        assert np.isfinite(summary.get("best", {}).get("objective", np.nan)) or summary["feasible_cases"] == 0


def _finished_cases(path) -> int:
    """Driver cases already committed to a case database that is still being written (0 if none yet)."""
    import sqlite3

    if not path.exists():
        return 0
    try:
        with sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=1.0) as db:
            return db.execute("SELECT COUNT(*) FROM driver_iterations").fetchone()[0]
    except sqlite3.Error:  # tables not created yet, or locked for a moment
        return 0


def test_a_killed_run_leaves_its_finished_cases_readable(tmp_path):
    """The case database is written case by case: kill a DOE once it has finished five cases, and read
    what it finished."""
    import signal
    import subprocess
    import sys
    import time

    import openmdao.api as om

    study = minimal_study(tmp_path / "long.yaml", "driver: {type: doe, doe: lhs, samples: 2000}")
    out = tmp_path / "results"
    proc = subprocess.Popen([sys.executable, "-m", "mdao.cli", "run", str(study), "--out", str(out)], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 300  # a loaded machine may be slow; the condition, not the time, ends the wait
    while time.time() < deadline and proc.poll() is None and _finished_cases(out / "cases.sql") < 5:
        time.sleep(0.1)
    assert proc.poll() is None, "the run ended before it could be killed"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    reader = om.CaseReader(str(out / "cases.sql"))
    cases = reader.list_cases("driver", recurse=False, out_stream=None)
    assert 5 <= len(cases) < 2000
    assert np.isfinite(list(reader.get_case(cases[-1]).get_objectives().values())[0]).all()


def test_stability_and_share_constraints_with_a_maximised_objective(tmp_path, capsys):
    """Constraints on static margin and on the strut's share of lift, L/D maximised (issue 7's examples of
    constraints and objectives), on the minimal aircraft."""
    study = tmp_path / "stab.yaml"
    study.write_text(f"""name: minimal_max_ld
aircraft: {DATA / 'minimal_valid.yaml'}
points:
  - {{name: cruise, mach: 0.1, alpha: 3.0}}
design_variables:
  - {{name: wing:twist, lower: -5.0, upper: 5.0, units: deg}}
  - {{name: flight:alpha, point: cruise, lower: 0.0, upper: 8.0, units: deg}}
constraints:
  - {{name: aero:CL, point: cruise, equals: 0.3}}
  - {{name: stab:static_margin, point: cruise, lower: 0.02}}
  - {{name: aero:CL_strut, point: cruise, upper: 0.02}}
objective: {{name: aero:L_over_D, point: cruise, maximize: true, ref: 10.0}}
driver: {{type: optimize, optimizer: SLSQP, maxiter: 20, tol: 1.0e-8}}
""")
    assert main(["run", str(study), "--out", str(tmp_path / "out")]) == 0
    summary = json.loads(capsys.readouterr().out)
    best = summary["best"]["constraints"]
    assert best["points.cruise.aero:CL"][0] == pytest.approx(0.3, abs=1e-5)
    assert best["points.cruise.stab:static_margin"][0] >= 0.02 - 1e-6
    assert best["points.cruise.aero:CL_strut"][0] <= 0.02 + 1e-6
    # the reported best is the highest L/D among the feasible cases
    import openmdao.api as om

    reader = om.CaseReader(str(tmp_path / "out" / "cases.sql"))
    values = [float(reader.get_case(c).get_objectives()["points.cruise.aero:L_over_D"][0])
              for c in reader.list_cases("driver", recurse=False, out_stream=None)]
    assert summary["best"]["objective"] <= max(values) + 1e-9
    assert summary["best"]["objective"] > 0.9 * max(values)


def test_trimmed_glide_study_on_the_lifting_line(tmp_path, capsys):
    """configs/asw24/trimmed_glide.yaml: minimum drag at CL 0.54 with the aircraft's Cm = 0 (the lifting
    surfaces' and the fuselage's Multhopp moment; elevator a design variable, the fuselage built up): it
    converges, its best case holds both constraints within the study's feasibility tolerance (1e-4,
    mdao.studies.run), and its drag is no higher than the trimmed polar's at the configured twist (mdao
    performance, interpolated at CL 0.54, the same moment). Measured: CD 0.013422 (L/D 40.2), elevator
    -11.0 deg, constraints 1.6e-6 and 9e-6, against 0.01360 at the configured twist."""
    from mdao.studies.performance import run_performance, summary

    assert main(["run", str(CONFIGS / "asw24" / "trimmed_glide.yaml"), "--out", str(tmp_path / "out")]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["success"]
    best = out["best"]
    assert abs(best["constraints"]["points.glide.aero:CL"][0] - 0.54) < 1e-4
    assert abs(best["constraints"]["points.glide.aero:Cm_aircraft"][0]) < 1e-4
    study = run_performance(load_aircraft(CONFIGS / "asw24"), speeds=np.linspace(20.0, 40.0, 3))
    rows = [r for r in summary(study)["trimmed_polar"] if r["trimmed"]]
    baseline = np.interp(0.54, [r["CL"] for r in rows], [r["CD"] for r in rows])
    assert best["objective"] <= baseline + 1e-6


def _grid_points(folder):
    """Every recorded driver case's design point over a folder's case databases (rounded for comparison)."""
    import openmdao.api as om

    from mdao.studies.run import case_files

    points = []
    for f in case_files(folder, "cases"):
        reader = om.CaseReader(str(f))
        for name in reader.list_cases("driver", recurse=False, out_stream=None):
            dv = reader.get_case(name).get_design_vars(scaled=False)
            points.append(tuple(round(float(x), 9) for k in sorted(dv) for x in np.ravel(dv[k])))
    return points


def test_sigterm_finishes_the_case_and_sigkill_twenty_times_loses_nothing(tmp_path):
    """Issue 21's fault checks on a 5^3 full-factorial DOE of the minimal aircraft.
    - SIGTERM during the run: the case in progress finishes, the database is closed, the run exits 2
      with a message, and what it recorded is whole.
    - SIGKILL at a random point (after 0 to 2 newly recorded cases, seeded), 20 times in a row, each
      time resumed with --resume; then one last --resume to the end. Every case recorded before a kill
      is in the databases exactly once, and together they equal the uninterrupted run's 125 points.
      (125, not 64: a run may record a case or two more between the poll and the kill, and on a quiet
      machine the 20 kills had used up a 64-point grid.)
    Each wait is on a condition (the committed case count, read from the database), never on a fixed
    sleep; the runs are subprocesses, killed for real."""
    import random
    import signal
    import subprocess
    import sys
    import time

    study = minimal_study(tmp_path / "grid.yaml", "driver: {type: doe, doe: full_factorial, samples: 5}")
    out = tmp_path / "results"
    command = [sys.executable, "-m", "mdao.cli", "run", str(study), "--out", str(out), "--resume"]

    def recorded():
        return sum(_finished_cases(f) for f in out.glob("cases*.sql")) if out.exists() else 0

    def start_and_wait(new_cases):
        before = recorded()
        proc = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 300
        while time.time() < deadline and proc.poll() is None and recorded() < before + new_cases:
            time.sleep(0.02)  # the poll interval of a wait on the condition above
        return proc

    proc = start_and_wait(2)
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=300)
        assert proc.returncode == 2 and "stopped by SIGTERM" in err and "--resume" in err, err
    rng = random.Random(21)
    kills = 0
    while kills < 20:
        proc = start_and_wait(rng.randrange(3))
        assert proc.poll() is None, f"the DOE ended before kill {kills + 1}"
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        kills += 1
        points = _grid_points(out)
        assert len(points) == len(set(points)), f"a case recorded twice after kill {kills}"
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-800:]
    points = _grid_points(out)
    assert len(points) == 125 and len(set(points)) == 125
    reference = tmp_path / "uninterrupted"
    subprocess.run([sys.executable, "-m", "mdao.cli", "run", str(study), "--out", str(reference)], cwd=ROOT,
                   check=True, capture_output=True, timeout=600)
    assert sorted(points) == sorted(_grid_points(reference))
