"""Names of a package that load with their module on first use (PEP 562)."""

from __future__ import annotations

import importlib
import sys
from typing import Any, Callable, Mapping


def lazy_attributes(package: str, modules: Mapping[str, str]
                    ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of ``package`` whose names live in submodules.

    ``modules`` maps each public name to the submodule that defines it (``"curves"``
    for ``package.curves``). A name is imported on first access and then kept in the
    package's namespace, so later accesses cost nothing.

    >>> getattr_, dir_ = lazy_attributes("luxkit.viz", {"polar_curve": "curves"})
    >>> getattr_("polar_curve").__name__, "polar_curve" in dir_()
    ('polar_curve', True)
    """
    def __getattr__(name: str) -> Any:
        module = modules.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{module}"), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(modules))

    return __getattr__, __dir__
