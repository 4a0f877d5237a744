"""The robot walking in the pipe, drawn from a step file: one frame (`robot_frame`) or one
period as a looping GIF/MP4 (`animate`).

Views in the body frame S (inertial: the body moves at constant speed,
docs/MODEL.md#the-robot-and-the-pipe): side view
x-y (plane pi1, legs 1-4), top view x-z (plane pi2, legs 5-8), end view y-z (all legs, looking
along -x), and the gait diagram. The pipe wall slides backwards at -v (its tick marks), so the
supporting feet stand still on it.
"""
from __future__ import annotations

import os
import subprocess

import matplotlib
import numpy as np
import xarray as xr
from PIL import Image
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.patches import Circle, Rectangle

from ..results.data import as_step, design_params, open_any_step
from ..results.geometry import leg_points
from .figures import LEG_COLORS, _figure, styled

__all__ = ["robot_frame", "animate", "RobotDrawing"]


class RobotDrawing:
    """The artists of one robot picture; `update(n)` moves them to sample n."""

    @styled
    def __init__(self, step: xr.Dataset, figsize=(13.5, 9.0)):
        self.step = step
        p = design_params(step)
        self.rho, self.d = float(p["pipe.radius"]), float(p["robot.d"])
        self.a, self.b = float(p["robot.a"]), float(p["robot.b"])
        self.pts = leg_points(step)
        self.sup = step["supporting"].transpose("sample", "leg").values.astype(bool)
        self.t = step["t"].values
        self.phase = step["phase"].values
        self.v = float(step.attrs["speed"])
        self.s = float(step.attrs.get("step_length", self.v * step.attrs["period"]))
        self.spacing = self.s / max(1, round(self.s / 0.1))  # wall marks: the loop stays seamless
        xs = np.concatenate([self.pts["knee"][..., 0].ravel(), self.pts["foot"][..., 0].ravel(), [self.a, self.b]])
        self.x_data = (float(xs.min()) - 0.05, float(xs.max()) + 0.05)
        self.xlim = (self.x_data[0], self.x_data[1] + 0.26)  # room for the h arrow on the right
        self.fig = _figure(figsize=figsize)
        outer = self.fig.add_gridspec(2, 1, height_ratios=[1.0, 1.0])
        top = outer[0].subgridspec(1, 2)
        bottom = outer[1].subgridspec(1, 2, width_ratios=[1.0, 1.9])
        self.ax_side = self.fig.add_subplot(top[0])
        self.ax_top = self.fig.add_subplot(top[1])
        self.ax_end = self.fig.add_subplot(bottom[0])
        self.ax_gait = self.fig.add_subplot(bottom[1])
        self._plane(self.ax_side, "y", range(0, 4), "side view, plane π1 (x-y): legs 1-4")
        self._plane(self.ax_top, "z", range(4, 8), "plane π2 (x-z, seen from -y): legs 5-8")
        self._end()
        self._gait()
        self.title = self.fig.suptitle("")
        self.update(0)

    # -- the two plane views ---------------------------------------------------------------
    def _plane(self, ax, coord, legs, title):
        rho, d = self.rho, self.d
        c = 1 if coord == "y" else 2
        x0, x1 = self.xlim
        for sgn in (1, -1):
            ax.fill_between([x0, x1], sgn * rho, sgn * (rho + 0.07), color="0.75", zorder=0)
            ax.plot([x0, x1], [sgn * rho] * 2, color="0.25", lw=2.0, zorder=1)
            ax.plot([x0, x1], [sgn * d] * 2, color="0.55", lw=0.8, ls=":", zorder=1)
        ax.plot([x0, x1], [0, 0], color="0.6", lw=0.8, ls="-.", zorder=1)
        marks = LineCollection([], colors="0.35", lw=1.2, zorder=1)
        ax.add_collection(marks)
        ax.add_patch(Rectangle((self.b, -d), self.a - self.b, 2 * d, facecolor="#9ab8d8", edgecolor="#1f4e79",
                               lw=1.5, alpha=0.8, zorder=2))
        ax.plot([0], [0], "+", color="#1f4e79", ms=10, mew=2, zorder=3)
        ax.text(0.01, 0.012, "C", color="#1f4e79", fontsize=10, zorder=3)
        hip = self.pts["hip"]
        lines, feet = [], []
        for i in legs:
            ln, = ax.plot([], [], "-o", color=LEG_COLORS[i], lw=3.0, ms=5, mfc="white", mew=1.5, zorder=4)
            ft, = ax.plot([], [], "o", color=LEG_COLORS[i], ms=8, mew=1.8, zorder=5)
            lines.append(ln)
            feet.append(ft)
            # leg number inside the body, next to its hip
            ax.text(hip[i, 0] - np.sign(hip[i, 0]) * 0.05, hip[i, c] - np.sign(hip[i, c]) * 0.045, f"{i + 1}",
                    color=LEG_COLORS[i], fontsize=12, fontweight="bold", ha="center", va="center", zorder=6)
        h = rho - d
        xa = self.x_data[1] + 0.03
        ax.annotate("", (xa, rho), (xa, d), arrowprops=dict(arrowstyle="<->", color="0.2", lw=1.0))
        ax.text(xa + 0.012, (rho + d) / 2, f"h = ρ - d\n= {h:.4g} m", ha="left", va="center", fontsize=9)
        ax.text(0.0, rho + 0.035, f"pipe wall, ρ = {rho:g} m", fontsize=8.5, ha="center", va="center",
                bbox=dict(fc="0.75", ec="none", pad=0.6), zorder=2)
        ax.text(0.0, d + 0.006, f"hip line {coord} = ±d = ±{d:g} m", fontsize=8.5, ha="center", va="bottom",
                color="0.35", zorder=2)
        ax.set_xlim(x0, x1)
        ax.set_ylim(-rho - 0.07, rho + 0.07)
        ax.set_aspect("equal")
        ax.set_ylabel(f"{coord} [m]")
        ax.set_xlabel("x [m] (forward →)")
        ax.set_title(title)
        setattr(self, f"_{coord}", (c, list(legs), lines, feet, marks))

    def _update_plane(self, coord, n):
        c, legs, lines, feet, marks = getattr(self, f"_{coord}")
        hip, knee, foot = self.pts["hip"], self.pts["knee"][n], self.pts["foot"][n]
        for i, ln, ft in zip(legs, lines, feet):
            ln.set_data([hip[i, 0], knee[i, 0], foot[i, 0]], [hip[i, c], knee[i, c], foot[i, c]])
            ft.set_data([foot[i, 0]], [foot[i, c]])
            ft.set_markerfacecolor(LEG_COLORS[i] if self.sup[n, i] else "white")
        shift = (self.s * self.phase[n]) % self.spacing
        xs = np.arange(self.xlim[0] - self.spacing, self.xlim[1] + self.spacing, self.spacing) - shift
        xs = xs[(xs >= self.xlim[0]) & (xs <= self.xlim[1])]
        r = self.rho
        segs = [[(x, r), (x + 0.03, r + 0.05)] for x in xs] + [[(x, -r), (x + 0.03, -r - 0.05)] for x in xs]
        marks.set_segments(segs)

    # -- the end view ----------------------------------------------------------------------
    def _end(self):
        ax, rho, d = self.ax_end, self.rho, self.d
        ax.add_patch(Circle((0, 0), rho + 0.06, facecolor="0.75", edgecolor="none", zorder=0))
        ax.add_patch(Circle((0, 0), rho, facecolor="white", edgecolor="0.25", lw=2.0, zorder=0))
        ax.add_patch(Circle((0, 0), d, facecolor="#9ab8d8", edgecolor="#1f4e79", lw=1.5, alpha=0.8, zorder=2))
        self._end_lines, self._end_feet = [], []
        for i in range(8):
            front = i in (0, 1, 4, 5)
            ln, = ax.plot([], [], "-o" if front else "--o", color=LEG_COLORS[i], lw=2.6 if front else 1.6,
                          ms=4, mfc="white", zorder=4 if front else 3)
            ft, = ax.plot([], [], "o", color=LEG_COLORS[i], ms=7, mew=1.6, zorder=5)
            self._end_lines.append(ln)
            self._end_feet.append(ft)
        hip = self.pts["hip"]
        for i in (0, 1, 4, 5):  # beside the leg, halfway to the wall
            y, z = hip[i, 1], hip[i, 2]
            r = (d + rho) / 2 / np.hypot(y, z)
            ax.text(y * r + (0.02 if z else 0), z * r + (0.02 if y else 0), f"{i + 1},{i + 3}",
                    color=LEG_COLORS[i], fontsize=10, fontweight="bold", ha="left" if z else "center",
                    va="bottom" if y else "center", zorder=6)
        lim = rho + 0.07
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
        ax.set_aspect("equal")
        ax.set_xlabel("y [m]")
        ax.set_ylabel("z [m]")
        ax.set_title("end view (y-z), from the front\nsolid: front legs, dashed: rear")
        ax.text(0, -rho - 0.035, f"ρ = {rho:g} m", ha="center", va="center", fontsize=9)

    def _update_end(self, n):
        hip, knee, foot = self.pts["hip"], self.pts["knee"][n], self.pts["foot"][n]
        for i, (ln, ft) in enumerate(zip(self._end_lines, self._end_feet)):
            ln.set_data([hip[i, 1], knee[i, 1], foot[i, 1]], [hip[i, 2], knee[i, 2], foot[i, 2]])
            ft.set_data([foot[i, 1]], [foot[i, 2]])
            ft.set_markerfacecolor(LEG_COLORS[i] if self.sup[n, i] else "white")

    # -- the gait diagram ------------------------------------------------------------------
    def _gait(self):
        ax = self.ax_gait
        ph = self.phase
        for i in range(8):
            s = self.sup[:, i]
            edges = np.flatnonzero(np.diff(np.concatenate([[0], s.astype(int), [0]])))
            spans = [(ph[min(a, len(ph) - 1)], ph[min(b, len(ph) - 1)] - ph[min(a, len(ph) - 1)])
                     for a, b in zip(edges[::2], edges[1::2])]
            ax.broken_barh(spans, (i + 0.6, 0.8), facecolor=LEG_COLORS[i], alpha=0.85)
        self._cursor = ax.axvline(0, color="black", lw=2.0)
        ax.set_xlim(0, 1)
        ax.set_ylim(8.6, 0.4)
        ax.set_yticks(range(1, 9), [f"leg {i}" for i in range(1, 9)], fontsize=8.5)
        ax.set_xlabel("phase t/T (bars: foot on the wall, carrying load; filled foot markers above)")
        ax.set_title("gait diagram", fontsize=11)

    def _dynamic(self):
        arts = [self.title, self._cursor, *self._end_lines, *self._end_feet]
        for coord in ("y", "z"):
            _, _, lines, feet, marks = getattr(self, f"_{coord}")
            arts += [marks, *lines, *feet]
        return arts

    def frames(self, samples, dpi=80):
        """RGBA images (h, w, 4) of the given samples: the static picture is drawn once, the
        moving artists (legs, feet, wall marks, cursor, title) blitted onto it per frame."""
        self.fig.set_dpi(dpi)
        canvas = FigureCanvasAgg(self.fig)
        dynamic = sorted(self._dynamic(), key=lambda a: a.get_zorder())
        for a in dynamic:
            a.set_animated(True)
        self.update(samples[0])
        canvas.draw()
        self.fig.set_layout_engine("none")  # keep the layout of the first frame
        background = canvas.copy_from_bbox(self.fig.bbox)
        for n in samples:
            canvas.restore_region(background)
            self.update(n)
            for a in dynamic:
                self.fig.draw_artist(a)
            yield np.array(canvas.buffer_rgba())

    def update(self, n: int):
        self._update_plane("y", n)
        self._update_plane("z", n)
        self._update_end(n)
        self._cursor.set_xdata([self.phase[n], self.phase[n]])
        st = self.step
        src = st.encoding.get("source")
        self.title.set_text(
            f"Robot in the pipe: v = {self.v:.4g} m/s, s = {self.s:.4g} m, T = {st.attrs['period']:.4g} s   "
            f"t = {self.t[n]:.3f} s (t/T = {self.phase[n]:.2f}), body moved v t = {self.v * self.t[n]:.3f} m"
            + (f"\n{os.path.basename(src)}" if src else ""))
        return []


def robot_frame(step, sample=0) -> "matplotlib.figure.Figure":
    """One picture of the robot at a sample of the step (a Dataset, or a path: open_any_step)."""
    step = as_step(step)
    drawing = RobotDrawing(step)
    drawing.update(int(sample))
    return drawing.fig


def animate(step, path, stride=1, fps=None, dpi=90) -> str:
    """Writes one period of the walk, looping, to `path` (.gif with Pillow, .mp4 with ffmpeg).
    Frames: every `stride`-th sample except the last (= the first: the gait is periodic).
    `fps` default: real time, within 5..30 frames per second. Returns the path."""
    step = as_step(step)
    path = os.fspath(path)
    frames = list(range(0, step.sizes["sample"] - 1, max(1, int(stride))))
    if fps is None:
        fps = float(np.clip(len(frames) / float(step.attrs["period"]), 5, 30))
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    images = RobotDrawing(step).frames(frames, dpi)
    if path.lower().endswith(".gif"):
        # one palette for all frames (the picture's flat colours): fast, and Pillow then stores
        # only the changed part of each frame
        pics, palette = [], None
        for rgba in images:
            im = Image.fromarray(rgba[..., :3])
            if palette is None:
                palette = im.quantize(colors=255, method=Image.Quantize.FASTOCTREE)
            pics.append(im.quantize(palette=palette, dither=Image.Dither.NONE))
        pics[0].save(path, save_all=True, append_images=pics[1:], duration=int(round(1000 / fps)), loop=0)
    else:
        first = next(images)
        h, w = first.shape[:2]
        cmd = ["ffmpeg", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgba", "-s", f"{w}x{h}",
               "-r", f"{fps:g}", "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264",
               "-pix_fmt", "yuv420p", path]
        with subprocess.Popen(cmd, stdin=subprocess.PIPE) as proc:
            proc.stdin.write(first.tobytes())
            for rgba in images:
                proc.stdin.write(rgba.tobytes())
            proc.stdin.close()
            if proc.wait() != 0:
                raise RuntimeError(f"ffmpeg failed writing {path}")
    return path
