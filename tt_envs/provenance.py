"""What a training session records about where it ran: the code's commit and the machine.

A shipped checkpoint's provenance names the commit of every session that trained it and the machine
each ran on, read at run time (CPU model, core count, accelerator), so a figure copied from it says
what hardware it was measured on. The teacher and the students share these two functions.
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys
from pathlib import Path
from typing import Any

__all__ = ["git_commit", "machine", "session_machines"]

#: the repository root of this checkout (``git`` runs here; outside a checkout the commit is None)
REPO_ROOT = Path(__file__).resolve().parent.parent


def git_commit(root: str | os.PathLike = REPO_ROOT) -> str | None:
    """``HEAD``'s hash in ``root``, with ``-dirty`` when tracked files differ from it; None outside git."""
    try:
        r = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10)
        if r.returncode != 0:
            return None
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                               capture_output=True, text=True, timeout=10).stdout.strip()
        return r.stdout.strip() + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return None


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine() -> dict[str, Any]:
    """The machine this process runs on: CPU model, logical cores (and how many this process may use),
    memory, OS, Python, and the torch accelerator when torch is already imported."""
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        usable = os.cpu_count()
    try:
        mem_gib = round(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30, 1)
    except (ValueError, OSError, AttributeError):
        mem_gib = None
    out: dict[str, Any] = {"cpu": _cpu_model(), "cores": os.cpu_count(), "usable_cores": usable, "memory_gib": mem_gib,
                           "os": platform.platform(), "python": platform.python_version()}
    torch = sys.modules.get("torch")
    if torch is not None:
        out["torch"] = torch.__version__
        out["gpu"] = torch.cuda.get_device_name(0) if torch.cuda.is_available() else None
    return out


def session_machines(sessions: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The distinct machines a run's sessions recorded, in first-use order (a session from before
    machines were recorded counts as ``{"recorded": False}``)."""
    out: list[dict[str, Any]] = []
    for s in sessions:
        m = s.get("machine") or {"recorded": False}
        if m not in out:
            out.append(m)
    return out
