"""The real QGIS desktop under Xvfb: plugin loaded in a fresh profile, menu entries, Build orthomosaic dialog.

tests/gui/desktop_probe.py runs inside QGIS (`qgis --code`), writes a JSON report and screenshots
to tests/artifacts/gui_desktop/ (kept as test artefacts), then quits QGIS.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path
from typing import Any, Dict, Optional

import pytest

from uavmosaic.core import simulation as sim

pytestmark = pytest.mark.qgis

MAIN_ENTRIES = ("Build orthomosaic", "Simulate UAV flight", "Camera from photo metadata (EXIF)",
                "Add OpenStreetMap basemap", "Open UAV Mosaic help")
MODEL_ID = "uavmosaic:Self-calibrated mosaic and comparison with reference"
FLIGHT = dict(width=480, height=360, lines=2, frames_per_line=5, buildings=4, water=False)
SEEDS = (7, 8)
PROFILE_INI = """[PythonPlugins]
uavmosaic=true

[locale]
overrideFlag=true
userLocale=en_US

[qgis]
checkVersion=false
"""


BLOCK_CV2 = """import sys


class BlockCv2:
    \"\"\"Makes 'cv2' unimportable, as on a machine without OpenCV.\"\"\"

    def find_spec(self, name, path=None, target=None):
        if name == "cv2" or name.startswith("cv2."):
            raise ModuleNotFoundError("No module named 'cv2'", name="cv2")
        return None


sys.meta_path.insert(0, BlockCv2())
"""


def run_desktop(repo_root: Path, package_dir: Path, base: Path, artifacts: Path,
                extra_env: Optional[Dict[str, str]] = None, timeout: float = 150,
                script: str = "desktop_probe.py") -> Dict[str, Any]:
    """Start `qgis` under xvfb-run with the probe `script` (tests/gui/) in a fresh profile and return its
    JSON report."""
    qgis, xvfb_run = shutil.which("qgis"), shutil.which("xvfb-run")
    if qgis is None or xvfb_run is None:
        pytest.skip("QGIS desktop (qgis) or xvfb-run (Debian package xvfb) not installed")
    ini = base / "profile" / "profiles" / "default" / "QGIS" / "QGIS3.ini"
    ini.parent.mkdir(parents=True)
    ini.write_text(PROFILE_INI, encoding="utf-8")
    runtime = base / "runtime"
    runtime.mkdir(mode=0o700)
    shutil.rmtree(artifacts, ignore_errors=True)
    artifacts.mkdir(parents=True)
    report = artifacts / "report.json"
    env = {key: value for key, value in os.environ.items() if key not in ("QT_QPA_PLATFORM", "DISPLAY")}
    env.update({"QGIS_CUSTOM_CONFIG_PATH": str(base / "profile"), "QGIS_PLUGINPATH": str(package_dir),
                "XDG_RUNTIME_DIR": str(runtime), "UAVMOSAIC_PROBE_JSON": str(report),
                "UAVMOSAIC_PROBE_DIR": str(artifacts), "PYTHONNOUSERSITE": "1", **(extra_env or {})})
    command = [xvfb_run, "-a", "-s", "-screen 0 1280x900x24", qgis, "--nologo", "--noversioncheck",
               "--code", str(repo_root / "tests" / "gui" / script)]
    try:
        done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired as error:
        so_far = report.read_text() if report.exists() else None
        pytest.fail(f"QGIS did not quit within {timeout} s; report so far: {so_far}"
                    f"\n{error.stderr}")
    (artifacts / "qgis_stderr.txt").write_text(done.stderr or "", encoding="utf-8")
    assert report.is_file(), f"the probe wrote no report (exit {done.returncode}):\n{done.stderr[-3000:]}"
    return json.loads(report.read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def desktop_report(repo_root: Path, package_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> Dict[str, Any]:
    """The probe's report from a normal start."""
    return run_desktop(repo_root, package_dir, tmp_path_factory.mktemp("desktop"),
                       repo_root / "tests" / "artifacts" / "gui_desktop")


def test_plugin_loads_without_warnings(desktop_report: Dict[str, Any]) -> None:
    assert desktop_report["errors"] == []
    assert desktop_report["plugin_loaded"] is True
    assert desktop_report["message_bar_items"] == []


def test_menu_and_toolbar_entries_exist(desktop_report: Dict[str, Any]) -> None:
    menu = desktop_report["menu"]
    assert menu is not None, "Raster > UAV Mosaic menu missing"
    assert all(entry in menu for entry in MAIN_ENTRIES), menu
    assert menu[-2:] == ["Add OpenStreetMap basemap", "Open UAV Mosaic help"]
    assert desktop_report["toolbar"] == "Build orthomosaic"


def test_basemap_and_help_entries_work(desktop_report: Dict[str, Any]) -> None:
    assert ["OpenStreetMap", "wms"] in desktop_report["layers"]
    assert len(desktop_report["opened_urls"]) == 1
    assert desktop_report["opened_urls"][0].endswith("README.md")


def test_build_orthomosaic_dialog_opens_from_the_menu(desktop_report: Dict[str, Any], repo_root: Path) -> None:
    assert desktop_report.get("dialog_algorithm") == "uavmosaic:build_orthomosaic", desktop_report.get("dialogs")
    assert any("build orthomosaic" in title.lower() for title in desktop_report["dialogs"])
    assert {"INPUT", "CAMERA", "OUTPUT", "FOOTPRINTS"} <= set(desktop_report["dialog_parameters"])
    shot = repo_root / "tests" / "artifacts" / "gui_desktop" / "build_orthomosaic_dialog.png"
    assert shot.is_file() and shot.stat().st_size > 5000
    assert (shot.read_bytes()[:8]) == b"\x89PNG\r\n\x1a\n"


def test_missing_opencv_is_reported_in_the_message_bar(repo_root: Path, package_dir: Path, tmp_path: Path) -> None:
    """Without cv2 the plugin still loads and tells the user, in the message bar, how to install it."""
    hook = tmp_path / "hook"
    hook.mkdir()
    (hook / "sitecustomize.py").write_text(BLOCK_CV2, encoding="utf-8")
    report = run_desktop(repo_root, package_dir, tmp_path / "desktop",
                         repo_root / "tests" / "artifacts" / "gui_desktop_no_cv2", {"PYTHONPATH": str(hook)})
    assert report["plugin_loaded"] is True
    assert len(report["message_bar_items"]) == 1
    message = report["message_bar_items"][0]
    assert "cv2" in message and "sudo apt install python3-opencv" in message
    assert "python3 -m pip install opencv-python-headless" in message
    assert report["menu"][-2:] == ["Add OpenStreetMap basemap", "Open UAV Mosaic help"]


@pytest.fixture(scope="module")
def model_report(repo_root: Path, package_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> Dict[str, Any]:
    """The probe's report after running MODEL_ID from the toolbox (one flight) and as a batch (two flights)."""
    base = tmp_path_factory.mktemp("desktop_models")
    flights = [sim.run_simulation(sim.SimulationConfig(seed=seed, **FLIGHT), base / f"flight{seed}") for seed in SEEDS]
    (base / "batch").mkdir()
    runs = {"model": MODEL_ID, "out_dir": str(base / "batch"),
            "flights": [{"photos": f.images_dir, "reference": f.orthophoto} for f in flights]}
    report = run_desktop(repo_root, package_dir, base / "desktop", repo_root / "tests" / "artifacts" / "gui_models",
                         {"UAVMOSAIC_PROBE_FLIGHTS": json.dumps(runs), "PYTHONPATH": str(repo_root / "tests" / "gui")},
                         timeout=400)
    return {**report, "runs": runs}


def test_model_runs_from_the_toolbox_with_temporary_outputs(model_report: Dict[str, Any], repo_root: Path) -> None:
    """The toolbox entry opens the model's dialog; with the outputs it offers (temporary) the layers appear."""
    assert model_report["errors"] == []
    offered = model_report["toolbox_outputs_offered"]
    assert {"mosaic:Orthomosaic", "mosaic:Footprints", "mosaic:Report", "compare:Arrows"} <= set(offered)
    assert {offered[key] for key in ("mosaic:Orthomosaic", "mosaic:Footprints", "compare:Arrows")} == \
        {"TEMPORARY_OUTPUT"}
    results = model_report["toolbox_results"]
    layers = {row["source"].split("|")[0]: row for row in model_report["toolbox_layers"]}
    for key in ("mosaic:Orthomosaic", "mosaic:Footprints", "compare:Arrows"):
        assert results[key] in layers, (key, results[key], list(layers))
        assert layers[results[key]]["valid"], key
    assert layers[results["mosaic:Orthomosaic"]]["renderer"] == "multibandcolor"  # its style applied on load
    assert layers[results["mosaic:Footprints"]]["renderer"] == "graduatedSymbol"
    html = model_report["toolbox_html_report"]  # beside the temporary mosaic (not a model output)
    assert html["exists"] and Path(html["path"]).parent == Path(results["mosaic:Orthomosaic"]).parent, html
    for shot in ("model_dialog.png", "model_dialog_log.png", "model_result.png"):
        path = repo_root / "tests" / "artifacts" / "gui_models" / shot
        assert path.is_file() and path.stat().st_size > 5000, shot


def test_model_runs_as_a_batch_over_two_flights(model_report: Dict[str, Any]) -> None:
    """The toolbox's batch dialog: one row per flight, each row's outputs written and loaded into the project."""
    rows = model_report["batch_rows"]
    assert [row["photos"] for row in rows] == [flight["photos"] for flight in model_report["runs"]["flights"]]
    loaded = {row["source"].split("|")[0] for row in model_report["batch_layers"] if row["valid"]}
    for row in rows:
        for key in ("mosaic:Orthomosaic", "mosaic:Footprints", "compare:Arrows"):
            assert Path(row[key]).is_file(), row[key]
            assert row[key] in loaded, (row[key], sorted(loaded))
        assert Path(row["mosaic:Report"]).is_file()
        mosaic = Path(row["mosaic:Orthomosaic"])
        assert mosaic.with_name(mosaic.stem + "_report.html").is_file()  # the HTML report beside each mosaic
