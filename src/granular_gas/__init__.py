"""granular-gas: event-driven simulation of the free cooling of a 1D granular gas.

>>> import granular_gas as gg
>>> ds = gg.simulate(n=1000, length=1000.0, alpha=0.9, tau_end=20, record_tau=range(21))
>>> gg.write_netcdf(ds, "run.nc")
"""

import importlib

from .params import ParameterError, RunParameters
from .provenance import __version__, code_digest

# loaded on first use, so that importing a part of the package (the driver of
# a simulation job, say) does not import xarray and pandas with it
_LAZY = {"simulate": "simulation", "open_run": "runfile", "write_netcdf": "runfile"}


def __getattr__(name):
    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


def warm_up():
    """Compile (or load from numba's cache) every kernel, in this process.

    Run it once before starting parallel jobs, so that they only read the
    on-disk cache and never race to write it.
    """
    from .simulation import simulate

    simulate(n=8, length=8.0, alpha=0.9, tau_end=2, record_tau=[0, 1], snapshot_tau=[1], histogram_tau=[1], moments_tau=[1], final_state=True)
    simulate(n=8, length=8.0, alpha=0.9, tau_end=2, boundary="periodic", regularization="tc", t_c=1e-9)


__all__ = ["simulate", "write_netcdf", "open_run", "warm_up", "RunParameters", "ParameterError", "code_digest", "__version__"]
