"""Translations: the French .ts is complete and, with the French locale, QGIS shows translated names."""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any, Dict, Iterator

import pytest

TS = Path(__file__).resolve().parent.parent / "i18n" / "uavmosaic_fr.ts"
PLACEHOLDER = re.compile(r"\{[^}]*\}")
FRENCH = {"build_orthomosaic": "Construire l'orthomosaïque", "simulate_flight": "Simuler un vol de drone"}


def _messages() -> Iterator[ET.Element]:
    return ET.parse(TS).getroot().iter("message")


def test_french_translation_is_complete_and_keeps_placeholders() -> None:
    messages = list(_messages())
    assert len(messages) > 300
    for message in messages:
        source, translation = message.findtext("source"), message.find("translation")
        assert translation.get("type") is None, f"unfinished or obsolete: {source!r}"
        assert translation.text and translation.text.strip(), f"empty translation: {source!r}"
        assert PLACEHOLDER.findall(translation.text) == PLACEHOLDER.findall(source), source


@pytest.mark.qgis
def test_french_covers_every_display_name_help_and_label(qgis_app: Any) -> None:
    """Every string an algorithm shows (name, help table, parameter and output labels) has a French entry."""
    from uavmosaic.processing.provider import discover

    known = {(context.findtext("name"), message.findtext("source"))
             for context in ET.parse(TS).getroot().iter("context") for message in context.iter("message")}
    classes, errors = discover()
    assert not errors
    missing = []
    for cls in classes.values():
        alg = cls()
        alg.initAlgorithm()
        texts = {cls.DISPLAY_NAME, *(t for t in cls.HELP.values() if t),
                 *(p.description() for p in alg.parameterDefinitions()),
                 *(o.description() for o in alg.outputDefinitions())}
        missing += [(cls.__name__, text) for text in texts if (cls.__name__, text) not in known]
    assert not missing, f"run i18n/update_ts.py and translate: {missing[:5]}"


@pytest.fixture(scope="module")
def french_qm(repo_root: Path) -> Path:
    """i18n/uavmosaic_fr.qm compiled with lrelease (the build step; .qm files are not committed)."""
    if shutil.which("lrelease") is None:
        pytest.skip("lrelease not installed (Debian: qttools5-dev-tools)")
    subprocess.run(["bash", str(repo_root / "scripts" / "build_zip"), "--translations"], check=True,
                   capture_output=True, env={**os.environ, "QT_SELECT": "qt5"})
    qm = repo_root / "i18n" / "uavmosaic_fr.qm"
    assert qm.is_file() and qm.stat().st_size > 10000
    return qm


@pytest.fixture
def french_locale(qgis_app: Any) -> Iterator[None]:
    """QGIS user locale set to French for one test, restored afterwards."""
    from qgis.core import QgsSettings

    settings = QgsSettings()
    saved = {key: settings.value(key) for key in ("locale/userLocale", "locale/overrideFlag")}
    settings.setValue("locale/userLocale", "fr_FR")
    settings.setValue("locale/overrideFlag", True)
    yield
    for key, value in saved.items():
        if value is None:
            settings.remove(key)
        else:
            settings.setValue(key, value)


@pytest.mark.qgis
def test_plugin_shows_french_names_with_the_french_locale(french_qm: Path, french_locale: None,
                                                          without_provider: None) -> None:
    from qgis.core import QgsApplication
    from uavmosaic import classFactory

    plugin = classFactory(None)
    plugin.initProcessing()
    try:
        assert plugin.translator is not None
        registry = QgsApplication.processingRegistry()
        names = {alg.name(): alg.displayName() for alg in registry.providerById("uavmosaic").algorithms()}
        assert {key: names[key] for key in FRENCH} == FRENCH
        build = registry.algorithmById("uavmosaic:build_orthomosaic")
        assert build.group() == "Mosaïquage"
        assert build.parameterDefinition("INPUT").description() == "Dossier de photos"
        assert plugin.tr("Open UAV Mosaic help") == "Ouvrir l'aide d'UAV Mosaic"
    finally:
        plugin.unload()
    assert registry.providerById("uavmosaic") is None


@pytest.mark.qgis
def test_qgis_process_lists_french_names_in_a_french_profile(french_qm: Path, qgis_env: Dict[str, str],
                                                             tmp_path: Path) -> None:
    from conftest import QGIS_PROCESS, QgisProcess

    if not os.access(QGIS_PROCESS, os.X_OK):
        pytest.skip("qgis_process.bin not installed")
    profile = tmp_path / "profile"
    (profile / "profiles" / "default" / "QGIS").mkdir(parents=True)
    (profile / "profiles" / "default" / "QGIS" / "QGIS3.ini").write_text(
        "[locale]\nuserLocale=fr_FR\noverrideFlag=true\n", encoding="utf-8")
    tool = QgisProcess({**qgis_env, "QGIS_CUSTOM_CONFIG_PATH": str(profile)})
    listing = tool.cli("list").stdout
    assert "uavmosaic:build_orthomosaic\tConstruire l'orthomosaïque" in listing
    assert "uavmosaic:simulate_flight\tSimuler un vol de drone" in listing
