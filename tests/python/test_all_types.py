"""Every FMI type through the harness, on AllTypes: a test FMU shaped like the Reference FMUs'
Feedthrough, written in C for these tests (tests/c-fmu/alltypes.c) and built with gcc, FMI 3.0 and FMI 2.0.

- The harness and fmpy give the same values, column by column, and the same last time: fmpy's
  simulate_fmu for the types its recorder keeps, fmpy's FMU classes stepped by hand for String and
  Binary (which simulate_fmu does not record).
- The FMU asks to end the simulation (terminate_at): both end there, the harness with exit 0, a
  notice naming the instance and the time, and the last row kept.
- A NaN output stops the run naming the producer, unless --allow-non-finite.
- AllTypes coupled to our Gain through LinearTransformations (Int32 -> Float64 -> Int16), and to a
  second AllTypes by a whole array, an array element and an exact Int64, checked row by row against
  the Jacobi relations computed here.
- The CSV read back by pandas with the right dtype per column.
"""
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from conftest import build_c_fmu, fmu_path, harness

STOP, STEP = 1.0, 0.1
TICKS = round(STOP / STEP)
# A few ulp of the largest value (about 10) of a Float64, and of a Float32 (whose sum in + (float)t
# rounds in float32: a time one Float64 ulp apart may round one Float32 ulp apart).
FLOAT_ULPS = 8 * np.finfo(np.float64).eps * 10
FLOAT32_ULPS = 2 * np.finfo(np.float32).eps * 10


@pytest.fixture(scope="session")
def alltypes(tmp_path_factory):
    """Build AllTypes.fmu for FMI 2.0 and 3.0: {2: path, 3: path}."""
    built = {}
    for version in (2, 3):
        fmu = build_c_fmu("alltypes", "AllTypes", version, tmp_path_factory.mktemp(f"alltypes{version}"))
        assert validate_fmu(str(fmu)) == [], f"fmpy finds the FMI {version}.0 test FMU invalid"
        built[version] = fmu
    return built


# The outputs of each version and how each reads back from the harness's CSV.
OUTPUTS = {
    3: {"Float32_output": "float32", "Float64_output": "float", "Int8_output": "int", "UInt8_output": "int", "Int16_output": "int",
        "UInt16_output": "int", "Int32_output": "int", "UInt32_output": "int", "Int64_output": "int", "UInt64_output": "int",
        "Boolean_output": "bool", "String_output": "str", "Binary_output": "bytes", "Enumeration_output": "int"},
    2: {"Real_output": "float", "Integer_output": "int", "Boolean_output": "bool", "String_output": "str", "Enumeration_output": "int"},
}


def parse(text, kind):
    """A CSV field of the harness as the Python value of its kind (integers exact)."""
    if kind == "float32":
        return np.float32(float(text))
    if kind == "float":
        return float(text)
    if kind == "int":
        return int(text)
    if kind == "bool":
        assert text in ("0", "1"), f"a Boolean is written 0 or 1, not {text!r}"
        return text == "1"
    if kind == "bytes":
        assert text.startswith("0x"), text
        return bytes.fromhex(text[2:])
    return text


def read_fields(path):
    """The harness CSV as {column: [field text]} (csv module: RFC 4180 quoting)."""
    import csv
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: [r[i] for r in rows[1:]] for i, name in enumerate(rows[0])}


def run(fmu, tmp_path, *args):
    out = tmp_path / "out.csv"
    result = harness("run", fmu, "--stop-time", STOP, "--step-size", STEP, "--output", out, "--quiet", *args)
    return result, out


def by_hand(fmu, version, names, start_values=None):
    """Step the FMU with fmpy's FMU classes, reading `names` (any type) at every point: the rows
    [(time, {name: value})]. Stops where the FMU asks to, as fmpy's simulate_fmu does."""
    md = read_model_description(str(fmu))
    vr = {v.name: v for v in md.modelVariables}
    unzipped = extract(str(fmu))
    cls = FMU3Slave if version == 3 else FMU2Slave
    token = md.instantiationToken if version == 3 else md.guid
    f = cls(guid=token, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="AllTypes")
    f.instantiate()
    for name, value in (start_values or {}).items():
        (f.setFloat64 if version == 3 else f.setReal)([vr[name].valueReference], [value])
    if version == 3:
        f.enterInitializationMode(startTime=0.0)
    else:
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
    f.exitInitializationMode()

    def get(name):
        v = vr[name]
        ref = [v.valueReference]
        if v.type == "String":
            s = f.getString(ref)[0]
            return s.decode() if isinstance(s, bytes) else s
        if v.type == "Binary":
            return bytes(f.getBinary(ref)[0])
        if version == 2:
            return {"Real": f.getReal, "Integer": f.getInteger, "Enumeration": f.getInteger, "Boolean": f.getBoolean}[v.type](ref)[0]
        getter = "getInt64" if v.type == "Enumeration" else f"get{v.type}"
        return getattr(f, getter)(ref)[0]

    rows = [(0.0, {n: get(n) for n in names})]
    for k in range(TICKS):
        t = k * STEP
        if version == 3:
            _, terminate, _, _ = f.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
        else:
            try:
                f.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
                terminate = False
            except Exception:
                terminate = f.getBooleanStatus(3)  # fmi2Terminated, after fmi2Discard
                if not terminate:
                    raise
        rows.append(((k + 1) * STEP, {n: get(n) for n in names}))
        if terminate:
            break
    f.terminate()
    f.freeInstance()
    return rows


def assert_same_as_fmpy(fields, fmu, version, start_values=None):
    """Every output column of the harness equals fmpy's, exactly, on the same times."""
    outputs = OUTPUTS[version]
    recorded = [n for n, kind in outputs.items() if kind not in ("str", "bytes")] + (["y"] if version == 3 else [])
    ref = simulate_fmu(str(fmu), stop_time=STOP, output_interval=STEP, output=recorded, start_values=start_values or {})
    times = [float(t) for t in fields["time"]]
    assert len(times) == len(ref), f"harness has {len(times)} rows, fmpy {len(ref)}"
    np.testing.assert_allclose(times, ref["time"], rtol=0, atol=1e-12)
    for name in recorded:
        if name == "y":
            for i in range(3):
                ours = [float(x) for x in fields[f"y[{i + 1}]"]]
                np.testing.assert_allclose(ours, ref["y"][:, i], rtol=0, atol=FLOAT_ULPS, err_msg=f"y[{i + 1}]")
            continue
        ours = [parse(x, outputs[name]) for x in fields[name]]
        theirs = [x.item() if hasattr(x, "item") and outputs[name] != "float32" else x for x in ref[name]]
        if outputs[name] in ("float", "float32"):
            # Floats carry the time (y = u + t): fmpy and the harness compute the communication
            # points differently (k·h here), which may differ in the last bit of t; so a few ulp.
            ulps = FLOAT32_ULPS if outputs[name] == "float32" else FLOAT_ULPS
            np.testing.assert_allclose(np.array(ours, dtype=float), np.array(theirs, dtype=float), rtol=0, atol=ulps, err_msg=name)
        else:
            assert ours == theirs, f"{name}: harness {ours} fmpy {theirs}"
    texts = [n for n, kind in outputs.items() if kind in ("str", "bytes")]
    hand = by_hand(fmu, version, texts, start_values)
    assert len(hand) == len(times)
    for name in texts:
        ours = [parse(x, outputs[name]) for x in fields[name]]
        assert ours == [row[name] for _, row in hand], name


@pytest.mark.parametrize("version", [3, 2])
def test_every_output_equals_fmpys(alltypes, version, tmp_path):
    result, out = run(alltypes[version], tmp_path)
    assert result.returncode == 0, result.stderr
    fields = read_fields(out)
    assert_same_as_fmpy(fields, alltypes[version], version)
    # The values move as the model says (not only equal between two tools).
    assert fields["String_output"][3] == 'a,"b" 3'
    assert fields["Enumeration_output"][:4] == ["2", "3", "1", "2"]
    if version == 3:
        # Every digit of the 64-bit integers: 2^53 + 1 + k, UInt64 max - k.
        assert [int(x) for x in fields["Int64_output"][:3]] == [2**53 + 1, 2**53 + 2, 2**53 + 3]
        assert int(fields["UInt64_output"][2]) == 2**64 - 1 - 2
        assert fields["Binary_output"][2] == "0x0aff02"


@pytest.mark.parametrize("version", [3, 2])
def test_a_requested_end_keeps_the_last_row_and_exits_0(alltypes, version, tmp_path):
    result, out = run(alltypes[version], tmp_path, "--set", "AllTypes.terminate_at=0.5")
    assert result.returncode == 0, result.stderr
    assert 'instance "AllTypes" asked to end the simulation at t = 0.5 s' in result.stderr, result.stderr
    fields = read_fields(out)
    assert float(fields["time"][-1]) == pytest.approx(0.5, abs=1e-12)
    assert_same_as_fmpy(fields, alltypes[version], version, {"terminate_at": 0.5})


@pytest.mark.parametrize("version", [3, 2])
def test_nan_stops_the_run_naming_the_producer(alltypes, version, tmp_path):
    output = "Float64_output" if version == 3 else "Real_output"
    result, out = run(alltypes[version], tmp_path, "--set", "AllTypes.nan_at=0.3")
    assert result.returncode != 0
    assert f'instance "AllTypes": output {output} is NaN at t = 0.3' in result.stderr, result.stderr
    fields = read_fields(out)  # the rows before are kept
    assert len(fields["time"]) == 3
    result, out = run(alltypes[version], tmp_path, "--set", "AllTypes.nan_at=0.3", "--allow-non-finite")
    assert result.returncode == 0, result.stderr
    column = pd.read_csv(out)[output]
    assert column[:3].notna().all() and column[3:].isna().all()


def test_sets_and_a_scenario_reach_every_type(alltypes, tmp_path):
    fmu = alltypes[3]
    scenario = tmp_path / "s.json"
    scenario.write_text('{"defaults": {"model": "AllTypes"}, "events": ['
                        '{"time": 0.5, "variable": "String_input", "action": "override", "value": "late"},'
                        '{"time": 0.5, "variable": "Int64_input", "action": "override", "value": 9007199254740995},'
                        '{"time": 0.3, "variable": "UInt8_input", "action": "bias", "value": 1},'
                        '{"time": 0.2, "variable": "u[2]", "action": "override", "value": 10}]}')
    sets = ["AllTypes.Int8_input=-128", "AllTypes.Binary_input=0x0102", "AllTypes.Enumeration_input=fast", "AllTypes.Boolean_input=false",
            "AllTypes.String_input=x y", "AllTypes.UInt32_input=4294967290"]
    result, out = run(fmu, tmp_path, "--scenario", scenario, *[a for s in sets for a in ("--set", s)])
    assert result.returncode == 0, result.stderr
    f = read_fields(out)
    k = 2  # the row at t = 0.2
    assert int(f["Int8_output"][k]) == -128 + k
    assert f["Binary_output"][k] == "0x010202"
    assert f["Enumeration_output"][k] == str((3 - 1 + k) % 3 + 1)
    assert f["Boolean_output"][:2] == ["0", "1"]
    assert f["UInt32_output"][k] == str(4294967290 + k)
    assert f["String_output"][4] == "x y 4" and f["String_output"][6] == "late 6"
    # The override acts from its tick on: the step from 0.5 is the first to see it.
    assert int(f["Int64_output"][5]) == 2**53 + 1 + 5 and int(f["Int64_output"][6]) == 9007199254740995 + 6
    assert int(f["UInt8_output"][4]) == 250 + 1 + 4
    assert float(f["y[2]"][3]) == pytest.approx(2 * 10 + 0.3) and float(f["y[1]"][3]) == pytest.approx(1 + 0.3)
    for bad, message in [("AllTypes.UInt8_input=256", "256 is outside the UInt8 range 0..=255"),
                         ("AllTypes.Enumeration_input=warp", "\"warp\" is not an item of Mode (1 off, 2 slow, 3 fast)"),
                         ("AllTypes.Binary_input=0x0", "is not hexadecimal bytes")]:
        result, _ = run(fmu, tmp_path, "--set", bad)
        assert result.returncode != 0 and message in result.stderr, result.stderr


def test_observing_elements_and_array_inputs(alltypes, tmp_path):
    result, out = run(alltypes[3], tmp_path, "--observe", "AllTypes.y[2],AllTypes.u,AllTypes.Int64_input")
    assert result.returncode == 0, result.stderr
    f = read_fields(out)
    assert list(f) == ["time", "y[2]", "u[1]", "u[2]", "u[3]", "Int64_input"], "a single FMU's columns are bare"
    assert f["u[3]"][0] == "3.0" and f["Int64_input"][0] == str(2**53 + 1)
    result, _ = run(alltypes[3], tmp_path, "--observe", "AllTypes.y[4]")
    assert result.returncode != 0 and "y[4]: y has indices [1..=3]" in result.stderr, result.stderr


COUPLED = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
  version="1.0" name="coupled">
  <ssd:System name="coupled">
    <ssd:Elements>
      <ssd:Component name="a1" source="AllTypes.fmu"/>
      <ssd:Component name="a2" source="AllTypes.fmu"/>
      <ssd:Component name="gain" source="Gain.fmu">
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
          <ssv:Parameter name="k"><ssv:Real value="3"/></ssv:Parameter>
        </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a1" startConnector="Int32_output" endElement="gain" endConnector="u">TRANSFORM1</ssd:Connection>
      <ssd:Connection startElement="gain" startConnector="y" endElement="a1" endConnector="Int16_input">TRANSFORM2</ssd:Connection>
      <ssd:Connection startElement="a1" startConnector="y" endElement="a2" endConnector="u"/>
      <ssd:Connection startElement="a1" startConnector="y[3]" endElement="a2" endConnector="Float64_input"/>
      <ssd:Connection startElement="a1" startConnector="Int64_output" endElement="a2" endConnector="Int64_input"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
"""


def coupled_system(alltypes, directory, transform1, transform2):
    for name, path in [("AllTypes.fmu", alltypes[3]), ("Gain.fmu", fmu_path("fmi3", "Gain"))]:
        (directory / name).write_bytes(Path(path).read_bytes())
    ssd = directory / "coupled.ssd"
    ssd.write_text(COUPLED.replace("TRANSFORM1", transform1).replace("TRANSFORM2", transform2))
    return ssd


def test_coupled_to_gain_through_linear_transformations(alltypes, tmp_path):
    ssd = coupled_system(alltypes, tmp_path, '<ssc:LinearTransformation factor="0.5" offset="1"/>', '<ssc:LinearTransformation factor="10"/>')
    observe = ["a1.Int32_output", "gain.u", "gain.y", "a1.Int16_input", "a1.Int16_output", "a1.y", "a2.u", "a2.y", "a2.Float64_input",
               "a1.Int64_output", "a2.Int64_input"]
    out = tmp_path / "out.csv"
    result = harness("run", ssd, "--step-size", STEP, "--observe", ",".join(observe), "--output", out, "--quiet")
    assert result.returncode == 0, result.stderr
    f = read_fields(out)
    col = lambda name, kind=float: [kind(x) for x in f[name]]
    int32, u, y, i16_in, i16_out = col("a1.Int32_output", int), col("gain.u"), col("gain.y"), col("a1.Int16_input", int), col("a1.Int16_output", int)
    assert len(int32) == TICKS + 1
    for k in range(TICKS + 1):
        t = k * STEP
        assert int32[k] == -7 + k
        assert u[k] == 0.5 * int32[k] + 1  # Int32 -> Float64 through the transformation
        assert i16_in[k] == round(10 * y[k])  # Float64 -> Int16: scaled, rounded
        # Jacobi: a step reads the inputs of the step's start (row 0: initialization settled them).
        given = k - 1 if k else 0
        assert y[k] == 3 * u[given]
        assert i16_out[k] == 2 * i16_in[given] + k
        for i in range(3):
            a1y, a2u, a2y = col(f"a1.y[{i + 1}]"), col(f"a2.u[{i + 1}]"), col(f"a2.y[{i + 1}]")
            assert a2u[k] == a1y[k]  # the whole array, element by element
            assert a2y[k] == pytest.approx((i + 1) * a2u[given] + t, abs=1e-12)
        assert col("a2.Float64_input")[k] == col("a1.y[3]")[k]  # one element to a scalar
        assert col("a2.Int64_input", int)[k] == col("a1.Int64_output", int)[k] == 2**53 + 1 + k  # exact
    # Without the transformation the different types are refused, naming the connection.
    bare = coupled_system(alltypes, tmp_path, "", "")
    result = harness("run", bare, "--step-size", STEP, "--quiet")
    assert result.returncode != 0
    assert "a1.Int32_output is Int32, gain.u is Float64; numbers of different types connect only through an explicit LinearTransformation" \
        in result.stderr, result.stderr


def test_pandas_reads_each_column_with_its_type(alltypes, tmp_path):
    """Booleans are written 0/1 (the fmi-cross-check rules; CSV compare tools and fmpy read them),
    so pandas reads them as integers that convert to bool; strings are quoted (RFC 4180), so
    commas and quotes inside survive; binaries are 0x-prefixed hex, so no reader takes them for
    numbers; 64-bit integers keep every digit (UInt64 beyond Int64 reads as uint64)."""
    for version in (3, 2):
        result, out = run(alltypes[version], tmp_path)
        assert result.returncode == 0, result.stderr
        frame = pd.read_csv(out)
        for name, kind in OUTPUTS[version].items():
            column = frame[name]
            if kind in ("float", "float32"):
                assert column.dtype == np.float64, name
            elif kind == "int":
                assert pd.api.types.is_integer_dtype(column.dtype), f"{name}: {column.dtype}"
            elif kind == "bool":
                assert pd.api.types.is_integer_dtype(column.dtype) and set(column) <= {0, 1}, name
                assert column.astype(bool).tolist()[:2] == [True, False]
            else:
                assert pd.api.types.is_string_dtype(column.dtype), f"{name}: {column.dtype}"
        assert frame["String_output"][0] == 'a,"b" 0'
        if version == 3:
            assert frame["UInt64_output"].dtype == np.uint64 and int(frame["UInt64_output"][0]) == 2**64 - 1
            assert int(frame["Int64_output"][0]) == 2**53 + 1
            assert frame["Binary_output"][1] == "0x0aff01"
            assert frame["y[3]"].dtype == np.float64
