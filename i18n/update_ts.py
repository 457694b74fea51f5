"""Refresh i18n/uavmosaic_<lang>.ts with pylupdate5 (existing translations are kept).

    QT_QPA_PLATFORM=offscreen python3 i18n/update_ts.py [fr ...]

pylupdate5 only sees literal tr("...") calls, while most algorithm strings (display names, help
tables, labels built in loops) reach self.tr() as variables. This script therefore instantiates
every algorithm under QGIS, writes each runtime string as a literal
QCoreApplication.translate(context, "...") call into a temporary file, and runs pylupdate5 over
plugin/, processing/ and that file. Needs Debian's python3-qgis and pyqt5-dev-tools.
"""
from __future__ import annotations

import re
import subprocess
import xml.etree.ElementTree as ET
import sys
import tempfile
from pathlib import Path
from typing import Dict, List, Set

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
TR_BASE = re.compile(r'tr_base\("((?:[^"\\]|\\.)*)"\)')


def runtime_strings() -> Dict[str, Set[str]]:
    """Strings the algorithms translate at run time, by context (class name, 'UavAlgorithm')."""
    from qgis.core import QgsApplication

    app = QgsApplication([], False)
    app.initQgis()
    link_dir = Path(tempfile.mkdtemp(prefix="uavmosaic-i18n-"))
    (link_dir / "uavmosaic").symlink_to(ROOT, target_is_directory=True)
    sys.path.insert(0, str(link_dir))
    from uavmosaic.processing import base
    from uavmosaic.processing.provider import discover

    classes, errors = discover()
    if errors:
        raise SystemExit(f"cannot import algorithms: {errors}")
    found: Dict[str, Set[str]] = {"UavAlgorithm": set(base.GROUPS.values())}
    found["UavAlgorithm"].update(text for _, text in base.ERROR_MESSAGES)
    for path in (ROOT / "processing").rglob("*.py"):
        found["UavAlgorithm"].update(TR_BASE.findall(path.read_text(encoding="utf-8")))
    for cls in classes.values():
        alg = cls()
        alg.initAlgorithm()
        texts = found.setdefault(cls.__name__, set())
        texts.add(cls.DISPLAY_NAME)
        texts.update(text for text in cls.HELP.values() if text)
        for param in alg.parameterDefinitions():
            texts.add(param.description())
            texts.update(getattr(param, "options", lambda: [])())
            file_filter = getattr(param, "fileFilter", lambda: "")()
            if file_filter:
                texts.add(file_filter)
        texts.update(out.description() for out in alg.outputDefinitions())
    return {context: {t for t in texts if t and t.strip()} for context, texts in found.items()}


def literal_file(strings: Dict[str, Set[str]], folder: Path) -> Path:
    """A Python file pylupdate5 can read, one translate() call per runtime string."""
    lines: List[str] = ["from qgis.PyQt.QtCore import QCoreApplication", ""]
    for context in sorted(strings):
        for text in sorted(strings[context]):
            lines.append(f"QCoreApplication.translate({context!r}, {text!r})")
    path = folder / "runtime_strings.py"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def tidy(path: Path, contexts: Set[str], language: str) -> None:
    """Drop contexts no code translates with (e.g. 'alg' from helpers calling alg.tr()) and the
    locations pointing into the temporary file; set the language."""
    tree = ET.parse(path)
    root = tree.getroot()
    root.set("language", language)
    for context in list(root.findall("context")):
        if context.findtext("name") not in contexts:
            root.remove(context)
        for message in context.findall("message"):
            for location in message.findall("location"):
                if "runtime_strings.py" in location.get("filename", ""):
                    message.remove(location)
    ET.indent(tree, "    ")
    body = ET.tostring(root, encoding="unicode")
    path.write_text('<?xml version="1.0" encoding="utf-8"?>\n<!DOCTYPE TS>\n' + body + "\n", encoding="utf-8")


def main(languages: List[str]) -> int:
    """Run pylupdate5 for each language."""
    strings = runtime_strings()
    contexts = set(strings) | {"UavMosaicPlugin", "UavMosaicProvider"}
    with tempfile.TemporaryDirectory() as tmp:
        extra = literal_file(strings, Path(tmp))
        sources = sorted(str(p) for folder in ("plugin", "processing") for p in (ROOT / folder).rglob("*.py"))
        for language in languages:
            target = HERE / f"uavmosaic_{language}.ts"
            subprocess.run(["pylupdate5", "-noobsolete", *sources, str(extra), "-ts", str(target)], check=True)
            tidy(target, contexts, language)
            print(target)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or ["fr"]))
