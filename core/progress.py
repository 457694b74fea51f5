"""Progress and cancellation as plain callables, so the core stays QGIS-free."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

from .errors import CancelledError

ProgressFn = Callable[[float], None]
CancelFn = Callable[[], bool]


def _no_progress(_fraction: float) -> None:
    return None


def _never() -> bool:
    return False


@dataclass(frozen=True)
class Monitor:
    """Progress sink (fraction 0..1) and cancellation probe handed to long core calls."""

    progress: ProgressFn = _no_progress
    cancelled: CancelFn = _never

    def check(self) -> None:
        """Raise CancelledError if the user asked to stop."""
        if self.cancelled():
            raise CancelledError("run cancelled by the user")

    def step(self, fraction: float) -> None:
        """Report progress and honour cancellation in one call."""
        self.progress(min(1.0, max(0.0, float(fraction))))
        self.check()

    def sub(self, start: float, end: float) -> "Monitor":
        """A monitor mapping 0..1 onto [start, end] of this one (one stage of many)."""
        span = end - start
        return Monitor(lambda f: self.progress(start + span * min(1.0, max(0.0, f))), self.cancelled)


def as_monitor(monitor: Optional[Monitor]) -> Monitor:
    return monitor if monitor is not None else Monitor()
