"""Seams and blending on a simulated town (buildings up to 25 % of the 80 m flying height), measured on
the written raster: share of raised objects a seam cuts or doubles as the frames see them (leaning
roof and walls), the buildings moved by the mosaic's mean offset against the truth (`raw`: not
moved, so the georeferencing error counts too; `footpr.`: a seam through the ground footprint), the colour step
across seams against its floor at non-seam positions (evaluate.seam_colour_difference; `net` and `n.fl.`: the
same with the truth orthophoto's difference at the same pixel pairs taken off, so the scene's own texture
across the seam does not count),
photometric unevenness and relative error against the truth orthophoto, compositing time (wall, and CPU
over every thread, which a loaded machine disturbs less); and peak memory as the survey grows.

    python bench/seams.py                       # voronoi+feather+frame gains (before) vs the others
    python bench/seams.py --scale 50 200        # compositing memory and time of the default, 50 -> 200 frames
    python bench/seams.py --png docs/seams.png  # before/after picture of a seam region
    python bench/seams.py --why dp --seed 5     # dp + multiband + channels; why each crossed building is crossed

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
if len(sys.argv) > 6 and sys.argv[6] == "why":  # keep the locked raised objects for `why`
    import numpy as np
    from pathlib import Path as _P
    from uavmosaic.core.mosaic import composite as _cm, seams as _sm
    kept = {}
    def search(frames, camera, sg, *a, _search=_cm._search, **k):
        kept.update(x0=sg.low.x0, y0=sg.low.y0, gsd=sg.low.gsd, names=[_P(fr.path).name for fr in frames],
                    outlines=[fr.outline for fr in sg.frames])
        return _search(frames, camera, sg, *a, **k)
    def owners(*a, _owners=_sm.raised_owners, **k):
        kept["owners"] = _owners(*a, **k)
        return kept["owners"]
    _cm._search, _sm.raised_owners = search, owners
r = build_orthomosaic(MosaicConfig(images=fl + "/images", output=out, camera_file=fl + "/truth/camera.json",
                                   seams=out[:-4] + "_seams.gpkg", seams_method=seams, blend=blend, gains=gains))
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
res = {"placed": r.placed, "compositing_s": r.timings["compositing"], "compositing_cpu_s": cpu["s"], "peak_mb": peak}
if "kept" in globals():
    np.savez(out[:-4] + "_why.npz", owners=kept.get("owners", np.zeros((0, 0), np.int32)),
             outlines=np.stack(kept["outlines"]), names=np.array(kept["names"]),
             grid=np.array([kept["x0"], kept["y0"], kept["gsd"]]))
if len(sys.argv) < 7 or sys.argv[6] == "why":
    acc = raster_accuracy(out, fl + "/truth/orthophoto.tif")
    raw = seam_crossing(r.seams, fl)
    c = seam_crossing(r.seams, fl, offset_m=(acc.mean_dx_m, acc.mean_dy_m))
    step = seam_colour_difference(out, r.seams, truth_tif=fl + "/truth/orthophoto.tif",
                                  offset_m=(acc.mean_dx_m, acc.mean_dy_m))
    res.update(raised=c.raised, crossed=c.crossed, footprint=c.footprint_crossed, colour=step.seam, floor=step.control,
               net=step.net, net_floor=step.net_control,
               dx=acc.mean_dx_m, dy=acc.mean_dy_m, raw_raised=raw.raised, raw_crossed=raw.crossed,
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


def why(d: Path, tif: str, offset: tuple, merged_m2: float = 600.0) -> dict:
    """Why each crossed building is crossed (the bench's own measure, evaluate.seam_crossing): `missed`
    (under half its footprint locked as raised), `split` (locked to several frames), `uncovered` (its
    owner frame does not hold all of its appearance), `merged` or `incomplete` (the locked blob, larger
    than `merged_m2` (several objects) or not, leaves part of the owner's appearance out), `leak`
    (locked whole, but a neighbour's region shows it as that frame saw it), `cut` (the rest: a seam
    still cuts the owner's appearance)."""
    import geopandas as gpd
    import numpy as np
    from rasterio.features import rasterize
    from rasterio.transform import Affine
    from scipy import ndimage
    from shapely.affinity import affine_transform
    from shapely.geometry import Polygon

    sys.path.insert(0, _package_path())
    from uavmosaic.core.simulation.evaluate import _regions, building_appearance, seam_lines
    from uavmosaic.core.simulation.truth import Truth

    kept = np.load(tif[:-4] + "_why.npz")
    owners, names = kept["owners"], list(kept["names"])
    x0, y0, gsd = kept["grid"]
    tr = Affine(gsd, 0, x0, 0, -gsd, y0)
    outlines = [affine_transform(Polygon(o), [gsd, 0, 0, -gsd, x0 + 0.5 * gsd, y0 - 0.5 * gsd]) for o in kept["outlines"]]
    seams = tif[:-4] + "_seams.gpkg"
    truth = Truth.load(d)
    flying = float(np.median([f.centre[2] for f in truth.frames])) - truth.takeoff_elevation
    blds = gpd.read_file(d / "truth" / "buildings.gpkg")
    tall = blds[blds["height"] >= 0.2 * flying]
    lines, coverage = seam_lines(seams, with_coverage=True)
    regions, _ = _regions(seams)
    borders = [(name, poly, lines.intersection(poly.boundary.buffer(1e-6))) for name, poly in regions]
    dx, dy = offset

    def cells(geom):
        return rasterize([(geom, 1)], out_shape=owners.shape, transform=tr, fill=0, dtype="uint8") > 0 \
            if not geom.is_empty else np.zeros(owners.shape, bool)

    def appearance(name, foot, base, height):
        cx, cy, cz = truth.frame(name).centre
        return building_appearance(foot, base, height, (cx + dx, cy + dy, cz)).buffer(-1.0)

    blobs, _ = ndimage.label(owners >= 0)
    count = {c: 0 for c in ("missed", "split", "uncovered", "merged", "incomplete", "leak", "cut")}
    for foot, base, height in zip(tall.geometry.translate(dx, dy), tall["base"], tall["height"]):
        if not coverage.contains(foot):
            continue
        shown, cut = 0, False
        for name, poly, border in borders:
            if poly.intersects(foot.buffer(3 * height)):
                app = appearance(name, foot, float(base), float(height))
                if poly.intersection(app).area > 0.25:
                    shown += 1
                    cut |= border.intersects(app)
        if not (cut or shown != 1):
            continue
        f = cells(foot)
        locked = owners[f]
        if (locked >= 0).mean() < 0.5:
            count["missed"] += 1
            continue
        ks, n = np.unique(locked[locked >= 0], return_counts=True)
        if len(ks) > 1 and np.sort(n)[-2] >= 0.15 * n.sum():
            count["split"] += 1
            continue
        k = int(ks[np.argmax(n)])
        app = appearance(names[k], foot, float(base), float(height))
        blob = blobs == blobs[f & (owners == k)].max()
        if not outlines[k].contains(app):
            count["uncovered"] += 1
        elif (owners[cells(app)] == k).mean() < 1.0:
            count["merged" if blob.sum() * gsd ** 2 > merged_m2 else "incomplete"] += 1
        else:
            count["leak" if shown != 1 else "cut"] += 1
    return count


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cache", default=str(Path(tempfile.gettempdir()) / "uavmosaic-bench"))
    ap.add_argument("--scale", nargs="*", type=int, help="frame counts for the memory table")
    ap.add_argument("--png", help="write the before/after picture here")
    ap.add_argument("--why", nargs="*", metavar="SEAMS", help="only these seam methods (with multiband and channel gains), "
                    "and why each crossed building is crossed (`why`)")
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
          f"{'step':>5} {'floor':>5} {'net':>5} {'n.fl.':>5} {'uneven %':>8} {'rel. m':>6} {'abs. m':>6} {'compositing s':>13} {'CPU s':>6}")
    runs = METHODS if a.why is None else [(m, "multiband", "channels") for m in a.why or ["dp"]]
    for seams, blend, gains in runs:
        tif = str(d / f"seams_{seams}_{blend}_{gains}.tif")
        r = _child(RUN, str(d), tif, seams, blend, gains, *(["why"] if a.why is not None else []))
        if "error" in r:
            print(f"{seams:>9} {blend:>9} {gains:>8} failed: {r['error']}")
            continue
        print(f"{seams:>9} {blend:>9} {gains:>8} {r['raised']:>6} {r['crossed']:>7} "
              f"{r['crossed'] / max(1, r['raised']):>6.2f} {r['raw_crossed'] / max(1, r['raw_raised']):>5.2f} "
              f"{r['footprint'] / max(1, r['raised']):>7.2f} "
              f"{r['colour']:>5.1f} {r['floor']:>5.1f} {r['net']:>5.1f} {r['net_floor']:>5.1f} {r['uneven']:>8.1f} "
              f"{r['relative_m']:>6.3f} {r['absolute_m']:>6.2f} {r['compositing_s']:>13.1f} {r['compositing_cpu_s']:>6.2f}",
              flush=True)
        if a.why is not None and seams != "voronoi":
            print("          why crossed: " + ", ".join(f"{k} {v}" for k, v in why(d, tif, (r["dx"], r["dy"])).items()))
    if a.png:
        picture(d, str(d / "seams_voronoi_feather_frame.tif"), str(d / "seams_graphcut_multiband_channels.tif"), a.png)


if __name__ == "__main__":
    main()
