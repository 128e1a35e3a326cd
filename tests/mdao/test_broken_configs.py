"""Every file in tests/broken_configs is one mistake away from tests/data/minimal_valid.yaml and must
be refused with its own message: file, YAML line, field path and reason, and exit status 2 from the CLI.
The expected path and message fragment of each file are in broken_configs/expected.yaml."""

import pytest
import yaml

from mdao.cli import main
from tests.conftest import ROOT
from mdao.config import ConfigError, load_aircraft

HERE = ROOT / "tests"
BROKEN = HERE / "broken_configs"
EXPECTED = yaml.safe_load((BROKEN / "expected.yaml").read_text())


def test_enough_kinds_of_mistake():
    assert len(EXPECTED) >= 15
    assert sorted(EXPECTED) == sorted(p.stem for p in BROKEN.glob("*.yaml") if p.name != "expected.yaml")


def test_the_base_is_valid():
    ac = load_aircraft(HERE / "data" / "minimal_valid.yaml")
    assert set(ac.surfaces) == {"wing", "strut"}


@pytest.mark.parametrize("kind", sorted(EXPECTED))
def test_broken_config_is_refused_with_its_reason(kind):
    path = BROKEN / f"{kind}.yaml"
    with pytest.raises(ConfigError) as info:
        load_aircraft(path)
    problems = info.value.problems
    expected = EXPECTED[kind]
    matching = [p for p in problems if p.path == expected["path"] and expected["message"] in p.reason]
    assert matching, f"expected {expected}, got {[str(p) for p in problems]}"
    assert all(p.file == str(path) for p in problems)
    assert matching[0].line is not None and matching[0].line >= 1
    assert len(problems) <= 2, "a single mistake should not cascade into many messages"


@pytest.mark.parametrize("kind", ["negative_chord", "unknown_key", "strut_end_floating"])
def test_cli_exit_status_and_one_line_per_problem(kind, capsys):
    path = BROKEN / f"{kind}.yaml"
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err and all(line.startswith(f"{path}:") for line in err)
    assert EXPECTED[kind]["message"] in err[0]


def test_all_problems_reported_at_once(tmp_path):
    """Two independent mistakes in one file: both are reported by one load."""
    text = (HERE / "data" / "minimal_valid.yaml").read_text()
    text = text.replace("area: 10.0", "area: -10.0").replace("chordwise: 4", "chordwise: 0")
    path = tmp_path / "two_mistakes.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as info:
        load_aircraft(path)
    paths = {p.path for p in info.value.problems}
    assert {"reference.area", "surfaces[0](wing).panels.chordwise"} <= paths


def test_yaml_is_read_with_a_safe_loader(tmp_path):
    """A Python-object tag must not be constructed."""
    path = tmp_path / "unsafe.yaml"
    path.write_text("name: !!python/object/apply:os.system ['echo pwned']\n")
    with pytest.raises(ConfigError) as info:
        load_aircraft(path)
    assert "YAML" in str(info.value)
