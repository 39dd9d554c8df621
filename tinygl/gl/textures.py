"""The context's texture calls: texture objects and units, image specification, parameters, mipmaps, completeness.

A texture image is an (H, W, 4) uint8 RGBA array, row 0 = t = 0 (tinygl.gl.texture_formats). A draw hands every
sampler uniform of the program its unit's texture as a ``sampler.BoundTexture`` (the packed chain), or an
incomplete one, which samples (0, 0, 0, 1). Completeness is OpenGL ES 2.0 section 3.7.10 plus WebGL 1's
non-power-of-two rule: an NPOT texture needs CLAMP_TO_EDGE in s and t and a min filter without mipmaps.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tinygl.gl import enums as E
from tinygl.gl import texture_formats as F
from tinygl.gl.arguments import as_glint
from tinygl.gl.errors import ErrorState
from tinygl.gl.limits import MAX_CUBE_MAP_TEXTURE_SIZE, MAX_TEXTURE_SIZE, MAX_TEXTURE_UNITS
from tinygl.gl.pixels import read_window
from tinygl.pipeline import sampler as S

CUBE_FACES = tuple(E.TEXTURE_CUBE_MAP_POSITIVE_X + i for i in range(6))
IMAGE_TARGETS = (E.TEXTURE_2D, *CUBE_FACES)
MIN_FILTERS = {E.NEAREST: S.NEAREST, E.LINEAR: S.LINEAR, E.NEAREST_MIPMAP_NEAREST: S.NEAREST_MIPMAP_NEAREST,
               E.LINEAR_MIPMAP_NEAREST: S.LINEAR_MIPMAP_NEAREST, E.NEAREST_MIPMAP_LINEAR: S.NEAREST_MIPMAP_LINEAR,
               E.LINEAR_MIPMAP_LINEAR: S.LINEAR_MIPMAP_LINEAR}
MAG_FILTERS = {E.NEAREST: S.NEAREST, E.LINEAR: S.LINEAR}
WRAPS = {E.REPEAT: S.REPEAT, E.CLAMP_TO_EDGE: S.CLAMP_TO_EDGE, E.MIRRORED_REPEAT: S.MIRRORED_REPEAT}
_PARAM_VALUES = {E.TEXTURE_MIN_FILTER: MIN_FILTERS, E.TEXTURE_MAG_FILTER: MAG_FILTERS, E.TEXTURE_WRAP_S: WRAPS,
                 E.TEXTURE_WRAP_T: WRAPS}
_PARAM_FIELDS = {E.TEXTURE_MIN_FILTER: "min_filter", E.TEXTURE_MAG_FILTER: "mag_filter", E.TEXTURE_WRAP_S: "wrap_s",
                 E.TEXTURE_WRAP_T: "wrap_t"}
_SAMPLER_TARGETS = {"sampler2D": E.TEXTURE_2D, "samplerCube": E.TEXTURE_CUBE_MAP}


def _is_pot(n: int) -> bool:
    return n > 0 and n & (n - 1) == 0


def _mip_count(width: int, height: int) -> int:
    """Levels of a full chain down to 1x1: floor(log2(max(w, h))) + 1."""
    return max(int(width), int(height)).bit_length()


@dataclass
class TextureImage:
    """One image of a texture: its size, WebGL format and type, and the RGBA8 texels (row 0 = t = 0)."""

    width: int
    height: int
    format: int
    type: int
    data: np.ndarray  # (height, width, 4) uint8

    @property
    def bits(self) -> tuple[int, int, int, int]:
        """(r, g, b, a) bits of the format (luminance counts as r = g = b)."""
        return F.BITS[(self.format, self.type)]


class Texture:
    """WebGLTexture: one 2D texture or cube map (its target is fixed by the first bindTexture)."""

    def __init__(self, context: Any) -> None:
        self.context = context
        self.target: int | None = None
        self.deleted = False
        self.faces: list[dict[int, TextureImage]] = [{}]
        self.min_filter = E.NEAREST_MIPMAP_LINEAR
        self.mag_filter = E.LINEAR
        self.wrap_s = E.REPEAT
        self.wrap_t = E.REPEAT
        self.version = 0
        self._packed: tuple[int, tuple[np.ndarray, np.ndarray, np.ndarray]] | None = None

    def image(self, face: int, level: int) -> TextureImage | None:
        """The image of a face (0 for TEXTURE_2D, 0..5 for the cube faces in enum order) and level, or None."""
        return self.faces[face].get(level) if face < len(self.faces) else None

    def set_image(self, face: int, level: int, image: TextureImage) -> None:
        """Specify (or replace) one image."""
        self.faces[face][level] = image
        self.version += 1

    def _chain(self, face: int, base: TextureImage, mipmapped: bool) -> list[TextureImage] | None:
        """The images sampling uses on a face (level 0, or the full mip chain), None if incomplete."""
        if not mipmapped:
            return [base]
        chain = []
        for level in range(_mip_count(base.width, base.height)):
            img = self.faces[face].get(level)
            w, h = max(base.width >> level, 1), max(base.height >> level, 1)
            if img is None or (img.width, img.height, img.format, img.type) != (w, h, base.format, base.type):
                return None
            chain.append(img)
        return chain

    def complete_chains(self) -> list[list[TextureImage]] | None:
        """Every face's chain if the texture is complete (ES 2.0 3.7.10 and WebGL's NPOT rule), else None."""
        base = self.image(0, 0)
        if base is None or base.width == 0 or base.height == 0:
            return None
        mipmapped = MIN_FILTERS[self.min_filter] >= S.NEAREST_MIPMAP_NEAREST
        if not (_is_pot(base.width) and _is_pot(base.height)):
            if mipmapped or self.wrap_s != E.CLAMP_TO_EDGE or self.wrap_t != E.CLAMP_TO_EDGE:
                return None
        chains = []
        for face in range(len(self.faces)):
            img = self.image(face, 0)
            if img is None or (img.width, img.height, img.format, img.type) != (
                    base.width, base.height, base.format, base.type):
                return None
            chain = self._chain(face, img, mipmapped)
            if chain is None:
                return None
            chains.append(chain)
        return chains

    def packed(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(texels, levels, params) for the sampler, rebuilt when an image or parameter changed.

        The images sampled become views of the packed texels, so writes into them (texSubImage2D, rendering
        into an attached level) are seen by sampling without a repack.
        """
        if self._packed is not None and self._packed[0] == self.version:
            return self._packed[1]
        chains = self.complete_chains()
        if chains is None:
            arrays = (S.INCOMPLETE_TEXELS, S.INCOMPLETE_LEVELS, S.INCOMPLETE_PARAMS)
        else:
            kind = S.KIND_CUBE if self.target == E.TEXTURE_CUBE_MAP else S.KIND_2D
            arrays = S.pack([[img.data for img in chain] for chain in chains], kind, MIN_FILTERS[self.min_filter],
                            MAG_FILTERS[self.mag_filter], WRAPS[self.wrap_s], WRAPS[self.wrap_t])
            for img, view in zip((img for chain in chains for img in chain), S.level_views(arrays[0], arrays[1])):
                img.data = view
        self._packed = (self.version, arrays)
        return arrays

    def __repr__(self) -> str:
        name = {E.TEXTURE_2D: "TEXTURE_2D", E.TEXTURE_CUBE_MAP: "TEXTURE_CUBE_MAP"}.get(self.target, "unbound")
        return f"<WebGLTexture {name}{' deleted' if self.deleted else ''}>"


class TextureCalls(ErrorState):
    """createTexture ... generateMipmap, and the sampler state a draw hands the pipeline."""

    _pixel_store: dict[int, Any]  # pixels.PixelCalls: UNPACK_* modes

    def _init_textures(self) -> None:
        """Unit 0 active; nothing bound on any of the MAX_TEXTURE_UNITS units."""
        self._active_unit = 0
        self._units: list[dict[int, Texture | None]] = [{E.TEXTURE_2D: None, E.TEXTURE_CUBE_MAP: None}
                                                       for _ in range(MAX_TEXTURE_UNITS)]

    # -- objects and units -------------------------------------------------------------------------------
    def createTexture(self) -> Texture:
        """A new WebGLTexture (its target is decided by the first bindTexture)."""
        return Texture(self)

    def isTexture(self, texture: Any) -> bool:
        """True for a live texture of this context that has been bound at least once."""
        return isinstance(texture, Texture) and texture.context is self and not texture.deleted and \
            texture.target is not None

    def activeTexture(self, texture: int) -> None:
        """Select the unit TEXTURE0 + i (0 <= i < MAX_COMBINED_TEXTURE_IMAGE_UNITS) later texture calls act on."""
        unit = as_glint(texture) - E.TEXTURE0
        if not 0 <= unit < MAX_TEXTURE_UNITS:
            return self._record(E.INVALID_ENUM)
        self._active_unit = unit
        return None

    def bindTexture(self, target: int, texture: Texture | None) -> None:
        """Bind a texture (or None) to TEXTURE_2D / TEXTURE_CUBE_MAP of the active unit; the target is for life."""
        target = as_glint(target)
        if target not in (E.TEXTURE_2D, E.TEXTURE_CUBE_MAP):
            return self._record(E.INVALID_ENUM)
        if texture is not None:
            if not self._owned(texture, Texture, "WebGLTexture"):
                return None
            if texture.target not in (None, target):
                return self._record(E.INVALID_OPERATION)
            if texture.target is None:
                texture.target = target
                texture.faces = [{} for _ in range(6 if target == E.TEXTURE_CUBE_MAP else 1)]
        self._units[self._active_unit][target] = texture
        return None

    def deleteTexture(self, texture: Texture | None) -> None:
        """Delete a texture: it is unbound from every unit of this context."""
        if texture is None or not self._owned(texture, Texture, "WebGLTexture"):
            return
        texture.deleted = True
        self._detach_texture(texture)  # framebuffer_objects.FramebufferObjects
        for unit in self._units:
            for target, bound in unit.items():
                if bound is texture:
                    unit[target] = None

    def _bound_texture(self, target: int) -> Texture | None:
        """The active unit's texture for target (TEXTURE_2D, TEXTURE_CUBE_MAP or a face), or None."""
        return self._units[self._active_unit][E.TEXTURE_CUBE_MAP if target in CUBE_FACES else target]

    # -- parameters ---------------------------------------------------------------------------------------
    def texParameteri(self, target: int, pname: int, param: int) -> None:
        """TEXTURE_MIN_FILTER, TEXTURE_MAG_FILTER, TEXTURE_WRAP_S, TEXTURE_WRAP_T of the bound texture."""
        self._tex_parameter(target, pname, param)

    def texParameterf(self, target: int, pname: int, param: float) -> None:
        """texParameteri with the value given as a float (GL converts it to the enum)."""
        try:
            value = int(float(param))
        except (TypeError, ValueError, OverflowError):
            raise TypeError(f"expected a number, got {type(param).__name__}") from None
        self._tex_parameter(target, pname, value)

    def _texture_at(self, target: int, valid: bool) -> Texture | None:
        """The active unit's texture for target, or None after recording INVALID_ENUM (``valid`` False: the
        target or parameter name is unknown) or INVALID_OPERATION (nothing bound)."""
        if not valid:
            self._record(E.INVALID_ENUM)
            return None
        texture = self._bound_texture(target)
        if texture is None:
            self._record(E.INVALID_OPERATION)
        return texture

    def _parameter_texture(self, target: int, pname: int) -> Texture | None:
        """The texture a parameter call names (TEXTURE_2D / TEXTURE_CUBE_MAP and a known pname)."""
        return self._texture_at(target, target in (E.TEXTURE_2D, E.TEXTURE_CUBE_MAP) and pname in _PARAM_VALUES)

    def _tex_parameter(self, target: Any, pname: Any, param: Any) -> None:
        target, pname, param = as_glint(target), as_glint(pname), as_glint(param)
        texture = self._parameter_texture(target, pname)
        if texture is None:
            return None
        if param not in _PARAM_VALUES[pname]:
            return self._record(E.INVALID_ENUM)
        setattr(texture, _PARAM_FIELDS[pname], param)
        texture.version += 1
        return None

    def getTexParameter(self, target: int, pname: int) -> int | None:
        """The bound texture's filter or wrap mode (INVALID_ENUM for other names, INVALID_OPERATION if none is bound)."""
        target, pname = as_glint(target), as_glint(pname)
        texture = self._parameter_texture(target, pname)
        return None if texture is None else getattr(texture, _PARAM_FIELDS[pname])

    # -- image specification -------------------------------------------------------------------------------
    def _image_texture(self, target: int) -> Texture | None:
        """The texture an image target (TEXTURE_2D or a cube face) of the active unit names."""
        return self._texture_at(target, target in IMAGE_TARGETS)

    def _image_target(self, target: int, level: int, width: int, height: int) -> tuple[Texture, int] | None:
        """Validate an image target, level and size (records the error); the bound texture and the face."""
        texture = self._image_texture(target)
        if texture is None:
            return None
        limit = MAX_CUBE_MAP_TEXTURE_SIZE if target in CUBE_FACES else MAX_TEXTURE_SIZE
        if level < 0 or level >= _mip_count(limit, limit) or width < 0 or height < 0 or \
                width > limit >> level or height > limit >> level:
            self._record(E.INVALID_VALUE)
            return None
        if target in CUBE_FACES and width != height:
            self._record(E.INVALID_VALUE)
            return None
        if level > 0 and not (_is_pot(width) and _is_pot(height)):  # WebGL 1: NPOT textures have one level
            self._record(E.INVALID_VALUE)
            return None
        return texture, (target - E.TEXTURE_CUBE_MAP_POSITIVE_X if target in CUBE_FACES else 0)

    def _unpack(self, rgba8: np.ndarray, fmt: int, gl_type: int) -> np.ndarray:
        """Apply UNPACK_FLIP_Y_WEBGL and UNPACK_PREMULTIPLY_ALPHA_WEBGL, then store in the format's bits."""
        if self._pixel_store[E.UNPACK_FLIP_Y_WEBGL]:
            rgba8 = rgba8[::-1]
        if self._pixel_store[E.UNPACK_PREMULTIPLY_ALPHA_WEBGL]:
            rgba8 = F.premultiply(rgba8)
        return np.ascontiguousarray(F.quantize(rgba8, fmt, gl_type))

    def _client_pixels(self, width: int, height: int, fmt: int, gl_type: int, pixels: Any) -> np.ndarray | None:
        """The RGBA8 image of a width x height ArrayBufferView upload (None, bytes or a numpy array), or None
        after recording INVALID_OPERATION (wrong element type, too little data)."""
        if pixels is None:
            return np.zeros((height, width, 4), np.uint8)
        if isinstance(pixels, np.ndarray):
            want = np.uint8 if gl_type == E.UNSIGNED_BYTE else np.uint16
            if pixels.dtype != want:  # WebGL: the view's type must match type
                self._record(E.INVALID_OPERATION)
                return None
            data = np.ascontiguousarray(pixels).astype(pixels.dtype.newbyteorder("<"), copy=False).tobytes()
        elif isinstance(pixels, (bytes, bytearray, memoryview)):
            data = bytes(pixels)
        else:
            raise TypeError(f"texture data must be a numpy array, bytes or None, got {type(pixels).__name__}")
        _, needed = F.upload_size(width, height, fmt, gl_type, self._pixel_store[E.UNPACK_ALIGNMENT])
        if len(data) < needed:
            self._record(E.INVALID_OPERATION)
            return None
        return F.decode(data, width, height, fmt, gl_type, self._pixel_store[E.UNPACK_ALIGNMENT])

    def texImage2D(self, *args: Any) -> None:
        """texImage2D(target, level, internalformat, width, height, border, format, type, pixels) with pixels a
        numpy array, bytes or None (zeros); or texImage2D(target, level, internalformat, format, type, source)
        with source a Pillow image, an (H, W, 3|4) uint8 array, an RGB565 frame or a context (the canvas)."""
        if len(args) == 9:
            target, level, internal, width, height, border, fmt, gl_type = (as_glint(v) for v in args[:8])
            pixels, source = args[8], None
        elif len(args) == 6:
            target, level, internal, fmt, gl_type = (as_glint(v) for v in args[:5])
            source = F.source_pixels(args[5])
            if source is None:
                raise TypeError(f"texImage2D: not an image source: {type(args[5]).__name__} (a Pillow image, an "
                                f"(H, W, 3|4) uint8 array, an RGB565 frame or a context)")
            height, width = source.shape[:2]
            border, pixels = 0, None
        else:
            raise TypeError(f"texImage2D takes 6 or 9 arguments, got {len(args)}")
        found = self._image_target(target, level, width, height)
        if found is None:
            return None
        texture, face = found
        if border != 0:
            return self._record(E.INVALID_VALUE)
        error = F.pair_error(fmt, gl_type)
        if error:
            return self._record(error)
        if internal not in F.FORMATS:
            return self._record(E.INVALID_VALUE)
        if internal != fmt:  # WebGL 1: internalformat must equal format
            return self._record(E.INVALID_OPERATION)
        rgba = source if source is not None else self._client_pixels(width, height, fmt, gl_type, pixels)
        if rgba is None:
            return None
        texture.set_image(face, level, TextureImage(width, height, fmt, gl_type, self._unpack(rgba, fmt, gl_type)))
        return None

    def texSubImage2D(self, *args: Any) -> None:
        """texSubImage2D(target, level, xoffset, yoffset, width, height, format, type, pixels) or
        texSubImage2D(target, level, xoffset, yoffset, format, type, source); format and type must be the image's."""
        if len(args) == 9:
            target, level, x, y, width, height, fmt, gl_type = (as_glint(v) for v in args[:8])
            if args[8] is None:
                raise TypeError("texSubImage2D: pixels must not be null")
            pixels, source = args[8], None
        elif len(args) == 7:
            target, level, x, y, fmt, gl_type = (as_glint(v) for v in args[:6])
            source = F.source_pixels(args[6])
            if source is None:
                raise TypeError(f"texSubImage2D: not an image source: {type(args[6]).__name__}")
            height, width = source.shape[:2]
            pixels = None
        else:
            raise TypeError(f"texSubImage2D takes 7 or 9 arguments, got {len(args)}")
        image = self._sub_image(target, level, x, y, width, height)
        if image is None:
            return None
        error = F.pair_error(fmt, gl_type)
        if error:
            return self._record(error)
        if (fmt, gl_type) != (image.format, image.type):
            return self._record(E.INVALID_OPERATION)
        rgba = source if source is not None else self._client_pixels(width, height, fmt, gl_type, pixels)
        if rgba is None:
            return None
        image.data[y:y + height, x:x + width] = self._unpack(rgba, fmt, gl_type)
        return None

    def _sub_image(self, target: int, level: int, x: int, y: int, width: int, height: int) -> TextureImage | None:
        """The existing image a sub-image call updates, or None after recording the error."""
        texture = self._image_texture(target)
        if texture is None:
            return None
        if level < 0 or x < 0 or y < 0 or width < 0 or height < 0:
            self._record(E.INVALID_VALUE)
            return None
        image = texture.image(target - E.TEXTURE_CUBE_MAP_POSITIVE_X if target in CUBE_FACES else 0, level)
        if image is None:
            self._record(E.INVALID_OPERATION)
            return None
        if x + width > image.width or y + height > image.height:
            self._record(E.INVALID_VALUE)
            return None
        return image

    def compressedTexImage2D(self, target: int, level: int, internalformat: int, width: int, height: int,
                             border: int, data: Any) -> None:
        """No compressed format exists here (COMPRESSED_TEXTURE_FORMATS is empty): INVALID_ENUM, as in WebGL 1
        without a compression extension."""
        as_glint(internalformat)
        self._record(E.INVALID_ENUM)

    def compressedTexSubImage2D(self, target: int, level: int, xoffset: int, yoffset: int, width: int, height: int,
                                format: int, data: Any) -> None:
        """As compressedTexImage2D: no compressed format exists, INVALID_ENUM."""
        as_glint(format)
        self._record(E.INVALID_ENUM)

    # -- copies from the framebuffer ------------------------------------------------------------------------
    def _copy_source(self, fmt: int) -> Any:
        """The bound framebuffer a copy reads (None after recording INVALID_FRAMEBUFFER_OPERATION, or
        INVALID_OPERATION when it has no colour or lacks a component fmt needs: ES 2.0 3.7.2)."""
        target = self._bound_target()  # framebuffer_objects.FramebufferObjects
        if target is None:
            return None
        if target.color.size == 0 or (fmt in (E.ALPHA, E.LUMINANCE_ALPHA, E.RGBA) and target.bits[3] == 0):
            self._record(E.INVALID_OPERATION)
            return None
        target.resolve()  # an antialiased default framebuffer: copies read the resolved pixels
        return target

    @staticmethod
    def _framebuffer_rgba8(target: Any, x: int, y: int, width: int, height: int) -> np.ndarray:
        """A window rectangle of a target's colour as (height, width, 4) RGBA8, row 0 = window y; pixels outside
        the framebuffer are (0, 0, 0, 0), as WebGL specifies for copies."""
        from tinygl.color import rgb565_to_rgb888

        out = np.zeros((height, width, 4), np.uint8)
        inside, values = read_window(target, x, y, width, height)
        if target.color565.size:
            out[inside + (slice(0, 3),)] = rgb565_to_rgb888(values)
            out[inside + (3,)] = 255
        else:
            out[inside] = values
        return out

    def copyTexImage2D(self, target: int, level: int, internalformat: int, x: int, y: int, width: int,
                       height: int, border: int) -> None:
        """Specify an image from a rectangle of the framebuffer's colour (stored as internalformat/UNSIGNED_BYTE)."""
        target, level, fmt, x, y, width, height, border = (
            as_glint(v) for v in (target, level, internalformat, x, y, width, height, border))
        found = self._image_target(target, level, width, height)
        if found is None:
            return None
        texture, face = found
        if border != 0:
            return self._record(E.INVALID_VALUE)
        if fmt not in F.FORMATS:
            return self._record(E.INVALID_ENUM)
        source = self._copy_source(fmt)
        if source is None:
            return None
        rgba = F.quantize(self._framebuffer_rgba8(source, x, y, width, height), fmt, E.UNSIGNED_BYTE)
        texture.set_image(face, level, TextureImage(width, height, fmt, E.UNSIGNED_BYTE, rgba))
        return None

    def copyTexSubImage2D(self, target: int, level: int, xoffset: int, yoffset: int, x: int, y: int, width: int,
                          height: int) -> None:
        """Replace a rectangle of an existing image with framebuffer colour (converted to the image's format)."""
        target, level, xoffset, yoffset, x, y, width, height = (
            as_glint(v) for v in (target, level, xoffset, yoffset, x, y, width, height))
        image = self._sub_image(target, level, xoffset, yoffset, width, height)
        if image is None:
            return None
        source = self._copy_source(image.format)
        if source is None:
            return None
        rgba = F.quantize(self._framebuffer_rgba8(source, x, y, width, height), image.format, image.type)
        image.data[yoffset:yoffset + height, xoffset:xoffset + width] = rgba
        return None

    # -- mipmaps ------------------------------------------------------------------------------------------
    def generateMipmap(self, target: int) -> None:
        """Levels 1..q from level 0 by 2x2 box filtering (each level from the one above, rounded to its format)."""
        target = as_glint(target)
        texture = self._texture_at(target, target in (E.TEXTURE_2D, E.TEXTURE_CUBE_MAP))
        if texture is None:
            return None
        bases = [texture.image(face, 0) for face in range(len(texture.faces))]
        first = bases[0]
        if any(b is None for b in bases) or first is None:
            return self._record(E.INVALID_OPERATION)
        if any((b.width, b.height, b.format, b.type) != (first.width, first.height, first.format, first.type)
               for b in bases) or not (_is_pot(first.width) and _is_pot(first.height)):
            return self._record(E.INVALID_OPERATION)  # WebGL 1: NPOT or not cube complete
        for face, base in enumerate(bases):
            data = base.data
            for level in range(1, _mip_count(base.width, base.height)):
                data = F.quantize(_box_halve(data), base.format, base.type)
                texture.set_image(face, level, TextureImage(data.shape[1], data.shape[0], base.format, base.type,
                                                            data))
        return None

    # -- what a draw hands the pipeline ------------------------------------------------------------------------
    def _sampler_uniforms(self, program: Any, uniforms: dict) -> bool:
        """Replace each sampler uniform's unit number in ``uniforms`` by that unit's BoundTexture (a sampler array's
        units by a tuple of them).

        False (INVALID_OPERATION recorded) when two samplers of different types name the same unit, or a sampler
        reads the texture the bound framebuffer draws into, which WebGL 1 forbids at draw time.
        """
        kinds: dict[int, str] = {}
        fbo = self._framebuffer  # framebuffer_objects.FramebufferObjects
        drawn = fbo.attachments.get(E.COLOR_ATTACHMENT0) if fbo is not None else None
        for name, gtype in program.uniform_types.items():
            if gtype.kind != "sampler":
                continue
            element = gtype.name.split("[")[0]  # "sampler2D[2]": an array of sampler2D
            bound = []
            for unit in np.atleast_1d(np.asarray(uniforms[name], np.int64)).tolist():
                if kinds.setdefault(unit, element) != element:
                    self._record(E.INVALID_OPERATION)
                    return False
                texture = self._units[unit][_SAMPLER_TARGETS[element]]
                if texture is not None and drawn is not None and drawn.texture is texture:
                    self._record(E.INVALID_OPERATION)  # WebGL 1 6.26: a feedback loop (sampling the texture drawn into)
                    return False
                if texture is None:
                    arrays = (S.INCOMPLETE_TEXELS, S.INCOMPLETE_LEVELS, S.INCOMPLETE_PARAMS)
                else:
                    arrays = texture.packed()
                bound.append(S.BoundTexture(unit, element == "samplerCube", *arrays))
            uniforms[name] = tuple(bound) if gtype.length else bound[0]
        return True


def _box_halve(img: np.ndarray) -> np.ndarray:
    """The next mip level of an RGBA8 image: each texel the rounded mean of its 2x2 (or 2x1) block."""
    h, w = img.shape[:2]
    v = img.astype(np.uint32)
    if h > 1:
        v = v[0::2] + v[1::2]
    if w > 1:
        v = v[:, 0::2] + v[:, 1::2]
    n = (2 if h > 1 else 1) * (2 if w > 1 else 1)
    return ((v + n // 2) // n).astype(np.uint8)


TEXTURE_PARAMETERS = {
    E.ACTIVE_TEXTURE: lambda gl: E.TEXTURE0 + gl._active_unit,
    E.TEXTURE_BINDING_2D: lambda gl: gl._units[gl._active_unit][E.TEXTURE_2D],
    E.TEXTURE_BINDING_CUBE_MAP: lambda gl: gl._units[gl._active_unit][E.TEXTURE_CUBE_MAP],
}
