"""Ray, the optional scale-out backend of ``thinktwice eval`` and ``thinktwice collect``."""

from __future__ import annotations

from typing import Any

__all__ = ["init_ray"]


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
