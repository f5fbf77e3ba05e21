"""Run-time budgets of a command: wall-clock seconds and resident memory.

Every command takes ``--budget-seconds S`` and ``--max-memory MB``.  While the command runs,
a timer (``SIGALRM`` every :data:`TICK` seconds) checks the clock and the process's resident
set size; past either budget it raises :class:`~exactgrasp.errors.BudgetInterrupt`, which the
command line reports as one line, an :class:`~exactgrasp.errors.EngineLimitError` with
``limit`` ``"budget_seconds"`` or ``"max_memory"``, exit status 4.  As a backstop against a
single allocation that outruns the timer, the address space is capped too
(``RLIMIT_AS``, at the current size plus 1.25 times the memory budget plus 256 MiB): Python
then raises ``MemoryError``, also reported as the memory limit.  Everything is restored
when the command returns, so :func:`exactgrasp.cli.main` can be called in-process.

The timer runs Python code between bytecodes, so a single long call into a C library would
delay it; the input limits (:mod:`exactgrasp.numbers.limits`) keep every such call short.
Budgets need the main thread and POSIX timers; elsewhere (another thread, Windows) the
command runs without them.
"""
from __future__ import annotations

import os
import signal
import threading
import time
from contextlib import contextmanager
from typing import Iterator, Optional

from ..errors import BudgetInterrupt

#: Default wall-clock budget of a command, in seconds.
DEFAULT_SECONDS = 600.0
#: Default resident-memory budget of a command, in MiB.
DEFAULT_MEMORY_MB = 2048
#: How often the timer checks the budgets, in seconds.
TICK = 0.05
#: After raising, the timer waits this long before raising again (see ``budgets``).
RERAISE = 0.25

_MIB = 1024 * 1024


def _nonnegative(text: str) -> float:
    import argparse
    import math

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (value >= 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"expected a number >= 0 (0: no limit), got {text!r}")
    return value


def add_budget_options(c) -> None:
    """The two budget options, for every command's parser."""
    c.add_argument("--budget-seconds", type=_nonnegative, default=DEFAULT_SECONDS, metavar="S",
                   help=f"stop with exit status 4 after S seconds of wall-clock time (default "
                        f"{DEFAULT_SECONDS:g}; 0: no limit)")
    c.add_argument("--max-memory", type=_nonnegative, default=DEFAULT_MEMORY_MB, metavar="MB",
                   help=f"stop with exit status 4 when the process holds more than MB MiB of memory "
                        f"(default {DEFAULT_MEMORY_MB}; 0: no limit)")


def resident_bytes() -> int:
    """The process's resident set size in bytes (peak size where ``/proc`` is missing)."""
    try:
        with open("/proc/self/statm", "rb") as fh:
            return int(fh.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        import resource

        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def _address_space_bytes() -> Optional[int]:
    try:
        with open("/proc/self/statm", "rb") as fh:
            return int(fh.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return None


@contextmanager
def budgets(seconds: Optional[float], memory_mb: Optional[float]) -> Iterator[None]:
    """Enforce the budgets while the block runs (``None`` or ``0``: no limit)."""
    seconds = seconds if seconds and seconds > 0 else None
    memory = int(memory_mb * _MIB) if memory_mb and memory_mb > 0 else None
    if (seconds is None and memory is None) or threading.current_thread() is not threading.main_thread() \
            or not hasattr(signal, "setitimer"):
        yield
        return
    deadline = time.monotonic() + seconds if seconds is not None else None

    raised = [None, None]

    def check(signum, frame):
        if _importing(frame):
            # An exception inside an import leaves a half-initialised module (numpy, scipy)
            # that breaks every later use in this process: the next tick decides instead.
            return
        now = time.monotonic()
        if raised[0] is not None and now - raised[0] < RERAISE:
            # Unwinding from the interrupt just raised: a second one would cut the clean-up
            # short (and leave the timer armed past its handler, killing the process).  An
            # interrupt swallowed on the way (raised inside a gc callback, say) is raised again
            # once RERAISE has passed.
            return
        if deadline is not None and now >= deadline:
            raised[0] = now
            raised[1] = BudgetInterrupt(f"time budget of {seconds:g} s used up (--budget-seconds)",
                                        limit="budget_seconds", seconds=seconds)
            raise raised[1]
        if memory is not None:
            rss = resident_bytes()
            if rss > memory:
                raised[0] = now
                raised[1] = BudgetInterrupt(f"memory budget of {memory // _MIB} MiB exceeded ({rss // _MIB} MiB "
                                            "resident; --max-memory)", limit="max_memory", bytes=rss)
                raise raised[1]

    old_handler = signal.signal(signal.SIGALRM, check)
    tick = TICK if seconds is None else min(TICK, seconds)
    signal.setitimer(signal.ITIMER_REAL, tick, tick)
    old_rlimit = _cap_address_space(memory)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0, 0)
        signal.signal(signal.SIGALRM, old_handler if old_handler is not None else signal.SIG_DFL)
        _restore_address_space(old_rlimit)
    if raised[1] is not None:
        # The block ran to its end although a budget ran out: the interrupt was swallowed on
        # the way (raised inside a gc callback, which Python reports and ignores) and the work
        # finished before the next one.  The budget still decides the outcome, so the same
        # command with the same budget always ends the same way.
        raise raised[1]


def _importing(frame) -> bool:
    """Whether the interrupted code is inside an ``import`` (importlib's frames on the stack)."""
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


def _cap_address_space(memory: Optional[int]):
    if memory is None:
        return None
    try:
        import resource
    except ImportError:  # pragma: no cover - not POSIX
        return None
    size = _address_space_bytes()
    if size is None:
        return None
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    cap = size + memory + memory // 4 + 256 * _MIB
    if hard != resource.RLIM_INFINITY:
        cap = min(cap, hard)
    if soft != resource.RLIM_INFINITY and soft <= cap:
        return None  # already capped at least as tightly
    try:
        resource.setrlimit(resource.RLIMIT_AS, (cap, hard))
    except (ValueError, OSError):
        return None
    return soft, hard


def _restore_address_space(old) -> None:
    if old is None:
        return
    import resource

    try:
        resource.setrlimit(resource.RLIMIT_AS, old)
    except (ValueError, OSError):  # pragma: no cover - raising a soft limit back is always allowed
        pass
