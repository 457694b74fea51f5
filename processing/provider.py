"""The UAV Mosaic Processing provider: discovers algorithm modules and bundled models."""
from __future__ import annotations

import importlib
import inspect
import pkgutil
import traceback
from pathlib import Path
from typing import Dict, List, Optional, Set, Tuple, Type

from qgis.core import Qgis, QgsApplication, QgsMessageLog, QgsProcessingModelAlgorithm, QgsProcessingProvider
from qgis.PyQt.QtCore import QCoreApplication
from qgis.PyQt.QtGui import QIcon

from . import algorithms
from .base import ICON_PATH, RASTER_EXTENSIONS, VECTOR_EXTENSIONS, UavAlgorithm
from .deps import install_commands, requirement_for

MODELS_DIR = Path(__file__).resolve().parent.parent / "models"
LOG_TAG = "UAV Mosaic"


def discover() -> Tuple[Dict[str, Type[UavAlgorithm]], Dict[str, str]]:
    """(classes by algorithm name, import errors by module name) for processing/algorithms."""
    classes: Dict[str, Type[UavAlgorithm]] = {}
    errors: Dict[str, str] = {}
    for info in sorted(pkgutil.iter_modules(algorithms.__path__), key=lambda i: i.name):
        module_name = f"{algorithms.__name__}.{info.name}"
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as error:
            errors[info.name] = missing_module_message(error.name or str(error))
            continue
        except Exception:  # noqa: BLE001 (one broken module must not hide the others)
            errors[info.name] = traceback.format_exc()
            continue
        for obj in vars(module).values():
            if _is_algorithm_class(obj, module_name):
                classes[obj.NAME] = obj
    return classes, errors


def missing_module_message(module: str) -> str:
    """One-line explanation of a missing Python package with the commands installing it."""
    apt, pip = install_commands([requirement_for(module)])
    return f"needs the Python package '{module}': {apt} (Debian/Ubuntu) or {pip} (in QGIS's Python)"


def _is_algorithm_class(obj: object, module_name: str) -> bool:
    """True for a concrete UavAlgorithm subclass defined in module_name."""
    return (
        inspect.isclass(obj)
        and issubclass(obj, UavAlgorithm)
        and obj.__module__ == module_name
        and bool(obj.NAME)
        and not inspect.isabstract(obj)
    )


def model_files(folder: Optional[Path] = None) -> List[Path]:
    """Processing models (.model3) shipped in the repository's models/ folder (or folder)."""
    folder = MODELS_DIR if folder is None else folder
    return sorted(folder.glob("*.model3")) if folder.is_dir() else []


def unresolved_providers(model: QgsProcessingModelAlgorithm) -> Set[str]:
    """Provider ids of the model's steps whose algorithm is not registered (yet)."""
    return {child.algorithmId().split(":")[0] for child in model.childAlgorithms().values()
            if child.algorithm() is None}


class UavMosaicProvider(QgsProcessingProvider):
    """Processing provider 'uavmosaic'; adding an algorithm means adding one module."""

    def __init__(self) -> None:
        super().__init__()
        self.load_errors: Dict[str, str] = {}
        self.unresolved: Set[str] = set()
        self.live_preview = None  # in the desktop, plugin/live_layer.LivePreviewLayers (live_mosaic's layers)
        QgsApplication.processingRegistry().providerAdded.connect(self.on_provider_added)

    def unload(self) -> None:
        """Stop listening to the registry (it deletes the provider after this)."""
        QgsApplication.processingRegistry().providerAdded.disconnect(self.on_provider_added)

    def on_provider_added(self, provider_id: str) -> None:
        """Reload when a provider a model step needs appears (this one included), as QGIS's model provider does.

        A .model3 builds its destination parameters from its steps' algorithms while loading; the registry
        adds a provider only after loadAlgorithms, so on the first load the models' own steps are
        unresolved and the models come without outputs.
        """
        if provider_id in self.unresolved:
            self.refreshAlgorithms()

    def id(self) -> str:
        """Provider id used in algorithm ids ('uavmosaic:...')."""
        return "uavmosaic"

    def name(self) -> str:
        """Provider name shown in the toolbox."""
        return QCoreApplication.translate("UavMosaicProvider", "UAV Mosaic")

    def longName(self) -> str:  # noqa: N802
        """Same as name()."""
        return self.name()

    def icon(self) -> QIcon:
        """The plugin icon."""
        return QIcon(str(ICON_PATH))

    def svgIconPath(self) -> str:  # noqa: N802
        """Icon path (a PNG; QGIS accepts any image here)."""
        return str(ICON_PATH)

    def supportedOutputRasterLayerExtensions(self) -> List[str]:  # noqa: N802
        """Only GeoTIFF: the core writes no other raster format."""
        return list(RASTER_EXTENSIONS)

    def supportedOutputVectorLayerExtensions(self) -> List[str]:  # noqa: N802
        """The vector formats the core writes, chosen by extension (core.fileio.write_vector)."""
        return list(VECTOR_EXTENSIONS)

    def defaultRasterFileExtension(self) -> str:  # noqa: N802
        """GeoTIFF."""
        return RASTER_EXTENSIONS[0]

    def defaultVectorFileExtension(self, hasGeometry: bool = True) -> str:  # noqa: N802, N803
        """GeoPackage, whatever the user's QGIS default."""
        return VECTOR_EXTENSIONS[0]

    def loadAlgorithms(self) -> None:  # noqa: N802
        """Add one instance of every discovered algorithm class and every bundled model."""
        classes, self.load_errors = discover()
        for name, error in self.load_errors.items():
            QgsMessageLog.logMessage(f"processing/algorithms/{name}.py: {error}", LOG_TAG, Qgis.Critical)
        for cls in classes.values():
            self.addAlgorithm(cls())
        self.unresolved = set()
        for path in model_files():
            model = QgsProcessingModelAlgorithm()
            if model.fromFile(str(path)):
                self.unresolved |= unresolved_providers(model)
                self.addAlgorithm(model)
            else:
                QgsMessageLog.logMessage(f"cannot read model {path}", LOG_TAG, Qgis.Warning)
