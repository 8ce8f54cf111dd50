"""Board time -> host time, the rule of the MAVLink bridge's BoardClock
(include/aerial_phri/bridge/board_clock.h, src/core/bridge/board_clock.cpp), ported line for line
because that class is C++ only (no Python binding) and the Crazyflie bridge is Python.

stamp = board_time + offset. The offset is the smallest (host_now - board_time) seen (the
least-delayed packet is the best estimate of the clock difference), so a stamp is never ahead of the
host clock at its arrival. It is re-synchronised (a jump, counted) when a packet disagrees with it by
more than `resync_threshold` (a Crazyflie reboot, drift). Times in seconds; board time in us.
"""
import math


class BoardClock(object):
    def __init__(self, resync_threshold=0.1):
        if not (isinstance(resync_threshold, (int, float)) and math.isfinite(resync_threshold)
                and resync_threshold > 0.0):
            raise ValueError('clock/resync_threshold must be > 0 (got %r)' % (resync_threshold,))
        self.resync_threshold = float(resync_threshold)
        self.offset = 0.0
        self.count = 0
        self.resyncs = 0

    def to_host(self, board_usec, host_now):
        """Host time (s) for a board time (us, integer) received at host time host_now (s)."""
        board = 1e-6 * float(board_usec)
        candidate = host_now - board
        if self.count == 0 or abs(candidate - self.offset) > self.resync_threshold:
            if self.count > 0:
                self.resyncs += 1
            self.offset = candidate
            self.count = 1
        else:
            if candidate < self.offset:
                self.offset = candidate
            self.count += 1
        return board + self.offset


class TimestampUnwrapper(object):
    """The Crazyflie's log timestamps are 24-bit milliseconds since boot (cflib log.py: three bytes,
    little endian): they wrap every 2^24 ms = 4.66 h. This keeps a 64-bit count: a step back by more
    than half the range is a wrap; a smaller step back is reordering and maps to the earlier epoch."""
    WRAP = 1 << 24

    def __init__(self):
        self.epoch = 0
        self.last = None

    def unwrap(self, ts24):
        if self.last is not None:
            if ts24 < self.last and self.last - ts24 > self.WRAP // 2:
                self.epoch += 1
            elif ts24 > self.last and ts24 - self.last > self.WRAP // 2 and self.epoch > 0:
                return (self.epoch - 1) * self.WRAP + ts24  # a late packet from before the wrap
        self.last = ts24
        return self.epoch * self.WRAP + ts24
