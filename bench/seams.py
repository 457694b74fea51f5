"""Seams and blending on a simulated town (buildings up to 25 % of the 80 m flying height), measured on
the written raster: share of raised objects a seam cuts or doubles as the frames see them (leaning
roof and walls), the buildings moved by the mosaic's mean offset against the truth (`raw`: not
moved, so the georeferencing error counts too; `footpr.`: a seam through the ground footprint), the colour step
across seams against its floor at non-seam positions (evaluate.seam_colour_difference),
photometric unevenness and relative error against the truth orthophoto, compositing time (wall, and CPU
over every thread, which a loaded machine disturbs less); and peak memory as the survey grows.

    python bench/seams.py                       # voronoi+feather+frame gains (before) vs the others
    python bench/seams.py --scale 50 200        # compositing memory and time of the default, 50 -> 200 frames
    python bench/seams.py --png docs/seams.png  # before/after picture of a seam region

Prints figures; asserts nothing. Each run is a child process so its peak RSS is its own.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from orthomosaic import _child, _package_path, flight  # noqa: E402  (bench helpers: child runs, cached flights)

TOWN = dict(seed=3, width=960, height=720, buildings=150, building_max_height_m=20.0, terrain_relief_m=1.0)

RUN = """
import json, resource, sys, time
from uavmosaic.core.mosaic import pipeline
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.pipeline import build_orthomosaic
from uavmosaic.core.georef.quality import raster_accuracy
from uavmosaic.core.simulation.evaluate import photometric_unevenness, seam_colour_difference, seam_crossing
fl, out, seams, blend, gains = sys.argv[1:6]
cpu = {}
def timed(*a, _composite=pipeline.composite, **k):  # CPU seconds of compositing (every thread): the load-proof figure
    t = time.process_time()
    labels = _composite(*a, **k)
    cpu["s"] = time.process_time() - t
    return labels
pipeline.composite = timed
r = build_orthomosaic(MosaicConfig(images=fl + "/images", output=out, camera_file=fl + "/truth/camera.json",
                                   seams=out[:-4] + "_seams.gpkg", seams_method=seams, blend=blend, gains=gains))
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
res = {"placed": r.placed, "compositing_s": r.timings["compositing"], "compositing_cpu_s": cpu["s"], "peak_mb": peak}
if len(sys.argv) < 7:
    acc = raster_accuracy(out, fl + "/truth/orthophoto.tif")
    raw = seam_crossing(r.seams, fl)
    c = seam_crossing(r.seams, fl, offset_m=(acc.mean_dx_m, acc.mean_dy_m))
    step = seam_colour_difference(out, r.seams)
    res.update(raised=c.raised, crossed=c.crossed, footprint=c.footprint_crossed, colour=step.seam, floor=step.control,
               raw_raised=raw.raised, raw_crossed=raw.crossed,
               relative_m=acc.relative_rmse_m, absolute_m=acc.absolute_rmse_m,
               uneven=photometric_unevenness(out, fl + "/truth/orthophoto.tif"))
print(json.dumps(res))
"""

METHODS = (("voronoi", "feather", "frame"), ("dp", "feather", "frame"), ("graphcut", "feather", "frame"),
           ("voronoi", "feather", "channels"), ("voronoi", "multiband", "channels"),
           ("dp", "multiband", "channels"), ("graphcut", "feather", "channels"), ("graphcut", "multiband", "frame"),
           ("graphcut", "multiband", "channels"))


def picture(d: Path, before: str, after: str, png: str) -> None:
    """Side by side: the same seam region composed before and after, seams in red, tall buildings in cyan."""
    import geopandas as gpd
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import rasterio
    from rasterio.windows import from_bounds

    sys.path.insert(0, _package_path())
    from uavmosaic.core.simulation.evaluate import seam_lines

    blds = gpd.read_file(d / "truth" / "buildings.gpkg")
    blds = blds[blds["height"] >= 16.0]
    with rasterio.open(before) as src:
        b = src.bounds
    cx, cy = (b.left + b.right) / 2, (b.bottom + b.top) / 2
    box = (cx - 50, cy - 50, cx + 50, cy + 50)
    fig, axes = plt.subplots(1, 2, figsize=(12, 6.2))
    for ax, path, title in zip(axes, (before, after), ("before: voronoi + feather, frame gains", "after: graphcut + multiband, channel gains")):
        with rasterio.open(path) as src:
            img = src.read([1, 2, 3], window=from_bounds(*box, transform=src.transform)).transpose(1, 2, 0)
        ax.imshow(img, extent=(box[0], box[2], box[1], box[3]))
        lines = seam_lines(path[:-4] + "_seams.gpkg")
        for g in getattr(lines, "geoms", [lines]):
            ax.plot(*g.xy, color="red", lw=1.0)
        blds.boundary.plot(ax=ax, color="cyan", lw=0.8)
        ax.set_xlim(box[0], box[2])
        ax.set_ylim(box[1], box[3])
        ax.set_title(title)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    print(f"picture: {png}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cache", default=str(Path(tempfile.gettempdir()) / "uavmosaic-bench"))
    ap.add_argument("--scale", nargs="*", type=int, help="frame counts for the memory table")
    ap.add_argument("--png", help="write the before/after picture here")
    ap.add_argument("--seed", type=int, default=TOWN["seed"], help="town seed (the README figures: 3)")
    a = ap.parse_args()
    cache = Path(a.cache)
    cache.mkdir(parents=True, exist_ok=True)
    if a.scale:
        print(f"{'frames':>6} {'method':>20} {'compositing s':>13} {'CPU s':>6} {'peak MB':>8}")
        for n in a.scale:
            d = flight(cache, 4, max(1, n // 4))
            for seams, blend, gains in (("voronoi", "feather", "frame"), ("dp", "feather", "frame"),
                                        ("graphcut", "multiband", "channels")):
                r = _child(RUN, str(d), str(d / f"seams_{seams}.tif"), seams, blend, gains, "fast")
                if "error" in r:
                    print(f"{n:>6} {seams + '+' + blend:>20} failed: {r['error']}")
                    continue
                print(f"{r['placed']:>6} {seams + '+' + blend:>20} {r['compositing_s']:>13.1f} "
                      f"{r['compositing_cpu_s']:>6.2f} {r['peak_mb']:>8.0f}",
                      flush=True)
        return
    town = {**TOWN, "seed": a.seed}
    d = flight(cache, 3, 10, "_seams_town" + ("" if a.seed == TOWN["seed"] else f"_{a.seed}"), **town)
    print(f"{'seams':>9} {'blend':>9} {'gains':>8} {'raised':>6} {'crossed':>7} {'share':>6} {'raw':>5} {'footpr.':>7} "
          f"{'step':>5} {'floor':>5} {'uneven %':>8} {'rel. m':>6} {'abs. m':>6} {'compositing s':>13} {'CPU s':>6}")
    for seams, blend, gains in METHODS:
        r = _child(RUN, str(d), str(d / f"seams_{seams}_{blend}_{gains}.tif"), seams, blend, gains)
        if "error" in r:
            print(f"{seams:>9} {blend:>9} {gains:>8} failed: {r['error']}")
            continue
        print(f"{seams:>9} {blend:>9} {gains:>8} {r['raised']:>6} {r['crossed']:>7} "
              f"{r['crossed'] / max(1, r['raised']):>6.2f} {r['raw_crossed'] / max(1, r['raw_raised']):>5.2f} "
              f"{r['footprint'] / max(1, r['raised']):>7.2f} "
              f"{r['colour']:>5.1f} {r['floor']:>5.1f} {r['uneven']:>8.1f} "
              f"{r['relative_m']:>6.3f} {r['absolute_m']:>6.2f} {r['compositing_s']:>13.1f} {r['compositing_cpu_s']:>6.2f}",
              flush=True)
    if a.png:
        picture(d, str(d / "seams_voronoi_feather_frame.tif"), str(d / "seams_graphcut_multiband_channels.tif"), a.png)


if __name__ == "__main__":
    main()
