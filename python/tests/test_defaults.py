"""The keyword defaults are the command layer's: `glidersim.defaults` is built from each
request's `Default` (the one source), and every signature must agree with it."""

from __future__ import annotations

import inspect

import pytest

import glidersim
from conftest import BASELINE


def target(name):
    obj = glidersim
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj


@pytest.mark.parametrize("name", sorted(glidersim.defaults))
def test_signature_defaults_are_the_requests(name):
    params = inspect.signature(target(name)).parameters
    for keyword, value in glidersim.defaults[name].items():
        assert keyword in params, f"{name}: no keyword {keyword}"
        default = params[keyword].default
        if default is Ellipsis:
            continue  # a tuple default, which the signature does not show: checked below
        if name == "sweep" and keyword == "margin":
            assert default is None  # None stands for the request's margin, "5%"
            continue
        assert default == value and type(default) is type(value), f"{name}({keyword}={default!r}): the request's default is {value!r}"


def test_tuple_defaults_are_the_requests():
    d = glidersim.defaults
    assert glidersim.polar(BASELINE, flight=False).to_dict() == glidersim.polar(BASELINE, alpha=d["polar"]["alpha"], flight=False).to_dict()
    assert glidersim.sweep(BASELINE).to_dict() == glidersim.sweep(BASELINE, energy=d["sweep"]["energy"], margin=d["sweep"]["margin"]).to_dict()


def test_every_function_has_its_defaults():
    for name in ["fly", "modes", "polar", "crosscheck", "sweep", "montecarlo", "design", "optimize"]:
        assert name in glidersim.defaults
