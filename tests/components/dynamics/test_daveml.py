"""DAVE-ML 2.0 reader (components.dynamics.daveml) on the NASA check-case models
(../shared/reference/sim/models_daveml, SOURCES.md there: NASA TM-2015-218675's F-16, brick, cannonball)."""
import pytest

from components.dynamics.daveml import DaveMLError, read_daveml

from tests.conftest import reference


def _model(name):
    return read_daveml(reference("sim", "models_daveml", f"{name}.dml"))


def test_f16_aerodynamic_static_shots():
    """All 16 staticShot checks of F16_aero.dml, each with its six coefficients (cx, cy, cz, cl, cm, cn)
    and the reference lengths, within 1e-6 (issue 16): measured largest error 8e-12."""
    model = _model("F16_aero")
    results = model.check_cases()
    assert len(model.checks) == 16
    coefficients = [r for r in results if r.signal.startswith("aeroBody")]
    assert len(coefficients) == 16 * 6
    assert max(abs(r.computed - r.expected) for r in coefficients) < 1e-6
    assert all(r.ok for r in results)


def test_f16_propulsion_static_shots():
    """All 9 staticShot checks of F16_prop.dml within the file's own tolerances."""
    model = _model("F16_prop")
    results = model.check_cases()
    assert len(model.checks) == 9
    failed = [(r.case, r.signal, r.expected, r.computed) for r in results if not r.ok]
    assert not failed


def test_model_graph_and_limits():
    """The brick's airspeed input is held to its declared minimum (0.5 ft/s), so its rate normalisation
    stays finite at rest, and the clamp is reported; constants come from initialValue."""
    model = _model("brick_aero")
    warnings = []
    values = model.evaluate({"trueAirspeed": 0.0, "bodyAngularRate_Roll": 0.1, "bodyAngularRate_Pitch": 0.0,
                             "bodyAngularRate_Yaw": 0.0}, warnings)
    assert values["VRW"] == 0.5 and any("minimum" in w for w in warnings)
    assert values["PBO2V"] == pytest.approx(0.1 * 0.33333 / (2 * 0.5))


def test_bad_files_are_refused(tmp_path):
    """A file that does not parse, and a calculation naming an undefined variable: errors naming the
    file and the variable."""
    broken = tmp_path / "broken.dml"
    broken.write_text("<DAVEfunc><variableDef")
    with pytest.raises(DaveMLError, match="broken.dml"):
        read_daveml(broken)
    undefined = tmp_path / "undefined.dml"
    undefined.write_text('<DAVEfunc xmlns="http://daveml.org/2010/DAVEML"><variableDef name="y" varID="y" units="nd">'
                         '<calculation><math xmlns="http://www.w3.org/1998/Math/MathML"><apply><plus/><ci>x</ci>'
                         '<cn>1</cn></apply></math></calculation></variableDef></DAVEfunc>')
    with pytest.raises(DaveMLError, match="'y' uses undefined variable"):
        read_daveml(undefined)


def test_a_long_run_reports_each_clamp_once():
    """The limit log keeps one entry per variable and limit, with the count and the farthest value, so a
    run that sits outside a model's range for many steps says so once."""
    from components.dynamics.daveml import LimitLog

    model, log = _model("brick_aero"), LimitLog()
    for speed in (0.0, 0.1, 0.2):
        model.evaluate({"trueAirspeed": speed, "bodyAngularRate_Roll": 0.0, "bodyAngularRate_Pitch": 0.0,
                        "bodyAngularRate_Yaw": 0.0}, log)
    assert log.messages() == ["trueAirspeed below its minimum 0.5 (farthest 0): clamped 3 times"]


_SMALL = """<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
 <variableDef name="x" varID="x" units="nd"><isInput/></variableDef>
 <variableDef name="b" varID="b" units="nd" initialValue="1.5"/>
 <variableDef name="y" varID="y" units="nd"><calculation><math xmlns="http://www.w3.org/1998/Math/MathML">
  <piecewise><piece><apply><minus/><ci>x</ci></apply><apply><lt/><ci>x</ci><cn>0</cn></apply></piece>
  <otherwise><apply><power/><ci>x</ci><cn>2</cn></apply></otherwise></piecewise></math></calculation></variableDef>
 <variableDef name="z" varID="z" units="nd"><calculation><math xmlns="http://www.w3.org/1998/Math/MathML">
  <apply><max/><ci>x</ci><cn>1</cn><apply><divide/><ci>y</ci><cn>4</cn></apply></apply></math></calculation>
 </variableDef>
 <variableDef name="t" varID="t" units="nd"/>
 <variableDef name="s" varID="s" units="nd"/>
 <breakpointDef bpID="X"><bpVals>0, 1, 2</bpVals></breakpointDef>
 <breakpointDef bpID="A"><bpVals>0, 1</bpVals></breakpointDef>
 <function name="t_of_x"><independentVarRef varID="x" extrapolate="max"/><dependentVarRef varID="t"/>
  <functionDefn><griddedTableDef><breakpointRefs><bpRef bpID="X"/></breakpointRefs>
  <dataTable>0, 10, 30</dataTable></griddedTableDef></functionDefn></function>
 <function name="s_of_xb"><independentVarRef varID="x" min="0" max="1"/><independentVarRef varID="b"/>
  <dependentVarRef varID="s"/>
  <functionDefn><griddedTableDef><breakpointRefs><bpRef bpID="A"/><bpRef bpID="X"/></breakpointRefs>
  <dataTable>0, 1, 2, 10, 11, 12</dataTable></griddedTableDef></functionDefn></function>
</DAVEfunc>"""


@pytest.mark.parametrize("x, y, z, t, s", [
    (-1.0, 1.0, 1.0, 0.0, 1.5),       # t and s clamp x to 0
    (0.5, 0.25, 1.0, 5.0, 6.5),       # s: half-way in both axes, C order (b fastest)
    (3.0, 9.0, 3.0, 50.0, 11.5),      # t extrapolates past its last breakpoint; s clamps x to 1
])
def test_compiled_calculations_by_hand(tmp_path, x, y, z, t, s):
    """The calculations compiled from MathML and the written-out tables, against values worked by hand:
    piecewise, power, n-ary max, divide; 1-D linear extrapolation on the "max" side and clamping on the
    other; a 2-D table in C order (the last breakpoint set varying fastest, S-119 sec. 5.4)."""
    path = tmp_path / "small.dml"
    path.write_text(_SMALL)
    log = []
    values = read_daveml(path).evaluate({"x": x}, log)
    assert [values[k] for k in "yzts"] == pytest.approx([y, z, t, s], abs=1e-12)
    assert bool(log) == (x < 0 or x > 1)


def test_unsupported_mathml_is_refused_when_read(tmp_path):
    """An operator the compiler does not know is an error at read time naming the variable, not a
    failure part-way through a simulation."""
    path = tmp_path / "quotient.dml"
    path.write_text('<DAVEfunc xmlns="http://daveml.org/2010/DAVEML"><variableDef name="x" varID="x" units="nd">'
                    '<isInput/></variableDef><variableDef name="y" varID="y" units="nd"><calculation>'
                    '<math xmlns="http://www.w3.org/1998/Math/MathML"><apply><quotient/><ci>x</ci><cn>2</cn>'
                    '</apply></math></calculation></variableDef></DAVEfunc>')
    with pytest.raises(DaveMLError, match="'y': MathML operator 'quotient'"):
        read_daveml(path)


_UNGRIDDED = """<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
 <variableDef name="x" varID="x" units="nd"><isInput/></variableDef>
 <variableDef name="y" varID="y" units="nd"><isInput/></variableDef>
 <variableDef name="plane" varID="plane" units="nd"/>
 <variableDef name="line" varID="line" units="nd"/>
 <ungriddedTableDef utID="shared">
  <dataPoint>0 0 1</dataPoint><dataPoint>2 0 5</dataPoint><dataPoint>0 2 7</dataPoint>
  <dataPoint>2 2 11</dataPoint><dataPoint>0.5 1.5 6.5</dataPoint>
 </ungriddedTableDef>
 <function name="plane_of_xy"><independentVarRef varID="x" extrapolate="both"/>
  <independentVarRef varID="y" extrapolate="both"/><dependentVarRef varID="plane"/>
  <functionDefn><ungriddedTableRef utID="shared"/></functionDefn></function>
 <function name="line_of_x"><independentVarRef varID="x"/><dependentVarRef varID="line"/>
  <functionDefn><ungriddedTableDef><dataPoint>1 10</dataPoint><dataPoint>0 0</dataPoint><dataPoint>3 20</dataPoint>
  </ungriddedTableDef></functionDefn></function>
</DAVEfunc>"""


def test_ungridded_tables(tmp_path):
    """S-119 ungridded tables: scattered samples of the plane 1 + 2x + 3y are reproduced exactly inside
    their hull (linear interpolation on a triangulation is exact for a plane); outside it, the nearest
    point's value, logged. A 1-D table (points given out of order) is piecewise linear and clamped to
    its points' range. The compiled simulation path refuses such a model, so it flies in Python."""
    path = tmp_path / "ungridded.dml"
    path.write_text(_UNGRIDDED)
    model = read_daveml(path)
    log = []
    values = model.evaluate({"x": 1.2, "y": 0.7}, log)
    assert values["plane"] == pytest.approx(1 + 2 * 1.2 + 3 * 0.7, abs=1e-12)
    assert values["line"] == pytest.approx(10 + 5 * 0.2, abs=1e-12) and not log
    values = model.evaluate({"x": 4.0, "y": 3.0}, log)
    assert values["plane"] == 11.0 and values["line"] == 20.0
    assert any("outside the table's points" in m for m in log) and any("above the table range" in m for m in log)
    with pytest.raises(DaveMLError, match="ungridded table"):
        from components.dynamics.daveml import array_program_source

        array_program_source(model)
