"""Hostile-input fuzzing of the `mdao` command: seeded mutations of valid configurations and CLI argument
sets, each run in a worker process under a time and memory limit, and classified.

Classes: `clean` (exit 2 with every stderr line naming its file, field or argument), `generic` (exit 2
with the catch-all `mdao: SomeError:` line, which names nothing), `finite` (exit 0, and any JSON
printed holds no NaN or infinity), `nan` (exit 0 with a NaN or infinity in the JSON), `traceback` (an
exception escaped `main`), `hang` (over the time limit), `memory` (over the memory limit), `other`.

Used by tests/mdao/test_fuzz.py (a small seeded corpus in every run) and benchmarks/fuzz.py (longer).
"""
from __future__ import annotations

import contextlib
import io
import json
import os
import random
import resource
import signal
import subprocess
import sys
import tempfile
import traceback
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
TIME_LIMIT = 10.0  # s per case
MEMORY_LIMIT = 6 * 1024**3  # bytes of address space for the worker

# values a hostile or careless user might type, for any field
VALUES = [float("nan"), float("inf"), -float("inf"), 1e300, -1e300, 0, -1, 1e-300, 1e9, 100000, 3.5, "abc", "", None, [],
          {}, True, [1, 2], "../../../etc/passwd", "/dev/zero", -0.0, 2**63, "1e400", "nan"]


# ----------------------------------------------------------------------------- mutations


def _paths(data, prefix=()):
    """Every (path, value) in a nested dict/list tree."""
    yield prefix, data
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from _paths(v, prefix + (i,))


def _parent(data, path):
    node = data
    for p in path[:-1]:
        node = node[p]
    return node


def mutate(text: str, rng: random.Random) -> str:
    """One or two random edits of a YAML document: a value replaced by a hostile one, a key deleted or
    added, a list item duplicated or removed; or a text-level edit (truncation, stray bytes, an alias
    bomb)."""
    if rng.random() < 0.12:
        return _text_mutation(text, rng)
    data = yaml.safe_load(text)
    for _ in range(rng.choice((1, 1, 2))):
        paths = [p for p, _ in _paths(data) if p]
        path = rng.choice(paths)
        parent, key = _parent(data, path), path[-1]
        op = rng.random()
        if op < 0.6:
            parent[key] = rng.choice(VALUES)
        elif op < 0.75 and isinstance(parent, dict):
            del parent[key]
        elif op < 0.85 and isinstance(parent, list):
            parent.insert(key, parent[key]) if rng.random() < 0.5 else parent.pop(key)
        elif isinstance(parent, dict):
            parent[f"unknown_{rng.randrange(100)}"] = rng.choice(VALUES)
        else:
            parent[key] = rng.choice(VALUES)
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=False)


def _text_mutation(text: str, rng: random.Random) -> str:
    kind = rng.randrange(5)
    if kind == 4:  # nesting deeper than a recursive reader follows
        depth = rng.choice((500, 5000, 50000))
        return text + f"deep: {'[' * depth}{']' * depth}\n"
    if kind == 0:
        return text[:rng.randrange(len(text))]
    if kind == 1:
        cut = rng.randrange(len(text))
        return text[:cut] + "\udcff\udcfe" + text[cut:]  # undecodable bytes once written (surrogateescape)
    if kind == 2:
        levels = rng.randrange(6, 10)
        bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n" + "".join(
            f"a{i}: &a{i} [{', '.join(f'*a{i - 1}' for _ in range(9))}]\n" for i in range(1, levels))
        return bomb + text
    return text.replace("\n", " " * rng.randrange(1, 4) + "\n", rng.randrange(1, 5))


def _absolute_files(source: Path) -> str:
    """The configuration's text with its airfoil and polar files as absolute paths, so that a mutated
    copy in a temporary folder still finds them (and fails only where the mutation makes it fail)."""
    data = yaml.safe_load(source.read_text())
    for path, value in list(_paths(data)):
        if path and path[-1] in ("airfoil", "file") and isinstance(value, str) and (source.parent / value).is_file():
            _parent(data, path)[path[-1]] = str((source.parent / value).resolve())
    return yaml.safe_dump(data, sort_keys=False)


def config_cases(n: int, seed: int) -> list[dict]:
    """n mutated copies of the project's small configurations, each run as `mdao check` and `mdao
    analyze --alpha 2 --json` (so a value `check` passes must also be one `analyze` can use)."""
    rng = random.Random(seed)
    sources = [(ROOT / "tests" / "data" / "minimal_valid.yaml", "vlm"), (ROOT / "configs" / "p92j" / "aircraft.yaml", None),
               (ROOT / "configs" / "asw24" / "aircraft.yaml", None)]
    cases = []
    texts = {source: _absolute_files(source) for source, _ in sources}
    for k in range(n):
        source, fidelity = sources[k % len(sources)]
        text = mutate(texts[source], rng)
        extra = ["--fidelity", fidelity] if fidelity else []
        cases.append({"kind": "config", "source": str(source), "text": text,
                      "argv": [["check", "{file}"], ["analyze", "{file}", "--alpha", "2", "--json", *extra]]})
    return cases


def _number(rng):
    return rng.choice(["nan", "inf", "-inf", "1e300", "-1", "0", "1e-9", "0.99", "1.2", "1e9", "abc", "2", "-30000",
                       "1e400", "0.5", "45"])


def cli_cases(n: int, seed: int) -> list[dict]:
    """n argument sets for the analysis verbs, each with one or more hostile numbers."""
    rng = random.Random(seed + 1)
    configs = [str(ROOT / "tests" / "data" / "minimal_valid.yaml"), str(ROOT / "configs" / "p92j")]
    cases = []
    for _ in range(n):
        verb = rng.choice(["analyze", "stability", "sweep", "polar", "performance"])
        config = rng.choice(configs)
        if verb == "analyze":
            argv = ["analyze", config, "--alpha", _number(rng), "--mach", _number(rng), "--json"]
            if rng.random() < 0.5:
                argv += ["--beta", _number(rng)]
        elif verb == "stability":
            argv = ["stability", config, "--alpha", _number(rng), "--mach", _number(rng), "--json", "--out", "{tmp}"]
        elif verb == "sweep":
            argv = ["sweep", config, "--alpha", _number(rng), _number(rng), rng.choice(["1", "1e-9", "0", "-1", "nan"]),
                    "--json"]
        elif verb == "performance":
            argv = ["performance", config, "--mass", _number(rng), "--json"]
        else:
            argv = ["polar", rng.choice(["naca0012", "naca2412"]), "--re", _number(rng), "--mach", _number(rng),
                    "--alpha", "0", "4", "2", "--json", "--no-cache"]
            if rng.random() < 0.3:
                argv += ["--panels", rng.choice(["0", "-3", "100000", "nan", "12"])]
        cases.append({"kind": "cli", "argv": [argv]})
    return cases


# ----------------------------------------------------------------------------- classification


def _json_finite(text: str) -> bool:
    def refuse(name):
        raise ValueError(name)

    try:
        json.loads(text, parse_constant=refuse)
    except ValueError:
        return False
    return True


def classify(rc, out: str, err: str, escaped: str | None) -> str:
    if escaped is not None:
        return {"hang": "hang", "memory": "memory"}.get(escaped, "traceback")
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    if rc == 0:
        text = out.strip()
        if text.startswith("{") and not _json_finite(text):
            return "nan"
        if "nan" in text.lower().split() or "inf" in text.lower().split():
            return "nan"
        return "finite"
    if rc == 2:
        if not lines:
            return "generic"
        if any(ln.startswith("mdao: ") and ln.split(":")[1].strip().endswith(("Error", "Exception", "Warning"))
               for ln in lines):
            return "generic"
        return "clean"
    return "other"


class _Alarm(Exception):
    pass


def _run_one(argv: list[str]) -> tuple:
    """Run main(argv) in this process, with the time limit; (rc, stdout, stderr, escaped)."""
    from mdao.cli import main

    out, err = io.StringIO(), io.StringIO()

    def alarm(signum, frame):
        raise _Alarm()

    signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, TIME_LIMIT)
    escaped = None
    rc = None
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(argv)
    except _Alarm:
        escaped = "hang"
    except MemoryError:
        escaped = "memory"
    except BaseException:  # noqa: B036 - anything escaping main is the defect being looked for
        escaped = traceback.format_exc(limit=3)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    return rc, out.getvalue(), err.getvalue(), escaped


def worker() -> None:
    """Read cases (JSON lines) on stdin, write one result line per command on stdout."""
    import warnings

    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
    warnings.simplefilter("error", RuntimeWarning)  # a numpy RuntimeWarning on stderr is a defect too
    real_stdout = sys.stdout
    for line in sys.stdin:
        case = json.loads(line)
        with tempfile.TemporaryDirectory() as tmp:
            file = Path(tmp) / "aircraft.yaml"
            if "text" in case:
                file.write_bytes(case["text"].encode("utf-8", "surrogateescape"))
            results = []
            for argv in case["argv"]:
                argv = [a.replace("{file}", str(file)).replace("{tmp}", tmp) for a in argv]
                rc, out, err, escaped = _run_one(argv)
                results.append({"argv": argv, "rc": rc, "class": classify(rc, out, err, escaped),
                                "stderr": err[-500:], "escaped": escaped})
        real_stdout.write(json.dumps(results) + "\n")
        real_stdout.flush()


def run_corpus(cases: list[dict], progress=None) -> list[dict]:
    """Run the cases in one worker process (restarted after a case that kills it); every command's
    result, with the case it came from."""
    results = []
    # the mutated copies live in a temporary folder and name the project's airfoils by absolute path
    env = dict(os.environ, PYTHONWARNINGS="ignore::DeprecationWarning", MDAO_AERO_CACHE=tempfile.mkdtemp(),
               MDAO_ALLOW_OUTSIDE_FILES="1")
    proc = None
    for k, case in enumerate(cases):
        if proc is None or proc.poll() is not None:
            proc = subprocess.Popen([sys.executable, "-m", "tests.fuzzing", "worker"], cwd=ROOT, env=env, text=True,
                                    stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        proc.stdin.write(json.dumps(case) + "\n")
        proc.stdin.flush()
        line = proc.stdout.readline()
        if not line:  # the worker died (a hard crash or the kernel's memory killer)
            results += [{"case": case, "argv": argv, "class": "memory", "rc": None, "stderr": ""} for argv in case["argv"]]
            proc = None
            continue
        for r in json.loads(line):
            results.append({"case": case, **r})
        if progress:
            progress(k + 1, len(cases))
    if proc is not None:
        proc.stdin.close()
        proc.wait(timeout=60)
    return results


def counts(results: list[dict]) -> dict:
    out: dict = {}
    for r in results:
        out[r["class"]] = out.get(r["class"], 0) + 1
    return out


if __name__ == "__main__":
    if sys.argv[1:] == ["worker"]:
        worker()
    else:
        n_config, n_cli = (int(a) for a in sys.argv[1:3]) if len(sys.argv) > 2 else (60, 20)
        res = run_corpus(config_cases(n_config, 0) + cli_cases(n_cli, 0))
        print(counts(res))
        bad = [r for r in res if r["class"] not in ("clean", "finite")]
        for r in bad:
            print(r["class"], r["argv"][:6], (r.get("escaped") or r["stderr"]).strip().splitlines()[-1:])
        sys.exit(1 if bad else 0)
