"""Weather × daylight looks for the cameras (SPEC §5): colour transforms, fog, wet roads, night lights.

A :class:`WeatherSpec` holds CARLA-like ``WeatherParameters`` (cloudiness, precipitation, wetness/
deposits, fog density in 0..100, sun altitude/azimuth in degrees). The six Longest6 weathers
(``Cloudy, Wet, MidRain, WetCloudy, HardRain, SoftRain``) plus ``Clear`` take CARLA 0.9.10's preset
values; the six daylights (``Night, Twilight, Dawn, Morning, Noon, Sunset``) are sun altitudes
(−80°, −6°, 6°, 35°, 75°, 15°; Dawn in the east, Sunset in the west). The default, ``ClearNoon``, is the
identity: the renderer's neutral palette, no post-processing, zero cost.

What a look changes (:meth:`WeatherSpec.look` → :class:`Look`):

* the **palette** (the 256-entry material → colour table the renderer maps its material image
  through, so this part is free per frame): brightness (sun altitude, clouds, rain), tint (warm low
  sun, blue twilight/night), shading contrast between sunlit and shaded faces (flat when overcast or
  dark), desaturation under clouds, sky gradient; wet roads darker; at night everything dark except
  emissive materials (lit traffic-light lamps, vehicle head/tail lights, street lamps) and the ground in
  the street lamps' light pools;
* per pixel, only for non-neutral looks: **fog/rain haze** towards the horizon colour with depth
  (``1 − exp(−k · depth)``) and the **wet sheen** (road pixels blended towards the sky colour at grazing
  angles; on the ground the depth fixes the angle), both folded into one (material × depth bin) colour
  table (:meth:`Look.depth_table`) gathered once per pixel; at night the **ego's headlight** cone on
  the ground in front (a fixed per-camera gain image).

Semantic and depth images never change with the weather.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

__all__ = ["WeatherSpec", "Look", "WEATHERS", "DAYLIGHTS", "LONGEST6_WEATHERS", "LONGEST6_DAYLIGHTS"]

#: name -> (cloudiness, precipitation, wetness (deposits), fog density), CARLA 0.9.10 preset values.
WEATHERS: dict[str, tuple[float, float, float, float]] = {
    "Clear": (15.0, 0.0, 0.0, 0.0),
    "Cloudy": (80.0, 0.0, 0.0, 0.0),
    "Wet": (20.0, 0.0, 50.0, 0.0),
    "WetCloudy": (80.0, 0.0, 50.0, 0.0),
    "MidRain": (80.0, 30.0, 50.0, 0.0),
    "HardRain": (100.0, 100.0, 90.0, 0.0),
    "SoftRain": (70.0, 15.0, 50.0, 0.0),
}
#: name -> (sun altitude, sun azimuth) in degrees; azimuth in the world yaw convention (0 = +x east,
#: positive clockwise seen from above, i.e. 90 = south).
DAYLIGHTS: dict[str, tuple[float, float]] = {
    "Night": (-80.0, 0.0),
    "Twilight": (-6.0, 180.0),
    "Dawn": (6.0, 0.0),
    "Morning": (35.0, 30.0),
    "Noon": (75.0, 60.0),
    "Sunset": (15.0, 180.0),
}
#: SPEC §5: Longest6 draws one of each weather × daylight pair.
LONGEST6_WEATHERS = ("Cloudy", "Wet", "MidRain", "WetCloudy", "HardRain", "SoftRain")
LONGEST6_DAYLIGHTS = ("Night", "Twilight", "Dawn", "Morning", "Noon", "Sunset")

_NEUTRAL = (15.0, 0.0, 0.0, 0.0, 75.0, 60.0)


def _smoothstep(a: float, b: float, x: float) -> float:
    t = min(max((x - a) / (b - a), 0.0), 1.0)
    return t * t * (3.0 - 2.0 * t)


@dataclass(frozen=True)
class WeatherSpec:
    """CARLA-like weather parameters (0..100 scales, degrees); see the module docstring."""

    name: str = "ClearNoon"
    cloudiness: float = 15.0
    precipitation: float = 0.0
    wetness: float = 0.0
    fog_density: float = 0.0
    sun_altitude: float = 75.0
    sun_azimuth: float = 60.0

    def __post_init__(self) -> None:
        for k in ("cloudiness", "precipitation", "wetness", "fog_density"):
            v = getattr(self, k)
            if not (isinstance(v, (int, float)) and 0.0 <= v <= 100.0):
                raise ValueError(f"WeatherSpec.{k}: expected a number in [0, 100], got {v!r}")
        if not (isinstance(self.sun_altitude, (int, float)) and -90.0 <= self.sun_altitude <= 90.0):
            raise ValueError(f"WeatherSpec.sun_altitude: expected degrees in [-90, 90], got {self.sun_altitude!r}")
        if not (isinstance(self.sun_azimuth, (int, float)) and math.isfinite(self.sun_azimuth)):
            raise ValueError(f"WeatherSpec.sun_azimuth: expected finite degrees, got {self.sun_azimuth!r}")

    @classmethod
    def from_names(cls, weather: str = "Clear", daylight: str = "Noon") -> "WeatherSpec":
        """E.g. ``from_names("WetCloudy", "Sunset")``; names of :data:`WEATHERS` and :data:`DAYLIGHTS`."""
        if weather not in WEATHERS:
            raise ValueError(f"weather: unknown weather {weather!r}; known: {', '.join(WEATHERS)}")
        if daylight not in DAYLIGHTS:
            raise ValueError(f"daylight: unknown daylight {daylight!r}; known: {', '.join(DAYLIGHTS)}")
        c, p, w, f = WEATHERS[weather]
        alt, az = DAYLIGHTS[daylight]
        return cls(f"{weather}{daylight}", c, p, w, f, alt, az)

    @classmethod
    def from_preset(cls, name: str) -> "WeatherSpec":
        """A CARLA-style preset name such as ``"ClearNoon"``, ``"HardRainSunset"``, ``"WetCloudyNight"``."""
        m = re.fullmatch(r"(%s)(%s)" % ("|".join(sorted(WEATHERS, key=len, reverse=True)), "|".join(DAYLIGHTS)), str(name))
        if m is None:
            raise ValueError(f"weather preset: cannot parse {name!r} as <weather><daylight>, e.g. 'WetCloudySunset'")
        return cls.from_names(m.group(1), m.group(2))

    @property
    def is_neutral(self) -> bool:
        """True for the identity look (ClearNoon's parameters)."""
        return (self.cloudiness, self.precipitation, self.wetness, self.fog_density, self.sun_altitude,
                self.sun_azimuth) == _NEUTRAL

    @property
    def sun_direction(self) -> np.ndarray:
        """Unit world-frame horizontal direction towards the sun ``(cos az, sin az)``."""
        a = math.radians(self.sun_azimuth)
        return np.array([math.cos(a), math.sin(a)])

    def look(self, palette) -> "Look":
        return Look.build(self, palette)


#: Depth bins of :meth:`Look.depth_table` (material x depth bin -> colour), bin = min(depth / step, 255).
DEPTH_BINS = 256


@dataclass(frozen=True)
class Look:
    """Everything the renderer applies for one weather: palette and per-pixel effect parameters."""

    lut: np.ndarray  # (256, 3) uint8 material -> RGB
    shades: tuple[float, float, float, float]
    fog_k: float  # 1/m; 0 = no fog
    fog_rgb: np.ndarray  # (3,) uint8
    sheen: float  # 0..1 wet-road sky reflection strength; 0 = none
    sheen_rgb: np.ndarray  # (3,) uint8
    headlights: float  # 0..1 strength of the ego's headlight cone; 0 = off
    neutral: bool
    road_like: np.ndarray | None = None  # (256,) bool: materials with the wet sheen

    @property
    def depth_step(self) -> float:
        """Metres per depth bin of :meth:`depth_table`: fine enough for the sheen, long enough for fog."""
        far = 160.0 if self.fog_k <= 0.0 else min(max(5.0 / self.fog_k, 160.0), 1000.0)
        return far / (DEPTH_BINS - 1)

    def depth_table(self, camera_height: float = 2.5) -> np.ndarray:
        """(256, DEPTH_BINS, 3) uint8 colour image: row = material, column = depth bin.

        Folds the depth-dependent effects into one gather per pixel: the wet sheen of road-like
        materials (sky colour reflected at grazing angles; on the ground the depth fixes the angle,
        ``tan a = camera_height / depth``) and the fog towards ``fog_rgb`` (``1 - exp(-k depth)``).
        """
        key = ("_table", round(camera_height, 3))
        cache = self.__dict__.setdefault("_cache", {})
        if key in cache:
            return cache[key]
        d = (np.arange(DEPTH_BINS) + 0.5) * self.depth_step
        d[-1] = 1000.0  # the last bin holds everything beyond, the sky included
        col = np.repeat(self.lut.astype(np.float64)[:, None, :], DEPTH_BINS, axis=1)  # (256, B, 3)
        if self.sheen > 0.0 and self.road_like is not None:
            ang = np.arctan2(camera_height, d)
            w = self.sheen * (1.0 - np.sin(ang)) ** 5
            rl = self.road_like
            col[rl] = col[rl] * (1.0 - w[None, :, None]) + self.sheen_rgb.astype(np.float64) * w[None, :, None]
        if self.fog_k > 0.0:
            a = 1.0 - np.exp(-self.fog_k * d)
            col = col * (1.0 - a[None, :, None]) + self.fog_rgb.astype(np.float64) * a[None, :, None]
        cache[key] = table = np.ascontiguousarray(np.clip(np.rint(col), 0, 255).astype(np.uint8))
        return table

    @classmethod
    def build(cls, w: WeatherSpec, palette) -> "Look":
        if w.is_neutral:
            return cls(palette.rgb.copy(), (1.08, 1.0, 0.8, 0.62), 0.0, np.zeros(3, np.uint8), 0.0,
                       np.zeros(3, np.uint8), 0.0, True)
        e = float(w.sun_altitude)
        cloud = w.cloudiness / 100.0
        rain = w.precipitation / 100.0
        wet = min(1.0, w.wetness / 100.0 + 0.5 * rain)
        day = _smoothstep(-14.0, 8.0, e)  # 0 night .. 1 day
        sun_up = max(math.sin(math.radians(e)), 0.0) / math.sin(math.radians(75.0))
        direct = min(sun_up, 1.0) ** 0.5 * max(0.0, 1.0 - cloud) / (1.0 - 0.15)
        direct = min(direct, 1.0)
        # camera exposure partly compensates: overall gain relative to ClearNoon
        gain = (0.09 + 0.91 * day) * (1.0 - 0.22 * max(cloud - 0.15, 0.0)) * (1.0 - 0.18 * rain)
        warm = day * math.exp(-max(e, 0.0) / 12.0) * max(0.0, 1.0 - cloud)
        blue = 1.0 - day
        tint = np.array([1.0 + 0.16 * warm - 0.25 * blue, 1.0 - 0.03 * warm - 0.12 * blue, 1.0 - 0.28 * warm + 0.12 * blue])
        neutral_shades = np.array([1.08, 1.0, 0.8, 0.62])
        flat = 0.86
        shades = flat + direct * (neutral_shades - flat)
        base = palette.base_rgb.astype(np.float64)
        rgb = base.copy()
        solid = palette.shade >= 0
        rgb[solid] *= shades[palette.shade[solid]][:, None]
        # wet surfaces are darker
        rgb[palette.road_like] *= 1.0 - 0.38 * wet
        rgb *= gain * tint
        # desaturate under clouds / rain
        sat = 1.0 - 0.3 * max(cloud - 0.15, 0.0) - 0.15 * rain
        lum = rgb @ np.array([0.299, 0.587, 0.114])
        rgb = lum[:, None] + sat * (rgb - lum[:, None])
        # street lamps light their pools at night
        night = 1.0 - day
        rgb[palette.lit_pool] += night * base[palette.lit_pool] * np.array([0.5, 0.45, 0.36])
        # sky gradient
        zen_day, hor_day = np.array([70.0, 120.0, 200.0]), np.array([175.0, 205.0, 232.0])
        zen_set, hor_set = np.array([62.0, 84.0, 140.0]), np.array([240.0, 156.0, 96.0])
        zen_tw, hor_tw = np.array([22.0, 30.0, 70.0]), np.array([118.0, 92.0, 112.0])
        zen_n, hor_n = np.array([4.0, 6.0, 14.0]), np.array([18.0, 22.0, 34.0])
        if e >= 0:
            lowsun = math.exp(-e / 10.0)
            zen = zen_day * (1 - lowsun) + zen_set * lowsun
            hor = hor_day * (1 - lowsun) + hor_set * lowsun
        else:
            t = _smoothstep(-14.0, 0.0, e)
            zen = zen_n * (1 - t) + zen_tw * t
            hor = hor_n * (1 - t) + hor_tw * t
        grey_z, grey_h = np.array([150.0, 154.0, 160.0]), np.array([196.0, 198.0, 202.0])
        ov = min(1.0, cloud * 1.1) if cloud > 0.3 else 0.0
        dim = 0.09 + 0.91 * day
        zen = zen * (1 - ov) + grey_z * ov * dim * (1 - 0.3 * rain)
        hor = hor * (1 - ov) + grey_h * ov * dim * (1 - 0.3 * rain)
        sky_idx = np.nonzero(palette.sky)[0]
        for i, m in enumerate(sky_idx):
            t = i / max(len(sky_idx) - 1, 1)
            rgb[m] = zen * (1 - t) + hor * t
        # emissive materials: their day colour by day, their glow at night
        em = palette.emissive
        rgb[em] = base[em] * max(gain, 0.35) * (1 - night) + palette.glow[em].astype(np.float64) * night
        lut = np.clip(np.rint(rgb), 0, 255).astype(np.uint8)
        fog_k = 0.012 * rain + 0.03 * (w.fog_density / 100.0) + 0.0009 * max(cloud - 0.3, 0.0)
        fog_rgb = np.clip(np.rint(hor), 0, 255).astype(np.uint8)
        sheen = 0.5 * wet
        headlights = night  # the ego's low beams light the road in the dark only
        return cls(lut, tuple(float(s) for s in shades), float(fog_k), fog_rgb, float(sheen), fog_rgb.copy(),
                   float(headlights), False, palette.road_like.copy())
