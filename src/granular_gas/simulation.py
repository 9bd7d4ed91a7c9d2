"""``simulate``: one run from its parameters to a self-describing ``xarray.Dataset``.

The layers meet here: :class:`~granular_gas.params.RunParameters` validates,
:class:`~granular_gas.driver.Run` runs and returns a
:class:`~granular_gas.result.RunResult`, :func:`~granular_gas.output.describe`
formats it.  Every run is also judged here for a slow collapse, on the
clock series the driver samples whatever the run records
(:mod:`granular_gas.collapse`, which the driver does not import: it needs
pandas).
"""

from __future__ import annotations

from .collapse import judge
from .driver import Run
from .output import describe
from .params import ParameterError, RunParameters


def simulate(progress=False, **parameters):
    """Simulate the free cooling of a 1D granular gas; return an ``xarray.Dataset``.

    Keyword arguments are those of :class:`granular_gas.params.RunParameters`:

    n, length, alpha, wall_alpha
        Grains, line length L, grain-grain and wall restitution
        (``wall_alpha`` defaults to ``alpha``); 0 < alpha <= 1.
    v_max, init, seed
        Initial velocities uniform in ``[-v_max, v_max]`` (``init='uniform'``,
        the paper) or Gaussian with the same temperature ``v_max**2/3``
        (``'gaussian'``); positions uniform on the line, sorted.  Draws come
        from ``numpy.random.default_rng(seed)``: positions first, then velocities.
    x0, v0
        An explicit initial state instead (sorted positions in [0, L]); this
        is also how a run restarts from a saved snapshot.
    boundary
        ``'walls'`` (reflecting ends, restitution ``wall_alpha``) or
        ``'periodic'`` (a ring; the run is done in the centre-of-mass frame,
        the removed mean velocity is the attribute ``com_velocity_removed``).
    tau_end, t_end, max_events, wall_time
        Stop at ``tau = 2N/n``, at physical time, after a number of events, or
        after seconds of wall clock, whichever comes first.
    regularization, t_c, delta, on_collapse, collapse_run
        ``'tc'``: a collision is elastic if either grain collided less than
        ``t_c`` (physical time) ago; ``'cutoff'``: elastic if the relative
        speed is below ``delta``.  An inelastic collapse (a grain in
        ``collapse_run`` consecutive zero-time collisions) stops the run
        (``on_collapse='stop'``) or is recorded and passed (``'continue'``).
    record_tau, snapshot_tau, histogram_tau, moments_tau
        tau grids at which to record the temperature series, full snapshots
        (x, v, gaps), velocity histograms of ``v / sqrt(T)`` with
        ``histogram_bins`` bins on ``[-histogram_range, histogram_range]``, and
        the distribution moments of the molecular-chaos test.
    final_state
        Also store the final positions and velocities (for restarts).

    Every run is judged by its clock for a slow collapse, records or not
    (:mod:`granular_gas.collapse`): the attributes ``slow_collapse_detected``
    (0/1) and ``slow_collapse_criterion`` (which says if the run was too short
    to judge) are always present, ``slow_collapse_tau``/``slow_collapse_t``
    (the clock onset) where one is detected.

    Raises :class:`~granular_gas.params.ParameterError` before any work if a
    parameter is out of range.
    """
    params = parameters.pop("params", None)
    if params is None:
        try:
            params = RunParameters(**parameters)
        except TypeError as err:
            raise ParameterError(str(err)) from None
    elif parameters:
        raise ParameterError("give either params=RunParameters(...) or keyword parameters, not both")
    elif not isinstance(params, RunParameters):
        raise ParameterError(f"params must be a RunParameters (granular_gas.RunParameters(n=..., ...)); got a "
                             f"{type(params).__name__} (for a dict, call simulate(**params))")
    return dataset(Run(params, progress=progress).execute())


def dataset(result):
    """The Dataset of a :class:`~granular_gas.result.RunResult`, with the slow-collapse judgement."""
    ds = describe(result)
    # a collapse in progress that the engine passes as healthy: the physical
    # clock stalls while tau runs; judged on the run's own clock samples, so
    # every run is judged, whatever it records
    ds.attrs.update(judge(result.clock, result.params))
    return ds
