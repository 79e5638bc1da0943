"""Where a package's shared files (config/, launch/) are, from source or installed."""

from __future__ import annotations

from pathlib import Path


def share_dir(package: str, module_file: str) -> Path:
    """The directory holding ``package``'s ``config/`` and ``launch/``.

    Run from the source tree (the core's unit tests) that is the package directory beside the
    module; installed, it is ``share/<package>`` found through the ament index.
    """
    source = Path(module_file).resolve().parents[1]
    if (source / "package.xml").is_file():
        return source
    from ament_index_python.packages import get_package_share_directory

    return Path(get_package_share_directory(package))
