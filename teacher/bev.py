"""The teacher's BEV raster and state vector, read from a :class:`~tt_envs.world.World`.

Roach's BEV (SPEC §7) is 192×192 px at 5 px/m with the ego 40 px (8 m) above the bottom edge, a
16 px (3.2 m) route and 6 px (1.2 m) stop lines. The teacher defaults to **the same field of view at
half the resolution**: 96×96 px at 2.5 px/m, ego 20 px (8 m) above the bottom, route 8 px, stop
lines 3 px (x ∈ [−8, 30.4] m, y ∈ [−19.2, 19.2] m as Roach). Every pixel-sized parameter defaults
to Roach's metric size at the chosen resolution, so any (size, ppm) keeps Roach's geometry.
Pedestrians are drawn at least 1.6 m wide (Roach's code; SPEC's 0.8 m would be 2 px here), for a
raster at half Roach's resolution; ``pedestrian_min_side_m=None`` gives SPEC's 0.8 m.

The World's own renderer only takes ``bev_size`` / ``bev_pixels_per_meter`` (its ego offset and
thicknesses are Roach's pixel values), so the teacher owns a :class:`BevRenderer` per town and
renders through :func:`render_bev`, which lends it to ``World.render_bev`` for one call.
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field

from tt_envs import constants as C
from tt_envs.config import ConfigModel
from tt_envs.envs.route_env import GEAR_STEP_MS
from tt_envs.sensors.bev import BevConfig, BevRenderer
from tt_envs.world import static_layers

__all__ = ["TeacherBevSpec", "make_renderer", "render_bev", "roach_state", "GEAR_STEP_MS"]

#: Roach's metric sizes (SPEC §7 at 5 px/m).
_EGO_BEHIND_M = C.BEV_EGO_FROM_BOTTOM_PX / C.BEV_PIXELS_PER_METER  # 8 m
_ROUTE_THICK_M = C.BEV_ROUTE_THICKNESS_PX / C.BEV_PIXELS_PER_METER  # 3.2 m
_LIGHT_THICK_M = 6 / C.BEV_PIXELS_PER_METER  # 1.2 m


class TeacherBevSpec(ConfigModel):
    """Raster of the teacher; ``None`` pixel sizes follow Roach's metric sizes at this resolution."""

    size_px: Annotated[int, Field(strict=True, ge=8)] = 96
    pixels_per_meter: Annotated[float, Field(strict=True, gt=0.0)] = 2.5
    ego_from_bottom_px: Annotated[int, Field(strict=True, ge=0)] | None = None
    route_thickness_px: Annotated[int, Field(strict=True, ge=1)] | None = None
    light_thickness_px: Annotated[int, Field(strict=True, ge=1)] | None = None
    #: None: SPEC's 0.8 m minimum side; the recipe's 1.6 is Roach's code (half-extent clamp 0.8 m): at
    #: half Roach's resolution the clone drove into side-on pedestrians drawn 2 px wide
    pedestrian_min_side_m: Annotated[float, Field(strict=True, gt=0.0)] | None = 1.6

    def bev_config(self) -> BevConfig:
        p = float(self.pixels_per_meter)
        ego = self.ego_from_bottom_px if self.ego_from_bottom_px is not None else int(round(_EGO_BEHIND_M * p))
        route = self.route_thickness_px if self.route_thickness_px is not None else max(1, int(round(_ROUTE_THICK_M * p)))
        light = self.light_thickness_px if self.light_thickness_px is not None else max(1, int(round(_LIGHT_THICK_M * p)))
        ped = {} if self.pedestrian_min_side_m is None else {"pedestrian_min_side_m": float(self.pedestrian_min_side_m)}
        return BevConfig(size_px=int(self.size_px), pixels_per_meter=p, ego_from_bottom_px=int(ego),
                         route_thickness_px=int(route), light_thickness_px=int(light), **ped)

    @property
    def shape(self) -> tuple[int, int, int]:
        return (C.BEV_NUM_CHANNELS, int(self.size_px), int(self.size_px))


def make_renderer(world, spec: TeacherBevSpec) -> BevRenderer:
    """A renderer of ``spec`` for the world's town (static rasters cached per town and ppm)."""
    return BevRenderer(spec.bev_config(), static_layers(world.cmap, spec.pixels_per_meter))


def render_bev(world, renderer: BevRenderer) -> np.ndarray:
    """``world.render_bev()`` drawn with ``renderer`` (a fresh (15, H, W) uint8 array)."""
    old = world.bev, world.bev_config
    world.bev, world.bev_config = renderer, renderer.config
    try:
        return np.array(world.render_bev(), copy=True)
    finally:
        world.bev, world.bev_config = old


def roach_state(world) -> np.ndarray:
    """The 6-d Roach state (previous throttle, steer, brake, gear/5, ego-frame vx, vy), as the env."""
    m = world.measurements()
    gear = 0.0 if m.speed < 0.1 else min(1.0 + m.speed // GEAR_STEP_MS, 5.0)
    return np.array([*m.control, gear / 5.0, *m.velocity], np.float32)
