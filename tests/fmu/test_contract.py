"""The FMI contract: call sequence, logging, bad input, instances in threads, FMU
state, exported symbols. The tests of the contract run on both units, the calculator
`CableRobot` and the plant `CableRobotPlant` (each described by a `Unit`); the ones
about the calculator's own behaviour run on it alone."""

import math
import re
import subprocess
import threading
from ctypes import byref, c_double, c_int, c_void_p

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Model,
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.fmi3 import FMU3Model, FMU3Slave

from conftest import FMU2, FMU3, HISTORY, LIBRARY, ROOT, vrs

ERROR = 3


class Log:
    """Collects (status, category, message) from either standard's callback."""

    def __init__(self):
        self.lines = []

    def fmi2_callbacks(self):
        from ctypes import CDLL
        from ctypes.util import find_library

        libc = CDLL(find_library("c"))

        def logger(env, name, status, category, message):
            self.lines.append((status, category.decode(), message.decode()))

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(libc.calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(libc.free)
        from fmpy.logging import addLoggerProxy

        # fmpy formats the variadic message natively before calling Python.
        addLoggerProxy(byref(callbacks))
        self._keep = (logger, callbacks)
        return callbacks

    def fmi3_callback(self, env, status, category, message):
        self.lines.append((status, category.decode(), message.decode()))

    def errors(self):
        return [m for s, _, m in self.lines if s == ERROR]

    def warnings(self):
        return [m for s, _, m in self.lines if s == 1]


class Unit:
    """What the contract tests need to know about one FMU: its files, identifier,
    the magic of its serialised state, outputs to read at each step with a check that
    a row is a healthy one, two inputs to refuse NaN and infinity in, the parameters
    of two instances that differ, the start of a run that moves, and whether a
    serialised state continues bit for bit (the plant's does not carry its warm
    starts: it continues to the cables' solver tolerance)."""

    def __init__(self, identifier, fmus, magic, out, healthy, bad_inputs, instances, moving, exact, library):
        self.identifier = identifier
        self.fmus = fmus
        self.magic = magic
        self.out = out
        self.healthy = healthy
        self.bad_inputs = bad_inputs
        self.instances = instances
        self.moving = moving
        self.exact = exact
        self.library = library


def plant_library(directory):
    return directory / "binaries" / "linux64" / "CableRobotPlant.so"


UNITS = {
    "calculator": Unit(
        "CableRobot",
        {2: FMU2, 3: FMU3},
        b"CBLSTAB\0",
        ["T1", "T2", "T3", "T4", "omega_d", "feasible"],
        lambda row: row[-1] == 1.0,
        ["z", "ax"],
        [{"m_p": 50.0}, {"m_p": 80.0, "rho": 0.3}],
        {"m_p": 60.0},
        True,
        lambda directory: LIBRARY,
    ),
    "plant": Unit(
        "CableRobotPlant",
        {2: ROOT / "target/fmu/CableRobotPlant.fmu", 3: ROOT / "target/fmu/CableRobotPlant-fmi3.fmu"},
        b"CBLPLNT\0",
        ["x", "y", "z", "T1", "T2", "T3", "T4", "omega_d"],
        lambda row: all(t > 0.0 for t in row[3:7]),
        ["L0_1", "fex"],
        [{"m_p": 50.0}, {"m_p": 80.0, "rho": 0.3}],
        {"m_p": 60.0, "start_at_rest": 0.0, "x0": 29.5, "damping": 5.0},
        False,
        plant_library,
    ),
}


@pytest.fixture(scope="module", params=list(UNITS))
def unit(request):
    """Each unit with both FMUs extracted: (Unit, {2: (dir, description), 3: ...})."""
    import shutil

    from fmpy import extract, read_model_description

    profile = UNITS[request.param]
    dirs = {}
    for version, fmu in profile.fmus.items():
        directory = extract(str(fmu))
        dirs[version] = (directory, read_model_description(directory))
    yield profile, dirs
    for directory, _ in dirs.values():
        shutil.rmtree(directory, ignore_errors=True)


LIBRARY_LOADING = threading.Lock()


def slave(unzipped, version, name="a", log=None, model_exchange=False, logging_on=False):
    directory, md = unzipped[version]
    cls = {(2, False): FMU2Slave, (2, True): FMU2Model, (3, False): FMU3Slave, (3, True): FMU3Model}[
        (version, model_exchange)
    ]
    interface = md.modelExchange if model_exchange else md.coSimulation
    # fmpy loads the library with the process's working directory changed to it and
    # back, which two threads interleave: the test of two threads could leave the
    # process in an extracted folder that the fixture then deletes.
    with LIBRARY_LOADING:
        fmu = cls(
            guid=md.guid, unzipDirectory=directory, modelIdentifier=interface.modelIdentifier, instanceName=name
        )
    log = log or Log()
    if version == 2:
        fmu.instantiate(callbacks=log.fmi2_callbacks(), loggingOn=logging_on)
    else:
        fmu.instantiate(logMessage=log.fmi3_callback, loggingOn=logging_on)
    return fmu, md, log


def initialize(fmu, version, parameters=None, md=None):
    if version == 2:
        fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in (parameters or {}).items():
        set_value(fmu, version, md, name, value)
    fmu.exitInitializationMode()


def set_value(fmu, version, md, name, value):
    """Sets a Real, Integer or Boolean variable by name."""
    [variable] = [v for v in md.modelVariables if v.name == name]
    if variable.type == "Boolean":
        fmu.setBoolean([variable.valueReference], [bool(value)])
    elif variable.type in ("Integer", "Int32"):
        (fmu.setInteger if version == 2 else fmu.setInt32)([variable.valueReference], [int(value)])
    else:
        set_real(fmu, version, [variable.valueReference], [value])


def set_real(fmu, version, refs, values):
    (fmu.setReal if version == 2 else fmu.setFloat64)(refs, values)


def get_real(fmu, version, refs):
    return (fmu.getReal if version == 2 else fmu.getFloat64)(refs)


def step(fmu, version, t, h):
    if version == 2:
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    else:
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)


OUT = ["T1", "T2", "T3", "T4", "omega_d", "feasible"]


def run_steps(fmu, version, md, start, steps, h=0.01, names=OUT):
    out = vrs(md, *names)
    rows = []
    for k in range(steps):
        t = start + k * h
        step(fmu, version, t, h)
        rows.append(get_real(fmu, version, out))
    return rows


@pytest.mark.parametrize("version", [2, 3])
def test_wrong_state_gives_error_and_reset_recovers(unit, version):
    profile, unzipped = unit
    fmu, md, log = slave(unzipped, version)
    with pytest.raises(FMICallException) as error:
        step(fmu, version, 0.0, 0.01)  # before initialisation
    assert error.value.status == ERROR
    assert any("illegal call sequence" in m for m in log.errors())
    with pytest.raises(FMICallException):
        fmu.exitInitializationMode()  # still refused: the instance is in the error state
    fmu.reset()
    initialize(fmu, version)
    rows = run_steps(fmu, version, md, 0.0, 5, names=profile.out)
    assert profile.healthy(rows[-1]), rows[-1]
    fmu.terminate()
    fmu.freeInstance()


@pytest.mark.parametrize("version", [2, 3])
def test_model_exchange_call_on_co_simulation_instance_is_refused(unit, version):
    fmu, md, log = slave(unit[1], version)
    initialize(fmu, version)
    assert raw_set_time(fmu, version, 1.0) == ERROR
    assert any("fmi%dSetTime" % version in m for m in log.errors())
    fmu.freeInstance()


@pytest.mark.parametrize("version", [2, 3])
def test_nan_input_is_an_error_naming_the_variable(unit, version):
    profile, unzipped = unit
    first, second = profile.bad_inputs
    fmu, md, log = slave(unzipped, version)
    initialize(fmu, version)
    with pytest.raises(FMICallException) as error:
        set_real(fmu, version, vrs(md, first), [math.nan])
    assert error.value.status == ERROR
    pattern = r"\b%s = NaN: must be a finite number" % first
    assert any(re.search(pattern, m) for m in log.errors()), log.lines
    with pytest.raises(FMICallException):
        set_real(fmu, version, vrs(md, second), [math.inf])  # error state until reset
    fmu.reset()
    initialize(fmu, version)
    with pytest.raises(FMICallException):
        set_real(fmu, version, vrs(md, second), [math.inf])
    assert any(f"{second} = inf" in m for m in log.errors())
    fmu.freeInstance()


@pytest.mark.parametrize("version", [2, 3])
def test_bad_parameter_is_an_error_naming_it(unit, version):
    fmu, md, log = slave(unit[1], version)
    if version == 2:
        fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    set_real(fmu, version, vrs(md, "T_min"), [-5.0])
    with pytest.raises(FMICallException):
        fmu.exitInitializationMode()
    assert any("T_min" in m for m in log.errors()), log.lines
    fmu.freeInstance()


@pytest.mark.parametrize("version", [2, 3])
def test_wrong_guid_is_refused(unit, version):
    profile, unzipped = unit
    directory, md = unzipped[version]
    cls = FMU2Slave if version == 2 else FMU3Slave
    fmu = cls(guid="{not-the-guid}", unzipDirectory=directory, modelIdentifier=profile.identifier, instanceName="x")
    log = Log()
    with pytest.raises(Exception, match="instantiate"):
        if version == 2:
            fmu.instantiate(callbacks=log.fmi2_callbacks())
        else:
            fmu.instantiate(logMessage=log.fmi3_callback)
    assert any("does not match" in m for m in log.errors())


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("logging_on", [True, False])
def test_infeasible_pose_zero_outputs_one_warning_per_entry(unzipped, version, logging_on):
    fmu, md, log = slave(unzipped, version, logging_on=logging_on)
    if version == 2:
        fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    (fmu.setInteger if version == 2 else fmu.setInt32)(vrs(md, "trajectory_source"), [0])
    fmu.exitInitializationMode()
    up = vrs(md, "fez")
    out = vrs(md, "feasible", "T1", "T2", "omega_s", "omega_d")
    t = 0.0
    seen = []
    # feasible, infeasible (cables cannot push up), still infeasible, feasible, infeasible
    for force in [0.0, 1e6, 1e6, 0.0, 1e6]:
        set_real(fmu, version, up, [force])
        step(fmu, version, t, 0.01)
        t += 0.01
        seen.append(get_real(fmu, version, out))
    assert [row[0] for row in seen] == [1.0, 0.0, 0.0, 1.0, 0.0]
    for row in seen:
        assert all(math.isfinite(v) for v in row)
        if row[0] == 0.0:
            assert row[1:] == [0.0, 0.0, 0.0, 0.0]
    warnings = [m for m in log.warnings() if "infeasib" in m]
    # Warnings follow loggingOn and the categories, like every message but errors.
    if logging_on:
        assert len(warnings) == 2, log.lines
        assert "binding" in warnings[0]
    else:
        assert warnings == [], log.lines
    fmu.freeInstance()


@pytest.mark.parametrize("version", [2, 3])
def test_two_instances_in_two_threads_equal_one_at_a_time(unit, version):
    profile, unzipped = unit
    parameters = profile.instances

    def run(p, name, results):
        fmu, md, _ = slave(unzipped, version, name=name)
        initialize(fmu, version, p, md)
        results[name] = run_steps(fmu, version, md, 0.0, 1000, names=profile.out)
        fmu.terminate()
        fmu.freeInstance()

    alone = {}
    for i, p in enumerate(parameters):
        run(p, f"i{i}", alone)
    together = {}
    threads = [threading.Thread(target=run, args=(p, f"i{i}", together)) for i, p in enumerate(parameters)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert together == alone
    assert alone["i0"] != alone["i1"]


@pytest.mark.parametrize("version", [2, 3])
def test_serialized_state_restored_in_fresh_instance_continues_identically(unit, version):
    profile, unzipped = unit
    fmu, md, _ = slave(unzipped, version, name="original")
    initialize(fmu, version, profile.moving, md)
    run_steps(fmu, version, md, 0.0, 300, names=profile.out)
    if version == 2:
        state = fmu.getFMUstate()
        data = fmu.serializeFMUstate(state)
        fmu.freeFMUstate(state)
    else:
        state = fmu.getFMUState()
        data = fmu.serializeFMUState(state)
        fmu.freeFMUState(state)
    assert bytes(data[:8]) == profile.magic
    expected = run_steps(fmu, version, md, 3.0, 300, names=profile.out)
    fmu.freeInstance()

    fresh, md, _ = slave(unzipped, version, name="restored")
    initialize(fresh, version)
    if version == 2:
        state = fresh.deSerializeFMUstate(data)
        fresh.setFMUstate(state)
        fresh.freeFMUstate(state)
    else:
        state = fresh.deserializeFMUState(data)
        fresh.setFMUState(state)
        fresh.freeFMUState(state)
    assert get_real(fresh, version, vrs(md, "m_p")) == [60.0]
    continued = run_steps(fresh, version, md, 3.0, 300, names=profile.out)
    if profile.exact:
        assert continued == expected
    else:
        # The serialised plant state holds no warm starts and no substep size: the
        # integrator restarts with a first substep of its own and the cables' Newton
        # solves cold, so the continuation is the same trajectory within the
        # integrator's error bound (tolerance = 1e-9 m per substep), not bit for bit.
        gap = np.abs(np.array(continued) - np.array(expected)) / np.maximum(1.0, np.abs(expected))
        assert gap.max() <= 1e-8, gap.max()
    assert continued[0] != continued[-1]  # it moves on
    fresh.freeInstance()


@pytest.mark.parametrize("version", [2, 3])
def test_restored_fmu_state_continues_bit_for_bit(unit, version):
    """An FMU state in memory holds everything, warm starts included: going back to
    it and stepping again repeats the same numbers exactly."""
    profile, unzipped = unit
    fmu, md, _ = slave(unzipped, version)
    initialize(fmu, version, profile.moving, md)
    run_steps(fmu, version, md, 0.0, 100, names=profile.out)
    state = fmu.getFMUstate() if version == 2 else fmu.getFMUState()
    first = run_steps(fmu, version, md, 1.0, 100, names=profile.out)
    (fmu.setFMUstate if version == 2 else fmu.setFMUState)(state)
    again = run_steps(fmu, version, md, 1.0, 100, names=profile.out)
    (fmu.freeFMUstate if version == 2 else fmu.freeFMUState)(state)
    assert again == first
    assert first[0] != first[-1]
    fmu.freeInstance()


@pytest.mark.parametrize("version", [2, 3])
def test_model_exchange_outputs_follow_time(unzipped, version):
    fmu, md, _ = slave(unzipped, version, model_exchange=True)
    initialize(fmu, version)
    fmu.enterContinuousTimeMode()
    fmu.setTime(2.5)
    [z] = get_real(fmu, version, vrs(md, "pose_z"))
    assert z == pytest.approx(10.0 - 0.1 * 2.5**2)
    fmu.terminate()
    fmu.freeInstance()


def raw_set_time(fmu, version, time):
    """Calls fmiXSetTime, which fmpy's Co-Simulation classes do not offer."""
    function = getattr(fmu.dll, "fmi%dSetTime" % version)
    function.argtypes = [c_void_p, c_double]
    function.restype = c_int
    return function(fmu.component, time)


def test_exports_exactly_the_standard_functions(unit):
    import fmpy

    profile, unzipped = unit
    library = profile.library(pathlib_of(unzipped[2][0]))
    headers = pathlib_headers(fmpy)
    declared = set()
    for header in headers:
        declared |= set(re.findall(r"FMI[23]_Export\s+\w+TYPE\s+(fmi[23]\w+)\s*;", header.read_text()))
    assert len(declared) == 44 + 75
    symbols = subprocess.run(
        ["nm", "-D", "--defined-only", str(library)], check=True, capture_output=True, text=True
    ).stdout.split()
    exported = {s for s in symbols if s.startswith(("fmi2", "fmi3"))}
    assert exported == declared
    c_abi = {s for s in symbols if s.startswith("cablestab_")}
    if profile.identifier == "CableRobot":
        assert c_abi >= {
            "cablestab_robot_new",
            "cablestab_solve",
            "cablestab_last_error",
            "cablestab_robot_free",
        }
    else:
        assert c_abi == set()  # the C API is the calculator's


def pathlib_of(directory):
    import pathlib

    return pathlib.Path(directory)


def pathlib_headers(fmpy):
    import pathlib

    code = pathlib.Path(fmpy.__file__).parent / "c-code"
    return [code / "fmi2Functions.h", code / "fmi3Functions.h"]


def test_value_references_of_the_native_bench_harness(unzipped):
    # tests/c_abi/bench_step.c addresses variables by value reference.
    _, md = unzipped[2]
    assert vrs(md, "trajectory_source") == [27]
    assert vrs(md, "x", "fez") == [35, 46]
    assert vrs(md, "cable_stiffness") == [47]
    outputs = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    assert outputs == list(range(48, 98))


def test_declared_dependencies_are_the_true_ones(unzipped):
    """Perturbing an input changes exactly the outputs that declare it (in the
    inputs mode; continuous outputs are checked both ways)."""
    fmu, md, _ = slave(unzipped, 2)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setInteger(vrs(md, "trajectory_source"), [0])
    fmu.exitInitializationMode()
    inputs = [v for v in md.modelVariables if v.causality == "input"]
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    declared = {u.variable.name: {d.name for d in (u.dependencies or [])} for u in md.outputs}
    out_refs = [v.valueReference for v in outputs]
    base = fmu.getReal(out_refs)
    for variable in inputs:
        [value] = fmu.getReal([variable.valueReference])
        fmu.setReal([variable.valueReference], [value + 0.5])
        # Beyond round-off: warm starts move the last bits of the catenary solution.
        changed = {
            o.name
            for o, a, b in zip(outputs, base, fmu.getReal(out_refs))
            if o.name not in HISTORY and abs(a - b) > 1e-10 * max(1, abs(a))
        }
        fmu.setReal([variable.valueReference], [value])
        pose_only = [k for k, o in enumerate(outputs) if o.name not in HISTORY]
        restored = fmu.getReal(out_refs)
        assert [restored[k] for k in pose_only] == pytest.approx([base[k] for k in pose_only], rel=1e-10)
        undeclared = {name for name in changed if variable.name not in declared[name]}
        assert not undeclared, f"{variable.name} changes {undeclared} without declaring it"
        for name in ["T1", "T2", "T3", "T4", "omega_d"]:
            assert (name in changed) == (variable.name in declared[name]), (variable.name, name)
    fmu.freeInstance()


@pytest.mark.parametrize("name", list(UNITS))
def test_fmi3_model_structure_lists_what_the_standard_asks(name):
    """FMI 3.0 section 2.4.8: every output (initial calculated) is an <InitialUnknown>,
    and an event indicator is not: the plant's indicators are local variables, listed
    only as <EventIndicator>s. Read from the XML itself, not through an importer."""
    import xml.etree.ElementTree as ET
    import zipfile

    with zipfile.ZipFile(UNITS[name].fmus[3]) as fmu:
        root = ET.fromstring(fmu.read("modelDescription.xml"))
    variables = {int(v.get("valueReference")): v for v in root.find("ModelVariables")}
    structure = root.find("ModelStructure")
    listed = lambda tag: [int(e.get("valueReference")) for e in structure.findall(tag)]
    outputs = sorted(vr for vr, v in variables.items() if v.get("causality") == "output")
    indicators = listed("EventIndicator")
    assert sorted(listed("Output")) == outputs
    assert sorted(listed("InitialUnknown")) == outputs
    assert not set(indicators) & set(listed("InitialUnknown"))
    assert all(variables[vr].get("causality") == "local" for vr in indicators)
    assert len(indicators) == (4 if name == "plant" else 0)
