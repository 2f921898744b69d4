"""What the worker pools of ``thinktwice eval`` and ``thinktwice collect`` share: Ray, the optional
scale-out backend, and workers that end with their parent."""

from __future__ import annotations

import os
import threading
import time
from typing import Any

__all__ = ["init_ray", "exit_with_parent"]


def exit_with_parent(parent_pid: int, poll_s: float = 0.5) -> None:
    """End this process as soon as its parent is gone: a kill -9 or SIGTERM of the parent leaves no
    one to stop its pool, whose orphans would go on using the cores (and writing episodes)."""

    def watch() -> None:
        while True:
            if os.getppid() != parent_pid:
                os._exit(3)
            time.sleep(poll_s)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


def init_ray(address: str | None = None) -> Any:
    """The ``ray`` module, initialised once per process: a local ``ray.init()``, or connected to the
    cluster at ``address``. A clear error names the extra to install when ray is missing."""
    try:
        import ray
    except ImportError:
        raise RuntimeError("--backend ray: ray is not installed (pip install 'thinktwice-gym[ray]')") from None
    if not ray.is_initialized():
        ray.init(address=address) if address else ray.init()
    return ray
