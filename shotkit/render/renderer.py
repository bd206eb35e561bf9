"""The frame renderer: one offscreen context and one scene, rendered from camera poses.

``Renderer(world, camera)`` builds the scene once; each call places the camera (CV
convention ``T_wc``) and the moving objects (``world.pose(name, t)``) and renders:
colour, depth, object labels, or the mask of one object (with the others in front of it,
or alone). The mask pair gives the measured visibility of a target:
``visible fraction = visible target pixels / target pixels when rendered alone``.

One Renderer per process (or per worker); release it with ``close()`` or a ``with``
block. Not thread-safe. Shadows, a background gradient or a sky, a ground grid and a
tone map are options of the colour image (``shotkit.render.style``); the other passes
never see them (the tone map's scaled lights light nothing else).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from types import TracebackType
from typing import Any, TypeVar

import numpy as np

from shotkit.errors import RenderError
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.types import Array, Pose
from shotkit.render import gl
from shotkit.render.look import GAMMA, sky_pixels, sky_table, source_level, tone_lut
from shotkit.render.style import DEFAULT_BACKGROUND, FrameStyle
from shotkit.scene.regions import Region
from shotkit.scene.world import World
from shotkit.signals import check_interrupt

__all__ = ["DEFAULT_BACKGROUND", "Renderer", "Visibility"]
#: Near and far clipping distances (m).
DEFAULT_ZNEAR = 0.05
DEFAULT_ZFAR = 500.0


@dataclass(frozen=True)
class Visibility:
    """Measured visibility of one object in one view.

    Attributes
    ----------
    visible_px : int
        Pixels where the object is the nearest surface.
    total_px : int
        Pixels the object covers when rendered alone (others removed).
    """

    visible_px: int
    total_px: int

    @property
    def fraction(self) -> float:
        """``visible_px / total_px``; 0.0 when the object is out of view (total 0)."""
        return self.visible_px / self.total_px if self.total_px else 0.0


def _label_color(label: int) -> tuple[int, int, int]:
    """RGB code (r, g, b) of label ``label`` >= 1 (24-bit little-endian)."""
    return (label & 0xFF, (label >> 8) & 0xFF, (label >> 16) & 0xFF)


_C = TypeVar("_C", bound="Closing")


class Closing:
    """``with`` support for an object holding a GL context: leaving the block calls
    ``close()`` (which subclasses define, idempotent)."""

    def close(self) -> None:
        raise NotImplementedError

    def __enter__(self: _C) -> _C:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


class Renderer(Closing):
    """Renders a World through a PinholeCamera with pyrender.

    Parameters
    ----------
    world : World
        Objects (``visible=False`` ones are not drawn), lights, ambient light.
    camera : PinholeCamera
        Intrinsics and resolution of every image.
    background : (3,) float
        Clear colour, linear RGB in [0, 1], without a ``style``.
    clip : (float, float)
        Near and far clipping distances (m).
    style : FrameStyle, optional
        The look of :meth:`render` (``shotkit.render.style``; None: the flat look, the
        images in the loop's): its background; shadows from the directional and spot
        lights; a vertical background ``gradient`` (top and bottom colours, where
        nothing is drawn); a ground ``grid`` in the colour and depth images (never in
        labels or masks); a ``tone`` map (lights divided by its headroom, then the
        curve, ``shotkit.render.look``: the background and the grid's colour are then
        display colours, after the curve); a ``sky`` by ray elevation where nothing is
        drawn (in place of the gradient). Its overlays and depth of field are the
        frames' (``render.frames``).
    smooth_meshes : bool
        Shade loaded meshes smooth (the written frames); False for images in the loop.

    Raises
    ------
    RenderError
        When no OpenGL context can be made.
    """

    def __init__(
        self,
        world: World,
        camera: PinholeCamera,
        *,
        background: tuple[float, float, float] = DEFAULT_BACKGROUND,
        clip: tuple[float, float] = (DEFAULT_ZNEAR, DEFAULT_ZFAR),
        style: FrameStyle | None = None,
        smooth_meshes: bool = False,
    ) -> None:
        self.world = world
        self.camera = camera
        znear, zfar = clip
        self._znear = znear
        self._view = camera  # the intrinsics rendered through (a zoom changes them)
        st = FrameStyle(background=background) if style is None else style
        background, grid, tone, sky = st.background, st.grid, st.tone, st.sky
        self.shadows = st.shadows
        self.gradient = st.gradient
        self.sky = sky
        self._sky = None if sky is None else sky_table(sky)
        self._lut = None if tone is None else tone_lut(tone)
        if sky is not None:  # partly covered edge pixels blend with about the horizon
            background = tuple(  # type: ignore[assignment]
                0.7 * h + 0.3 * z for h, z in zip(sky.horizon, sky.zenith, strict=True)
            )
        if tone is not None:  # display colours: the levels the curve maps to them
            background = tuple(float(c) for c in source_level(tone, background))  # type: ignore[assignment]
            if grid is not None:  # emissive enters pyrender squared (mesh.frag)
                emit = source_level(tone, grid.color) ** (GAMMA / 2.0)
                grid = replace(grid, color=tuple(float(c) for c in emit))  # type: ignore[arg-type]
        # context first: a platform fallback must happen before scene objects exist
        self._r: Any = gl.offscreen(camera.width, camera.height)
        try:
            self._gs = gl.build_scene(
                world,
                camera,
                background=background,
                znear=znear,
                zfar=zfar,
                grid=grid,
                smooth_meshes=smooth_meshes,
            )
            if tone is not None:
                gl.scale_lights(self._gs, 1.0 / tone.headroom)
        except Exception:
            self.close()
            raise
        self.names: tuple[str, ...] = tuple(self._gs.nodes)
        self._labels = {name: i + 1 for i, name in enumerate(self.names)}
        self._bodies: dict[str, tuple[str, ...]] = {}  # an object and its parts (_body)

    # ------------------------------------------------------------------ lifecycle
    def close(self) -> None:
        """Free the GL context and its resources (idempotent)."""
        r, self._r = getattr(self, "_r", None), None
        if r is not None:
            r.delete()
            del r  # pyrender's __del__ runs here, where an exception would be dropped
        check_interrupt()  # ... so a Ctrl-C or SIGTERM that landed in it is raised now

    @property
    def view(self) -> PinholeCamera:
        """The intrinsics the next image is rendered through (a zoom's included)."""
        return self._view

    def set_fov(self, vfov_deg: float) -> None:
        """Zoom: render from now on through ``camera.with_vfov(vfov_deg)`` (degrees)."""
        if self._r is None:
            raise RenderError("renderer already closed")
        self._view = self.camera.with_vfov(vfov_deg)
        gl.set_intrinsics(self._gs, self._view)

    def _place(self, T_wc: Pose, t: float) -> Any:
        if self._r is None:
            raise RenderError("renderer already closed")
        gl.set_camera(self._gs, T_wc)
        gl.set_time(self._gs, self.world, t)
        return self._r

    # --------------------------------------------------------------------- passes
    def render(self, T_wc: Pose, t: float = 0.0) -> np.ndarray:
        """Colour image (H, W, 3) uint8 from camera pose ``T_wc`` (4, 4) at time ``t``."""
        if self.gradient is None and self.sky is None and self._lut is None:
            return gl.color_pass(self._place(T_wc, t), self._gs, self.shadows)
        return self.render_rgbd(T_wc, t)[0]

    def render_rgbd(self, T_wc: Pose, t: float = 0.0) -> tuple[np.ndarray, Array]:
        """Colour image (H, W, 3) uint8, as :meth:`render`, and depth (H, W) float32
        (camera-frame Z in m, 0 where nothing is seen) of one pass."""
        r = self._place(T_wc, t)
        rgb, depth = gl.color_depth_pass(r, self._gs, self.shadows)
        if self._lut is not None:
            rgb = self._lut[rgb]
        if self._sky is not None:
            rows, cols = np.nonzero(depth <= 0)
            rgb[rows, cols] = sky_pixels(self._view, T_wc, self._sky, rows, cols)
            return rgb, depth
        if self.gradient is None:
            return rgb, depth
        top, bottom = (np.asarray(c, dtype=np.float64) for c in self.gradient)
        h = rgb.shape[0]
        a = ((np.arange(h) + 0.5) / h)[:, None]
        rows = np.clip(np.round(((1.0 - a) * top + a * bottom) * 255.0), 0, 255).astype(np.uint8)
        empty = depth <= 0
        rgb[empty] = np.broadcast_to(rows[:, None, :], rgb.shape)[empty]
        return rgb, depth

    def render_depth(self, T_wc: Pose, t: float = 0.0) -> Array:
        """Depth (H, W) float32: camera-frame Z (m) per pixel, 0 where nothing is seen."""
        return gl.depth_pass(self._place(T_wc, t), self._gs)

    def render_labels(self, T_wc: Pose, t: float = 0.0) -> np.ndarray:
        """Object label (H, W) int32 per pixel: ``names.index(name) + 1``, 0 = background."""
        colors = {name: _label_color(k) for name, k in self._labels.items()}
        seg = gl.seg_pass(self._place(T_wc, t), self._gs, colors).astype(np.int32)
        return seg[..., 0] | (seg[..., 1] << 8) | (seg[..., 2] << 16)

    def label(self, name: str) -> int:
        """Label of object ``name`` in ``render_labels`` images."""
        try:
            return self._labels[name]
        except KeyError:
            raise RenderError(
                f"object {name!r} is not rendered (unknown or visible: false)"
            ) from None

    def mask(self, name: str, T_wc: Pose, t: float = 0.0, *, alone: bool = False) -> np.ndarray:
        """Mask (H, W) bool of the pixels of object ``name``.

        ``alone=False``: where ``name`` is the nearest surface (others may hide it);
        ``alone=True``: where it would be seen with every other object removed.
        """
        k = self.label(name)
        if alone:
            seg = gl.seg_pass(self._place(T_wc, t), self._gs, {name: (255, 255, 255)})
            return seg[..., 0] > 0
        return self.render_labels(T_wc, t) == k

    def visibility(
        self, name: str, T_wc: Pose, t: float = 0.0, *, labels: np.ndarray | None = None
    ) -> Visibility:
        """Visible and total (alone) pixel counts of object ``name`` (two SEG passes;
        one, the alone pass, given ``labels``: :meth:`render_labels` of this view)."""
        seen = self.mask(name, T_wc, t) if labels is None else labels == self.label(name)
        vis = int(np.count_nonzero(seen))
        tot = int(np.count_nonzero(self.mask(name, T_wc, t, alone=True)))
        return Visibility(vis, tot)

    def visible_fractions(
        self, names: Sequence[str | Region], T_wc: Pose, t: float = 0.0
    ) -> dict[str, float]:
        """The visible fraction (0-1) of each of ``names`` in one view, keyed by
        :attr:`~shotkit.scene.regions.Region.name` (a plain string: a whole object).

        One label pass for all of them, then the alone pass of each object that needs it,
        once (a target with no visible pixel is 0.0 whatever its total: its alone pass is
        not made). A whole object: :meth:`visible_fraction`. An anchor's region: the
        pixels of the object and of its attached parts (``World.parts_of``: a head on
        a body) in the anchor's disc (:meth:`region_pixels`) that are seen, over those
        they cover there alone; 1.0 without the alone pass when every pixel of the
        disc is theirs; 0.0 when the disc is out of the frame or behind the camera;
        the whole object's fraction when they cover none of the disc alone (an anchor
        off the surface, where there is nothing of it to be seen).
        """
        labels = self.render_labels(T_wc, t)
        alone: dict[tuple[str, ...], np.ndarray] = {}

        def own(names: tuple[str, ...]) -> np.ndarray:
            if names not in alone:
                colors = {n: (255, 255, 255) for n in names}
                alone[names] = gl.seg_pass(self._place(T_wc, t), self._gs, colors)[..., 0] > 0
            return alone[names]

        out: dict[str, float] = {}
        for target in names:
            reg = Region.of(target)
            shown = labels == self.label(reg.object)
            if reg.anchor is not None:
                # a region is the object's and its attached parts' (a head on a body)
                body = self._body(reg.object)
                shown = np.isin(labels, [self._labels[n] for n in body])
            if not np.any(shown):
                out[reg.name] = 0.0
                continue
            if reg.anchor is not None:
                disc = self.region_pixels(reg, T_wc, t)
                if disc is None:
                    out[reg.name] = 0.0
                    continue
                seen = shown[disc]
                if np.all(seen):
                    out[reg.name] = 1.0
                    continue
                mine = own(body)[disc]
                if np.any(mine):
                    out[reg.name] = Visibility(
                        int(np.count_nonzero(seen & mine)), int(np.count_nonzero(mine))
                    ).fraction
                    continue
                shown = labels == self.label(reg.object)  # off its surface: the object
            out[reg.name] = Visibility(
                int(np.count_nonzero(shown)), int(np.count_nonzero(own((reg.object,))))
            ).fraction
        return out

    def _body(self, name: str) -> tuple[str, ...]:
        """``name`` and its rendered attached parts (``World.parts_of``), found once."""
        if name not in self._bodies:
            self._bodies[name] = tuple(n for n in self.world.parts_of(name) if n in self._labels)
        return self._bodies[name]

    def region_pixels(
        self, region: Region, T_wc: Pose, t: float = 0.0
    ) -> tuple[np.ndarray, np.ndarray] | None:
        """The pixels (rows, columns) of ``region``'s disc in this view, None when it
        has none in the frame (out of it, or the anchor behind the near plane).

        The anchor projects to ``(u, v)`` (pixels, through the current intrinsics, a
        zoom's included); the disc holds the pixels whose centres lie within
        ``radius fx / Z`` horizontally and ``radius fy / Z`` vertically of it, and always
        the pixel ``(u, v)`` falls in (a radius of 0: that pixel alone).
        """
        cam = self._view
        T_cw = np.linalg.inv(T_wc)
        P = T_cw[:3, :3] @ region.centre(self.world, t) + T_cw[:3, 3]
        z = float(P[2])
        if not z > self._znear:
            return None
        u = cam.fx * P[0] / z + cam.cx
        v = cam.fy * P[1] / z + cam.cy
        if not (np.isfinite(u) and np.isfinite(v)):
            return None
        ru = region.radius * cam.fx / z
        rv = region.radius * cam.fy / z
        i0, i1 = math.floor(u - ru), math.floor(u + ru)
        j0, j1 = math.floor(v - rv), math.floor(v + rv)
        cols = np.arange(max(i0, 0), min(i1, cam.width - 1) + 1)
        rows = np.arange(max(j0, 0), min(j1, cam.height - 1) + 1)
        if cols.size == 0 or rows.size == 0:
            return None
        jj, ii = np.meshgrid(rows, cols, indexing="ij")
        if ru > 0 and rv > 0:
            inside = ((ii + 0.5 - u) / ru) ** 2 + ((jj + 0.5 - v) / rv) ** 2 <= 1.0
        else:
            inside = np.zeros(ii.shape, dtype=bool)
        inside |= (ii == math.floor(u)) & (jj == math.floor(v))
        if not inside.any():
            return None
        return jj[inside], ii[inside]

    def visible_fraction(self, name: str, T_wc: Pose, t: float = 0.0) -> float:
        """Visible pixels of ``name`` over its pixels when rendered alone (0 if unseen)."""
        return self.visibility(name, T_wc, t).fraction
