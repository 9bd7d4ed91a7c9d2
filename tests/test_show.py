"""`granular-gas show FILE`: what it prints is what the run file says (read here
independently, with netCDF4), `--plot` draws ln T(tau), and bad files get clear errors."""

import json
import math
import re
import subprocess
import sys

import netCDF4
import numpy as np
import pytest

import granular_gas as gg
from granular_gas import cli


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Run files written by `granular-gas simulate`: a healthy run with records, a collapsed one, one without records."""
    d = tmp_path_factory.mktemp("show")
    common = ["--quiet", "--seed", "3"]
    argv = {
        "healthy": ["--n", "300", "--length", "300", "--alpha", "0.9", "--tau-end", "6", "--record-tau", "0:6:0.5", "--snapshot-tau", "6"],
        "collapsed": ["--n", "50", "--length", "50", "--alpha", "0.3", "--tau-end", "50", "--record-tau", "0:4:1"],
        "bare": ["--n", "100", "--length", "100", "--alpha", "0.8", "--tau-end", "3"],
    }
    paths = {}
    for name, args in argv.items():
        paths[name] = d / f"{name}.nc"
        assert cli.main(["simulate", *args, *common, "--out", str(paths[name])]) == 0
    return paths


def attributes(path):
    """The global attributes of a run file, read with netCDF4 (not with the package)."""
    with netCDF4.Dataset(path) as nc:
        return {k: nc.getncattr(k) for k in nc.ncattrs()}


def show(*args):
    return subprocess.run([sys.executable, "-m", "granular_gas.cli", "show", *map(str, args)], capture_output=True, text=True)


def rows(stdout):
    """'label   text' lines as {label: text} (labels are separated from their text by two or more spaces)."""
    out = {}
    for line in stdout.splitlines():
        m = re.match(r"^\s*(\S.*?)\s{2,}(\S.*)$", line)
        if m:
            out.setdefault(m.group(1), m.group(2))
    return out


def numbers(text):
    return [float(x.replace(",", "")) for x in re.findall(r"-?\d[\d,]*\.?\d*(?:e[+-]?\d+)?", text)]


@pytest.mark.parametrize("name", ["healthy", "collapsed"])
def test_show_prints_the_files_parameters_status_and_metrics(runs, name):
    proc = show(runs[name])
    assert proc.returncode == 0, proc.stderr
    a = attributes(runs[name])
    r = rows(proc.stdout)
    for key in ("n", "length", "alpha", "seed", "tau_end"):
        assert numbers(r[key]) == [pytest.approx(a[key], rel=1e-6)], key
    grid = json.loads(a["record_tau"])  # a short grid in full, a long one as its size and ends
    assert numbers(r["record_tau"]) == (grid if len(grid) <= 6 else [len(grid), grid[0], grid[-1]])
    assert r["regularization"] == a["regularization"] == "none"
    # a parameter that is None has no attribute, and is shown as none
    for key in ("t_c", "delta", "t_end", "max_events", "wall_time", "x0", "v0"):
        assert key not in a and r[key] == "none", key
    assert r["final_state"] == "no" and a["final_state"] == 0
    assert r["missing records"] == a.get("missing_records", "none")
    assert r["status"] == f"{a['status']}: {a['status_message']}"
    events, collisions, walls = numbers(r["events"])
    assert (events, collisions, walls) == (a["events"], a["collisions"], a["wall_hits"])
    assert numbers(r["tau reached"]) == [pytest.approx(a["final_tau"], rel=1e-6)]
    T, ln_T = numbers(r["T at the end"])
    assert T == pytest.approx(math.exp(a["final_ln_T"]), rel=1e-5) and ln_T == pytest.approx(a["final_ln_T"], rel=1e-5)
    assert numbers(r["t at the end"])[0] == pytest.approx(a["final_t"], rel=1e-5)
    wall, cpu, rate = numbers(r["wall time"])
    assert wall == pytest.approx(a["wall_time_s"], rel=5e-3) and cpu == pytest.approx(a["cpu_time_s"], rel=5e-3)
    assert rate == pytest.approx(a["collisions_per_second"], rel=5e-3)
    assert numbers(r["zero-time collisions"]) == [a["zero_time_collisions"]]
    assert numbers(r["energy ledger error"])[0] == pytest.approx(a["energy_ledger_error"], rel=5e-3, abs=1e-300)
    assert str(a["slow_collapse_criterion"]) in r["slow collapse (clock)"]
    if name == "collapsed":
        assert a["collapse_detected"] == 1 and a["status"] == "collapsed"
        onset, t_onset, detected, first, last, grains, x, after = numbers(r["collapse (engine)"].replace("..", " "))
        assert onset == pytest.approx(a["collapse_tau"], rel=1e-5) and t_onset == pytest.approx(a["collapse_t"], rel=1e-5)
        assert detected == pytest.approx(a["collapse_detected_tau"], rel=1e-5)
        assert (first, last, grains, after) == (a["collapse_first_grain"], a["collapse_last_grain"], a["collapse_grains"], a["zero_time_after_collapse"])
        assert x == pytest.approx(a["collapse_position"], rel=1e-5)
    else:
        assert a["collapse_detected"] == 0 and r["collapse (engine)"] == "none detected by the engine"
    if a["slow_collapse_detected"]:
        assert numbers(r["slow collapse (clock)"])[:2] == [pytest.approx(a["slow_collapse_tau"], rel=1e-5), pytest.approx(a["slow_collapse_t"], rel=1e-5)]
    else:
        assert r["slow collapse (clock)"].startswith("none detected")
    with netCDF4.Dataset(runs[name]) as nc:
        records = nc.dimensions["tau"].size
    assert r["recorded"].startswith(f"{records} temperature records")


def test_plot_draws_ln_T_of_the_records(runs, tmp_path, monkeypatch):
    out = tmp_path / "lnT.png"
    drawn = {}
    import matplotlib.axes

    plot = matplotlib.axes.Axes.plot

    def spy(self, x, y, *args, **kw):  # what reaches the axes: the file's tau and ln T
        drawn["x"], drawn["y"] = np.asarray(x), np.asarray(y)
        return plot(self, x, y, *args, **kw)

    monkeypatch.setattr(matplotlib.axes.Axes, "plot", spy)
    assert cli.main(["show", str(runs["healthy"]), "--plot", str(out)]) == 0
    with netCDF4.Dataset(runs["healthy"]) as nc:
        np.testing.assert_array_equal(drawn["x"], nc["tau"][:])
        np.testing.assert_array_equal(drawn["y"], nc["ln_T"][:])
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lnT.png"]  # no temporary file left


def test_plot_is_refused_for_a_file_without_temperature_records(runs, tmp_path):
    out = tmp_path / "lnT.png"
    proc = show(runs["bare"], "--plot", out)
    assert proc.returncode == 2 and proc.stdout == ""
    assert "has no temperature records" in proc.stderr and "--record-tau" in proc.stderr and str(runs["bare"]) in proc.stderr
    assert not out.exists()
    # without --plot the same file is shown
    proc = show(runs["bare"])
    assert proc.returncode == 0 and rows(proc.stdout)["recorded"] == "no series (attributes only)"


def test_missing_and_non_run_files_get_clear_errors(runs, tmp_path, capsys):
    text = tmp_path / "notes.txt"
    text.write_text("not a netCDF file\n")
    series = tmp_path / "series.nc"
    from granular_gas.analysis.ensemble import temperature_series

    gg.write_netcdf(temperature_series([runs["healthy"]]), series)  # a granular-gas file, but no run
    cases = {
        tmp_path / "absent.nc": "does not exist",
        text: "is not a readable run file of granular-gas: it has no byte checksum",
        series: "is not a run file of granular-gas simulate",
        tmp_path: "is a directory, not a run file",
    }
    for path, message in cases.items():
        assert cli.main(["show", str(path)]) == 2, path
        out, err = capsys.readouterr()
        assert out == "" and err.startswith("granular-gas: error: ") and message in err and repr(str(path)) in err, err
    assert cli.main(["show", str(runs["healthy"]), "--plot", str(tmp_path / "lnT.txt")]) == 2
    assert "suffix" in capsys.readouterr().err and not (tmp_path / "lnT.txt").exists()


def test_a_file_with_older_variable_names_is_shown_with_a_note(runs, tmp_path):
    old = tmp_path / "old.nc"
    gg.write_netcdf(gg.open_run(runs["healthy"]).rename({"physical_time": "t", "ln_physical_time": "ln_t"}), old)
    proc = show(old, "--plot", tmp_path / "old.png")
    assert proc.returncode == 0, proc.stderr
    assert "granular-gas: note:" in proc.stderr and "'t' -> 'physical_time'" in proc.stderr
    assert rows(proc.stdout)["status"].startswith(attributes(old)["status"]) and (tmp_path / "old.png").exists()
