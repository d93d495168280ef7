"""Bad input raises the exception classes of glidersim.errors, carrying file, field path and
reason (or parameter, value and allowed), with the CLI's message."""

from __future__ import annotations

import json

import pytest

import glidersim
from conftest import BASELINE, BASELINE_DESIGN


def baseline_dict():
    return json.loads(BASELINE.read_text())


def cli_error(cli, *args):
    p = cli(*args, json_out=False, ok=False)
    assert p.returncode != 0
    return p.stderr.strip().splitlines()[-1].removeprefix("error: ")


def test_hierarchy():
    for cls in [glidersim.InputError, glidersim.ParameterError, glidersim.FlightError, glidersim.WriteError]:
        assert issubclass(cls, glidersim.Error)
    assert issubclass(glidersim.InputError, ValueError)
    assert issubclass(glidersim.ParameterError, ValueError)
    assert issubclass(glidersim.WriteError, OSError)


def test_missing_file(cli, tmp_path):
    missing = tmp_path / "nope.json"
    with pytest.raises(glidersim.InputError) as e:
        glidersim.load(missing)
    assert e.value.file == str(missing)
    assert e.value.field is None
    assert e.value.reason.startswith("cannot read file")
    assert str(e.value) == cli_error(cli, "fly", missing)


def test_field_of_the_wrong_type(cli, tmp_path):
    d = baseline_dict()
    d["aircraft"]["wing_area[ft^2]"] = "large"
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(d))
    with pytest.raises(glidersim.InputError) as e:
        glidersim.load(bad)
    assert e.value.file == str(bad)
    assert e.value.field == "aircraft.wing_area[ft^2]"
    assert e.value.reason
    assert str(e.value) == cli_error(cli, "fly", bad)
    # The same from a dict, which is named "<dict>".
    with pytest.raises(glidersim.InputError) as e:
        glidersim.load(d)
    assert (e.value.file, e.value.field) == ("<dict>", "aircraft.wing_area[ft^2]")


def test_field_out_of_its_domain(tmp_path):
    d = baseline_dict()
    d["aircraft"]["weight[lbf]"] = -1.0
    with pytest.raises(glidersim.InputError) as e:
        glidersim.load(d)
    assert e.value.field == "aircraft.weight[lbf]"


def test_not_json(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{ not json")
    with pytest.raises(glidersim.InputError) as e:
        glidersim.load(bad)
    assert e.value.file == str(bad) and e.value.field is not None and e.value.reason


def test_unknown_key_warns():
    d = baseline_dict()
    d["aircraft"]["wing_spam[ft]"] = 9
    with pytest.warns(glidersim.InputWarning, match="wing_spam"):
        g = glidersim.load(d)
    assert any("wing_spam" in w for w in g.warnings)


def test_not_a_glider():
    with pytest.raises(TypeError, match="a glider is"):
        glidersim.fly(42)


def test_energy_above_the_rule(cli):
    with pytest.raises(glidersim.ParameterError) as e:
        glidersim.fly(BASELINE, energy=25.0)
    assert (e.value.parameter, e.value.value) == ("energy", "25")
    assert e.value.quantity == "launch energy [ft-lbf]"
    assert "20" in e.value.allowed
    # The CLI's message with the keyword where the CLI names its flag.
    assert str(e.value) == cli_error(cli, "fly", BASELINE, "-e", "25").replace("--energy", "energy", 1)


@pytest.mark.parametrize(
    "call, parameter",
    [
        (lambda: glidersim.fly(BASELINE, rtol=-1.0), "rtol"),
        (lambda: glidersim.fly(BASELINE, gravity=0.0), "gravity"),
        (lambda: glidersim.fly(BASELINE, integrator="euler"), "integrator"),
        (lambda: glidersim.fly(BASELINE, atmosphere="thin"), "atmosphere"),
        (lambda: glidersim.fly(BASELINE, atmosphere="standard", density=0.002), "density"),
        (lambda: glidersim.fly(BASELINE, energy=5.0, initial_from_file=True), "energy"),
        (lambda: glidersim.fly(BASELINE).samples(rate=0.0), "rate"),
        (lambda: glidersim.modes(BASELINE, cm0="maybe"), "cm0"),
        (lambda: glidersim.polar(BASELINE, alpha=(10.0, -10.0, 1.0)), "alpha"),
        (lambda: glidersim.crosscheck(BASELINE, trim="climb"), "trim"),
        (lambda: glidersim.sweep(BASELINE, tol=1e-9), "tol"),
        (lambda: glidersim.sweep(BASELINE, margin="lots"), "margin"),
        (lambda: glidersim.montecarlo(BASELINE, runs=0), "runs"),
        (lambda: glidersim.montecarlo(BASELINE, runs=2, threads=0), "threads"),
        (lambda: glidersim.optimize(BASELINE_DESIGN, objective="fun"), "objective"),
    ],
)
def test_parameter_errors(call, parameter):
    with pytest.raises(glidersim.ParameterError) as e:
        call()
    assert e.value.parameter == parameter
    assert e.value.allowed
    assert str(e.value).startswith(parameter)


def test_design_needs_a_design_file():
    with pytest.raises(glidersim.InputError) as e:
        glidersim.design(BASELINE)
    assert e.value.file == str(BASELINE) and "design file" in e.value.reason


def test_write_error(tmp_path):
    f = glidersim.fly(BASELINE, energy=8.0)
    folder = tmp_path / "logs"
    folder.mkdir()
    with pytest.raises(glidersim.WriteError) as e:
        f.write_mcap(folder)  # a folder is never replaced by a file
    assert e.value.file == str(folder) and e.value.reason
    with pytest.raises(glidersim.WriteError) as e:
        f.write_mcap(BASELINE)  # nor is an input
    assert e.value.file == str(BASELINE)
    assert folder.is_dir()


def test_flight_error_time_limit():
    with pytest.raises(glidersim.FlightError) as e:
        glidersim.fly(BASELINE, energy=8.0, time_limit=0.5)
    assert "time limit" in str(e.value) and e.value.reason


def test_output_error_names_the_keyword(cli):
    # Error::Output { role } names the output's keyword, as the CLI names its flag.
    with pytest.raises(glidersim.WriteError) as e:
        glidersim.fly(BASELINE, energy=8.0, mcap=BASELINE)
    assert e.value.output == "mcap" and e.value.file == str(BASELINE)
    assert str(e.value) == cli_error(cli, "fly", BASELINE, "-e", "8", "--mcap", BASELINE).replace("--mcap", "mcap", 1)


def test_no_feasible_design(cli):
    with pytest.raises(glidersim.NoFeasibleDesign) as e:
        glidersim.optimize(BASELINE_DESIGN, population=4, generations=1, elements=6, cn_beta_min=1.0)
    assert e.value.evaluations == 8 and e.value.blocked
    assert str(e.value) == cli_error(cli, "optimize", BASELINE_DESIGN, "-p", "4", "-g", "1", "--elements", "6", "--cn-beta-min", "1")


def test_parameter_errors_of_the_command_layer_name_the_keyword():
    # Refused by the command layer's domain table, named by this function's keyword.
    with pytest.raises(glidersim.ParameterError) as e:
        glidersim.sweep(BASELINE, energy=(8.0, 9.0, 1.0), robust_percentile=10.0, robust_runs=0)
    assert e.value.parameter == "robust_runs"
    with pytest.raises(glidersim.ParameterError) as e:
        glidersim.optimize(BASELINE_DESIGN, objective="gusts", gust_runs=0)
    assert e.value.parameter == "gust_runs"
    with pytest.raises(glidersim.ParameterError) as e:
        glidersim.fly(BASELINE, log_rate=0.0, mcap="x.mcap")
    assert e.value.parameter == "log_rate"
    with pytest.raises(glidersim.ParameterError) as e:
        glidersim.design(BASELINE_DESIGN, elements=0)
    assert e.value.parameter == "elements"
