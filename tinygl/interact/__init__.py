"""Interaction techniques: the virtual trackball (4.13), picking by bounding volumes and ray
casting (3.9), rubber-band lines and interactive model building (3.10)."""
from tinygl.interact.building import PolygonBuilder, RubberBand
from tinygl.interact.picking import Hit, Pickable, pick, ray_aabb, ray_from_clip, ray_triangles
from tinygl.interact.trackball import Trackball, trackball_view

__all__ = ["Trackball", "trackball_view", "Hit", "Pickable", "pick", "ray_aabb", "ray_from_clip",
           "ray_triangles", "RubberBand", "PolygonBuilder"]
