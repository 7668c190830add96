"""Shared by the benchmark scripts: one line that names the machine a result was measured on."""
import os
import platform


def machine():
    """'<cpu model>, <n> logical CPUs, <platform>' from /proc/cpuinfo (cpu 'unknown' elsewhere)."""
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{cpu}, {os.cpu_count()} logical CPUs, {platform.platform()}"
