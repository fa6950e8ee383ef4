"""The unicycle tracking law (Kanayama et al. 1990) and wheel-speed mapping.

Kanayama, Kimura, Miyazaki, Noguchi, "A stable tracking control method for an
autonomous mobile robot", ICRA 1990: with the pose error (ex, ey, etheta) in the
robot frame, v = v_r cos(etheta) + kx ex and w = w_r + v_r (ky ey + ktheta sin(etheta)).

Kanayama's heading terms vanish at v_r = 0, so a turn in place would be open loop;
``kturn sin(etheta)`` is added to w (a common variant) so the yaw is tracked there too.
"""
from __future__ import annotations

import dataclasses
import math


@dataclasses.dataclass(frozen=True)
class Gains:
    """Kanayama gains: kx [1/s], ky [1/m^2], ktheta [1/m], and kturn [1/s] for the yaw at rest."""

    kx: float = 2.0
    ky: float = 8.0
    ktheta: float = 4.0
    kturn: float = 4.0


def tracking_command(pose: tuple[float, float, float], ref: tuple[float, float, float],
                     v_ref: float, w_ref: float, gains: Gains = Gains()) -> tuple[float, float]:
    """Forward speed [m/s] and turn rate [rad/s] that bring ``pose`` (x, y, yaw) onto ``ref``."""
    x, y, th = pose
    xr, yr, thr = ref
    c, s = math.cos(th), math.sin(th)
    ex = c * (xr - x) + s * (yr - y)
    ey = -s * (xr - x) + c * (yr - y)
    eth = math.atan2(math.sin(thr - th), math.cos(thr - th))
    v = v_ref * math.cos(eth) + gains.kx * ex
    w = w_ref + v_ref * (gains.ky * ey + gains.ktheta * math.sin(eth)) + gains.kturn * math.sin(eth)
    return v, w


def wheel_speeds(v: float, w: float, track: float, radius: float, limit: float) -> tuple[float, float]:
    """Left and right wheel angular speeds [rad/s] for (v, w), scaled down together to ``limit``."""
    left = (v - w * track / 2) / radius
    right = (v + w * track / 2) / radius
    peak = max(abs(left), abs(right))
    if peak > limit:
        left, right = left * limit / peak, right * limit / peak
    return left, right
