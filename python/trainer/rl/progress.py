"""A one-line progress bar (steps, steps/s, recent reward) for terminals and logs."""
from __future__ import annotations

import sys
import time


class ProgressBar:
    def __init__(self, total: int, start: int = 0, stream=None, width: int = 24):
        self.total, self.start_step = total, start
        self.stream = stream or sys.stderr
        self.width = width
        self.t0 = time.perf_counter()
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()

    def update(self, step: int, **fields: float) -> None:
        frac = min(step / self.total, 1.0) if self.total else 1.0
        filled = int(frac * self.width)
        rate = (step - self.start_step) / max(time.perf_counter() - self.t0, 1e-9)
        extra = " ".join(f"{k} {v:.3g}" for k, v in fields.items())
        line = (f"[{'#' * filled}{'.' * (self.width - filled)}] {100 * frac:5.1f}% "
                f"{step:,}/{self.total:,} steps  {rate:,.0f} steps/s  {extra}")
        self.stream.write(("\r" + line) if self.tty else line + "\n")
        self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()
