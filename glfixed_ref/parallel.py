"""The threads the numba kernels share (their loops release the GIL, ``nogil=True``): a call's
work cut into ranges, the first run by the caller and the rest by a pool of one thread fewer
than this process's CPUs.  Each range writes only its own rows, so results do not depend on
the cut."""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from functools import lru_cache
from typing import TypeVar

S = TypeVar("S")
T = TypeVar("T")


def threads() -> int:
    """The threads the kernels run on: the CPUs this process may use."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


@lru_cache(maxsize=1)
def pool() -> ThreadPoolExecutor:
    """The threads that run all but the first range of a call (the caller runs that one)."""
    return ThreadPoolExecutor(max_workers=max(1, threads() - 1), thread_name_prefix="glfixed-kernel")


def parts(count: int, minimum: int) -> int:
    """Into how many parts ``count`` items go: up to ``threads()``, each of at least ``minimum``
    (one for few items)."""
    return max(1, min(threads(), count // max(minimum, 1)))


def ranges(count: int, minimum: int) -> list[tuple[int, int]]:
    """[begin, end) of the ``parts`` near-equal parts of ``count`` items."""
    cut = parts(count, minimum)
    cuts = [count * part // cut for part in range(cut + 1)]
    return [(cuts[part], cuts[part + 1]) for part in range(cut)]


def each(work: Callable[[int, int], T], cut: list[tuple[int, int]]) -> list[T]:
    """``work(begin, end)`` of every range of ``cut``, the first on the calling thread and the
    rest on ``pool()``; their results in order."""
    pending = [pool().submit(work, begin, end) for begin, end in cut[1:]]
    first = work(*cut[0])
    return [first] + [done.result() for done in pending]


def interleaved(work: Callable[[S], T], items: Sequence[S]) -> list[T]:
    """``work(item)`` of every item, the calling thread taking every ``threads()``-th from the
    first and ``pool()`` the others; their results in order."""
    share = threads()
    pending = {k: pool().submit(work, item) for k, item in enumerate(items) if k % share}
    mine = {k: work(item) for k, item in enumerate(items) if not k % share}
    return [mine[k] if k in mine else pending[k].result() for k in range(len(items))]
