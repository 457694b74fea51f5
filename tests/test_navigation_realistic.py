"""GPS-denied tracking on realistic inputs (issue 18): a reference from another source, noisy XMP attitude, a DEM
that is not the rendering terrain. Drift bounds near the measured values, and honest uncertainty."""
from pathlib import Path

import numpy as np
import pytest

from uavmosaic.core import simulation as sim
from uavmosaic.core.errors import InputError
from uavmosaic.core.io.raster import DemSampler, open_georaster
from uavmosaic.core.navigation.attitude import attitude_estimates
from uavmosaic.core.navigation.tracking import TrackConfig, track_flight
from uavmosaic.core.registry import FEATURES
from uavmosaic.core.simulation.dem import DemError, perturbed_dem
from uavmosaic.core.simulation.reference import ReferenceLook, independent_reference

REF_FEATURE = "akaze" if "akaze" in FEATURES.available() else "sift"
SHIFT = (2.0, -1.5)  # metres east, north: the reference layer's own georeferencing error
FLIGHT = dict(width=480, height=360, altitude=120.0, waypoints=((-120.0, -80.0), (120.0, -80.0), (120.0, 80.0)),
              frame_spacing_m=20.0, buildings=6, water=False, gcp_targets=0, seed=5, attitude_sigma_deg=1.0)


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    """The flight (XMP tilt off by 1 degree), its independent reference and perturbed DEM."""
    root = tmp_path_factory.mktemp("realistic")
    flight = sim.run_simulation(sim.SimulationConfig(**FLIGHT), root / "flight")
    ref = independent_reference(flight.orthophoto, str(root / "reference.tif"), ReferenceLook(coarsen=2.0,
                                                                                              shift_m=SHIFT))
    dem = perturbed_dem(str(root / "flight" / "truth" / "dsm.tif"), str(root / "dem.tif"),
                        DemError(offset_m=3.0, noise_m=2.0, coarsen=4.0))
    return flight, ref, dem, str(root / "cache")


def _run(case, out, **kw):
    flight, ref, dem, cache = case
    return track_flight(TrackConfig(images_dir=flight.images_dir, output=str(out), camera_file=flight.camera_json,
                                    truth_file=flight.poses_json, dem=dem, reference=ref,
                                    reference_feature=REF_FEATURE, keypoint_budget=3000, cache_dir=cache, **kw))


def test_independent_reference_is_coarser_shifted_and_photometrically_different(case):
    flight, ref, _, _ = case
    with open_georaster(flight.orthophoto) as a, open_georaster(ref) as b:
        assert abs(b.res[0] / a.res[0] - 2.0) < 0.05 and b.crs == a.crs
        assert abs(b.transform.c - a.transform.c - SHIFT[0]) < 1e-6
        assert abs(b.transform.f - a.transform.f - SHIFT[1]) < 1e-6
        src = a.read(1, out_shape=(b.height, b.width)).astype(float)
        out = b.read(1).astype(float)
    ok = (src > 0) & (out > 0)
    assert out[ok].std() < src[ok].std() and abs(out[ok].mean() - src[ok].mean()) > 5.0
    with pytest.raises(InputError, match="coarsen >= 1"):
        ReferenceLook(coarsen=0.5)


def test_perturbed_dem_has_the_offset_and_noise(case):
    flight, _, dem, _ = case
    truth = sim.Truth.load(flight.out_dir)
    xy = np.array([f.centre[:2] for f in truth.frames])
    diff = DemSampler(dem, truth.crs)(*xy.T) - DemSampler(str(Path(flight.out_dir) / "truth" / "dsm.tif"), truth.crs)(*xy.T)
    assert 1.0 < diff.mean() < 5.0 and diff.std() > 0.3


def test_noisy_xmp_tilt_is_shrunk_towards_the_mean():
    class Meta:
        def __init__(self, p, r):
            self.gimbal_pitch, self.gimbal_roll = p - 90.0, r

    rng = np.random.default_rng(0)
    true = rng.normal(0.0, 0.5, (400, 2))
    metas = [Meta(*t) for t in true + rng.normal(0.0, 1.0, true.shape)]
    tilt, left = attitude_estimates(metas, 1.0)
    err_raw = np.hypot(*(np.array([(m.gimbal_pitch + 90.0, m.gimbal_roll) for m in metas]) - true).T).mean()
    err = np.hypot(*(np.array(tilt) - true).T).mean()
    assert err < 0.6 * err_raw and 0.3 < left < 0.6
    exact, left0 = attitude_estimates([Meta(*t) for t in true], 0.0)
    assert np.allclose(exact, true) and left0 == 0.05
    assert attitude_estimates(metas, None)[0][0] == (0.0, 0.0)


def test_fixes_bound_the_drift_with_an_independent_reference_and_noisy_attitude(case, tmp_path):
    import geopandas as gpd

    flight = case[0]
    result = _run(case, tmp_path / "real.gpkg")
    filtered, vo = result.stats["filtered"], result.stats["vo_only"]
    assert result.fixes >= 0.8 * flight.frames
    # only the start's GPS (5 m) measures the reference's own shift, so against the truth most of its 2.5 m stays:
    # 2.92 m PyPI, 2.64 m Debian (2.79 and 2.40 before issue 18's second round)
    assert filtered.mean < np.hypot(*SHIFT) + 1.0 and filtered.max < 6.0 and filtered.mean < 0.6 * vo.mean, (filtered,
                                                                                                             vo)
    frames = gpd.read_file(result.output, layer="frames")
    # in the map's frame (the truth moved by the shift): what the tracker adds, 1.25 m PyPI, 1.49 m Debian
    own = np.hypot(frames["x"] - frames["true_x"] - SHIFT[0], frames["y"] - frames["true_y"] - SHIFT[1])
    assert own.mean() < 2.0 and own.mean() < 0.35 * vo.mean, own.mean()
    fixed = frames["fix_used"] == 1
    fix_err = np.hypot(frames["fix_x"] - frames["true_x"] - SHIFT[0], frames["fix_y"] - frames["true_y"] - SHIFT[1])
    assert fixed.sum() == result.fixes and fix_err[fixed].mean() < 3.0, fix_err[fixed].mean()
    e = np.stack([frames["x"] - frames["true_x"], frames["y"] - frames["true_y"]], axis=1)
    cov = np.stack([np.stack([frames["cov_xx"], frames["cov_xy"]], 1), np.stack([frames["cov_xy"], frames["cov_yy"]],
                                                                                 1)], 1)
    nees = np.einsum("ni,nij,nj->n", e, np.linalg.inv(cov), e)
    assert np.all(np.isclose(np.sqrt(np.linalg.eigvalsh(cov).max(axis=1)), frames["sigma_m"]))
    assert np.mean(nees <= 5.991) >= 0.85 and 0.5 < nees.mean() < 4.0, nees  # 100 %; NEES 1.98 PyPI, 1.86 Debian
