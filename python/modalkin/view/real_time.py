"""How many fixed steps a live simulation owes the wall clock at each frame: the scheduler of
LiveSimulation, apart from its thread so that a test can drive it with a clock of its own."""

import time
from typing import Callable


class RealTimeClock:
    """Counts simulated time owed to the wall clock (times the time scale) in steps of dt. A frame that
    falls more than max_lag of wall time behind gives the rest up (dropped, and counted in lagging)
    instead of spiralling into ever longer catch-ups. At every frame the bookkeeping holds:
    simulated + dropped + owed == wall * scale, owed within two steps of zero."""

    def __init__(self, dt: float, max_lag: float, clock: Callable[[], float] = time.perf_counter):
        self.dt, self.max_lag, self._clock = dt, max_lag, clock
        self.lagging = 0  # frames that could not keep real time
        self.dropped = 0.0  # s of simulated time given up over them
        self.restart()

    def restart(self):
        """From now on (play, or after a pause): nothing owed."""
        self._last, self.owed = self._clock(), 0.0

    def steps(self, scale: float, prompt: bool = False) -> int:
        """The steps to take now. prompt: a control moved, so take one step now if less than one is owed
        (at most two steps ahead of the wall clock, paid back at the next frames)."""
        now = self._clock()
        self.owed += (now - self._last) * scale
        self._last = now
        if self.owed > self.max_lag * scale:
            self.lagging += 1
            self.dropped += self.owed - self.max_lag * scale
            self.owed = self.max_lag * scale
        steps = int(self.owed / self.dt)
        if prompt and steps == 0 and self.owed > -self.dt:
            steps = 1
        self.owed -= steps * self.dt
        return steps
