"""Hostile and careless input (issue 21): limits before work starts, finite numbers everywhere, a
message naming the file, field or argument, and nothing written where it should not be."""
import json
import os
import re
import time
from pathlib import Path

import pytest

from mdao.cli import main
from mdao.config import ConfigError, load_aircraft, load_study
from mdao.io.jsonout import NonFiniteResult, dumps
from tests.conftest import ROOT, minimal_study

MINIMAL = ROOT / "tests" / "data" / "minimal_valid.yaml"


def one_line_error(capsys, argv) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) >= 1 and not re.match(r"mdao: \w+(Error|Exception|Warning): ", err[0])  # never the catch-all
    return "\n".join(err)


def test_alias_bomb_is_refused_before_it_expands(tmp_path):
    """Nine levels of nine aliases (9^9 = 387 million values once expanded): refused from the composed
    graph, whose expanded size is counted in linear time. Measured: 20 ms (the old location walker
    took 49 s on a 421-byte file of this kind, and a 9-level one reached 10.7 GB)."""
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]" for i in range(1, 9)]
    path = tmp_path / "bomb.yaml"
    path.write_text("\n".join(lines) + "\nname: bomb\n")
    start = time.perf_counter()
    with pytest.raises(ConfigError, match="alias bomb"):
        load_aircraft(path)
    assert time.perf_counter() - start < 0.5


def test_deep_nesting_is_a_named_error(tmp_path, capsys):
    """50,000 nested brackets exhaust PyYAML's recursive composer: a one-line error on the file, not
    `mdao: RecursionError`."""
    path = tmp_path / "deep.yaml"
    path.write_text("name: x\nsurfaces: " + "[" * 50000 + "]" * 50000 + "\n")
    assert "nested too deeply" in one_line_error(capsys, ["check", str(path)])


def test_devices_fifos_folders_and_undecodable_files_are_named(tmp_path, capsys):
    """/dev/zero (endless), a FIFO (blocks forever) and a folder are refused without reading them; a
    file with a byte that is not UTF-8 names its line."""
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    for path, reason in (("/dev/zero", "not a regular file"), (str(fifo), "not a regular file")):
        assert reason in one_line_error(capsys, ["check", path])
    bad = tmp_path / "latin1.yaml"
    bad.write_bytes(MINIMAL.read_bytes().replace(b"minimal_valid", b"minimal_\xe9"))
    assert "line 2: byte 0xe9 is not UTF-8" in one_line_error(capsys, ["check", str(bad)])


def _with_polar(tmp_path, table: str) -> Path:
    (tmp_path / "polar.csv").write_text(table)
    text = MINIMAL.read_text().replace("airfoil: naca0012}", "airfoil: polar.csv}", 1)
    config = tmp_path / "aircraft.yaml"
    config.write_text(text)
    return config


@pytest.mark.parametrize("table, reason", [
    ("alpha,cl,cd\n0,0,0.01\n2,0.2,0.01\n", "at least 3 rows"),
    ("alpha,cl,cd\n0,0,0.01\n2,nan,0.01\n4,0.4,0.01\n", "row 3: a value is not finite"),
    ("alpha,cl,cd\n0,0,0.01\n2,0.2,0.01\n2,0.2,0.01\n", "alpha must increase"),
    ("alpha,cl,cd\n0,0,0.01\n2,0.2,-0.01\n4,0.4,0.01\n", "row 3: cd -0.01 is negative"),
    ("alpha,cl,cd\n0,0,0.01\n0.035,0.2,0.01\n0.07,0.4,0.01\n", "in degrees"),
])
def test_polar_tables_are_checked_when_read(tmp_path, capsys, table, reason):
    """A section's polar table: 3 rows at least, finite, alpha increasing, cd >= 0, alpha in degrees
    (0.07 rad is 4 deg: a lift slope of 5.7 per unit of the column is no airfoil's in degrees)."""
    message = one_line_error(capsys, ["check", str(_with_polar(tmp_path, table))])
    assert reason in message and "polar.csv" in message


def test_names_that_would_write_outside_the_results_folder_are_refused(tmp_path, capsys):
    """`name: ../../X` (or an absolute one) would put .stab, plots and results outside --out: the
    schema refuses it, naming the field. A study's results folder must stay below the study file
    and its recorder file be a plain name."""
    config = tmp_path / "aircraft.yaml"
    for name in ("../../X", "/tmp/X", "a/b", ".hidden"):
        config.write_text(MINIMAL.read_text().replace("name: minimal_valid", f"name: '{name}'"))
        assert ".yaml:2: name: " in one_line_error(capsys, ["check", str(config)])
    assert not (tmp_path.parent.parent / "X").exists()
    for extra, field in (("results: ../../elsewhere\n", "results"), ("name: ../up\n", "name")):
        study = minimal_study(tmp_path / "study.yaml")
        study.write_text(study.read_text().replace("name: minimal_min_cdi\n", "") + extra)
        with pytest.raises(ConfigError) as err:
            load_study(study)
        assert any(p.path == field for p in err.value.problems), err.value
    study = minimal_study(tmp_path / "study.yaml")
    study.write_text(study.read_text() + "recorder: {file: /etc/cases.sql}\n")
    with pytest.raises(ConfigError, match="plain file name"):
        load_study(study)


def test_overwrite_removes_only_the_studys_own_case_databases(tmp_path, capsys):
    """--overwrite deletes this study's case databases and nothing the user put beside them (the old
    glob took important.sqlite, backup.sql.gz and notes.sql.txt)."""
    study = minimal_study(tmp_path / "study.yaml", "driver: {type: doe, doe: full_factorial, samples: 2}")
    out = tmp_path / "out"
    assert main(["run", str(study), "--out", str(out)]) == 0
    keep = ["important.sqlite", "backup.sql.gz", "notes.sql.txt", "other_study.sql"]
    for name in keep:
        (out / name).write_text("mine")
    assert main(["run", str(study), "--out", str(out), "--overwrite"]) == 0
    assert all((out / name).read_text() == "mine" for name in keep)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["cases"] == 8
    capsys.readouterr()


@pytest.mark.parametrize("argv, named", [
    (["analyze", str(MINIMAL), "--alpha", "nan"], "argument --alpha: 'nan' is not a finite number"),
    (["stability", str(MINIMAL), "--alpha", "2", "--mach", "1.2"], "argument --mach: 1.2 is outside [0, 0.95]"),
    (["analyze", "configs/p92j", "--mach", "inf"], "argument --mach: 'inf' is not a finite number"),
    (["analyze", "configs/p92j", "--mach", "-1"], "argument --mach: -1 is outside"),
    (["polar", "naca0012", "--re", "1", "--alpha", "0", "2", "1"], "argument --re: 1 is outside [10000, 1e+09]"),
    (["polar", "naca0012", "--re", "inf", "--alpha", "0", "2", "1"], "argument --re: 'inf' is not a finite number"),
    (["polar", "naca0012", "--re", "1e6", "--mach", "0.99", "--alpha", "0", "2", "1"], "argument --mach: 0.99 is outside"),
    (["polar", "naca0012", "--inviscid", "--alpha", "0", "10", "1e-9"], "angles, over the 1000"),
    (["polar", "naca0012", "--inviscid", "--panels", "100000", "--alpha", "0", "1", "1"], "argument --panels"),
    (["sweep", str(MINIMAL), "--alpha", "0", "10", "1e-6"], "over the 2000 a sweep may have"),
    (["sweep", str(MINIMAL), "--alpha", "5", "0", "1"], "needs START <= STOP"),
    (["stability", "configs/p92j", "--alpha", "2", "--mach", "0.1", "--altitude", "-30000"], "outside the ISA"),
])
def test_hostile_arguments_are_one_line_errors_naming_the_argument(capsys, argv, named):
    """Each was accepted before (NaN .stab files, a lifting line ignoring Mach, 'converged' polars at
    Re 1 and Mach 0.99, a 74.5 GiB allocation), or failed with a generic message."""
    assert named in one_line_error(capsys, argv)


def test_a_mesh_too_large_for_memory_is_refused_at_check(tmp_path, capsys):
    """chordwise: 100000 passed `check`, then `analyze` tried to allocate it: now `check` gives the
    memory estimate and the limit, on the surface's panels field, at once; --memory-limit raises it."""
    config = tmp_path / "aircraft.yaml"
    config.write_text(MINIMAL.read_text().replace("chordwise: 4, spanwise: 10", "chordwise: 100000, spanwise: 10"))
    start = time.perf_counter()
    message = one_line_error(capsys, ["check", str(config)])
    assert time.perf_counter() - start < 5.0
    assert "surfaces[0](wing).panels: 2000064 lattice panels" in message and "over the 8 GB limit" in message
    assert "over the 50000 GB limit" in one_line_error(capsys, ["--memory-limit", "5e4", "check", str(config)])
    assert "MDAO_MEMORY_LIMIT_GB" not in os.environ  # the flag is the command's, not the process's


def test_a_non_finite_result_is_refused_naming_its_field():
    with pytest.raises(NonFiniteResult, match=r"stability derivatives: derivatives\.CLa is not finite"):
        dumps({"aircraft": "x", "derivatives": {"CLa": float("nan")}}, "stability derivatives")
    assert dumps({"a": [1.0, 2.0]}, "x") == '{"a": [1.0, 2.0]}'


def test_a_second_run_into_a_locked_folder_is_refused_and_writes_nothing(tmp_path, capsys):
    """Two runs into one folder used to interleave and leave an empty cases.sql that broke every later
    --resume: while one run holds the folder's lock, a second is refused before it creates anything."""
    import fcntl

    study = minimal_study(tmp_path / "study.yaml", "driver: {type: doe, doe: full_factorial, samples: 2}")
    out = tmp_path / "out"
    out.mkdir()
    with open(out / ".mdao-run.lock", "w") as held:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        assert "another `mdao run` is writing this folder" in one_line_error(capsys, ["run", str(study), "--out", str(out)])
    assert sorted(p.name for p in out.iterdir()) == [".mdao-run.lock"]
    assert main(["run", str(study), "--out", str(out)]) == 0  # once released, the folder is free


def test_a_damaged_polar_cache_entry_is_recomputed_never_served(tmp_path):
    """An entry that is empty, lacks keys, holds a NaN marked converged, or was edited, is detected (its
    schema and checksum), reported and recomputed; a cache that cannot be written is a warning and the
    computed polar is still returned."""
    from components.airfoil.polar import panel_airfoil, section
    from components.airfoil.tables import cached_polar

    panel = panel_airfoil(section("naca0012"), 120)
    args = (panel, 1e6, [0.0, 2.0], 9.0, (1.0, 1.0), 0.0)
    warnings = []
    rows, cached = cached_polar(*args, cache_dir=tmp_path, warn=warnings.append)
    assert not cached and not warnings
    entry = next(tmp_path.glob("*.json"))
    good = json.loads(entry.read_text())
    assert cached_polar(*args, cache_dir=tmp_path, warn=warnings.append) == (rows, True)
    edited = json.loads(entry.read_text())
    edited["points"][1]["cl"] = 9.0
    nan = json.loads(entry.read_text())
    nan["points"][0]["cl"] = float("nan")
    missing = {k: v for k, v in good.items() if k != "points"}
    for damaged, why in (("[]", "not a polar entry"), (json.dumps(missing), "not a polar entry"),
                         (json.dumps(edited), "checksum"), (json.dumps(nan, allow_nan=True), "checksum"),
                         ('{"points": [', "unreadable")):
        entry.write_text(damaged)
        warnings.clear()
        again, cached = cached_polar(*args, cache_dir=tmp_path, warn=warnings.append)
        assert not cached and again[1]["cl"] == pytest.approx(rows[1]["cl"], abs=1e-12)
        assert len(warnings) == 1 and why in warnings[0], (damaged, warnings)
    blocked = tmp_path / "not_a_folder"
    blocked.write_text("a file where the cache folder should be")
    warnings.clear()
    again, cached = cached_polar(*args, cache_dir=blocked, warn=warnings.append)
    assert not cached and again[0]["cl"] == pytest.approx(rows[0]["cl"], abs=1e-12)
    assert len(warnings) == 1 and "not written" in warnings[0]


def test_airfoil_files_stay_inside_the_configurations_tree(tmp_path, capsys):
    """An airfoil path that climbs out of the configuration's folder tree (by '..', an absolute path or a
    symlink) is refused before it is read, unless --allow-outside-files; and an error quotes at most a
    short, escaped excerpt of a line (it used to echo /etc/shadow's lines whole)."""
    tree = tmp_path / "project" / "aircraft"
    tree.mkdir(parents=True)
    outside = tmp_path / "secret.dat"
    outside.write_text("secret\n" + "root:$6$saltsaltsalt$" + "x" * 80 + ":19000:0:99999:7:::\n")
    (tree / "link.dat").symlink_to(outside)
    for spec in ("../../secret.dat", str(outside), "link.dat"):
        config = tree / "aircraft.yaml"
        config.write_text(MINIMAL.read_text().replace("airfoil: naca0012}", f"airfoil: '{spec}'}}", 1))
        assert "outside the configuration's folder tree" in one_line_error(capsys, ["check", str(config)])
    message = one_line_error(capsys, ["--allow-outside-files", "check", str(config)])
    assert "is not two numbers" in message and "x" * 41 not in message and "..." in message


def test_warnings_reach_stderr_as_one_line_messages(monkeypatch, capsys):
    """numpy's numerical RuntimeWarnings are gathered into one named line at the end of the command,
    other warnings each as one line naming the command; never numpy's multi-line source echo."""
    import warnings

    import numpy as np

    import mdao.cli

    def noisy(args):
        np.array([1e300]) * np.array([1e300])  # overflow
        warnings.warn("polar cache entry x.json: recomputed", UserWarning, stacklevel=2)
        print("{}")
        return 0

    monkeypatch.setattr(mdao.cli, "cmd_schema", noisy)
    assert main(["schema"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["mdao schema: warning: polar cache entry x.json: recomputed",
                   "mdao schema: numerical warning: overflow encountered in multiply (test_hostile_input.py:"
                   + err[1].split("test_hostile_input.py:")[1]]
    assert len(err) == 2


def test_a_stages_refusal_names_the_verb_and_file_after_global_options(tmp_path, capsys):
    """A refusal raised inside a stage is `mdao <verb>: <file>: <reason>`, also when global options
    (and their values) come before the verb."""
    from mdao.cli import _context, build_parser

    def context(argv):
        return _context(build_parser().parse_args(argv))

    assert context(["--memory-limit", "5", "check", "x.yaml"]) == "mdao check: x.yaml"
    assert context(["--allow-outside-files", "analyze", "c", "--alpha", "2"]) == "mdao analyze: c"
    assert context(["sweep", "--alpha", "0", "1", "1", "configs/p92j"]) == "mdao sweep: configs/p92j"
    assert context(["polar", "naca0012", "--inviscid", "--alpha", "0", "1", "1"]) == "mdao polar: naca0012"
