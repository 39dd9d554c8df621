"""tinygl.algorithms: the algorithms under the pipeline (the book's chapter 8) as small readable
functions a student can call, print and compare with what tinygl's pipeline and canvas draw.

    from tinygl.algorithms import cohen_sutherland, bresenham, scanline_fill, zbuffer, painter
"""
from tinygl.algorithms.antialias import antialiased_line, area_coverage, ideal_line
from tinygl.algorithms.clipping import (clip_polygon_to_plane, cohen_sutherland, liang_barsky, outcode,
                                        sutherland_hodgman, sutherland_hodgman_homogeneous)
from tinygl.algorithms.hidden import (book_area, can_paint_before, depth_sort, faces_viewer, is_back_facing,
                                      painter, scanline_hsr, zbuffer)
from tinygl.algorithms.lines import bresenham, dda
from tinygl.algorithms.polygons import (ear_clip, edge_buckets, flood_fill, inside_even_odd, inside_winding,
                                        scanline_fill, signed_area, winding_number)

__all__ = ["antialiased_line", "area_coverage", "ideal_line", "clip_polygon_to_plane", "cohen_sutherland",
           "liang_barsky", "outcode", "sutherland_hodgman", "sutherland_hodgman_homogeneous", "book_area",
           "can_paint_before", "depth_sort", "faces_viewer", "is_back_facing", "painter", "scanline_hsr", "zbuffer",
           "bresenham", "dda", "ear_clip", "edge_buckets", "flood_fill", "inside_even_odd", "inside_winding",
           "scanline_fill", "signed_area", "winding_number"]
