"""Where a result comes from: the package's version, a hash of its sources,
the versions of what it runs on and the command that made it.

A leaf module (it imports nothing of the package), so that the run layer
can record provenance without importing the package root.
"""

import functools
import hashlib
import pathlib
import platform
import shlex
import sys
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("granular-gas")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"


@functools.lru_cache(maxsize=None)
def code_digest():
    """A hash of the package's own source files.

    The workflow passes it to every rule as a parameter, so a change of the
    engine (which Snakemake cannot see inside imported modules) reruns what
    depends on it.
    """
    h = hashlib.sha256()
    root = pathlib.Path(__file__).parent
    for path in sorted(root.rglob("*.py")):
        h.update(path.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()[:16]


@functools.lru_cache(maxsize=None)
def software_versions():
    """The versions of Python and of every package the result depends on.

    Read once per process: parsing the packages' metadata costs about 3 ms,
    most of a small run's time, and the installed versions do not change
    under a running process.
    """
    parts = [f"python {platform.python_version()}", f"granular-gas {__version__}"]
    for name in ("numpy", "numba", "xarray", "netCDF4", "pandas"):
        try:
            parts.append(f"{name} {version(name)}")
        except PackageNotFoundError:
            parts.append(f"{name} not installed")
    return "; ".join(parts)


def command_line():
    """This process's command line, shell-quoted ("(interactive)" without one)."""
    return " ".join(shlex.quote(a) for a in sys.argv) if sys.argv and sys.argv[0] else "(interactive)"
