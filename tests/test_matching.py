"""Keypoint spreading, descriptor storage and the depth-disparity analysis of matches, against
exact two-view geometry."""
from dataclasses import replace

import numpy as np

from uavmosaic.core.mosaic import disparity
from uavmosaic.core.mosaic import features
from uavmosaic.core.mosaic import transforms
from uavmosaic.core import simulation as sim
from uavmosaic.core.camera.model import Camera, rotation_nadir
from uavmosaic.core.mosaic.matching import MatchConfig, match_pair


def test_spread_reaches_every_cell_before_piling_up_on_clutter():
    rng = np.random.default_rng(0)
    clutter = rng.uniform([0, 0], [200, 150], (3000, 2))  # strong responses crammed in one corner
    ground = rng.uniform([0, 0], [800, 600], (400, 2))
    pts = np.r_[clutter, ground]
    response = np.r_[rng.uniform(0.5, 1.0, 3000), rng.uniform(0.0, 0.1, 400)]
    keep = features.spread(pts, response, (600, 800), cap=500, cells=48)
    assert len(keep) == 500 and len(np.unique(keep)) == 500
    picked = pts[keep]
    outside = (picked[:, 0] > 220) | (picked[:, 1] > 170)
    # a response cut would keep no ground point at all; spreading keeps most of the far cells' points
    assert outside.sum() > 250
    assert np.argmax(response) in keep
    assert np.array_equal(features.spread(pts[:10], response[:10], (600, 800), cap=500), np.arange(10))


def test_sift_descriptors_are_stored_as_bytes_and_still_match(tmp_path):
    r = sim.run_simulation(sim.SimulationConfig(width=320, height=240, lines=1, frames_per_line=2, buildings=0,
                                                water=False, gcp_targets=0, seed=3), tmp_path / "f")
    cam = Camera.load(r.camera_json)
    paths = sorted((tmp_path / "f" / "images").glob("*.jpg"))
    f0, f1 = (features.extract(str(p), cam, "sift", 0.6, 800) for p in paths)
    assert f0.descriptors.dtype == np.uint8 and len(f0.points) > 100
    pair = match_pair(0, 1, f0, f1, MatchConfig(method="sift"))
    assert pair is not None and pair.inliers > 50


def _two_views(rng, n_ground=300, n_raised=150, n_false=150, height=12.0, flying=80.0, base=(0.0, 18.0)):
    """Matches between two nadir views over flat ground at z=0 with raised points at `height`."""
    cam = Camera.from_hfov(960, 720, 73.7)
    Ri, Rj = rotation_nadir(3.0), rotation_nadir(-2.0)
    Ci, Cj = np.array([0.0, 0.0, flying]), np.array([base[0], base[1], flying])
    fp = flying * 0.45
    P = np.c_[rng.uniform(-fp, fp, (n_ground + n_raised, 2)) + np.array(base) / 2,
              np.r_[np.zeros(n_ground), np.full(n_raised, height)]]
    xi, xj = cam.project((P - Ci) @ Ri), cam.project((P - Cj) @ Rj)
    ok = (xi.min(1) > 0) & (xj.min(1) > 0) & (xi[:, 0] < 960) & (xj[:, 0] < 960) & (xi[:, 1] < 720) & (xj[:, 1] < 720)
    raised = np.r_[np.zeros(n_ground, bool), np.ones(n_raised, bool)][ok]
    src = np.r_[xj[ok], rng.uniform([0, 0], [960, 720], (n_false, 2))]
    dst = np.r_[xi[ok], rng.uniform([0, 0], [960, 720], (n_false, 2))]
    kind = np.r_[np.where(raised, 1, 0), np.full(n_false, 2)]  # 0 ground, 1 raised, 2 false match
    return cam, src + rng.normal(0, 0.3, src.shape), dst + rng.normal(0, 0.3, dst.shape), kind


def test_parallax_tells_raised_objects_from_false_matches():
    rng = np.random.default_rng(4)
    cam, src, dst, kind = _two_views(rng)
    h, inl = transforms.fit("similarity", src, dst, 2.0)
    assert inl[kind == 0].mean() > 0.95 and not inl[kind == 1].any()  # RANSAC keeps the ground plane
    px = disparity.parallax(h, src, dst, (cam.cx, cam.cy), 2.0) & ~inl
    assert px[kind == 1].mean() > 0.95
    assert px[kind == 2].mean() < 0.05
    assert not px[kind == 0].any()


def test_parallax_is_undecided_without_a_baseline():
    rng = np.random.default_rng(5)
    cam, src, dst, kind = _two_views(rng, base=(0.0, 0.5))
    h, inl = transforms.fit("similarity", src, dst, 2.0)
    assert not disparity.parallax(h, src, dst, (cam.cx, cam.cy), 2.0).any()


def test_disparity_filter_never_unverifies_a_pair():
    rng = np.random.default_rng(6)
    cam, src, dst, kind = _two_views(rng, n_ground=40)
    h, inl = transforms.fit("similarity", src, dst, 2.0)
    res = disparity.filter_matches("similarity", src, dst, h, inl, 0.01, 2.0, min_keep=15)
    assert res.removed == 0 and np.array_equal(res.keep, inl)
    res = disparity.filter_matches("similarity", src, dst, h, inl, 1.0, 2.0, min_keep=15)
    assert res.keep.sum() >= 15 and (res.keep <= inl).all()


def test_neighbours_bound_the_sequence_window_and_the_other_lines():
    """NEIGHBOURS = n: each frame is paired with n frames either side in sequence and with its n
    GPS-nearest frames of other lines (within the overlap radius), so n changes the pair count."""
    from uavmosaic.core.mosaic.matching import candidate_pairs

    line = np.arange(10) * 20.0
    xy = np.r_[np.c_[line, np.zeros(10)], np.c_[line[::-1], np.full(10, 50.0)]]  # two lines, flown back
    counts = {}
    for n in (1, 3, 7):
        pairs = candidate_pairs(20, [True] * 20, n, xy, 120.0)
        across = [(i, j) for i, j in pairs if (i < 10) != (j < 10)]
        per_frame = np.bincount(np.ravel(across), minlength=20)
        assert per_frame.max() <= 2 * n + 1, (n, per_frame)  # its own n plus the others that chose it
        counts[n] = len(pairs)
    assert counts[1] < counts[3] < counts[7], counts
    assert all(abs(i - j) <= 1 for i, j in candidate_pairs(20, [True] * 20, 1, None, None))


def test_a_line_beyond_the_radius_is_paired_within_the_reach_across():
    """Lines 50 m apart, beyond the 45 m radius: frames with no other line's frame within the radius take
    their nearest within `across`; where one lies within the radius, `across` changes nothing."""
    from uavmosaic.core.mosaic.matching import candidate_pairs

    line = np.arange(10) * 20.0
    xy = np.r_[np.c_[line, np.zeros(10)], np.c_[line[::-1], np.full(10, 50.0)]]
    crossing = lambda pairs: [(i, j) for i, j in pairs if (i < 10) != (j < 10)]  # noqa: E731
    turn = {(8, 11), (9, 10), (9, 11), (8, 10)}  # the turn joins the lines in sequence
    assert set(crossing(candidate_pairs(20, [True] * 20, 3, xy, 45.0))) <= turn
    wide = crossing(candidate_pairs(20, [True] * 20, 3, xy, 45.0, across=70.0))
    assert len(wide) > 10 and all(np.hypot(*(xy[i] - xy[j])) < 70.0 for i, j in wide)
    near = xy.copy()
    near[10:, 1] = 40.0
    assert candidate_pairs(20, [True] * 20, 3, near, 45.0, 70.0) == candidate_pairs(20, [True] * 20, 3, near, 45.0)


def test_a_loosely_verified_pair_is_held_to_the_strict_threshold():
    """While the lens is unknown pairs are verified within 2 x RANSAC_PX; if it stays unknown each pair keeps
    only the inliers within RANSAC_PX of its similarity, refitted (and is dropped below the minimum)."""
    from uavmosaic.core.mosaic.config import MosaicConfig
    from uavmosaic.core.mosaic.matching import PairMatch, tightened

    rng = np.random.default_rng(3)
    src = rng.uniform(0, 500, (60, 2))
    true = np.array([[0.99, -0.05, 30.0], [0.05, 0.99, -12.0], [0, 0, 1]])
    dst = transforms.apply(true, src)
    angle = rng.uniform(0, 2 * np.pi, 20)
    dst[:20] += rng.uniform(3.5, 5.5, (20, 1)) * np.c_[np.cos(angle), np.sin(angle)]  # an unmodelled lens' edges
    loose = transforms.similarity_lsq(src, dst)  # what a fit to all of them gives: 1 px off on the good ones
    p = PairMatch(0, 1, loose, src, dst, 60, 60, 3.0, 0, 0, 2.0, dst, dst * 0, 6.0)
    strict = tightened(p, 3.0, 15)
    off = np.hypot(*(transforms.apply(loose, src) - dst).T)
    assert strict.inliers == int((off <= 3.0).sum()) and 35 <= strict.inliers < 60 and strict.threshold_px == 3.0
    good = np.hypot(*(transforms.apply(strict.transform, src[20:]) - dst[20:]).T)
    assert good.max() < 0.5 * np.hypot(*(transforms.apply(loose, src[20:]) - dst[20:]).T).max()
    assert tightened(p, 0.01, 15) is None
    assert MosaicConfig(images="i", output="o.tif").match_config().ransac_px == 6.0
    assert MosaicConfig(images="i", output="o.tif", camera_file="c.json").match_config().ransac_px == 3.0
    assert MosaicConfig(images="i", output="o.tif", self_calibration=False).match_config().ransac_px == 3.0


def test_match_frames_keeps_the_disparity_samples_only_for_the_disparity_map(tmp_path):
    """The pairs hold the first fit's disparity samples (half their memory) only when the disparity
    map is asked for; everything else about them is the same."""
    from dataclasses import replace

    from uavmosaic.core.mosaic import pipeline
    from uavmosaic.core.mosaic.config import MosaicConfig
    from uavmosaic.core.progress import Monitor

    r = sim.run_simulation(sim.SimulationConfig(width=320, height=240, lines=1, frames_per_line=4, buildings=3,
                                                water=False, gcp_targets=0, seed=5), tmp_path / "f")
    cfg = MosaicConfig(images=r.images_dir, output=str(tmp_path / "m.tif"), camera_file=r.camera_json)
    survey, _, cam = pipeline.read_survey(cfg)
    feats, usable, _ = pipeline.extract_features(cfg, survey.frames, cam, Monitor())
    plain = pipeline.match_frames(cfg, survey.frames, feats, usable, cam, Monitor())
    full = pipeline.match_frames(replace(cfg, disparity_map=str(tmp_path / "d.tif")), survey.frames, feats, usable,
                                 cam, Monitor())
    assert len(plain) == len(full) >= 3
    assert all(len(p.disparity_at) == len(p.disparity) == 0 for p in plain)
    assert all(len(p.disparity_at) == len(p.disparity) > 0 for p in full)
    for p, q in zip(plain, full):
        assert (p.i, p.j, p.inliers, p.confidence) == (q.i, q.j, q.inliers, q.confidence)
        assert np.array_equal(p.transform, q.transform) and np.array_equal(p.src, q.src)


def test_matches_piled_on_one_keypoint_do_not_verify_a_pair():
    """Repeated texture (water, grass) can send many keypoints of one frame to the same keypoint of
    the other; a similarity of scale 0 fits them all exactly, and a pair verified so collapsed every
    frame chained through it onto one point (the refinement then failed, 'Factor is exactly singular')."""
    rng = np.random.default_rng(4)
    thumb = np.zeros((8, 8, 3), np.uint8)
    desc_i = rng.integers(0, 256, (200, 128)).astype(np.uint8)
    pts_i = rng.uniform(0, 640, (200, 2))
    fi = features.Features(pts_i, desc_i, thumb, 1.0, 1.0)
    piled = np.clip(desc_i[0].astype(int) + rng.integers(-2, 3, (40, 128)), 0, 255).astype(np.uint8)
    fj = features.Features(rng.uniform(0, 640, (40, 2)), piled, thumb, 1.0, 1.0)
    cfg = MatchConfig(method="sift")
    assert match_pair(0, 1, fi, fj, cfg) is None
    # the same keypoints matched one to one are verified (the check does not reject real pairs)
    shift = transforms.similarity_lsq(np.array([[0, 0], [1, 0]]), np.array([[5, 3], [6, 3]]))
    fj = features.Features(transforms.apply(np.linalg.inv(shift), pts_i[:40]), desc_i[:40], thumb, 1.0, 1.0)
    pair = match_pair(0, 1, fi, fj, cfg)
    assert pair is not None and np.allclose(pair.transform, shift, atol=1e-6)


def test_a_wide_lens_tilted_off_nadir_is_verified_by_a_homography():
    """Two frames of an 84 deg barrel lens (unknown yet: EXIF, no distortion model) at 50 m over flat
    ground, 2 deg apart in tilt (no XMP to say so): perspective and distortion at the frame edges
    leave a similarity only a band of inliers, below the confidence that verifies a pair, so the line
    broke there; a homography verifies it, and the pair keeps more of the ground matches, with a
    similarity fitted to them for the placement."""
    rng = np.random.default_rng(11)
    lens = replace(Camera.from_hfov(720, 480, 84.0), k1=-0.17, k2=0.02)
    Ri, Rj = rotation_nadir(10.0, 1.9, -1.3), rotation_nadir(12.0, 0.9, 0.6)
    Ci, Cj = np.array([0.0, 0.0, 50.0]), np.array([4.0, 22.0, 50.0])
    P = np.c_[rng.uniform([-45, -20], [50, 45], (700, 2)), np.zeros(700)]
    xi, xj = lens.project((P - Ci) @ Ri), lens.project((P - Cj) @ Rj)
    ok = ((xi >= 0) & (xi < [720, 480]) & (xj >= 0) & (xj < [720, 480])).all(1)
    xi, xj, n = xi[ok], xj[ok], int(ok.sum())
    thumb = np.zeros((8, 8, 3), np.uint8)
    desc = rng.integers(0, 256, (n + 200, 128)).astype(np.uint8)  # a quarter false matches, as on the flight
    noise = rng.normal(0, 0.7, (2, n, 2))
    fi = features.Features(np.r_[xi + noise[0], rng.uniform(0, [720, 480], (200, 2))], desc, thumb, 1.0, 1.0)
    fj = features.Features(np.r_[xj + noise[1], rng.uniform(0, [720, 480], (200, 2))], desc, thumb, 1.0, 1.0)
    cfg = MatchConfig(method="sift", ransac_px=6.0)  # RANSAC_PX x 2 while the lens is unknown
    _, inl = transforms.fit("similarity", fj.points, fi.points, 6.0)
    assert inl.sum() < 8 + 0.3 * (n + 200)  # a similarity alone does not verify the pair
    pair = match_pair(0, 1, fi, fj, cfg, centre=(lens.cx, lens.cy))
    assert pair is not None and pair.inliers > max(inl.sum(), 0.5 * n)
    ray = Rj @ np.array([0.0, 0.0, 1.0])  # the ground frame j's principal point sees, in frame i
    seen = lens.project((Cj - Cj[2] / ray[2] * ray - Ci)[None] @ Ri)
    centre = np.array([[lens.cx, lens.cy]])

    def miss(W) -> float:
        return float(np.hypot(*(transforms.apply(W, centre) - seen)[0]))

    # as near as a similarity gets there: no further than the one fitted to all the true matches (9.6 px)
    assert miss(pair.transform) <= miss(transforms.similarity_lsq(xj, xi))
