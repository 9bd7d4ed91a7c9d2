"""granular-gas: event-driven simulation of the free cooling of a 1D granular gas.

>>> import granular_gas as gg
>>> ds = gg.simulate(n=1000, length=1000.0, alpha=0.9, tau_end=20, record_tau=range(21))
>>> gg.write_netcdf(ds, "run.nc")
"""

from .provenance import __version__, code_digest
from .driver import simulate
from .output import open_run, write_netcdf
from .params import ParameterError, RunParameters


def warm_up():
    """Compile (or load from numba's cache) every kernel, in this process.

    Run it once before starting parallel jobs, so that they only read the
    on-disk cache and never race to write it.
    """
    simulate(n=8, length=8.0, alpha=0.9, tau_end=2, record_tau=[0, 1], snapshot_tau=[1], histogram_tau=[1], moments_tau=[1], final_state=True)
    simulate(n=8, length=8.0, alpha=0.9, tau_end=2, boundary="periodic", regularization="tc", t_c=1e-9)


__all__ = ["simulate", "write_netcdf", "open_run", "warm_up", "RunParameters", "ParameterError", "code_digest", "__version__"]
