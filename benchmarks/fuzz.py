"""A longer fuzzing run than the test suite's (tests/mdao/test_fuzz.py): N mutated configurations and
M hostile argument sets per seed, over several seeds; prints the classification table and every
command that did not end as a clean rejection or a finite result. `make fuzz` runs it.

    python benchmarks/fuzz.py [CONFIGS [ARGUMENT_SETS [SEEDS]]]   (default 1000 300 3)
"""
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.fuzzing import cli_cases, config_cases, counts, run_corpus  # noqa: E402


def main(n_config: int = 1000, n_cli: int = 300, seeds: int = 3) -> int:
    classes = ("clean", "finite", "generic", "nan", "traceback", "hang", "memory", "other")
    print(f"| seed | commands | {' | '.join(classes)} | seconds |")
    print("|" + "---|" * (len(classes) + 3))
    failures = []
    for seed in range(seeds):
        start = time.perf_counter()
        results = run_corpus(config_cases(n_config, seed) + cli_cases(n_cli, seed))
        found = counts(results)
        print(f"| {seed} | {len(results)} | " + " | ".join(str(found.get(c, 0)) for c in classes)
              + f" | {time.perf_counter() - start:.0f} |", flush=True)
        failures += [r for r in results if r["class"] not in ("clean", "finite")]
    keep = Path(os.environ.get("MDAO_FUZZ_FAILURES", "results/fuzz_failures"))
    for k, r in enumerate(failures):
        print(r["class"], r["argv"][:7], (r.get("escaped") or r["stderr"]).strip()[-300:])
        if "text" in r["case"]:  # the mutated configuration, to run again by hand
            keep.mkdir(parents=True, exist_ok=True)
            (keep / f"{k:03d}_{r['class']}.yaml").write_bytes(r["case"]["text"].encode("utf-8", "surrogateescape"))
    if failures:
        print(f"failing configurations written to {keep}/")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(*(int(a) for a in sys.argv[1:4])))
