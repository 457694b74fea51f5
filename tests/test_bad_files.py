"""A bad file among good photos is skipped with a reason, not fatal (core level, both stacks)."""
from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Dict

import pytest
from PIL import Image

from uavmosaic.core import simulation as sim
from uavmosaic.core.errors import InputError
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.frames import load_survey
from uavmosaic.core.mosaic.pipeline import build_orthomosaic

FLIGHT = dict(seed=11, width=320, height=240, lines=1, frames_per_line=6, buildings=3, water=False)
# bad file name -> words its skip reason must contain
EXPECTED = {"a_empty.jpg": "empty file", "b_notes.jpg": "not a readable image", "frame_0003.jpg": "cannot be decoded",
            "c_small.jpg": "image size", "d_noexif.jpg": "no EXIF"}


@pytest.fixture(scope="module")
def flight(tmp_path_factory: pytest.TempPathFactory) -> sim.SimulationResult:
    return sim.run_simulation(sim.SimulationConfig(**FLIGHT), tmp_path_factory.mktemp("bad") / "flight")


def add_bad_files(folder: Path, good: Path) -> None:
    """The five kinds of bad file; frame_0003.jpg is truncated in place (a copy cut short)."""
    (folder / "a_empty.jpg").write_bytes(b"")
    (folder / "b_notes.jpg").write_text("not a photo\n")
    with Image.open(good) as img:
        img.resize((img.width // 2, img.height // 2)).save(folder / "c_small.jpg", exif=img.info["exif"])
        img.save(folder / "d_noexif.jpg")  # pixels only: no EXIF, no XMP
    truncated = folder / "frame_0003.jpg"
    if truncated.exists():
        truncated.write_bytes(truncated.read_bytes()[: truncated.stat().st_size // 2])


@pytest.fixture(scope="module")
def folder(flight: sim.SimulationResult, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("bad_photos") / "photos"
    shutil.copytree(flight.images_dir, out)
    add_bad_files(out, out / "frame_0001.jpg")
    return out


def test_survey_flags_each_bad_file_with_its_reason(folder: Path) -> None:
    reasons: Dict[str, str] = {f.name: f.skip_reason for f in load_survey(folder).frames}
    for name, words in EXPECTED.items():
        assert words in reasons[name], (name, reasons[name])
    assert sum(not r for r in reasons.values()) == FLIGHT["frames_per_line"] - 1


def test_mosaic_skips_bad_files_and_records_why(folder: Path, tmp_path: Path) -> None:
    import geopandas as gpd

    result = build_orthomosaic(MosaicConfig(images=str(folder), output=str(tmp_path / "m.tif"),
                                            footprints=str(tmp_path / "f.gpkg"), report=str(tmp_path / "r.json")))
    good = FLIGHT["frames_per_line"] - 1
    assert result.placed == good and result.skipped == len(EXPECTED)
    layer = gpd.read_file(result.footprints).set_index("file")
    report = {f["file"]: f for f in json.loads(Path(result.report).read_text())["frames"]}
    for name, words in EXPECTED.items():
        assert not layer.loc[name, "placed"] and words in layer.loc[name, "reason"]
        assert not report[name]["placed"] and words in report[name]["reason"]


def test_photo_whose_gps_failed_is_skipped_with_its_distance(flight: sim.SimulationResult, tmp_path: Path) -> None:
    """A photo whose GPS reads 0, 0 (a receiver without a fix) among good ones: skipped, and the
    reason says how far it lies from the others, in the report and the footprints layer."""
    import geopandas as gpd
    from test_orientation import rewrite_exif

    folder = tmp_path / "photos"
    shutil.copytree(flight.images_dir, folder)
    bad = folder / "frame_0003b.jpg"
    shutil.copy(folder / "frame_0003.jpg", bad)
    rewrite_exif(bad, lambda exif: exif.get_ifd(0x8825).update({2: (0.0, 0.0, 0.0), 4: (0.0, 0.0, 0.0)}))
    result = build_orthomosaic(MosaicConfig(images=str(folder), output=str(tmp_path / "m.tif"),
                                            footprints=str(tmp_path / "f.gpkg"), report=str(tmp_path / "r.json")))
    assert result.placed == FLIGHT["frames_per_line"] and result.skipped == 1
    report = {f["file"]: f for f in json.loads(Path(result.report).read_text())["frames"]}
    layer = gpd.read_file(result.footprints).set_index("file")
    for reason in (report[bad.name]["reason"], layer.loc[bad.name, "reason"]):
        assert "no verified overlap" in reason and "km away by GPS" in reason, reason


def test_fewer_than_two_usable_photos_fail_up_front(flight: sim.SimulationResult, tmp_path: Path) -> None:
    folder = tmp_path / "photos"
    folder.mkdir()
    shutil.copy(Path(flight.images_dir) / "frame_0001.jpg", folder)
    add_bad_files(folder, folder / "frame_0001.jpg")
    with pytest.raises(InputError, match=r"1 usable photo.*image_footprints.*a_empty.jpg: empty file"):
        load_survey(folder)
