"""The virtual trackball of book 4.13.2 with the quaternions of 4.14: drag to rotate, coasting
after release, the rotation kept as one quaternion updated incrementally (4.13.4).

The finger's clip-coordinate position is lifted onto the unit hemisphere (trackballView); two
successive points p1, p2 give the axis n = p1 x p2 and the angle asin|n|; the orientation is
q <- quat(angle, n) q. After the finger lifts, the last angular velocity keeps turning the ball
(the frictionless trackball) until the next touch. A joystick turns it at a rate instead.
"""
from __future__ import annotations

import math

import numpy as np

from tinygl.mv import multq, quat, quat_to_matrix

COAST_MIN_DEG_PER_S = 1.0      # slower than this on release: the ball stops
STICK_DEG_PER_S = 180.0        # full stick deflection turns the ball this fast
RELEASE_STILL_MS = 100         # a finger that rested this long before lifting leaves the ball still


def trackball_view(x: float, y: float) -> np.ndarray:
    """Clip point -> unit vector on the trackball: (x, y, sqrt(1 - x^2 - y^2)), or on the rim outside it."""
    d = x * x + y * y
    if d < 1.0:
        return np.array([x, y, math.sqrt(1.0 - d)])
    a = 1.0 / math.sqrt(d)
    return np.array([x * a, y * a, 0.0])


class Trackball:
    """``start/move/end(clipX, clipY, t_ms)`` from a touch; ``update(t_ms)`` each frame (coasting,
    stick); ``matrix()`` is the rotation as a mat4; ``attach(window)`` wires the window's events."""

    def __init__(self, coast: bool = True, stick_rate: float = STICK_DEG_PER_S) -> None:
        self.q = np.array([1.0, 0.0, 0.0, 0.0])
        self.coast = coast
        self.stick_rate = stick_rate
        self.tracking = False
        self.axis = np.array([0.0, 0.0, 1.0])
        self.velocity = 0.0            # degrees per millisecond while coasting
        self._last: np.ndarray | None = None
        self._last_t = 0.0
        self._updated_t: float | None = None
        self.stick = (0.0, 0.0)

    @property
    def moving(self) -> bool:
        return self.velocity != 0.0 or self.stick != (0.0, 0.0)

    def rotate(self, degrees: float, axis) -> None:
        """Incremental rotation: q <- quat(degrees, axis) q (normalized against drift)."""
        q = multq(quat(degrees, axis), self.q)
        self.q = q / np.linalg.norm(q)

    def start(self, x: float, y: float, t_ms: float) -> None:
        self.tracking = True
        self.velocity = 0.0
        self._last, self._last_t = trackball_view(x, y), t_ms

    def move(self, x: float, y: float, t_ms: float) -> None:
        if not self.tracking:
            return
        cur = trackball_view(x, y)
        n = np.cross(self._last, cur)
        s = float(np.linalg.norm(n))
        if s > 1e-9:
            angle = math.degrees(math.asin(min(1.0, s)))
            self.axis = n / s
            self.rotate(angle, self.axis)
            dt = t_ms - self._last_t
            self.velocity = angle / dt if dt > 0 else 0.0
            self._last_t = t_ms
        self._last = cur

    def end(self, t_ms: float) -> None:
        self.tracking = False
        if (not self.coast or t_ms - self._last_t > RELEASE_STILL_MS
                or self.velocity * 1000.0 < COAST_MIN_DEG_PER_S):
            self.velocity = 0.0
        self._updated_t = t_ms

    def update(self, t_ms: float) -> None:
        """Advance coasting and stick rotation to ``t_ms`` (call once per frame)."""
        if self._updated_t is None:
            self._updated_t = t_ms
        dt = t_ms - self._updated_t
        self._updated_t = t_ms
        if dt <= 0 or self.tracking:
            return
        if self.velocity:
            self.rotate(self.velocity * dt, self.axis)
        sx, sy = self.stick
        if sx or sy:   # stick right turns the front to the right (about +y), stick down about +x
            axis = np.array([sy, sx, 0.0])
            self.rotate(self.stick_rate * math.hypot(sx, sy) * dt / 1000.0, axis)

    def stop(self) -> None:
        self.velocity = 0.0

    def matrix(self):
        return quat_to_matrix(self.q)

    def attach(self, target) -> "Trackball":
        """Listen to a window's touch and joystick events."""
        target.addEventListener("touchstart", lambda e: self.start(e.clipX, e.clipY, e.timeStamp))
        target.addEventListener("touchmove", lambda e: self.move(e.clipX, e.clipY, e.timeStamp))
        target.addEventListener("touchend", lambda e: self.end(e.timeStamp))

        def stick(e) -> None:
            self.stick = (e.stickX, e.stickY)
        target.addEventListener("joystick", stick)
        return self
