"""Real-time scheduling for the link's two ends (the bridge's threads, the emulated board), no rclpy."""
from __future__ import annotations

import os

__all__ = ["set_fifo"]


def set_fifo(priority: int) -> OSError | None:
    """SCHED_FIFO at ``priority`` (1-99) for the calling thread and the threads and processes it starts from now
    on; 0 returns it to normal scheduling (SCHED_OTHER). Returns the machine's refusal (no CAP_SYS_NICE or rtprio
    limit), None when it took.
    """
    if not 0 <= priority <= 99:
        raise ValueError(f"priority must be 0 (normal) to 99, got {priority}")
    policy = os.SCHED_FIFO if priority else os.SCHED_OTHER
    try:
        os.sched_setscheduler(0, policy, os.sched_param(priority))
    except OSError as err:
        return err
    return None
