"""A one-line progress bar (count, rate, a few figures) for terminals and logs."""
from __future__ import annotations

import sys
import time


def _field(v) -> str:
    if isinstance(v, int) and not isinstance(v, bool):
        return f"{v:,}"
    return f"{v:.3g}" if isinstance(v, float) else str(v)


class ProgressBar:
    """`unit` names what is counted ("steps", "episodes"); the rate is per second, or per
    minute with per_minute=True (for slow units)."""

    def __init__(self, total: int, start: int = 0, stream=None, width: int = 24, unit: str = "steps",
                 per_minute: bool = False):
        self.total, self.start_step = total, start
        self.stream = stream or sys.stderr
        self.width = width
        self.unit = unit
        self.per_minute = per_minute
        self.t0 = time.perf_counter()
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()

    def update(self, step: int, **fields) -> None:
        frac = min(step / self.total, 1.0) if self.total else 1.0
        filled = int(frac * self.width)
        rate = (step - self.start_step) / max(time.perf_counter() - self.t0, 1e-9)
        rate_text = f"{rate * 60:,.1f} {self.unit}/min" if self.per_minute else f"{rate:,.0f} {self.unit}/s"
        extra = " ".join(f"{k} {_field(v)}" for k, v in fields.items())
        line = (f"[{'#' * filled}{'.' * (self.width - filled)}] {100 * frac:5.1f}% "
                f"{step:,}/{self.total:,} {self.unit}  {rate_text}  {extra}")
        self.stream.write(("\r" + line) if self.tty else line + "\n")
        self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()
