# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A bench script beside this one, loaded as a module: benches share each other's scoring without a package.

The benches are scripts (``python bench/<name>.py``), so one that scores as another does loads that file
rather than copying it. Python puts the script's folder on ``sys.path``, which is how this module is found;
the test suite adds the folder too (``conftest.load_bench``).
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

BENCH_DIR = Path(__file__).resolve().parent


def load_sibling(name: str) -> ModuleType:
    """``bench/<name>.py`` as the module ``name``, loaded once.

    It is registered in ``sys.modules`` before it runs, because its dataclasses look their module up there.
    """
    path = BENCH_DIR / f"{name}.py"
    loaded = sys.modules.get(name)
    if loaded is not None and getattr(loaded, "__file__", None) and Path(loaded.__file__).resolve() == path:
        return loaded
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such bench")
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]  # a half-run module must not be handed out by the next call
        raise
    return module
