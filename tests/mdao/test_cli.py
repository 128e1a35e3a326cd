"""The `mdao` command contract: verbs, exit statuses, one-line errors."""
import json


from mdao.cli import main

from tests.conftest import CONFIGS

SIX = ["cantilever", "sbw", "tbw", "tbw2", "p92j", "asw24"]


def test_check_all_six(capsys):
    assert main(["check"] + [str(CONFIGS / n) for n in SIX]) == 0
    out = capsys.readouterr().out
    assert out.count(": OK (") == 6
    assert "1588.789" in out and "104.850" in out and "27.000" in out  # tbw wing area, strut and jury span


def test_schema_lists_the_contract_keys(capsys):
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert set(schema["required"]) >= {"name", "units", "reference", "surfaces", "flight"}
    surface = schema["$defs"]["Surface"]["properties"]
    assert {"name", "role", "symmetric", "sections", "panels", "controls"} <= set(surface)
    assert schema["$defs"]["Surface"]["additionalProperties"] is False


def test_study_schema(capsys):
    assert main(["schema", "--study"]) == 0
    assert "design_variables" in json.loads(capsys.readouterr().out)["properties"]


def test_dsm_writes_n2(tmp_path, capsys):
    out = tmp_path / "n2.html"
    assert main(["dsm", str(CONFIGS / "tbw"), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "geometry" in text and "aero: vlm [built]" in text and "ABSENT" in text
    assert out.stat().st_size > 10_000


def test_bad_flag_is_a_one_line_error(capsys):
    assert main(["analyze", str(CONFIGS / "tbw"), "--alpha", "two"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "invalid float value" in err[0]


def test_missing_file(capsys):
    assert main(["check", "no/such/aircraft.yaml"]) == 2
    assert "file not found" in capsys.readouterr().err
