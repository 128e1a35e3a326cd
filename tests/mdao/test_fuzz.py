"""The fuzzing suite (issue 21): 300 seeded mutations of the project's small configurations, each run
as `mdao check` and `mdao analyze --json`, and 100 hostile argument sets for the analysis verbs, in a
worker process limited to 10 s a command and 6 GB of address space (tests/fuzzing.py). Every command
must end as a clean rejection (exit 2, a message naming its file, field or argument) or a finite
result: no hang, no memory blow-up, no NaN or infinity accepted, no traceback, no generic message, no
numpy RuntimeWarning (the worker makes them errors). Measured on this corpus: about 630 clean
rejections and 70 finite results in about 55 s. `make fuzz` runs a longer corpus (benchmarks/fuzz.py)."""
from tests.fuzzing import cli_cases, config_cases, counts, run_corpus


def test_fuzzed_configurations_and_arguments_end_cleanly():
    results = run_corpus(config_cases(300, seed=2026) + cli_cases(100, seed=2026))
    found = counts(results)
    assert len(results) == 700
    bad = [r for r in results if r["class"] not in ("clean", "finite")]
    assert not bad, (found, [(r["class"], r["argv"][:6], (r.get("escaped") or r["stderr"])[-300:]) for r in bad[:5]])
    assert found.get("finite", 0) > 20 and found.get("clean", 0) > 400  # the corpus exercises both outcomes
