"""The sparse cold record: rows only for grains that need one, grown on demand (issue 12, memory)."""

import numpy as np
import pytest

import granular_gas as gg
import granular_gas.driver as driver
import granular_gas.simulation as simulation
from granular_gas.impl import layout as L

# a ring at alpha = 0.5 collapses at tau ~ 5 and is followed past it: ~3e5
# zero-time collisions among a dozen grains (rows for zero-time records)
COLLAPSING = dict(n=2000, length=2000.0, alpha=0.5, boundary="periodic", tau_end=100, seed=4, on_collapse="continue",
                  record_tau=[25, 50, 100], snapshot_tau=[100])
# the figure-6 TC case: tight pairs in clusters moving as one (rows for low parts)
CLUSTERED = dict(n=1000, length=1e4, alpha=0.9, tau_end=500, seed=1, regularization="tc", t_c=1e-8,
                 record_tau=[250, 500], snapshot_tau=[500])


def _run(**kw):
    run = driver.Run(gg.RunParameters(**kw))
    return run, simulation.dataset(run.execute())


def _same(a, b):
    for key in ("collisions", "wall_hits", "zero_time_collisions", "final_ln_T", "final_t", "collapse_detected"):
        assert a.attrs[key] == b.attrs[key], key
    assert a.attrs.get("collapse_tau") == b.attrs.get("collapse_tau")
    for key in ("ln_T", "physical_time", "gap", "v"):
        np.testing.assert_array_equal(a[key].values, b[key].values, err_msg=key)


@pytest.mark.parametrize("case", [COLLAPSING, CLUSTERED], ids=["zero-time records", "low parts"])
def test_growing_the_cold_record_changes_nothing(case, monkeypatch):
    # from 4 rows the record grows several times during the run; with every
    # row there from the start the run is the same, bit for bit
    monkeypatch.setattr(L, "COLD_ROWS_FIRST", 4)
    grown, ds = _run(**case)
    rows_used = int(grown.state.es[L.E_NCOLD])
    assert rows_used > 8  # grown at least twice
    assert rows_used + 2 <= grown.state.cold.shape[0] < 2 * rows_used + 4
    monkeypatch.setattr(L, "COLD_ROWS_FIRST", case["n"] + 3)
    full, ds_full = _run(**case)
    assert full.state.cold.shape[0] == case["n"] + 3
    assert int(full.state.es[L.E_NCOLD]) == rows_used
    _same(ds, ds_full)


def test_rows_go_only_to_grains_with_zero_time_events_or_low_parts():
    # a homogeneous gas has neither: not one grain gets a row (its cold
    # record costs 4 bytes per grain, the row index)
    run, ds = _run(n=10000, length=1e4, alpha=0.99, tau_end=20, seed=0)
    assert ds.attrs["zero_time_collisions"] == 0
    assert int(run.state.es[L.E_NCOLD]) == 1
    assert run.state.cold.shape[0] == L.COLD_ROWS_FIRST and run.state.xref.dtype == np.int32
    assert np.all(run.state.xref == 0)
    # the collapsing ring: every grain with a row has a zero-time record or a low part
    run, ds = _run(**COLLAPSING)
    st = run.state
    owners = np.flatnonzero(st.xref)
    rows = st.xref[owners]
    assert len(np.unique(rows)) == len(rows) == int(st.es[L.E_NCOLD]) - 1  # one row each, all in use
    had_zero_time = st.cold[rows, L.C_ZFIRST] >= 0
    has_low = st.cold[rows, L.C_VL] != 0
    assert np.all(had_zero_time | has_low)
    # row 0 still holds the defaults
    np.testing.assert_array_equal(st.cold[0], L.COLD_DEFAULT)


def test_tc_times_are_a_dense_array_only_with_the_tc_model():
    run, _ = _run(n=100, length=100.0, alpha=0.9, tau_end=5, seed=1, regularization="tc", t_c=1e-6)
    assert run.state.tcoll.shape == (100,) and np.isfinite(run.state.tcoll).sum() > 90  # the grains that collided
    run, _ = _run(n=100, length=100.0, alpha=0.9, tau_end=5, seed=1)
    assert run.state.tcoll.shape == (0,)
