"""The orthomosaic quality report (HTML): what a person checks after a run, drawn from the typed
MosaicReport and the written mosaic — overview, frames placed and skipped, overlap, GPS against
solved positions, residuals, GCPs, camera, GSD, area and timings."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import List, Optional, Tuple

import numpy as np

from ..io import html as H
from ..errors import FileFormatError
from .report import FrameRecord, MosaicReport

SETTINGS = ("method", "model", "neighbours", "ratio", "ransac_px", "megapixels", "use_gps", "global_refinement",
            "estimate_tilt", "terrain", "gps_sigma_m", "gcp_sigma_m", "feather_px", "cog")


@dataclass(frozen=True)
class Offset:
    """A placed frame's recorded GPS position and its solved camera position (map units)."""

    file: str
    gps: Tuple[float, float]
    solved: Tuple[float, float]

    @property
    def distance(self) -> float:
        return float(np.hypot(self.solved[0] - self.gps[0], self.solved[1] - self.gps[1]))


def solved_position(report: MosaicReport, frame: FrameRecord) -> Optional[Tuple[float, float]]:
    """Solved camera position: the pose centre when terrain was modelled, else the ground point
    of the principal point (where the GPS prior of the refinement is applied)."""
    if frame.pose is not None and len(frame.pose):
        return float(frame.pose[0]), float(frame.pose[1])
    if frame.to_ground is None:
        return None
    p = frame.to_ground @ [report.camera.cx, report.camera.cy, 1.0]
    return float(p[0] / p[2]), float(p[1] / p[2])


def position_offsets(report: MosaicReport) -> List[Offset]:
    """GPS -> solved position of every placed frame that recorded GPS."""
    out = []
    for f in report.placed:
        solved = solved_position(report, f)
        if f.gps is not None and solved is not None:
            out.append(Offset(f.file, (float(f.gps[0]), float(f.gps[1])), solved))
    return out


def frame_outline(report: MosaicReport, frame: FrameRecord, per_edge: int = 16) -> np.ndarray:
    """The photo's border in mosaic pixels, carried as any photo observation is
    (`MosaicReport.photo_to_mosaic`: the lens, then the solved surface or the homography)."""
    w, h = report.camera.width, report.camera.height
    t = np.linspace(0.0, 1.0, per_edge, endpoint=False)
    raw = np.concatenate([np.c_[t * w, np.zeros_like(t)], np.c_[np.full_like(t, w), t * h],
                          np.c_[(1 - t) * w, np.full_like(t, h)], np.c_[np.zeros_like(t), (1 - t) * h]]) - 0.5
    return report.photo_to_mosaic(frame.file, raw)


def overlap_counts(report: MosaicReport, shape: Tuple[int, int]) -> np.ndarray:
    """How many placed photos cover each cell of a (rows, cols) grid spanning the mosaic."""
    import cv2

    rows, cols = shape
    sx, sy = cols / report.width, rows / report.height
    counts = np.zeros(shape, np.uint16)
    for f in report.placed:
        poly = frame_outline(report, f)
        if not np.isfinite(poly).all():
            continue
        mask = np.zeros(shape, np.uint8)
        cv2.fillPoly(mask, [np.round((poly + 0.5) * [sx, sy]).astype(np.int32)], 1)
        counts += mask
    return counts


def overlap_colours(top: int) -> np.ndarray:
    """BGR colours (top x 3, uint8) of the counts 1..top, spread over viridis."""
    import cv2

    levels = np.round(np.linspace(0, 255, max(top, 1))).astype(np.uint8) if top > 1 else np.zeros(1, np.uint8)
    return cv2.applyColorMap(levels.reshape(-1, 1), cv2.COLORMAP_VIRIDIS).reshape(-1, 3)


def _overlap_figure(counts: np.ndarray, valid: np.ndarray) -> str:
    """The overlap count map as a PNG drawn straight from the counts (one viridis colour per count,
    transparent where nothing is covered) with its key as a row of swatches: a tenth of the cost of
    a matplotlib figure, the largest of the report."""
    import cv2

    top = max(int(counts.max()), 1)
    colours = overlap_colours(top)
    shown = valid & (counts > 0)
    bgra = np.zeros((*counts.shape, 4), np.uint8)
    bgra[shown, :3] = colours[np.clip(counts[shown], 1, top) - 1]
    bgra[shown, 3] = 255
    ok, png = cv2.imencode(".png", bgra)
    if not ok:
        raise FileFormatError("could not encode the overlap map as PNG")
    swatches = "".join(f'<td style="background:#{c[2]:02x}{c[1]:02x}{c[0]:02x};color:{"#000" if n > top / 2 else "#fff"}">'
                       f"{n}</td>" for n, c in enumerate(colours, start=1))
    return (H.png_img(png.tobytes(), "overlap count map") +
            f"<table><tbody><tr><th>photos covering the point</th>{swatches}</tr></tbody></table>")


def _offsets_figure(offsets: List[Offset]) -> Tuple[str, float]:
    """Arrows from GPS to solved positions, exaggerated so the median arrow is ~6 % of the extent."""
    gps = np.array([o.gps for o in offsets])
    d = np.array([o.solved for o in offsets]) - gps
    extent = float(np.ptp(gps, axis=0).max()) or 1.0
    median = float(np.median(np.hypot(*d.T))) or 1.0
    gain = max(1.0, round(0.06 * extent / median))
    fig = H.new_figure(7.0, 5.5)
    ax = fig.add_subplot()
    ax.plot(gps[:, 0], gps[:, 1], "-", color="#bbb", lw=1, zorder=1)
    ax.plot(gps[:, 0], gps[:, 1], "o", color="#1f77b4", ms=3, zorder=2, label="GPS")
    ax.quiver(gps[:, 0], gps[:, 1], d[:, 0], d[:, 1], angles="xy", scale_units="xy", scale=1.0 / gain,
              color="#d62728", width=0.004, zorder=3, label=f"to solved position (x {gain:g})")
    ax.update_datalim(gps + gain * d)
    ax.autoscale_view()
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("easting (m)")
    ax.set_ylabel("northing (m)")
    ax.ticklabel_format(useOffset=False, style="plain")
    ax.legend(loc="best", fontsize="small")
    ax.set_title("GPS versus solved camera positions")
    return H.figure_img(fig, "GPS versus solved positions"), gain


def _histogram_figure(pair_px: np.ndarray, gcp_m: np.ndarray) -> str:
    panels = [p for p in ((pair_px, "pair residual (working px)", "matched pairs"),
                          (gcp_m, "GCP residual (m)", "GCP observations")) if len(p[0])]
    fig = H.new_figure(3.6 * len(panels), 3.2)
    for k, (values, label, what) in enumerate(panels, start=1):
        ax = fig.add_subplot(1, len(panels), k)
        ax.hist(values, bins=int(np.clip(np.sqrt(len(values)) * 2, 5, 30)), color="#4c72b0", edgecolor="white")
        ax.set_xlabel(label)
        ax.set_ylabel(what)
    return H.figure_img(fig, "residual histogram")


def summary_rows(report: MosaicReport, thumb: H.Thumbnail, offsets: List[Offset]) -> List[Tuple[str, str]]:
    """Headline figures: photos, GSD, size, area, CRS, GPS and GCP agreement, run time."""
    area = thumb.valid_fraction * report.width * report.height * abs(report.transform[0] * report.transform[4])
    gcp = np.array([g["residual_m"] for g in report.gcps if g.get("residual_m") is not None])
    rows = [("Photos", str(len(report.frames))), ("Placed", str(len(report.placed))),
            ("Skipped", str(len(report.frames) - len(report.placed))),
            ("GSD (cm)", H.fmt(None if report.gsd is None else report.gsd * 100.0, 2)),
            ("Mosaic size (px)", f"{report.width} x {report.height}"),
            ("Area covered (ha)", H.fmt(area / 1e4, 3)), ("CRS", report.crs or "none (pixel space)")]
    if offsets:
        rows.append(("GPS to solved, RMS (m)", H.fmt(float(np.sqrt(np.mean([o.distance ** 2 for o in offsets]))), 2)))
    if len(gcp):
        rows.append(("GCP residual RMS (m)", H.fmt(float(np.sqrt(np.mean(gcp ** 2))), 3)))
    rows.append(("Processing time (s)", H.fmt(sum(report.timings.values()), 1)))
    return rows


def _frames_table(report: MosaicReport, offsets: List[Offset]) -> str:
    by_file = {o.file: o.distance for o in offsets}
    rows = [(f.file, H.fmt(f.placed), f.reason, f.segment, f.inliers, H.fmt(f.confidence, 2), H.fmt(f.residual_px, 2),
             H.fmt(f.gain, 3), H.fmt(f.yaw_recorded, 1), H.fmt(f.yaw_solved, 1), H.fmt(f.height_m, 1),
             H.fmt(by_file.get(f.file), 2)) for f in report.frames]
    return H.table(("photo", "placed", "reason", "segment", "inliers", "confidence", "residual px", "gain",
                    "yaw recorded", "yaw solved", "height m", "GPS offset m"), rows,
                   bad=[not f.placed or f.yaw_overruled for f in report.frames])


def _gcp_table(report: MosaicReport) -> str:
    if not report.gcps:
        return H.note("No GCPs were used in this run.")
    rows = [(g.get("name", ""), g.get("image", ""), g.get("role", "control"), H.fmt(g.get("dx")), H.fmt(g.get("dy")),
             H.fmt(g.get("residual_m")), g.get("flag", "")) for g in report.gcps]
    return H.table(("GCP", "photo", "role", "dx m", "dy m", "residual m", "flag"), rows,
                   bad=[bool(g.get("flag")) for g in report.gcps])


def camera_rows(camera) -> List[Tuple[str, str]]:
    c = camera
    return [("Source", c.source or "–"), ("Image size (px)", f"{c.width} x {c.height}"), ("fx (px)", H.fmt(c.fx, 2)),
            ("fy (px)", H.fmt(c.fy, 2)), ("cx (px)", H.fmt(c.cx, 2)), ("cy (px)", H.fmt(c.cy, 2)),
            ("HFOV (deg)", H.fmt(c.hfov_deg, 2)), ("k1, k2, k3", ", ".join(H.fmt(v, 5) for v in (c.k1, c.k2, c.k3))),
            ("p1, p2", ", ".join(H.fmt(v, 5) for v in (c.p1, c.p2)))]


def _pictures(report: MosaicReport, thumb: H.Thumbnail) -> List[Tuple[str, str]]:
    level = "full resolution" if thumb.level is None else f"overview level {thumb.level}"
    sections = [("Overview", H.thumbnail_img(thumb, "orthomosaic overview") +
                 H.note(f"Read from the mosaic's {level}, 1 : {thumb.scale:.1f}."))]
    if report.placed:
        valid = thumb.rgba[..., 3] > 0
        counts = overlap_counts(report, valid.shape)
        inside = counts[valid]
        share = [(f"covered by {n}+ photos", H.fmt(float(np.mean(inside >= n)) * 100, 1) + " %")
                 for n in (2, 3, 5) if inside.size]
        sections.append(("Overlap", _overlap_figure(counts, valid) + H.key_values(share)))
    return sections


def write_html_report(report_path: str | Path, mosaic_path: str | Path, html_path: str | Path) -> Path:
    """Write the HTML quality report of a run from its JSON report and the written mosaic."""
    report = MosaicReport.load(report_path)
    thumb = H.raster_thumbnail(mosaic_path)
    offsets = position_offsets(report)
    sections = [("Summary", H.key_values(summary_rows(report, thumb, offsets)))] + _pictures(report, thumb)
    if offsets:
        img, gain = _offsets_figure(offsets)
        sections.append(("GPS and solved positions", img + H.note(
            f"Arrows run from each photo's GPS position to its solved position, drawn {gain:g} times longer.")))
    pair_px = np.array([p["residual_px"] for p in report.pairs if p.get("residual_px") is not None], float)
    gcp_m = np.array([g["residual_m"] for g in report.gcps if g.get("residual_m") is not None], float)
    if len(pair_px) or len(gcp_m):
        sections.append(("Residuals", _histogram_figure(pair_px, gcp_m)))
    sections += [("Frames", _frames_table(report, offsets)), ("Ground control points", _gcp_table(report)),
                 ("Camera used", H.key_values(camera_rows(report.camera))),
                 ("Settings", H.key_values([(k, H.fmt(report.config[k])) for k in SETTINGS if k in report.config])),
                 ("Timings (s)", H.key_values([(k, H.fmt(v, 2)) for k, v in report.timings.items()] +
                                              [("total", H.fmt(sum(report.timings.values()), 2))]))]
    title = f"UAV Mosaic quality report: {Path(mosaic_path).name}"
    return H.write_page(html_path, H.page(title, sections, f"Report {Path(report_path).name}"))
