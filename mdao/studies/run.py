"""Studies from YAML (`mdao run STUDY.yaml`): multipoint problems, optimisation and DOE drivers,
an SQLite case database in the results folder, a summary and a history plot.

Model layout: the geometry group is shared; each analysis point is a subgroup of `points` (an
OpenMDAO ParallelGroup, serial without MPI) holding that point's aero component, so its flight
inputs and aero outputs are addressed as `points.<point>.flight:alpha`, `points.<point>.aero:CL`;
study files name them by `name` plus `point`.
"""
from __future__ import annotations

import contextlib
import io
import json
import re
import time
import warnings
from pathlib import Path

import numpy as np
import openmdao.api as om
from openmdao.drivers.doe_generators import DOEGenerator

from ..config.loader import LoadedStudy
from ..config.schema import StabilityFidelity
from ..dsm import context_of, point_group, rows_for, with_fidelity, with_splines
from ..io.jsonout import dumps, nulls_for_non_finite, write_atomic

PER_POINT_PREFIXES = ("flight:", "aero:", "control:", "stab:")


class StudyError(ValueError):
    """A study that names something the model does not have."""


def _aircraft_for(loaded: LoadedStudy):
    ac = loaded.aircraft
    fidelity = loaded.study.fidelity or ac.config.fidelity
    study = loaded.study
    names = [d.name for d in study.design_variables] + [c.name for c in study.constraints]
    names += [study.objective.name] if study.objective else []
    if any(n.startswith("stab:") for n in names):  # the stability stage only when the study uses it
        fidelity = fidelity.model_copy(update={"stability": StabilityFidelity(method="derivatives")})
    return with_splines(with_fidelity(ac, fidelity), study_splines(study, ac.surfaces))


def study_splines(study, surfaces: dict) -> dict:
    """{surface: {"twist" | "chord": SplineSpec}} of the study's B-spline design variables."""
    from components.geometry.bspline import SplineSpec

    out: dict = {}
    for dv in study.design_variables:
        if dv.bspline is not None:
            surface, _, kind = dv.name.partition(":")
            if surface not in surfaces:
                raise StudyError(f"design variable '{dv.name}': the aircraft has no surface '{surface}' "
                                 f"({', '.join(surfaces)})")
            out.setdefault(surface, {})[kind.removesuffix("_cp")] = SplineSpec(dv.bspline.control_points,
                                                                               dv.bspline.degree)
    return out


def build_study_model(loaded: LoadedStudy) -> om.Group:
    """The geometry (aircraft level) and one point group per analysis point (dsm.point_group)."""
    ac = _aircraft_for(loaded)
    ctx = context_of(ac)
    rows = {r.name: r for r in rows_for(ctx)}
    if not rows["aero"].built:
        raise StudyError(f"aero fidelity '{rows['aero'].choice}' is not built")
    model = om.Group()
    model.add_subsystem("geometry", rows["geometry"].method.builder(ctx), promotes=["*"])
    shared = [f"{s}:{v}" for s in ac.surfaces for v in ("mesh", "incidence", "twist", "twist_cp")]  # -> every point
    points = om.ParallelGroup()
    for point in loaded.study.points:
        mach = ac.si.flight.mach if point.mach is None else point.mach
        group = point_group(ac, None, mach)
        if point.CL is not None:
            _fix_lift(group, point, ac)
        points.add_subsystem(point.name, group, promotes_inputs=[n for n in shared if _point_reads(n, ctx)])
    model.add_subsystem("points", points, promotes_inputs=[n for n in shared if _point_reads(n, ctx)])
    return model


def _fix_lift(group: om.Group, point, ac) -> None:
    """A point at fixed CL: a balance makes flight:alpha the angle that gives point.CL, converged at every
    evaluation by Broyden's method on that one state (a secant: CL is nearly linear in alpha). Newton
    would linearise the whole point at every iteration, the lattice's mesh adjoint included: 3.3 s a
    case on the TBW-I DOE instead of 0.16 s."""
    if ac.config.fidelity.trim.method != "none":
        raise StudyError(f"point '{point.name}': CL is fixed by the trim stage already (fidelity.trim)")
    alpha0 = point.alpha if point.alpha is not None else ac.si.flight.alpha
    balance = om.BalanceComp()
    balance.add_balance("flight:alpha", units="deg", val=alpha0, lhs_name="aero:CL", rhs_val=point.CL,
                        lower=-20.0, upper=30.0, desc=f"angle of attack for CL {point.CL:g}")
    group.add_subsystem("lift_balance", balance, promotes=["*"])
    broyden = om.BroydenSolver(state_vars=["flight:alpha"], compute_jacobian=False, maxiter=30, atol=1e-10,
                               rtol=1e-12, iprint=-1, err_on_non_converge=True, diverge_limit=1e6)
    broyden.options["alpha"] = 10.0  # first step dalpha = 10 deg per unit CL residual (CL_alpha ~ 0.1/deg)
    group.nonlinear_solver = broyden
    group.linear_solver = om.DirectSolver()


def _point_reads(name: str, ctx) -> bool:
    """Does a point's aero model read this geometry variable (VLM: meshes and incidences; lifting
    line: twists)?"""
    kind = name.rsplit(":", 1)[1]
    if ctx.aero == "vlm":
        return kind in ("mesh", "incidence")
    surface = name.split(":")[0]
    if kind == "twist_cp":
        return "twist" in ctx.aircraft.splines.get(surface, {}) and surface in ctx.lifting_line_surfaces()
    return kind == "twist" and surface in ctx.lifting_line_surfaces()


PLANFORM = ("span", "chord", "chord_cp", "delta_sweep", "delta_dihedral", "attach_eta")


def _refuse_ignored_design_variables(loaded: LoadedStudy):
    """The lifting line reads only the section twists from the geometry (its stations are laid out once,
    from the baseline planform), so a planform design variable would leave every output unchanged:
    refused with the reason, rather than an optimiser stalling on zero gradients."""
    ctx = context_of(_aircraft_for(loaded))
    if ctx.aero != "lifting_line":
        return
    for dv in loaded.study.design_variables:
        surface, _, kind = dv.name.partition(":")
        if surface in ctx.surfaces and kind in PLANFORM:
            raise StudyError(f"design variable '{dv.name}' does not reach the lifting line, which takes only "
                             "<surface>:twist and <surface>:twist_cp from the geometry; use fidelity aero vlm for "
                             "planform variables")


def _path(name: str, point: str | None, study) -> str:
    if name.startswith(PER_POINT_PREFIXES):
        names = [p.name for p in study.points]
        if point is None:
            if len(names) > 1:
                raise StudyError(f"'{name}' exists at every analysis point: say which (point: one of {', '.join(names)})")
            point = names[0]
        if point not in names:
            raise StudyError(f"point '{point}' is not an analysis point ({', '.join(names)})")
        return f"points.{point}.{name}"
    return name


def build_problem(loaded: LoadedStudy, recorder_path: Path | None = None) -> om.Problem:
    """The study's problem. Under MPI a DOE runs one serial problem per rank (on COMM_SELF) over its
    share of the cases: the models are not distributed, so OpenMDAO needs no PETSc for it."""
    study = loaded.study
    comm = None
    if study.driver.type == "doe" and mpi_size() > 1:
        from openmdao.utils.mpi import MPI

        comm = MPI.COMM_SELF
    prob = om.Problem(build_study_model(loaded), reports=False, comm=comm)
    model = prob.model
    _refuse_ignored_design_variables(loaded)
    fixed_lift = {p.name for p in study.points if p.CL is not None}
    for dv in study.design_variables:
        if dv.name == "flight:alpha" and (dv.point in fixed_lift or (dv.point is None and fixed_lift)):
            raise StudyError(f"design variable flight:alpha: point '{dv.point or next(iter(fixed_lift))}' has a fixed "
                             "CL, which solves alpha")
        model.add_design_var(_path(dv.name, dv.point, study), lower=dv.lower, upper=dv.upper, units=dv.units,
                             ref=dv.ref, indices=dv.indices)
    for con in study.constraints:
        model.add_constraint(_path(con.name, con.point, study), equals=con.equals, lower=con.lower, upper=con.upper)
    if study.objective is not None:
        ref = study.objective.ref or 1.0
        model.add_objective(_path(study.objective.name, study.objective.point, study),
                            ref=-ref if study.objective.maximize else ref)
    d = study.driver
    if d.type == "optimize":
        prob.driver = om.ScipyOptimizeDriver(optimizer=d.optimizer, maxiter=d.maxiter, tol=d.tol, disp=False)
    else:
        # The cases need the design variables' sizes: the generator is set after setup.
        prob.driver = om.DOEDriver(om.ListGenerator([]))
    if recorder_path is not None:
        prob.driver.add_recorder(om.SqliteRecorder(str(recorder_path)))
        prob.driver.recording_options["record_derivatives"] = study.recorder.record_derivatives
        prob.driver.recording_options["includes"] = [f"*{name}" for name in study.recorder.record]
    try:
        with _quiet_relevance():
            prob.setup()
            prob.final_setup()  # names that do not exist surface here
    except Exception as exc:
        lines = [line.strip() for line in str(exc).splitlines() if line.strip()]
        raise StudyError(lines[-1].split(">: ", 1)[-1] if lines else type(exc).__name__) from None
    if d.type == "doe":
        prob.driver.options["generator"] = om.ListGenerator(my_share(doe_cases(prob, study)))
    ac = _aircraft_for(loaded)
    for point in study.points:
        base = f"points.{point.name}"
        values = {"flight:beta": point.beta if point.beta is not None else ac.si.flight.beta}
        if point.CL is None:
            values["flight:alpha"] = point.alpha if point.alpha is not None else ac.si.flight.alpha
        mach = ac.si.flight.mach if point.mach is None else point.mach
        for name, value in values.items():
            prob.set_val(f"{base}.{name}", value, units="deg")
        prob.set_val(f"{base}.flight:mach", mach)
    return prob


@contextlib.contextmanager
def _quiet_relevance():
    """A fixed-CL point is a group with its own solver, which OpenMDAO's relevance graph treats as one
    unit and says so at every setup: true, and nothing for the user to act on."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="The following groups have a nonlinear solver")
        yield


def doe_cases(prob: om.Problem, study, seed: int = 0) -> list:
    """DOE cases over the design variables: seeded Latin hypercube (scipy.stats.qmc) or a full-factorial
    grid with `samples` levels per scalar variable (OpenMDAO's own generators need pyDOE)."""
    from itertools import product

    from scipy.stats import qmc

    dvs = prob.model.get_design_vars(get_sizes=True, use_prom_ivc=True)
    names = list(dvs)
    sizes = [int(dvs[n]["size"]) for n in names]
    lower = np.concatenate([np.broadcast_to(dvs[n]["lower"], sizes[k]) for k, n in enumerate(names)])
    upper = np.concatenate([np.broadcast_to(dvs[n]["upper"], sizes[k]) for k, n in enumerate(names)])
    n = study.driver.samples
    if study.driver.doe == "lhs":
        values = qmc.scale(qmc.LatinHypercube(d=len(lower), seed=seed).random(n), lower, upper)
    else:
        grid = [np.linspace(lo, hi, n) for lo, hi in zip(lower, upper)]
        values = np.array(list(product(*grid)))
    offsets = np.cumsum([0] + sizes)
    return [[(name, row[offsets[k]:offsets[k + 1]]) for k, name in enumerate(names)] for row in values]


def my_share(cases: list) -> list:
    """The cases of this rank (every size-th, starting at its rank); all of them outside MPI."""
    return cases[mpi_rank()::mpi_size()]


def mpi_size() -> int:
    """Ranks of the MPI world when run under mpirun with mpi4py installed, else 1."""
    from openmdao.utils.mpi import MPI

    return MPI.COMM_WORLD.size if MPI is not None else 1


def mpi_rank() -> int:
    from openmdao.utils.mpi import MPI

    return MPI.COMM_WORLD.rank if MPI is not None else 0


_CASE_FILE = re.compile(r"(?P<stem>[A-Za-z0-9][\w.+-]*?)(_rank\d+)?(\.\d+)?\.sql(_\d+)?")


def case_files(folder: Path, stem: str | None = None) -> list[Path]:
    """The folder's case databases as this project names them: <stem>.sql, the per-rank files of a
    parallel DOE (<stem>_rank<k>.sql, or OpenMDAO's <stem>.sql_<k>) and those a resume set aside
    (<stem>.<n>.sql); with `stem`, only that recorder's. Nothing else: a user's `backup.sql.gz`,
    `notes.sql.txt` or `important.sqlite` is never taken for one (and never deleted by --overwrite)."""
    out = []
    for p in folder.glob("*.sql*"):
        m = _CASE_FILE.fullmatch(p.name)
        if m and p.is_file() and (stem is None or m.group("stem") == stem):
            out.append(p)
    return sorted(out)


def results_folder(loaded: LoadedStudy) -> Path:
    return loaded.path.parent / loaded.study.results / loaded.study.name


def run_study(loaded: LoadedStudy, out: Path | None = None, resume: bool = False, overwrite: bool = False) -> dict:
    """Run a study into its results folder. An existing case database is never overwritten silently:
    `resume` continues a DOE with the cases it has not run yet (the finished ones stay in their file),
    `overwrite` starts again. One run at a time writes a folder: a second one is refused while the
    first holds the folder's lock. `resume` refuses a study whose definition (or aircraft file) has
    changed since its cases were run, and says what changed (study.json records it)."""
    folder = out or results_folder(loaded)
    folder.mkdir(parents=True, exist_ok=True)
    with _folder_lock(folder):
        return _run_study(loaded, folder, resume, overwrite)


@contextlib.contextmanager
def _folder_lock(folder: Path):
    """An exclusive, non-blocking lock on the results folder (rank 0 takes it for all ranks)."""
    import fcntl

    if mpi_rank() != 0:
        yield
        return
    handle = open(folder / ".mdao-run.lock", "w")
    try:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise StudyError(f"{folder}: another `mdao run` is writing this folder; wait for it to end, or give "
                             "another --out") from None
        yield
    finally:
        handle.close()


class _StopRequest:
    """SIGINT and SIGTERM during a study: a DOE finishes the case it is running and stops before the
    next (finish_the_case); an optimisation stops at once (a KeyboardInterrupt, as Python's own SIGINT).
    Either way the case database is closed with every finished case, and the run ends with a message.
    The previous handlers come back afterwards."""

    def __init__(self, finish_the_case: bool):
        self.finish_the_case = finish_the_case
        self.requested: str | None = None
        self._previous = {}

    def _handle(self, signum, frame):
        import signal

        self.requested = signal.Signals(signum).name
        if not self.finish_the_case:
            raise KeyboardInterrupt

    def __enter__(self):
        import signal
        import threading

        if threading.current_thread() is threading.main_thread():  # signals reach the main thread only
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def __exit__(self, *exc):
        import signal

        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        return False


class _Stoppable(DOEGenerator):
    """A DOE generator that yields no further case once a stop is requested."""

    def __init__(self, inner, stop: _StopRequest):
        super().__init__()
        self.inner, self.stop = inner, stop

    def __call__(self, design_vars, model=None):
        for case in self.inner(design_vars, model):
            if self.stop.requested:
                return
            yield case


def study_definition(loaded: LoadedStudy) -> dict:
    """What a study's cases depend on: its definition, and its aircraft file's content."""
    import hashlib

    return {"study": loaded.study.model_dump(mode="json"),
            "aircraft_sha256": hashlib.sha256(Path(loaded.aircraft.path).read_bytes()).hexdigest()}


def _changes(old, new, prefix: str = "") -> list[str]:
    """The dotted keys at which two definitions differ."""
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for key in sorted(set(old) | set(new), key=str):
            out += _changes(old.get(key), new.get(key), f"{prefix}.{key}" if prefix else str(key))
        return out
    return [] if old == new else [prefix or "<study>"]


def _run_study(loaded: LoadedStudy, folder: Path, resume: bool, overwrite: bool) -> dict:
    case_file = folder / loaded.study.recorder.file
    if mpi_size() > 1:
        if loaded.study.driver.type != "doe":
            raise StudyError("under MPI only DOE studies run (their cases are spread over the ranks)")
        case_file = folder / f"{case_file.stem}_rank{mpi_rank()}{case_file.suffix}"
    stem = Path(loaded.study.recorder.file).stem
    if resume and mpi_rank() == 0:
        _set_aside_unreadable(case_files(folder, stem))
    previous = case_files(folder, stem)
    if mpi_size() > 1:
        from openmdao.utils.mpi import MPI

        MPI.COMM_WORLD.barrier()  # every rank has looked before any rank writes
    if previous and not (resume or overwrite):
        raise StudyError(f"{folder} already holds a case database ({previous[0].name}); "
                         "use --resume (DOE) to continue it or --overwrite to start again")
    if resume and loaded.study.driver.type != "doe":
        raise StudyError("--resume continues a DOE; an optimisation restarts from its initial design")
    if overwrite:
        if mpi_rank() == 0:
            for f in previous:
                f.unlink(missing_ok=True)
        previous = []
        if mpi_size() > 1:
            from openmdao.utils.mpi import MPI

            MPI.COMM_WORLD.barrier()
    record, definition = folder / "study.json", study_definition(loaded)
    if resume and previous:
        if not record.is_file():
            raise StudyError(f"--resume: {folder} has no study.json recording what its cases were run with, so an "
                             "edited study cannot be told apart; run with --overwrite")
        changed = _changes(json.loads(record.read_text()), definition)
        if changed:
            raise StudyError(f"--resume: the study changed since its cases were run ({', '.join(changed[:5])}); "
                             "run it with --overwrite, or into another --out")
    elif mpi_rank() == 0:
        write_atomic(record, json.dumps(definition, indent=2) + "\n")
    if resume and case_file.exists():
        case_file.rename(folder / f"{case_file.stem}.{len(previous)}{case_file.suffix}")
    prob = build_problem(loaded, case_file)
    skipped = 0
    if resume and previous:
        done = _finished_design_points(case_files(folder, stem))
        todo = [case for case in doe_cases(prob, loaded.study)
                if not any(_same_point(case, d) for d in done)]
        skipped = len(doe_cases(prob, loaded.study)) - len(todo)
        prob.driver.options["generator"] = om.ListGenerator(my_share(todo))
    start = time.perf_counter()
    chatter = io.StringIO()
    stop = _StopRequest(loaded.study.driver.type == "doe")
    if stop.finish_the_case:
        prob.driver.options["generator"] = _Stoppable(prob.driver.options["generator"], stop)
    with stop, contextlib.redirect_stdout(chatter), _quiet_relevance():  # the optimiser's printout goes into the summary
        try:
            result = prob.run_driver()
        except KeyboardInterrupt:  # an optimisation stops where it is; its recorded cases are kept
            stop.requested = stop.requested or "SIGINT"
            result = None
    seconds = time.perf_counter() - start
    if stop.requested:
        prob.cleanup()  # closes the case database with every finished case in it
        done = sum(1 for _ in _driver_cases(case_files(folder, stem)))
        raise StudyError(f"stopped by {stop.requested} after {done} recorded cases (the case database keeps them); "
                         + ("`--resume` runs the rest" if stop.finish_the_case else "an optimisation starts again"))
    if mpi_size() == 1:  # the study's own model, as run (under MPI the page draws it from the case database)
        om.n2(prob, outfile=str(folder / "n2.html"), show_browser=False, title=f"{loaded.study.name}: N2")
    prob.cleanup()
    if mpi_size() > 1:
        from openmdao.utils.mpi import MPI

        MPI.COMM_WORLD.barrier()  # every rank's cases are on disk before rank 0 summarises
        if mpi_rank() != 0:
            return {"rank": mpi_rank()}
    summary = summarise(case_files(folder, stem), loaded.study)
    summary.update(study=loaded.study.name, driver=loaded.study.driver.type, seconds=seconds,
                   success=bool(result.success) if hasattr(result, "success") else not result,
                   resumed_skipping=skipped,
                   driver_message=" ".join(line.strip() for line in chatter.getvalue().splitlines()
                                           if line.strip() and not line.startswith("---")))
    write_atomic(folder / "summary.json", dumps(nulls_for_non_finite(summary), "study summary", indent=2) + "\n")
    summary["ranks"] = mpi_size()
    summary.update(study_plots(study_table(case_files(folder, stem)), folder))
    summary["folder"] = str(folder)
    summary["report"] = str(write_study_page(loaded, folder))
    return summary


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"


def write_study_page(loaded: LoadedStudy, folder: Path) -> Path:
    """The folder's report page, with the design structure matrix of the study's aircraft model."""
    from ..dsm import matrix_of, matrix_text
    from ..report.page import write_manifest, write_page

    comm = None
    if mpi_size() > 1:  # rank 0 alone writes the page: its model on its own communicator
        from openmdao.utils.mpi import MPI

        comm = MPI.COMM_SELF
    matrix, _ = matrix_of(_aircraft_for(loaded), comm=comm)
    write_atomic(folder / "dsm.txt", matrix_text(matrix) + "\n")
    study = loaded.study
    write_manifest(folder, f"Study {study.name}: {study.driver.type} on {matrix.aircraft.name}",
                   f"{loaded.path}: {study.driver.type} driver, {_count(len(study.design_variables), 'design variable')}, "
                   f"{_count(len(study.constraints), 'constraint')}; the case database is {study.recorder.file}.",
                   f"mdao run {loaded.path} --out {folder}", case_stem=Path(study.recorder.file).stem)
    return write_page(folder)


def study_plots(table: dict, folder: Path) -> dict:
    """The history plot (and a DOE's scatter) of a study's cases (study_table): {kind: path}."""
    from ..report.plots import doe_scatter_plot, history_plot

    out = {"history_plot": str(history_plot(table, folder / "history.png"))}
    if table["driver"] == "doe" and any(e["kind"] == "objective" for e in table["variables"].values()):
        out["scatter_plot"] = str(doe_scatter_plot(table, folder / "doe_scatter.png"))
    return out


def _set_aside_unreadable(files) -> list[Path]:
    """Case databases a killed run left with no case tables (it died before OpenMDAO created them) are
    renamed <name>.unreadable, out of every later resume's and summary's way; none is deleted."""
    moved = []
    for f in files:
        try:
            om.CaseReader(str(f)).list_cases("driver", recurse=False, out_stream=None)
        except Exception:  # sqlite3 errors and OpenMDAO's own, whichever the state of the file
            target = f.with_name(f.name + ".unreadable")
            f.rename(target)
            moved.append(target)
    return moved


def _finished_design_points(files) -> list[dict]:
    points = []
    for f in files:
        reader = om.CaseReader(str(f))
        for name in reader.list_cases("driver", recurse=False, out_stream=None):
            points.append({k: np.asarray(v) for k, v in reader.get_case(name).get_design_vars(scaled=False).items()})
    return points


def _same_point(case: list, done: dict) -> bool:
    return all(name in done and np.allclose(np.asarray(value), done[name], rtol=1e-9, atol=1e-12) for name, value in case)


def _bounds(study) -> dict:
    """Promoted constraint name -> (equals, lower, upper)."""
    if study is None:
        return {}
    return {_path(c.name, c.point, study): (c.equals, c.lower, c.upper) for c in study.constraints}


def _feasible(constraints: dict, bounds: dict, tol: float = 1e-4) -> bool:
    for name, value in constraints.items():
        v = np.asarray(value, float)
        if not np.all(np.isfinite(v)):
            return False
        equals, lower, upper = bounds.get(name, (None, None, None))
        scale = tol * max(1.0, float(np.max(np.abs(v))))
        if equals is not None and np.any(np.abs(v - equals) > scale):
            return False
        if lower is not None and np.any(v < lower - scale):
            return False
        if upper is not None and np.any(v > upper + scale):
            return False
    return True


def _driver_cases(files):
    files = [files] if isinstance(files, (str, Path)) else files
    for f in files:
        reader = om.CaseReader(str(f))
        for name in reader.list_cases("driver", recurse=False, out_stream=None):
            yield reader, reader.get_case(name)


def summarise(case_files, study=None) -> dict:
    """Best case of one or several case databases: the lowest objective among driver cases that meet
    the constraints."""
    files = [case_files] if isinstance(case_files, (str, Path)) else list(case_files)
    reader = om.CaseReader(str(files[0]))
    # Constraint bounds as recorded with the problem (so a case file alone is enough), else the study's.
    recorded = reader.problem_metadata.get("variables", {})
    bounds = {k: (m.get("equals"), m.get("lower"), m.get("upper")) for k, m in recorded.items()
              if isinstance(m, dict) and m.get("type") == "con"}
    bounds = bounds or _bounds(study)
    best, best_value, feasible_count, count = None, np.inf, 0, 0
    for _, case in _driver_cases(files):
        count += 1
        scaled = case.get_objectives(scaled=True)  # the driver's sense: lower is better, maximise included
        rank = float(np.sum(next(iter(scaled.values())))) if scaled else np.nan
        if _feasible(case.get_constraints(), bounds):
            feasible_count += 1
            if rank < best_value:
                best, best_value = case, rank
    if best is not None:
        best_value = float(np.sum(next(iter(best.get_objectives().values()))))
    out = {"cases": count, "feasible_cases": feasible_count}
    if best is not None:
        out["best"] = {"case": best.name, "objective": best_value,
                       "design_variables": {k: np.asarray(v).tolist() for k, v in best.get_design_vars().items()},
                       "constraints": {k: np.asarray(v).tolist() for k, v in best.get_constraints().items()}}
    return out


def _units_of(name: str, recorded: dict) -> str | None:
    """The units a driver variable is recorded in: its declared units, else the vocabulary's."""
    from components.vocabulary import lookup

    units = (recorded.get(name) or {}).get("units")
    if units is not None:
        return units
    try:
        return lookup(name.rsplit(".", 1)[-1]).units
    except KeyError:
        return None


def study_table(case_files) -> dict:
    """Every driver case of a study's case databases, for reports and plots: the driver kind, and per
    variable its kind (design variable, objective, constraint), units, bounds and the values of every
    case in order, with each case's feasibility."""
    files = [case_files] if isinstance(case_files, (str, Path)) else list(case_files)
    recorded = om.CaseReader(str(files[0])).problem_metadata.get("variables", {})
    bounds = {k: (m.get("equals"), m.get("lower"), m.get("upper")) for k, m in recorded.items()
              if isinstance(m, dict) and m.get("type") == "con"}
    table = {"driver": None, "variables": {}, "feasible": [], "cases": []}
    for _, case in _driver_cases(files):
        table["driver"] = table["driver"] or ("doe" if "DOEDriver" in case.name else "optimize")
        table["cases"].append(case.name)
        constraints = case.get_constraints()
        table["feasible"].append(_feasible(constraints, bounds))
        for kind, values in (("design variable", case.get_design_vars()), ("objective", case.get_objectives()),
                             ("constraint", constraints)):
            for name, value in values.items():
                entry = table["variables"].setdefault(name, {
                    "kind": kind, "units": _units_of(name, recorded), "values": [],
                    "bounds": bounds.get(name) if kind == "constraint" else
                    ((recorded.get(name) or {}).get("lower"), (recorded.get(name) or {}).get("upper"))})
                entry["values"].append(np.atleast_1d(np.asarray(value, float)).copy())
    for entry in table["variables"].values():
        entry["values"] = np.array(entry["values"])
    return table


def results_text(summary: dict, table: dict) -> str:
    """`mdao results` for people: the best case's variables with their units and bounds."""
    def fmt(values):
        values = np.atleast_1d(np.asarray(values, float))
        return ", ".join(f"{v:.6g}" for v in values) if values.size > 1 else f"{values[0]:.6g}"

    def bound_text(kind, b):
        if b is None:
            return ""
        if kind == "constraint":
            equals, lower, upper = b
            return (f"equals {fmt(equals)}" if equals is not None else
                    " ".join(t for t in (f">= {fmt(lower)}" if lower is not None else "",
                                         f"<= {fmt(upper)}" if upper is not None else "") if t))
        lower, upper = b
        return f"{fmt(lower)} .. {fmt(upper)}" if lower is not None and upper is not None else ""

    lines = [f"{table['driver'] or 'driver'}: {summary['cases']} cases, {summary['feasible_cases']} feasible"]
    best = summary.get("best")
    if best is None:
        lines.append("no feasible case")
        return "\n".join(lines) + "\n"
    lines.append(f"best case: {best['case']}")
    groups = {"objective": {}, "design variable": best["design_variables"], "constraint": best["constraints"]}
    groups["objective"] = {n: best["objective"] for n, e in table["variables"].items() if e["kind"] == "objective"}
    width = max(len(n) for g in groups.values() for n in g) if any(groups.values()) else 10
    for kind, values in groups.items():
        if not values:
            continue
        lines.append(f"{kind}s:" if kind != "objective" else "objective:")
        for name, value in values.items():
            entry = table["variables"].get(name, {})
            units = entry.get("units") or "-"
            b = bound_text(kind, entry.get("bounds"))
            lines.append(f"  {name:<{width}} [{units}] = {fmt(value)}" + (f"   ({b})" if b else ""))
    return "\n".join(lines) + "\n"
