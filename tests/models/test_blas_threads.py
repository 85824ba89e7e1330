"""One BLAS thread inside the context, the previous thread counts after it."""
from threadpoolctl import threadpool_info

from gyrostab.models.blas_threads import one_blas_thread


def _blas_threads():
    return sorted((i["filepath"], i["num_threads"]) for i in threadpool_info()
                  if i["user_api"] == "blas")


def test_one_blas_thread_inside_and_restored_after():
    before = _blas_threads()
    with one_blas_thread():
        inside = _blas_threads()
    assert [n for _, n in inside] == [1] * len(before)
    assert _blas_threads() == before
