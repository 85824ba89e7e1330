"""One BLAS thread for work on small matrices (a few to a few tens of rows).

OpenBLAS threads its calls on such matrices too, and on a loaded machine every threaded call
waits for a second core: SciPy's ``expm`` of a 5 x 5 matrix took 0.25 ms on one thread and
about 19 ms on two with the machine busy (OpenBLAS issue 4387, "Horribly slow multithreading
used for small matrices"; SciPy issue 17919). Small matrices gain nothing from threads, so the
frequency-domain studies run their controller designs and response operators under
:func:`one_blas_thread` (threadpoolctl, which sets every loaded BLAS's thread count and
restores it on exit).
"""
from __future__ import annotations

from functools import lru_cache

from threadpoolctl import ThreadpoolController


@lru_cache(maxsize=1)
def _controller() -> ThreadpoolController:
    # Listing the loaded BLAS libraries takes a few ms: once per process.
    return ThreadpoolController()


def one_blas_thread():
    """A context manager: one thread in every loaded BLAS inside, the previous counts after."""
    return _controller().limit(limits=1, user_api="blas")
