"""fmpy simulations of both FMUs, Co-Simulation and Model Exchange, against the CLI."""

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import FMU2, FMU3, INPUTS, SHARED, assert_matches_cli, close, spiral, spiral_signals

OUTPUTS = INPUTS + SHARED + ["pose_x", "pose_y", "pose_z"]
CASES = [(fmu, kind) for fmu in (FMU2, FMU3) for kind in ("CoSimulation", "ModelExchange")]


@pytest.mark.parametrize("fmu", [FMU2, FMU3], ids=["fmi2", "fmi3"])
def test_validate(fmu):
    assert validate_fmu(str(fmu)) == []


@pytest.mark.parametrize("fmu,kind", CASES, ids=[f"{f.stem}-{k}" for f, k in CASES])
@pytest.mark.parametrize("model,code", [("catenary", 2), ("straight", 1)])
def test_spiral_as_inputs_matches_cli(fmu, kind, model, code):
    result = simulate_fmu(
        str(fmu),
        fmi_type=kind,
        stop_time=10.0,
        output_interval=0.01,
        input=spiral_signals(),
        start_values={"trajectory_source": 0, "cable_model": code},
        output=OUTPUTS,
    )
    assert len(result) == 1001
    assert np.all(result["feasible"] == 1)
    assert_matches_cli(result, model)


@pytest.mark.parametrize("fmu,kind", CASES, ids=[f"{f.stem}-{k}" for f, k in CASES])
def test_built_in_spiral_matches_cli(fmu, kind):
    # A bare simulation: default parameters (built-in spiral, catenary), no inputs.
    result = simulate_fmu(str(fmu), fmi_type=kind, output=OUTPUTS)
    assert result["time"][-1] == pytest.approx(10.0)
    pose = spiral(result["time"])
    for axis in "xyz":
        assert np.allclose(result[f"pose_{axis}"], pose[axis], rtol=1e-12, atol=1e-12)
    rows = [{"t": t, **{name: pose[name][k] for name in INPUTS}} for k, t in enumerate(result["time"])]
    assert_matches_cli(result, "catenary", inputs_from=rows)


def test_velocity_influence_off_gives_omega_s():
    result = simulate_fmu(str(FMU2), start_values={"velocity_influence": False}, output=["omega_s", "omega_d", "f_v"])
    assert np.all(result["f_v"] == 1.0)
    assert np.array_equal(result["omega_d"], result["omega_s"])


def test_start_values_give_meaningful_outputs():
    # Outputs right after initialisation are the paper's pose at t = 0 (straight: SPEC 9).
    result = simulate_fmu(str(FMU3), stop_time=0.01, start_values={"cable_model": 1}, output=["T1", "T2", "T3", "T4"])
    expected = [849.2521, 442.2346, 270.6154, 423.5681]
    for name, value in zip(["T1", "T2", "T3", "T4"], expected):
        assert close(result[name][0], value, relative=1e-6)


@pytest.mark.parametrize("fmu", [FMU2, FMU3], ids=["fmi2", "fmi3"])
def test_documentation_lists_every_variable(fmu):
    import zipfile

    from fmpy import read_model_description

    with zipfile.ZipFile(fmu) as archive:
        html = archive.read("documentation/index.html").decode()
        if fmu == FMU2:
            assert archive.read("documentation/_main.html").decode() == html
    for variable in read_model_description(str(fmu)).modelVariables:
        assert f"<code>{variable.name}</code>" in html


@pytest.mark.parametrize("fmu,attribute", [(FMU2, "guid"), (FMU3, "instantiationToken")], ids=["fmi2", "fmi3"])
def test_token_is_the_hash_of_the_description(fmu, attribute):
    """GUID / instantiationToken = 128-bit FNV-1a of modelDescription.xml written
    with an empty token (fmu/src/description.rs)."""
    import re
    import zipfile

    with zipfile.ZipFile(fmu) as archive:
        xml = archive.read("modelDescription.xml").decode()
    token = re.search(f'{attribute}="([^"]*)"', xml).group(1)
    blank = xml.replace(f'{attribute}="{token}"', f'{attribute}=""', 1)
    h = 0x6C62272E07BB014262B821756295C58D
    for byte in blank.encode():
        h = ((h ^ byte) * 0x0000000001000000000000000000013B) % (1 << 128)
    digits = f"{h:032x}"
    assert token == "{%s-%s-%s-%s-%s}" % (digits[:8], digits[8:12], digits[12:16], digits[16:20], digits[20:])
