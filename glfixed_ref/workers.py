"""The threads a draw's array work is shared among: one a CPU this process may use
(``threads``), the caller and ``threads() - 1`` workers beside it (``pool``), for work that
releases the GIL (the numba kernels, numpy's products).  ``on_every_core`` runs the parts of a
job so; each part writes rows of its own, so that no result depends on the split.

Python's threads rather than BLAS's for the vertex stage's products (``matrix.transformed``): a
thread here sleeps until the parts it waits for are done, where OpenBLAS's threads wait on each
other spinning, and on a machine where another process held a core a product waited for the
thread descheduled there (the feedback of 10^5 points took a median 107 ms, its fastest 13 ms).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from functools import lru_cache
from typing import TypeVar

Part = TypeVar("Part")


def threads() -> int:
    """The threads a job runs on: the CPUs this process may use."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


@lru_cache(maxsize=1)
def pool() -> ThreadPoolExecutor:
    """The threads beside the caller that run the other parts of a job."""
    return ThreadPoolExecutor(max_workers=max(1, threads() - 1), thread_name_prefix="glfixed-kernel")


def on_every_core(work: Callable[[Part], object], parts: Sequence[Part]) -> None:
    """work(part) for each of ``parts``: the calling thread every threads()-th from the first, the
    pool the others; returns when all are done (raising the first error of a pool's part)."""
    share = threads()
    pending = [pool().submit(work, part) for k, part in enumerate(parts) if k % share]
    for part in parts[::share]:
        work(part)
    for done in pending:
        done.result()
