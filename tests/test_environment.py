"""The README's installs pin every package (constraints.txt), so that the
published figures are drawn by the same library versions on every machine:
the pins cover everything the package and its extras need, at the versions
the tests run with."""

import re
from importlib import metadata

from packaging.requirements import Requirement

from conftest import ROOT

EXTRAS = ("workflow", "test")


def canonical(name):
    return re.sub(r"[-_.]+", "-", name).lower()


def pins():
    out = {}
    for line in (ROOT / "constraints.txt").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            name, version = re.fullmatch(r"([A-Za-z0-9_.\-]+)==(\S+)", line).groups()
            out[canonical(name)] = version
    return out


def needed():
    """The installed distributions granular-gas[workflow,test] requires, transitively: {name: version}."""
    found, todo = {}, [("granular-gas", set(EXTRAS))]
    while todo:
        name, extras = todo.pop()
        dist = metadata.distribution(name)
        for text in dist.requires or []:
            req = Requirement(text)
            envs = [{"extra": e} for e in extras] or [{"extra": ""}]
            if req.marker is not None and not any(req.marker.evaluate(env) for env in envs):
                continue
            key = canonical(req.name)
            if key == "granular-gas":
                todo.append((key, set(req.extras)))
            elif key not in found:
                found[key] = metadata.distribution(req.name).version
                todo.append((key, set(req.extras)))
    return found


def test_everything_the_package_needs_is_pinned_at_its_installed_version():
    pinned, need = pins(), needed()
    assert len(need) > 30, need  # the closure was walked
    missing = sorted(set(need) - set(pinned))
    assert not missing, f"needed but not pinned in constraints.txt: {missing}"
    differ = {name: (version, pinned[name]) for name, version in need.items() if pinned[name] != version}
    assert not differ, f"installed != pinned (install with pip install -c constraints.txt): {differ}"
