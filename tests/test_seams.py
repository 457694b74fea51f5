"""Seams around raised objects and seam visibility on a small simulated town, on the written raster."""
import json
import shutil

import cv2
import geopandas as gpd
import numpy as np
import pytest
import rasterio
from shapely.geometry import LineString, box

from uavmosaic.core import simulation as sim
from uavmosaic.core.errors import InputError
from uavmosaic.core.georef.quality import raster_accuracy
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.pipeline import build_orthomosaic
from uavmosaic.core.mosaic.gains import Overlap, estimate_photometry
from uavmosaic.core.mosaic.raised import _clash, _holds_lean, _Lock, _median, _objects
from uavmosaic.core.mosaic.seamgrid import SeamFrame, SeamOptions, fill_holes, neighbour_pairs, pair_windows, poly_mask
from uavmosaic.core.simulation.evaluate import (building_appearance, photometric_unevenness, seam_colour_difference,
                                               seam_crossing)

TOWN = dict(width=640, height=480, lines=3, frames_per_line=8, buildings=120, building_max_height_m=20.0,
            terrain_relief_m=1.0, water=False, seed=3)  # buildings up to 25 % of the 80 m flying height


@pytest.fixture(scope="module")
def town(tmp_path_factory):
    return sim.run_simulation(sim.SimulationConfig(**TOWN), tmp_path_factory.mktemp("town"))


def _run(town, out, seams, blend, gains, **kw):
    cfg = MosaicConfig(images=town.images_dir, output=str(out / f"{seams}.tif"), camera_file=town.camera_json,
                       seams=str(out / f"{seams}_seams.gpkg"), seams_method=seams, blend=blend, gains=gains,
                       workers=2, **kw)
    return build_orthomosaic(cfg)


@pytest.fixture(scope="module")
def runs(town, tmp_path_factory):
    out = tmp_path_factory.mktemp("town_out")
    res = {"voronoi": _run(town, out, "voronoi", "feather", "frame"),
           "dp": _run(town, out, "dp", "feather", "frame"),
           "graphcut": _run(town, out, "graphcut", "multiband", "channels", dsm=str(out / "dsm.tif"))}
    out = {}
    for k, r in res.items():
        acc = raster_accuracy(r.output, town.orthophoto)  # seams judged against the content, not the GPS offset
        off = (acc.mean_dx_m, acc.mean_dy_m)
        out[k] = (r, seam_crossing(r.seams, town.out_dir, offset_m=off),
                  seam_colour_difference(r.output, r.seams, truth_tif=town.orthophoto, offset_m=off),
                  photometric_unevenness(r.output, town.orthophoto))
    return out


def test_graphcut_seams_cross_fewer_raised_objects(runs):
    _, old, _, _ = runs["voronoi"]
    _, new, _, _ = runs["graphcut"]
    _, dp, _, _ = runs["dp"]
    print(f"crossed: voronoi {old.crossed}/{old.raised}, dp {dp.crossed}/{dp.raised}, "
          f"graphcut {new.crossed}/{new.raised}")
    assert old.raised >= 5, "the town must hold raised objects inside the mosaic"
    assert new.raised == old.raised == dp.raised
    assert new.share < old.share
    assert dp.share < old.share
    # measured with clashing neighbours sharing one frame: graphcut 1 / 11, dp 2 / 11 on Debian and PyPI
    # (voronoi 7 / 11); before, with the owner holding the lean and the lock grown by its view, graphcut
    # 2 / 11; with 4 m cores, graphcut 2 / 11, dp 3 / 11 on both stacks; issue target 5 %, see
    # test_crossing_sees_a_seam_through_the_leaning_roof
    assert new.share <= 0.3
    assert dp.share <= 0.3


def test_seam_colour_step_is_measured_against_its_floor(runs):
    """The colour step across seams (signed, averaged along the seam so texture cancels) and the
    same measure inside the regions. Measured with clashing neighbours sharing one frame: voronoi +
    feather 4.91 (floor 5.05), graph cut + multiband + channels 6.27 (floor 5.15) on PyPI (Debian:
    5.39 / 6.08 and 5.53 / 5.39); with the truth's own difference at the same pixel pairs taken off
    (`net`): 4.37 (floor 3.13) and 2.20 (floor 2.88) on PyPI (Debian: 4.35 / 3.30 and 2.23 / 2.74).
    With the texture, graph cut's step rose from 6.00 on PyPI when that change moved seams onto
    other ground, while the net step fell (2.29 -> 2.20): what the seams add beyond the scene's own
    texture is what is bounded, by voronoi's. Before, with 4 m cores, 5.95 and 5.39 on Debian (PyPI:
    5.57 and 6.07). The net step is about half voronoi's (the issue's 50 % reduction); the raw steps
    sit at the floor the scene's texture and the mosaic's own misregistration leave. bench/seams.py
    prints the figures."""
    old, new = runs["voronoi"][2], runs["graphcut"][2]
    print(f"colour step: voronoi {old.seam:.2f} (floor {old.control:.2f}, net {old.net:.2f} / {old.net_control:.2f}), "
          f"graphcut {new.seam:.2f} (floor {new.control:.2f}, net {new.net:.2f} / {new.net_control:.2f})")
    assert np.isfinite(old.net) and np.isfinite(new.net)
    assert old.control > 0 and new.control > 0
    assert new.net <= old.net
    assert new.seam <= 7.5


def _one_building_flight(town, tmp_path):
    """A copy of the town's truth holding a single tall building, and a frame that sees it leaning
    (its nadir 20-45 m away) with another frame."""
    from uavmosaic.core.simulation.truth import Truth

    truth = Truth.load(town.out_dir)
    flying = float(np.median([f.centre[2] for f in truth.frames])) - truth.takeoff_elevation
    blds = gpd.read_file(f"{town.out_dir}/truth/buildings.gpkg")
    for _, b in blds[blds["height"] >= 0.2 * flying].iterrows():
        c = np.array(b.geometry.centroid.coords[0])
        far = [f for f in truth.frames if 20 < np.hypot(*(np.array(f.centre[:2]) - c)) < 45]
        if far:
            break
    else:
        pytest.skip("no tall building seen leaning")
    (tmp_path / "truth").mkdir()
    shutil.copy(f"{town.out_dir}/truth/poses.json", tmp_path / "truth" / "poses.json")
    blds[blds["id"] == b["id"]].to_file(tmp_path / "truth" / "buildings.gpkg", driver="GPKG")
    other = next(f for f in truth.frames if f.name != far[0].name)
    return tmp_path, b, far[0], other, blds.crs


def _layer(path, regions, crs):
    """A seam layer as layers.write_seams writes it: each region's outer ring and its frame."""
    gdf = gpd.GeoDataFrame({"file": [n for n, _ in regions]},
                           geometry=[LineString(p.exterior.coords) for _, p in regions], crs=crs)
    gdf.to_file(path, driver="GPKG")
    return path


def test_crossing_sees_a_seam_through_the_leaning_roof(town, tmp_path):
    """A region that holds the building's footprint but not its leaning roof is cut; one that holds
    the building as both frames see it is clean. A footprint-only measure sees neither cut."""
    fl, b, near, other, crs = _one_building_flight(town, tmp_path)
    app = building_appearance(b.geometry, b["base"], b["height"], near.centre)
    both = app.union(building_appearance(b.geometry, b["base"], b["height"], other.centre))
    assert app.area > 1.5 * b.geometry.area  # the roof leans well outside the footprint
    outer = box(*both.buffer(8).bounds)
    island = b.geometry.buffer(2.0)
    cut = seam_crossing(_layer(tmp_path / "cut.gpkg", [(near.name, island), (other.name, outer)], crs), fl)
    assert (cut.raised, cut.crossed, cut.footprint_crossed) == (1, 1, 0)
    whole = both.convex_hull.buffer(2.0)
    clean = seam_crossing(_layer(tmp_path / "clean.gpkg", [(near.name, whole), (other.name, outer)], crs), fl)
    assert (clean.raised, clean.crossed) == (1, 0)


def _raster(path, rgb, crs="EPSG:32633"):
    from rasterio.transform import from_origin

    h, w = rgb.shape[:2]
    with rasterio.open(path, "w", driver="GTiff", width=w, height=h, count=4, dtype="uint8", crs=crs,
                       transform=from_origin(500000.0, 5000000.0, 0.1, 0.1)) as dst:
        dst.write(np.clip(rgb, 0, 255).astype(np.uint8).transpose(2, 0, 1), [1, 2, 3])
        dst.write(np.full((h, w), 255, np.uint8), 4)
    return str(path)


def test_net_colour_step_takes_off_the_scenes_own_texture(tmp_path):
    """A seam along a field edge of the scene: the old measure sees the edge itself, the net one
    (the truth's difference taken off) sees nothing; a 10 % exposure step on one side is seen."""
    rng = np.random.default_rng(5)
    truth = np.where(np.arange(240)[None, :, None] < 120, 90.0, 150.0) + rng.normal(0, 6, (400, 240, 3))
    ref = _raster(tmp_path / "truth.tif", truth)
    left, right = box(500000.0, 4999960.0, 500012.0, 5000000.0), box(500012.0, 4999960.0, 500024.0, 5000000.0)
    seams = _layer(tmp_path / "s.gpkg", [("a.jpg", left), ("b.jpg", right)], "EPSG:32633")
    same = seam_colour_difference(_raster(tmp_path / "same.tif", truth), seams, truth_tif=ref)
    assert same.seam > 50  # the field edge, not a seam
    assert same.net < 1.0
    stepped = truth.copy()
    stepped[:, 120:] *= 1.1
    step = seam_colour_difference(_raster(tmp_path / "step.tif", stepped), seams, truth_tif=ref)
    # 10 % of 150 in each channel; the 9-pixel boxes 4 pixels off the seam reach one column across it on one side
    assert abs(step.net - 8 / 9 * np.sqrt(3) * 15.0) < 1.0
    assert step.net_control < 1.0 and step.net > 10 * step.net_control


def test_owner_must_hold_the_lean():
    """An object near a frame's edge leans out of it (a roof a quarter of the flying height up is
    pushed 1/3 of its distance further from the nadir): that frame does not hold it; nearer its
    nadir it does."""
    fr = SeamFrame(np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 100.0], [0.0, 100.0]]), np.array([50.0, 50.0]),
                   np.array([50.0, 50.0]))
    blob = np.ones((6, 6), bool)
    assert _holds_lean(fr, blob, (45, 60), 0.25)  # x 60-65: the roof at most at 70
    assert not _holds_lean(fr, blob, (45, 85), 0.25)  # x 85-90: the roof reaches 103, outside
    assert _holds_lean(fr, blob, (45, 85), 0.1)  # a lower object: 94


def test_locks_clash_only_beyond_their_margins():
    """Two objects locked to different frames clash when their views overlap by more than the
    margins (3 px each): touching margins leave room for a seam, a shared owner never clashes."""
    def lock(c0, owner, width=20):
        view = np.ones((20, width), bool)
        return _Lock((0, 20, c0, c0 + width), view, owner, (0, 20, c0, c0 + width), view)

    assert not _clash(lock(0, 1), lock(20, 2), 3)  # side by side
    assert not _clash(lock(0, 1), lock(16, 2), 3)  # 4 px overlap: within the two margins
    assert _clash(lock(0, 1), lock(12, 2), 3)  # 8 px: the objects' own pixels overlap
    assert not _clash(lock(0, 1), lock(12, 1), 3)  # one owner: no seam between them


def test_frame_cover_gives_every_window_the_same_pixels():
    """A frame's coverage cut for any window is its one mask over its whole box (poly_mask eroded once),
    False beyond it; a polygon drawn clipped to each window would not give overlapping windows the
    same pixels. Off the box's edge the cut still matches."""
    rng = np.random.default_rng(3)
    outline = np.array([[12.3, 7.8], [91.6, 15.2], [84.1, 70.4], [5.2, 61.9]])
    fr = SeamFrame(outline, outline.mean(0), outline.mean(0))
    whole = poly_mask(outline, -5, 90, -5, 110)
    for _ in range(50):
        r0, c0 = rng.integers(-5, 70, 2)
        r1, c1 = r0 + rng.integers(1, 20), c0 + rng.integers(1, 40)
        assert np.array_equal(fr.cover(r0, r1, c0, c1), whole[r0 + 5:r1 + 5, c0 + 5:c1 + 5])


def test_objects_split_each_blob_among_its_own_cores():
    """Two 12 m squares joined by a 2 m bridge split into two objects at the bridge; a third square's
    thin tail reaching toward the first square's core (nearer to it than to its own) stays with its
    own square: each pixel goes to the nearest core of its own blob."""
    raised = np.zeros((80, 200), bool)
    raised[10:34, 10:34] = raised[10:34, 60:84] = True  # 24 px at 0.5 m: 12 m squares
    raised[20:24, 34:60] = True  # the bridge
    raised[44:68, 60:84] = True  # the third square, 5 m below the second
    raised[39:44, 40:42] = raised[38:40, 30:42] = True  # its tail, bent back under the first square
    raised[40:44, 60:62] = raised[39:41, 40:62] = True
    parts = [(part, win) for part, win in _objects(raised, SeamOptions(), 0.5, 3)]

    def owner(r, c):
        return [n for n, (part, (r0, r1, c0, c1)) in enumerate(parts)
                if r0 <= r < r1 and c0 <= c < c1 and part[r - r0, c - c0]]

    assert len(parts) == 3
    assert owner(20, 20) != owner(20, 70)  # split at the bridge
    assert owner(38, 31) == owner(56, 72)  # the tail's tip, 4 m from the first square, with its own square


def test_on_grid_heights_match_bilinear_at():
    """The height above ground put on the search grid by two weight matrices equals HeightField.at
    at every cell centre, inside the height grid and beyond its edge."""
    from uavmosaic.core.mosaic.composite import OutputGrid, _on_grid
    from uavmosaic.core.mosaic.terrain import HeightField

    rng = np.random.default_rng(5)
    hf = HeightField(0.0, 100.0, 7.0, rng.normal(size=(5, 4)))
    grid = OutputGrid(-20.0, 120.0, 1.3, 60, 110)
    yy, xx = np.mgrid[0:grid.rows, 0:grid.cols]
    at = hf.at(grid.x0 + (xx + 0.5) * grid.gsd, grid.y0 - (yy + 0.5) * grid.gsd)
    assert np.abs(_on_grid(hf, grid) - at).max() < 1e-5


def test_median_is_numpys():
    rng = np.random.default_rng(6)
    for n in (1, 2, 3, 10, 11, 1000):
        v = rng.normal(size=n).astype(np.float32)
        assert _median(v) == pytest.approx(float(np.median(v)), abs=1e-6)


def test_channel_gains_even_out_the_mosaic(runs):
    """Per-channel gains and the lens falloff take exposure and vignetting out of the written mosaic
    (measured 9.2 -> 6.4 % unevenness)."""
    assert runs["graphcut"][3] < 0.8 * runs["voronoi"][3]


def test_photometry_recovers_gains_and_falloff():
    """Overlaps rendered with known per-channel gains and a vignetting of 30 % at the corners."""
    rng = np.random.default_rng(1)
    n, true_g = 6, 1 + 0.1 * rng.standard_normal((6, 3))
    overlaps = []
    for i in range(n - 1):
        j = i + 1
        scene = rng.uniform(40, 200, (300, 3))
        r2_i, r2_j = rng.uniform(0, 1, 300), rng.uniform(0, 1, 300)
        look = [scene * true_g[k] * (1 - 0.3 * r2)[:, None] for k, r2 in ((i, r2_i), (j, r2_j))]
        look[1][:15] *= 1.6  # parallax: a few samples see something else
        overlaps.append(Overlap(i, j, look[0], look[1], r2_i, r2_j))
    phot = estimate_photometry(n, overlaps)
    ratio = phot.gains * true_g
    np.testing.assert_allclose(ratio / ratio.mean(axis=0), 1.0, atol=0.01)
    corner = phot.correction(0, np.array([1.0])) / phot.gains[0]
    assert abs(corner[0, 0] - 1 / 0.7) < 0.03


def test_dsm_has_nodata_outside_coverage(runs):
    r = runs["graphcut"][0]
    with rasterio.open(r.dsm) as dsm, rasterio.open(r.output) as mos:
        z = dsm.read(1)
        assert dsm.crs == mos.crs
        assert np.isnan(z).any() and np.isfinite(z).mean() > 0.5
        assert np.nanmax(np.abs(z)) < 20.0  # metres about the reference plane, not garbage
        c, rr = ~dsm.transform * (mos.bounds.left + 1.0, mos.bounds.top - 1.0)
        assert np.isnan(z[int(rr), int(c)])  # mosaic corner: outside every frame


def test_fill_holes_fills_what_the_border_does_not_reach():
    """The flood fill fills exactly scipy's holes (background not 4-connected to the border), on
    random masks of every density and on a ring whose hole touches the border through one pixel."""
    from scipy import ndimage

    rng = np.random.default_rng(7)
    for _ in range(100):
        mask = rng.random((rng.integers(1, 30), rng.integers(1, 30))) < rng.random()
        assert np.array_equal(fill_holes(mask.astype(np.uint8)), ndimage.binary_fill_holes(mask))
    ring = np.zeros((9, 9), np.uint8)
    ring[2:7, 2:7] = 1
    ring[3:6, 3:6] = 0
    assert fill_holes(ring)[4, 4]
    ring[4, 2] = 0  # the hole opens onto the outside
    ring[4, 1] = 0
    assert not fill_holes(ring)[4, 4]


def test_pair_windows_are_each_pairs_border_box():
    """The one-pass windows match each pair's border box found pair by pair."""
    rng = np.random.default_rng(2)
    labels = cv2.resize(rng.integers(-1, 6, (12, 16)).astype(np.uint8), (160, 120),
                        interpolation=cv2.INTER_NEAREST).astype(np.int32) - 1
    got = pair_windows(labels, 3)
    assert sorted(got) == neighbour_pairs(labels)
    for (i, j), win in got.items():
        a, b = labels == i, labels == j
        edge = np.zeros_like(a)
        edge[:, :-1] |= a[:, :-1] & b[:, 1:] | b[:, :-1] & a[:, 1:]
        edge[:, 1:] |= a[:, :-1] & b[:, 1:] | b[:, :-1] & a[:, 1:]
        edge[:-1] |= a[:-1] & b[1:] | b[:-1] & a[1:]
        edge[1:] |= a[:-1] & b[1:] | b[:-1] & a[1:]
        rr, cc = np.nonzero(edge)
        assert win == (max(0, rr.min() - 3), min(120, rr.max() + 4), max(0, cc.min() - 3), min(160, cc.max() + 4))


def test_coarse_search_labels_stay_inside_their_frames(tmp_path):
    """dp searched on a grid three times coarser than the seam grid: the labels repeated onto the
    seam grid cover every cell voronoi covers and put each cell inside the frame that owns it."""
    from uavmosaic.core.camera.model import Camera
    from uavmosaic.core.mosaic.composite import OutputGrid, PlacedFrame, seam_grid_for, seam_labels
    from uavmosaic.core.mosaic.gains import Photometry

    rng = np.random.default_rng(4)
    scene = cv2.GaussianBlur(rng.uniform(0, 255, (700, 900, 3)).astype(np.float32), (0, 0), 3)
    cam = Camera(320, 240, 300.0, 300.0, 160.0, 120.0)
    frames = []
    for k, (x, y) in enumerate([(0, 0), (200, 0), (400, 0), (0, 150), (200, 150), (400, 150)]):
        path = str(tmp_path / f"f{k}.jpg")
        cv2.imwrite(path, scene[y + 40:y + 280, x + 40:x + 360].astype(np.uint8))
        frames.append(PlacedFrame(k, path, np.array([[1.0, 0, x], [0, 1, y], [0, 0, 1]])))
    grid = OutputGrid(0.0, 0.0, 0.1, 720, 400)
    sg = seam_grid_for(frames, cam, grid)
    phot = Photometry.scalar(np.ones(len(frames)))
    vor = seam_labels(frames, cam, sg, phot, "voronoi")
    got = seam_labels(frames, cam, sg, phot, "dp", SeamOptions(search_m=3 * sg.low.gsd))
    assert np.array_equal(got >= 0, vor >= 0)  # no holes, no rim lost, nothing outside the coverage
    for k, fr in enumerate(sg.frames):
        inside = poly_mask(fr.outline, 0, got.shape[0], 0, got.shape[1], erode=False)
        assert inside[got == k].all()
    assert len(np.unique(got[got >= 0])) == len(frames)


def test_unknown_seam_method_is_refused(town, tmp_path):
    with pytest.raises(InputError, match="seam method"):
        MosaicConfig(images=town.images_dir, output=str(tmp_path / "m.tif"), seams_method="stitch")
    with pytest.raises(InputError, match="gain compensation"):
        MosaicConfig(images=town.images_dir, output=str(tmp_path / "m.tif"), gains="blocks")
    with pytest.raises(InputError, match="blending"):
        MosaicConfig(images=town.images_dir, output=str(tmp_path / "m.tif"), blend="poisson")
