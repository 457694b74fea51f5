"""The live mosaic in the real QGIS desktop under Xvfb: while photos arrive, the plugin adds the preview
and its footprints to the project and refreshes them after every update (tests/gui/live_probe.py runs the
algorithm as the Processing dialog does, in a task). The screenshot is docs/live_preview.png's source."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Dict

import pytest

from uavmosaic.core import simulation as sim

from test_gui_desktop import run_desktop

pytestmark = pytest.mark.qgis

FLIGHT = dict(width=480, height=360, lines=2, frames_per_line=8, buildings=8, seed=7, water=False,
              terrain_relief_m=0.0)


@pytest.fixture(scope="module")
def live_report(repo_root: Path, package_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> Dict[str, Any]:
    base = tmp_path_factory.mktemp("desktop_live")
    flight = sim.run_simulation(sim.SimulationConfig(**FLIGHT), base / "flight")
    (base / "inbox").mkdir()
    (base / "out").mkdir()
    run = {"photos": flight.images_dir, "inbox": str(base / "inbox"), "output": str(base / "out" / "live.tif"),
           "camera": flight.camera_json, "interval": 0.6, "idle": 4, "shot_after": flight.frames * 3 // 4,
           "timeout": 300}
    report = run_desktop(repo_root, package_dir, base / "desktop", repo_root / "tests" / "artifacts" / "gui_live",
                         {"UAVMOSAIC_PROBE_LIVE": json.dumps(run)}, timeout=360, script="live_probe.py")
    return {**report, "run": run, "frames": flight.frames, "crs": flight.crs}


def test_preview_layers_appear_and_grow_during_the_run(live_report: Dict[str, Any]) -> None:
    assert live_report["errors"] == []
    running = [row for row in live_report["samples"] if row.get("valid")]
    assert running, live_report["samples"][-5:]
    assert all(row["rasters"] == 1 and row["vectors"] == 1 for row in running)  # added once, then refreshed
    assert running[0]["crs"] == live_report["crs"]
    # refreshed while photos were still arriving: more footprints and a larger preview extent
    early = next(row for row in running if row["delivered"] < live_report["frames"])
    assert running[-1]["features"] > early["features"] and running[-1]["area"] > early["area"]
    assert running[-1]["features"] == live_report["frames"]


def test_run_finishes_in_the_desktop_with_the_final_mosaic(live_report: Dict[str, Any]) -> None:
    assert live_report["task_ok"] is True
    results = live_report["results"]
    assert int(results["PLACED"]) == live_report["frames"] and int(results["SKIPPED"]) == 0
    assert Path(results["OUTPUT"]).is_file() and Path(results["PREVIEW"]).is_file()
    assert any("placed" in text and "skipped" in text for text in live_report["progress"])


def test_screenshot_of_the_preview_mid_flight(live_report: Dict[str, Any]) -> None:
    shot = live_report["shot"]
    assert shot["t"] < live_report["finished_t"]  # while the run was going (before the final mosaic)
    path = Path(shot["path"])
    assert path.is_file() and path.stat().st_size > 20000
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
