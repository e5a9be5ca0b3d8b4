"""What every benchmark script records: the machine and load, and where results go."""

from __future__ import annotations

import json
import math
import os
import platform

__all__ = ["machine", "write_results"]


def machine() -> dict:
    """CPU model, cores, load average (1/5/15 min), Python and platform."""
    model = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    load = os.getloadavg() if hasattr(os, "getloadavg") else (math.nan,) * 3
    return {
        "nproc": os.cpu_count(),
        "cpu": model,
        "load_1_5_15": [round(x, 2) for x in load],
        "python": platform.python_version(),
        "platform": platform.platform(),
    }


def write_results(res: dict, text: str, json_path=None, markdown_path=None) -> None:
    """Print the Markdown ``text``; write it and the figures ``res`` where asked."""
    print(text)
    if markdown_path:
        with open(markdown_path, "w") as fh:
            fh.write(text)
    if json_path:
        with open(json_path, "w") as fh:
            json.dump(res, fh, indent=1, default=str)
