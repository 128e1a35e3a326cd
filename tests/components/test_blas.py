"""BLAS threads only where they pay (components.blas): one thread inside the kernels below 2000 unknowns,
the caller's setting untouched outside them and above it."""
import numpy as np
from threadpoolctl import threadpool_info

from components.blas import SINGLE_THREAD_BELOW, blas_threads, single_threaded_below


def _blas_threads() -> int:
    np.ones((2, 2)) @ np.ones((2, 2))  # numpy's OpenBLAS is loaded (threadpoolctl lists loaded libraries)
    return max(p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas")


def test_one_thread_below_the_threshold_and_the_callers_setting_restored():
    before = _blas_threads()
    with blas_threads(SINGLE_THREAD_BELOW - 1):
        assert _blas_threads() == 1
    assert _blas_threads() == before
    with blas_threads(SINGLE_THREAD_BELOW):
        assert _blas_threads() == before

    class Kernel:
        size = 100

        @single_threaded_below(lambda self: self.size)
        def run(self):
            return _blas_threads()

    assert Kernel().run() == 1 and _blas_threads() == before
