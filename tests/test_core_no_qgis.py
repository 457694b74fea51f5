"""Every core module imports in a Python where qgis (and PyQt) cannot be imported."""
from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

BLOCKER = textwrap.dedent(
    """
    import importlib, sys

    class BlockQgis:
        '''Meta path finder refusing qgis and PyQt imports.'''

        def find_spec(self, name, path=None, target=None):
            if name.split('.')[0] in ('qgis', 'PyQt5', 'PyQt6'):
                raise ImportError(f'{name} is blocked: core must not import it')
            return None

    sys.meta_path.insert(0, BlockQgis())
    sys.path.insert(0, sys.argv[1])
    for name in sys.argv[2:]:
        importlib.import_module(name)
        print('imported', name)
    """
)


def core_modules(repo_root: Path) -> list:
    """Dotted names of every module under core/, as package 'uavmosaic'."""
    names = []
    for path in sorted((repo_root / "core").rglob("*.py")):
        parts = path.relative_to(repo_root).with_suffix("").parts
        names.append(".".join(("uavmosaic",) + (parts[:-1] if parts[-1] == "__init__" else parts)))
    return names


def test_core_modules_exist(repo_root: Path) -> None:
    assert "uavmosaic.core" in core_modules(repo_root)
    assert "uavmosaic.core.errors" in core_modules(repo_root)


def test_core_imports_without_qgis(repo_root: Path, package_dir: Path) -> None:
    modules = core_modules(repo_root)
    done = subprocess.run([sys.executable, "-c", BLOCKER, str(package_dir), *modules],
                          capture_output=True, text=True, timeout=300, cwd=str(package_dir))
    assert done.returncode == 0, done.stderr
    assert done.stdout.count("imported") == len(modules)


def test_root_package_imports_without_qgis(package_dir: Path) -> None:
    done = subprocess.run([sys.executable, "-c", BLOCKER, str(package_dir), "uavmosaic", "uavmosaic.processing.deps"],
                          capture_output=True, text=True, timeout=300, cwd=str(package_dir))
    assert done.returncode == 0, done.stderr
