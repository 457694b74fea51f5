"""Shared pytest setup: the repo importable as package 'uavmosaic', data and QGIS fixtures.

Tests that need QGIS carry the `qgis` marker (e.g. `pytestmark = pytest.mark.qgis`) and import
qgis inside tests or fixtures; they skip on the headless (PyPI venv) stack.
"""
from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any, Callable, Dict, Iterator

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent
SHARED_DATA = REPO_ROOT.parent / "shared" / "data"
PACKAGE = "uavmosaic"
QGIS_PROCESS = shutil.which("qgis_process.bin") or "/usr/bin/qgis_process.bin"


def _package_dir() -> Path:
    """A temp folder holding a 'uavmosaic' symlink to the repo root (any clone name works)."""
    folder = Path(tempfile.mkdtemp(prefix="uavmosaic-pkg-"))
    (folder / PACKAGE).symlink_to(REPO_ROOT, target_is_directory=True)
    return folder


def _keep(entry: str) -> bool:
    """False for sys.path entries that expose the repo's top folders (processing/ would shadow QGIS's)."""
    return Path(entry or os.getcwd()).resolve() != REPO_ROOT


PACKAGE_DIR = _package_dir()
sys.path[:] = [str(PACKAGE_DIR)] + [entry for entry in sys.path if _keep(entry)]
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")


def qgis_available() -> bool:
    """True where the QGIS Python bindings can be imported."""
    try:
        return importlib.util.find_spec("qgis") is not None and importlib.util.find_spec("qgis.core") is not None
    except (ImportError, ValueError):
        return False


def pytest_configure(config: pytest.Config) -> None:
    """Register the markers."""
    config.addinivalue_line("markers", "qgis: needs the QGIS Python bindings (skipped on the headless stack)")


def pytest_collection_modifyitems(config: pytest.Config, items: list) -> None:
    """Skip qgis-marked tests where QGIS is not importable."""
    if qgis_available():
        return
    skip = pytest.mark.skip(reason="QGIS Python bindings not importable (headless stack)")
    for item in items:
        if "qgis" in item.keywords:
            item.add_marker(skip)


def pytest_unconfigure(config: pytest.Config) -> None:
    """Remove the temp package folder."""
    shutil.rmtree(PACKAGE_DIR, ignore_errors=True)


@pytest.fixture(scope="session")
def repo_root() -> Path:
    """The repository (plugin) root folder."""
    return REPO_ROOT


@pytest.fixture(scope="session")
def package_dir() -> Path:
    """Folder on sys.path holding the 'uavmosaic' symlink (for subprocesses)."""
    return PACKAGE_DIR


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """../shared/data beside the repo, or skip when this clone has none."""
    if not SHARED_DATA.is_dir():
        pytest.skip(f"shared data folder {SHARED_DATA} is absent (only CI and developers have it)")
    return SHARED_DATA


@pytest.fixture(scope="session")
def qgis_env(tmp_path_factory: pytest.TempPathFactory) -> Dict[str, str]:
    """Environment of an isolated QGIS: own profile, plugin path with the 'uavmosaic' link, offscreen."""
    base = tmp_path_factory.mktemp("qgis")
    runtime = base / "runtime"
    runtime.mkdir(mode=0o700)
    return {
        "QGIS_CUSTOM_CONFIG_PATH": str(base / "profile"),
        "QGIS_PLUGINPATH": str(PACKAGE_DIR),
        "XDG_RUNTIME_DIR": str(runtime),
        "QT_QPA_PLATFORM": "offscreen",
    }


PROVIDERS: list = []  # registered Python providers must stay referenced, or the registry breaks


def _register_provider() -> None:
    """Register a fresh UavMosaicProvider, kept alive in PROVIDERS."""
    from qgis.core import QgsApplication
    from uavmosaic.processing.provider import UavMosaicProvider

    PROVIDERS.append(UavMosaicProvider())
    QgsApplication.processingRegistry().addProvider(PROVIDERS[-1])


@pytest.fixture(scope="session")
def qgis_app(qgis_env: Dict[str, str]) -> Iterator[Any]:
    """Session QgsApplication with Processing initialised and the UAV Mosaic provider registered."""
    if not qgis_available():
        pytest.skip("QGIS Python bindings not importable (headless stack)")
    os.environ.update(qgis_env)
    from qgis.core import QgsApplication

    app = QgsApplication([], False)
    app.initQgis()
    sys.path.append(os.path.join(QgsApplication.pkgDataPath(), "python", "plugins"))
    from processing.core.Processing import Processing

    Processing.initialize()
    _register_provider()
    yield app
    QgsApplication.processingRegistry().removeProvider("uavmosaic")


@pytest.fixture
def without_provider(qgis_app: Any) -> Iterator[None]:
    """Unregister the session's UAV Mosaic provider during a test (e.g. one starting the plugin), then restore it."""
    from qgis.core import QgsApplication

    registry = QgsApplication.processingRegistry()
    registry.removeProvider("uavmosaic")
    yield
    registry.removeProvider("uavmosaic")
    _register_provider()


class QgisProcess:
    """Runs qgis_process.bin in an isolated profile where the uavmosaic plugin is enabled."""

    def __init__(self, env: Dict[str, str]) -> None:
        self.env = {**os.environ, **env}
        self.cli("plugins", "enable", PACKAGE)

    def cli(self, *args: str, timeout: float = 600) -> subprocess.CompletedProcess:
        """Run qgis_process.bin with args; raise with its stderr when it fails."""
        done = subprocess.run([QGIS_PROCESS, *args], env=self.env, capture_output=True, text=True, timeout=timeout)
        if done.returncode != 0:
            command = " ".join(args)
            raise RuntimeError(f"qgis_process {command} failed ({done.returncode}):\n{done.stderr}\n{done.stdout}")
        return done

    def __call__(self, alg_id: str, **params: Any) -> Dict[str, Any]:
        """Run an algorithm with KEY=VALUE parameters and return qgis_process's parsed JSON."""
        args = [f"{key}={value}" for key, value in params.items()]
        return json.loads(self.cli("run", alg_id, "--json", "--", *args).stdout)

    run = __call__


@pytest.fixture(scope="session")
def qgis_process(qgis_env: Dict[str, str]) -> Callable[..., Dict[str, Any]]:
    """Callable run(alg_id, **params) -> JSON dict via qgis_process.bin; `.cli(*args)` for other commands."""
    if not os.access(QGIS_PROCESS, os.X_OK):
        pytest.skip("qgis_process.bin not installed")
    return QgisProcess(qgis_env)
