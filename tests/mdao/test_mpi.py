"""A DOE spread over 2 MPI ranks (issue 7). Skips, saying why, where MPI or mpi4py is missing; in CI
`make test` installs Debian's openmpi-bin and the mpi4py wheel first (Makefile target mpi-ci)."""
import json
import os
import shutil
import subprocess
import sys

import pytest

from tests.conftest import ROOT, minimal_study


def _mpi_available() -> str | None:
    if shutil.which("mpirun") is None:
        return "no mpirun on PATH (Debian: apt-get install openmpi-bin; or `make mpi`)"
    try:
        import mpi4py  # noqa: F401
    except ImportError:
        return "mpi4py is not installed (pip install mpi4py; or `make mpi`)"
    return None


@pytest.mark.skipif(_mpi_available() is not None, reason=_mpi_available() or "")
def test_doe_over_two_ranks(tmp_path):
    study = minimal_study(tmp_path / "doe.yaml", "driver: {type: doe, doe: full_factorial, samples: 2}")
    out = tmp_path / "results"
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
    command = ["mpirun", "-n", "2", sys.executable, "-m", "mdao.cli", "run", str(study), "--out", str(out)]
    done = subprocess.run(command, capture_output=True, text=True, env=env, timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-2000:]
    summary = json.loads(done.stdout[done.stdout.index("{"):])
    assert summary["ranks"] == 2 and summary["cases"] == 8  # 2 levels x 3 scalar design variables
    assert sorted(p.name for p in out.glob("*.sql")) == ["cases_rank0.sql", "cases_rank1.sql"]
