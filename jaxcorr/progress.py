"""A dependency-free text progress bar for long loops (sweeps, optimisation, finite differences)."""

import sys
import time


class Progress:
    """`Progress(total, label)`; call `update(done, note="")` as work completes and `close()` at the
    end. Writes one self-overwriting line to `stream` (stderr by default), at most every `every` s;
    silent when `enabled` is False."""

    def __init__(self, total, label="", stream=None, enabled=True, every=0.2, width=28):
        self.total, self.label, self.enabled = max(int(total), 1), label, enabled
        self.stream = stream if stream is not None else sys.stderr
        self.every, self.width = every, width
        self.start = time.perf_counter()
        self._last = -1.0
        self._shown = -1

    def update(self, done, note=""):
        if not self.enabled:
            return
        now = time.perf_counter()
        if (now - self._last < self.every and done < self.total) or done == self._shown:
            return
        self._last, self._shown = now, done
        frac = min(done / self.total, 1.0)
        bar = "#" * int(round(frac * self.width))
        elapsed = now - self.start
        eta = elapsed * (1 - frac) / frac if frac > 0 else float("nan")
        self.stream.write(
            f"\r{self.label} [{bar:<{self.width}}] {done}/{self.total} "
            f"{elapsed:.1f} s (eta {eta:.1f} s) {note}\033[K"
        )
        self.stream.flush()

    def close(self, note=""):
        if self.enabled:
            self.update(self.total, note)
            self.stream.write("\n")
            self.stream.flush()
