"""FMPy checks of the checked-in FMI 3.0 modelDescriptions (docs/FMI.md, FMI 3.0 modelDescription).

modelDescription/fmi3/<id>.xml is written by `cargo run --release -p fmu-build` from the same
declaration as the FMI 2.0 modelDescription/<id>.xml. Here FMPy validates each against the FMI 3.0
schema and its own model-structure rules, and each is compared with its FMI 2.0 twin: the same
variables with the same value references, types mapped, the same ModelStructure dependencies.
"""

import pathlib
from xml.etree import ElementTree

import pytest
from fmpy import read_model_description

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMI2 = ROOT / "modelDescription"
FMI3 = FMI2 / "fmi3"
IDS = sorted(p.stem for p in FMI2.glob("*.xml"))
TYPES = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}
# The value references fmu-export gives the variables FMI 3.0 needs and FMI 2.0 lacks.
TIME_VR = 1_000_000_000
EVENT_INDICATOR_VR = TIME_VR + 1


def read(version_dir: pathlib.Path, fmu_id: str):
    path = version_dir / f"{fmu_id}.xml"
    assert path.is_file(), f"{path} is missing: run `cargo run --release -p fmu-build`"
    return read_model_description(
        str(path),
        validate=True,
        validate_variable_names=True,
        validate_model_structure=True,
    )


def test_every_fmu_has_both():
    assert len(IDS) == 5, IDS  # Oscillator, BallbotPlant, BallbotPlant3D, SpeedLoops, BalanceController
    assert sorted(p.stem for p in FMI3.glob("*.xml")) == IDS


@pytest.mark.parametrize("fmu_id", IDS)
def test_valid_fmi3(fmu_id):
    md = read(FMI3, fmu_id)
    assert md.fmiVersion == "3.0"
    independent = [v for v in md.modelVariables if v.causality == "independent"]
    assert [(v.name, v.valueReference, v.type) for v in independent] == [
        ("time", TIME_VR, "Float64")
    ]


@pytest.mark.parametrize("fmu_id", IDS)
def test_same_interface_as_fmi2(fmu_id):
    md2 = read(FMI2, fmu_id)
    md3 = read(FMI3, fmu_id)
    assert md3.guid != md2.guid  # the token hashes the FMI 3.0 text

    # The capability flags, read from the XML itself: FMPy maps the FMI 3.0 names onto its FMI 2.0
    # fields only in part.
    x2 = ElementTree.parse(FMI2 / f"{fmu_id}.xml").getroot()
    x3 = ElementTree.parse(FMI3 / f"{fmu_id}.xml").getroot()
    renamed = {
        "modelIdentifier": "modelIdentifier",
        "canGetAndSetFMUstate": "canGetAndSetFMUState",
        "canSerializeFMUstate": "canSerializeFMUState",
        "providesDirectionalDerivative": "providesDirectionalDerivatives",
    }
    for iface in ("ModelExchange", "CoSimulation"):
        a, b = x2.find(iface), x3.find(iface)
        assert (a is None) == (b is None), iface
        if a is None:
            continue
        for old, new in renamed.items():
            assert b.get(new) == a.get(old), (iface, new)
        # Adjoint derivatives are computed from the directional ones, so offered with them.
        assert b.get("providesAdjointDerivatives") == a.get("providesDirectionalDerivative"), iface
        if iface == "ModelExchange":
            assert a.get("completedIntegratorStepNotNeeded") == "true"
            assert b.get("needsCompletedIntegratorStep") == "false"
        else:
            step = "canHandleVariableCommunicationStepSize"
            assert b.get(step) == a.get(step)
            assert b.get("hasEventMode") == "false"

    by_vr = {v.valueReference: v for v in md3.modelVariables}
    assert len(by_vr) == len(md3.modelVariables)
    for v2 in md2.modelVariables:
        v3 = by_vr[v2.valueReference]
        assert v3.name == v2.name
        assert v3.type == TYPES[v2.type], v2.name
        for attr in ("causality", "variability", "initial", "unit", "displayUnit", "description"):
            assert getattr(v3, attr) == getattr(v2, attr), (v2.name, attr)
        for attr in ("start", "min", "max", "nominal"):
            assert getattr(v3, attr) == getattr(v2, attr), (v2.name, attr)
        assert (v3.derivative and v3.derivative.name) == (v2.derivative and v2.derivative.name)

    added = [v for v in md3.modelVariables if v.valueReference >= TIME_VR]
    indicators = [v for v in added if v.valueReference >= EVENT_INDICATOR_VR]
    assert len(added) == 1 + md2.numberOfEventIndicators
    assert [u.variable.name for u in md3.eventIndicators] == [v.name for v in indicators]
    assert all(v.causality == "local" and v.variability == "continuous" for v in indicators)

    def structure(unknowns):
        return [
            (u.variable.name, sorted(d.name for d in (u.dependencies or [])))
            for u in unknowns
        ]

    assert structure(md3.outputs) == structure(md2.outputs)
    assert structure(md3.derivatives) == structure(md2.derivatives)
    assert structure(md3.initialUnknowns) == structure(md2.initialUnknowns)
    assert {u.name for u in md3.unitDefinitions} == {u.name for u in md2.unitDefinitions}
