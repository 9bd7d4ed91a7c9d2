"""Attacks beyond issue 24's list: histogram memory, a negative memory limit,
an outdir reached through a symbolic link."""

import os

import numpy as np
import pytest

from conftest import ROOT
from granular_gas.params import ParameterError, RunParameters


def test_histograms_beyond_the_memory_limit_are_refused(monkeypatch):
    # 10^6 histograms of 10^5 bins: 800 GB of counts, accepted and run until the machine ran out
    monkeypatch.setenv("GRANULAR_GAS_MEMORY_LIMIT", "64G")
    with pytest.raises(ParameterError, match=r"histogram_bins .*histogram_tau.*GB"):
        RunParameters(n=10, tau_end=2e5, histogram_bins=100_000, histogram_tau=np.arange(0, 2e5, 0.2))
    RunParameters(n=10, tau_end=2e5, histogram_bins=80, histogram_tau=np.arange(0, 2e5, 0.2))  # 0.6 GB: fine


@pytest.mark.parametrize("value", ["-5", "-1G"])
def test_a_negative_memory_limit_is_refused_naming_the_variable(monkeypatch, value):
    monkeypatch.setenv("GRANULAR_GAS_MEMORY_LIMIT", value)
    with pytest.raises(ParameterError, match=r"GRANULAR_GAS_MEMORY_LIMIT must be a number of bytes"):
        RunParameters(n=10, tau_end=1)


def test_an_outdir_through_a_link_to_the_project_is_refused(tmp_path):
    from granular_gas.workflow import outdir_problem

    link = tmp_path / "project"
    os.symlink(ROOT, link)
    assert outdir_problem(str(link / "docs"), root=ROOT)
    assert outdir_problem(str(link / "results" / "x"), root=ROOT) is None
