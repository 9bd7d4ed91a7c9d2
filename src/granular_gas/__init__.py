"""granular-gas: event-driven simulation of the free cooling of a 1D granular gas.

>>> import granular_gas as gg
>>> ds = gg.simulate(n=1000, length=1000.0, alpha=0.9, tau_end=20, record_tau=range(21))
>>> gg.write_netcdf(ds, "run.nc")
"""

import functools
import hashlib
import pathlib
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


from .driver import simulate  # noqa: E402
from .output import open_run, write_netcdf  # noqa: E402
from .params import ParameterError, RunParameters  # noqa: E402


def warm_up():
    """Compile (or load from numba's cache) every kernel, in this process.

    Run it once before starting parallel jobs, so that they only read the
    on-disk cache and never race to write it.
    """
    simulate(n=8, length=8.0, alpha=0.9, tau_end=2, record_tau=[0, 1], snapshot_tau=[1], histogram_tau=[1], moments_tau=[1], final_state=True)
    simulate(n=8, length=8.0, alpha=0.9, tau_end=2, boundary="periodic", regularization="tc", t_c=1e-9)


__all__ = ["simulate", "write_netcdf", "open_run", "warm_up", "RunParameters", "ParameterError", "code_digest", "__version__"]
