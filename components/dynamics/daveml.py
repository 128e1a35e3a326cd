"""DAVE-ML 2.0 (AIAA S-119) model files: variables, MathML calculations, gridded and ungridded tables,
check cases.

A DAVEfunc file declares variables (`variableDef`: a constant `initialValue`, a model input, or a
`calculation` in content MathML), breakpoint sets (`breakpointDef`), gridded tables
(`griddedTableDef`: data in C order, the last breakpoint changing fastest), scattered-point tables
(`ungriddedTableDef`, see UngriddedTable) and functions that look a
dependent variable up in a table from independent variables (`function`, with each independent
variable's `min`, `max` and `extrapolate`). The model is evaluated as a graph: every variable is
computed once its dependencies are, in an order fixed when the file is read (a cycle or a reference to
an undefined variable is an error naming the variable). That order is compiled, when the file is read,
into one generated Python function (each variable a local, each table look-up written out), so an
evaluation costs about 20 us for the F-16's aerodynamics instead of interpreting the XML tree.

Interpolation is multilinear (S-119's default). `extrapolate="neither"` (and an absent attribute)
clamps the independent variable to [min, max] and records a warning for the caller; "min"/"max"/"both"
extrapolate linearly on that side. `checkData/staticShot` cases are the file's own self-checks:
`check_cases()` evaluates each and compares every `checkOutputs` signal within its `tol`.

Units are the file's own (ft, deg, slug, ...): callers convert at the boundary (see units.py).
"""
from __future__ import annotations

import math
from bisect import bisect_right
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

NS = {"d": "http://daveml.org/2010/DAVEML", "m": "http://www.w3.org/1998/Math/MathML"}


class DaveMLError(ValueError):
    """A model file that cannot be read or evaluated; the message names the file and the variable."""


@dataclass
class Variable:
    var_id: str
    name: str
    units: str
    initial: float | None = None
    is_input: bool = False
    is_output: bool = False
    math: ET.Element | None = None  # the content-MathML expression (child of <math>)
    minimum: float | None = None
    maximum: float | None = None


@dataclass
class Table:
    """A gridded function: dependent = table(independents), multilinear."""

    dependent: str
    independents: list[str]
    breakpoints: list[np.ndarray]
    data: np.ndarray
    limits: list[tuple[float, float, str]]  # (min, max, extrapolate) per independent variable


@dataclass
class UngriddedTable:
    """A function given at scattered points (S-119 ungriddedTableDef): piecewise linear between the
    points in 1-D, linear on their Delaunay triangulation (scipy) in more dimensions. Each independent
    variable is first held to its [min, max] unless that side extrapolates; a point still outside the
    points' convex hull takes the nearest point's value, and that is logged like a clamp."""

    dependent: str
    independents: list[str]
    points: np.ndarray  # (n, d)
    values: np.ndarray  # (n,)
    limits: list[tuple[float, float, str]]

    def __post_init__(self):
        if self.points.shape[1] == 1:
            order = np.argsort(self.points[:, 0])
            self._x, self._y = self.points[order, 0], self.values[order]
        else:
            from scipy.interpolate import LinearNDInterpolator, NearestNDInterpolator

            self._linear = LinearNDInterpolator(self.points, self.values)
            self._nearest = NearestNDInterpolator(self.points, self.values)

    def __call__(self, point, names, warnings) -> float:
        point = list(point)
        for k, (lo, hi, extrapolate) in enumerate(self.limits):
            if point[k] < lo and extrapolate not in ("min", "both"):
                _warn(warnings, names[k], point[k], lo, "below the table range")
                point[k] = lo
            elif point[k] > hi and extrapolate not in ("max", "both"):
                _warn(warnings, names[k], point[k], hi, "above the table range")
                point[k] = hi
        if self.points.shape[1] == 1:
            x, xs, ys = point[0], self._x, self._y
            i = min(max(int(np.searchsorted(xs, x, side="right")) - 1, 0), len(xs) - 2)
            return float(ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i]))
        value = float(self._linear(*point))
        if math.isnan(value):
            _warn(warnings, " / ".join(names), 0.0, 0.0, "outside the table's points (nearest point's value)")
            value = float(self._nearest(*point))
        return value


@dataclass
class CheckCase:
    name: str
    inputs: dict  # signal name or varID -> value
    outputs: list  # (signal name or varID, value, tol)


@dataclass
class CheckResult:
    case: str
    signal: str
    expected: float
    computed: float
    tolerance: float

    @property
    def ok(self) -> bool:
        return abs(self.computed - self.expected) <= self.tolerance


@dataclass
class DaveModel:
    path: Path
    variables: dict[str, Variable]
    tables: dict[str, Table | UngriddedTable]  # dependent varID -> table
    order: list[str]  # evaluation order of every computed variable
    checks: list[CheckCase] = field(default_factory=list)

    def __post_init__(self):
        self.by_name = {v.name: k for k, v in self.variables.items()}
        computed = set(self.order)
        self._initial_values = {k: v.initial for k, v in self.variables.items()
                                if k not in computed and v.initial is not None}
        self._required_inputs = [k for k, v in self.variables.items()
                                 if v.is_input and k not in computed and v.initial is None]
        self._limited_keys = {k for k, v in self.variables.items() if v.minimum is not None or v.maximum is not None}
        self._program = _compile(self)

    # ------------------------------------------------------------------ evaluation

    def find(self, key: str) -> str | None:
        """The varID of a varID or a variable name (S-119 standard names, as check cases use), or None."""
        return key if key in self.variables else self.by_name.get(key)

    def var_id(self, key: str) -> str:
        """find(), with an error naming the file where the model has no such variable."""
        found = self.find(key)
        if found is None:
            raise DaveMLError(f"{self.path.name}: no variable '{key}'")
        return found

    def accepts(self, key: str) -> bool:
        """Whether a value by this name or varID can be given: a variable the model does not compute."""
        var_id = self.by_name.get(key, key)
        var = self.variables.get(var_id)
        return var is not None and var.math is None and var_id not in self.tables

    @property
    def inputs(self) -> list[str]:
        return [k for k, v in self.variables.items() if v.is_input]

    @property
    def outputs(self) -> list[str]:
        return [k for k, v in self.variables.items() if v.is_output]

    def evaluate(self, inputs: dict | None = None, warnings: list | None = None) -> dict:
        """Every variable's value (varID -> float) for the given inputs (varID or name -> value).
        Inputs not given take their initialValue; an input with neither is an error. Clamped table
        look-ups and input limits are appended to `warnings` when given. A given value for a computed
        variable replaces its calculation (as a check case may fix an intermediate signal)."""
        values = dict(self._initial_values)
        given = {}
        variables, limited = self.variables, self._limited_keys
        for k, v in (inputs or {}).items():
            key = k if k in variables else self.var_id(k)
            v = float(v)
            given[key] = values[key] = _limited(variables[key], v, warnings) if key in limited else v
        for key in self._required_inputs:
            if key not in given:
                raise DaveMLError(f"{self.path.name}: input '{self.variables[key].name}' ({key}) has no value "
                                  "and no initialValue")
        self._program(values, given, warnings)
        return values

    # ------------------------------------------------------------------ self-checks

    def check_cases(self) -> list[CheckResult]:
        """Every staticShot's checkOutputs against the model (tolerance from the file)."""
        out = []
        for case in self.checks:
            values = self.evaluate(case.inputs)
            for signal, expected, tol in case.outputs:
                out.append(CheckResult(case.name, signal, expected, values[self.var_id(signal)], tol))
        return out


class LimitLog:
    """Clamped values during a run, one entry per (variable, limit): how often, and the farthest value,
    so a long simulation reports each departure from a model's range once instead of at every step."""

    def __init__(self):
        self.entries: dict[tuple[str, str], list] = {}

    def note(self, name: str, value: float, bound: float, what: str):
        entry = self.entries.setdefault((name, what), [0, value, bound])
        entry[0] += 1
        if abs(value - bound) > abs(entry[1] - bound):
            entry[1] = value

    def append(self, text: str):  # a plain message (list-like use)
        self.note(text, 0.0, 0.0, "")

    def messages(self) -> list[str]:
        return [f"{name} {what} {bound:g} (farthest {value:g}): clamped {count} times" if what else name
                for (name, what), (count, value, bound) in self.entries.items()]

    def __len__(self):
        return len(self.entries)


def _warn(warnings, name: str, value: float, bound: float, what: str):
    if warnings is None:
        return
    if isinstance(warnings, LimitLog):
        warnings.note(name, value, bound, what)
    else:
        warnings.append(f"{name} {value:g} {what} {bound:g}: clamped")


def _limited(var: Variable, value: float, warnings) -> float:
    """The value held to the variable's declared minValue / maxValue (e.g. the brick model's
    airspeed >= 0.5 ft/s, which keeps its rate normalisation finite at rest)."""
    if var.minimum is not None and value < var.minimum:
        _warn(warnings, var.name, value, var.minimum, "below its minimum")
        return var.minimum
    if var.maximum is not None and value > var.maximum:
        _warn(warnings, var.name, value, var.maximum, "above its maximum")
        return var.maximum
    return value


# ---------------------------------------------------------------------- interpolation


def _python_warning(name: str, x: str, bound: float, what: str) -> str:
    return f"_warn(warnings, {name!r}, {x}, {_literal(bound)}, {what!r})"


def _limit_lines(var: Variable, name: str, indent: str, warning=_python_warning) -> list[str]:
    """Statements holding the local `name` to the variable's declared minValue / maxValue, each clamp
    recorded by the statement `warning(variable name, local, bound, what)` gives."""
    out = []
    for bound, test, what in ((var.minimum, "<", "below its minimum"), (var.maximum, ">", "above its maximum")):
        if bound is not None:
            out += [f"{indent}if {name} {test} {_literal(bound)}:",
                    f"{indent}    {warning(var.name, name, bound, what)}",
                    f"{indent}    {name} = {_literal(bound)}"]
    return out


def _dependencies(var: Variable, table) -> set[str]:
    """The variables one calculation or table look-up reads."""
    return set(table.independents) if table is not None else _references(var.math)


def _inputs_read(model: DaveModel) -> list[str]:
    """The variables the calculations read but do not compute (inputs, constants), in file order."""
    computed = set(model.order)
    read = set().union(*(_dependencies(model.variables[k], model.tables.get(k)) for k in model.order))
    return [k for k in model.variables if k in read and k not in computed]


def _table_source(table: Table, arguments: list[str], names: list[str], prefix: str, scope: dict,
                  warning=_python_warning, arrays: bool = False) -> list[str]:
    """Python statements that look one gridded table up into the local `prefix`: each independent
    variable (the locals `arguments`) clamped to its [min, max] unless that side extrapolates, then
    multilinear interpolation written out corner by corner (linear extrapolation outside the breakpoints
    where asked). Written out rather than called: a simulation looks up every table at every step,
    where a general routine's loops cost more than the arithmetic. The grids and the data (C order)
    are bound into `scope` as lists (as arrays, for numba, with `arrays`). `warning(name, x, bound,
    what)` gives the statement that records a clamp (bound a float)."""
    data = np.ascontiguousarray(table.data, dtype=float)
    scope[f"{prefix}_d"] = data.ravel() if arrays else data.ravel().tolist()
    strides = [s // data.itemsize for s in data.strides]
    lines, active = [], []
    for k, (argument, name, grid, (lo, hi, extrapolate)) in enumerate(
            zip(arguments, names, table.breakpoints, table.limits)):
        x, i, w, g = f"{prefix}_x{k}", f"{prefix}_i{k}", f"{prefix}_w{k}", f"{prefix}_g{k}"
        lines.append(f"{x} = {argument}")
        if extrapolate not in ("min", "both"):
            lines += [f"if {x} < {_literal(lo)}:",
                      f"    {warning(name, x, lo, 'below the table range')}",
                      f"    {x} = {_literal(lo)}"]
        if extrapolate not in ("max", "both"):
            lines += [f"if {x} > {_literal(hi)}:",
                      f"    {warning(name, x, hi, 'above the table range')}",
                      f"    {x} = {_literal(hi)}"]
        if len(grid) == 1:  # a single breakpoint: the table does not vary along this axis
            continue
        scope[g] = np.asarray(grid, dtype=float) if arrays else [float(b) for b in grid]
        lines += [f"{i} = _bisect({g}, {x}) - 1",
                  f"if {i} < 0:", f"    {i} = 0",
                  f"elif {i} > {len(grid) - 2}:", f"    {i} = {len(grid) - 2}",
                  f"{w} = ({x} - {g}[{i}]) / ({g}[{i} + 1] - {g}[{i}])"]
        active.append((w, strides[k], i))
    base = " + ".join(f"{i} * {stride}" for _, stride, i in active) or "0"
    lines.append(f"{prefix}_b = {base}")

    def lerp(axis: int, offset: int) -> str:  # interpolate along active axes axis.. at a fixed corner offset
        if axis == len(active):
            return f"{prefix}_d[{prefix}_b + {offset}]"
        w, stride, _ = active[axis]
        low, high = lerp(axis + 1, offset), lerp(axis + 1, offset + stride)
        return f"((1.0 - {w}) * {low} + {w} * {high})"

    lines.append(f"{prefix} = {lerp(0, 0)}")
    return lines


# ---------------------------------------------------------------------- MathML, compiled

_NARY = {"plus": " + ", "times": " * "}
_CALLS = {"max": "max", "min": "min", "abs": "abs", "sin": "math.sin", "cos": "math.cos", "tan": "math.tan",
          "arcsin": "math.asin", "arccos": "math.acos", "arctan": "math.atan", "exp": "math.exp", "ln": "math.log",
          "floor": "math.floor", "ceiling": "math.ceil", "root": "math.sqrt", "arctan2": "math.atan2"}
_ARITY = {"abs": 1, "sin": 1, "cos": 1, "tan": 1, "arcsin": 1, "arccos": 1, "arctan": 1, "exp": 1, "ln": 1,
          "floor": 1, "ceiling": 1, "root": 1, "not": 1, "arctan2": 2, "divide": 2, "power": 2}
_INFIX = {"divide": " / ", "power": " ** ", "lt": " < ", "gt": " > ", "leq": " <= ", "geq": " >= ",
          "eq": " == ", "neq": " != "}


def _tag(element: ET.Element) -> str:
    return element.tag.rsplit("}", 1)[-1]


def _expression(node: ET.Element, local: dict, owner: str, path: Path) -> str:
    """Python source of one content-MathML expression; variables as the locals `local` names them."""
    def fail(what):
        raise DaveMLError(f"{path.name}: variable '{owner}': {what} is not supported")

    def sub(n):
        return _expression(n, local, owner, path)

    tag = _tag(node)
    if tag == "cn":
        return _literal(float(node.text.strip()))
    if tag == "ci":
        return local[node.text.strip()]
    if tag == "piecewise":
        pieces, otherwise = [], f"_no_piece({owner!r})"
        for piece in node:
            if _tag(piece) == "piece":
                expression, condition = list(piece)
                pieces.append((sub(expression), sub(condition)))
            elif _tag(piece) == "otherwise":
                otherwise = sub(list(piece)[0])
        source = otherwise
        for expression, condition in reversed(pieces):
            source = f"({expression} if {condition} else {source})"
        return source
    if tag in ("math", "semantics"):
        return sub(list(node)[0])
    if tag != "apply":
        fail(f"MathML element '{tag}'")
    children = list(node)
    op = _tag(children[0])
    if op == "piecewise" and len(children) == 1:  # <apply><piecewise>..., as the F-16 files write it
        return sub(children[0])
    args = [sub(c) for c in children[1:]]
    if op in _ARITY and len(args) != _ARITY[op] or not args:
        fail(f"MathML operator '{op}' with {len(args)} arguments")
    if op == "minus" and len(args) in (1, 2):
        return f"(-{args[0]})" if len(args) == 1 else f"({args[0]} - {args[1]})"
    if op in _NARY:
        return "(" + _NARY[op].join(args) + ")"
    if op in ("and", "or"):
        return "(" + f" {op} ".join(args) + ")"
    if op == "not":
        return f"(not {args[0]})"
    if op in _INFIX and len(args) == 2:
        return f"({args[0]}{_INFIX[op]}{args[1]})"
    if op in _CALLS and (op not in ("max", "min") or len(args) > 1):
        return f"{_CALLS[op]}({', '.join(args)})"
    if op in ("max", "min"):
        return args[0]
    fail(f"MathML operator '{op}' with {len(args)} arguments")


def _literal(value: float) -> str:
    value = float(value)  # a numpy scalar's repr is not a Python literal
    return repr(value) if math.isfinite(value) else f"float({str(value)!r})"


def _compile(model: DaveModel):
    """The model's calculations as one Python function program(values, given, warnings), generated once
    when the file is read: each variable a local, each table a bound look-up, in evaluation order. It
    fills `values` (which arrives with the inputs and initial values) and leaves a given value of a
    computed variable in place of its calculation. An unsupported operator is an error here, at read
    time, naming the variable."""
    local = {key: f"v{i}" for i, key in enumerate(model.variables)}
    scope = {"math": math, "_bisect": bisect_right, "_warn": _warn, "_no_piece": None, "DaveMLError": DaveMLError}

    def no_piece(owner):
        raise DaveMLError(f"{model.path.name}: variable '{owner}': no piece of a piecewise applies")

    scope["_no_piece"] = no_piece
    lines = ["def program(values, given, warnings):", "    try:", "        pass"]
    for key in _inputs_read(model):
        lines.append(f"        {local[key]} = values[{key!r}]")
    lines.append("    except KeyError as missing:")
    lines.append(f"        raise DaveMLError({model.path.name!r} + ': variable ' + str(missing) + "
                 "' is used but has no value') from None")
    for key in model.order:
        var = model.variables[key]
        name = local[key]
        lines += [f"    if {key!r} in given:", f"        {name} = values[{key!r}]", "    else:"]
        if key in model.tables and isinstance(model.tables[key], UngriddedTable):
            table = model.tables[key]
            scope[f"_u_{name}"] = table
            scope[f"_n_{name}"] = [model.variables[n].name for n in table.independents]
            arguments = ", ".join(local[n] for n in table.independents)
            lines.append(f"        {name} = _u_{name}(({arguments},), _n_{name}, warnings)")
        elif key in model.tables:
            table = model.tables[key]
            body = _table_source(table, [local[n] for n in table.independents],
                                 [model.variables[n].name for n in table.independents], f"_{name}", scope)
            lines += [f"        {line}" for line in body] + [f"        {name} = _{name}"]
        else:
            lines.append(f"        {name} = {_expression(var.math, local, key, model.path)}")
        lines += _limit_lines(var, name, "    ")
        lines.append(f"    values[{key!r}] = {name}")
    code = compile("\n".join(lines), f"<DAVE-ML {model.path.name}>", "exec")
    exec(code, scope)  # noqa: S102 - source generated above from the parsed model, never from raw text
    return scope["program"]


def _references(node: ET.Element) -> set[str]:
    return {e.text.strip() for e in node.iter() if _tag(e) == "ci"}


# ---------------------------------------------------------------------- reading


def _numbers(text: str) -> np.ndarray:
    cleaned = text.replace(",", " ").split()
    return np.array([float(x) for x in cleaned])


def _float(attr: str | None) -> float | None:
    return None if attr is None or attr.strip() == "" else float(attr)


def read_daveml(path: str | Path) -> DaveModel:
    """Read a DAVE-ML 2.0 file. Errors name the file and the element."""
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        raise DaveMLError(f"{path}: not a readable DAVE-ML file ({exc})") from None
    if _tag(root) != "DAVEfunc":
        raise DaveMLError(f"{path}: root element is <{_tag(root)}>, not <DAVEfunc>")
    variables: dict[str, Variable] = {}
    for v in root.iter(f"{{{NS['d']}}}variableDef"):
        key = v.get("varID")
        if not key:
            raise DaveMLError(f"{path}: a variableDef has no varID")
        calc = v.find("d:calculation/m:math", NS)
        variables[key] = Variable(
            key, v.get("name", key), v.get("units", ""), _float(v.get("initialValue")),
            v.find("d:isInput", NS) is not None, v.find("d:isOutput", NS) is not None,
            list(calc)[0] if calc is not None and len(calc) else None,
            _float(v.get("minValue")), _float(v.get("maxValue")))
    breakpoints = {b.get("bpID"): _numbers(b.find("d:bpVals", NS).text)
                   for b in root.iter(f"{{{NS['d']}}}breakpointDef")}
    shared_tables = {}
    for t in root.findall("d:griddedTableDef", NS):
        shared_tables[t.get("gtID")] = t
    tables: dict[str, Table] = {}
    for f in root.iter(f"{{{NS['d']}}}function"):
        fname = f.get("name", "?")
        independents = f.findall("d:independentVarRef", NS)
        dependent = f.find("d:dependentVarRef", NS)
        if dependent is None:
            raise DaveMLError(f"{path}: function '{fname}' has no dependentVarRef")
        defn = f.find("d:functionDefn", NS)
        scattered = _ungridded(root, defn)
        if scattered is not None:
            tables[dependent.get("varID")] = _ungridded_table(path, fname, scattered, independents, dependent)
            continue
        table = defn.find("d:griddedTableDef", NS) if defn is not None else None
        if table is None and defn is not None and defn.find("d:griddedTableRef", NS) is not None:
            ref = defn.find("d:griddedTableRef", NS).get("gtID")
            table = shared_tables.get(ref) or next((t for t in root.iter(f"{{{NS['d']}}}griddedTableDef")
                                                    if t.get("gtID") == ref), None)
        if table is None:
            raise DaveMLError(f"{path}: function '{fname}': no gridded or ungridded table found")
        bp_ids = [b.get("bpID") for b in table.findall("d:breakpointRefs/d:bpRef", NS)]
        missing = [b for b in bp_ids if b not in breakpoints]
        if missing:
            raise DaveMLError(f"{path}: function '{fname}' names undefined breakpoints {missing}")
        bps = [breakpoints[b] for b in bp_ids]
        data = _numbers(table.find("d:dataTable", NS).text)
        shape = tuple(len(b) for b in bps)
        if data.size != math.prod(shape):
            raise DaveMLError(f"{path}: function '{fname}': {data.size} table values for breakpoints {shape}")
        if len(independents) != len(bps):
            raise DaveMLError(f"{path}: function '{fname}': {len(independents)} independent variables for "
                              f"{len(bps)} breakpoint sets")
        limits = []
        for ref, bp in zip(independents, bps):
            lo = _float(ref.get("min"))
            hi = _float(ref.get("max"))
            limits.append((bp[0] if lo is None else lo, bp[-1] if hi is None else hi,
                           ref.get("extrapolate", "neither")))
        dep = dependent.get("varID")
        tables[dep] = Table(dep, [r.get("varID") for r in independents], bps, data.reshape(shape), limits)
    for dep, table in tables.items():
        for name in table.independents + [dep]:
            if name not in variables:
                raise DaveMLError(f"{path}: a function uses variable '{name}', which is not defined")
    order = _evaluation_order(path, variables, tables)
    return DaveModel(path, variables, tables, order, _check_cases(root))


def _ungridded(root: ET.Element, defn: ET.Element | None) -> ET.Element | None:
    if defn is None:
        return None
    table = defn.find("d:ungriddedTableDef", NS)
    if table is None and defn.find("d:ungriddedTableRef", NS) is not None:
        ref = defn.find("d:ungriddedTableRef", NS).get("utID")
        table = next((t for t in root.iter(f"{{{NS['d']}}}ungriddedTableDef") if t.get("utID") == ref), None)
    return table


def _ungridded_table(path: Path, fname: str, table: ET.Element, independents, dependent) -> UngriddedTable:
    rows = [_numbers(p.text) for p in table.findall("d:dataPoint", NS)]
    d = len(independents)
    if len(rows) < d + 1 or any(r.size != d + 1 for r in rows):
        raise DaveMLError(f"{path}: function '{fname}': an ungridded table needs at least {d + 1} dataPoints of "
                          f"{d + 1} numbers ({d} independent values, then the dependent one)")
    data = np.array(rows)
    limits = []
    for k, ref in enumerate(independents):
        lo, hi = _float(ref.get("min")), _float(ref.get("max"))
        limits.append((data[:, k].min() if lo is None else lo, data[:, k].max() if hi is None else hi,
                       ref.get("extrapolate", "neither")))
    try:
        return UngriddedTable(dependent.get("varID"), [r.get("varID") for r in independents], data[:, :d], data[:, d],
                              limits)
    except Exception as exc:  # scipy's triangulation of degenerate points (e.g. all on one line)
        raise DaveMLError(f"{path}: function '{fname}': the ungridded points cannot be triangulated ({exc})") from None


def _evaluation_order(path: Path, variables: dict, tables: dict) -> list[str]:
    deps = {key: _dependencies(var, tables.get(key)) for key, var in variables.items()
            if key in tables or var.math is not None}
    for key, refs in deps.items():
        undefined = sorted(r for r in refs if r not in variables)
        if undefined:
            raise DaveMLError(f"{path}: variable '{key}' uses undefined variable(s) {', '.join(undefined)}")
    order, done, visiting = [], set(), set()

    def visit(key):
        if key in done or key not in deps:
            return
        if key in visiting:
            raise DaveMLError(f"{path}: variable '{key}' depends on itself")
        visiting.add(key)
        for ref in sorted(deps[key]):
            visit(ref)
        visiting.discard(key)
        done.add(key)
        order.append(key)

    for key in deps:
        visit(key)
    return order


def _check_cases(root: ET.Element) -> list[CheckCase]:
    cases = []
    for shot in root.iter(f"{{{NS['d']}}}staticShot"):
        def signals(block):
            out = []
            if block is None:
                return out
            for s in block.findall("d:signal", NS):
                key = (s.findtext("d:signalName", namespaces=NS) or s.findtext("d:varID", namespaces=NS)).strip()
                value = float(s.findtext("d:signalValue", namespaces=NS))
                tol = s.findtext("d:tol", namespaces=NS)
                out.append((key, value, float(tol) if tol else 0.0))
            return out

        inputs = {k: v for k, v, _ in signals(shot.find("d:checkInputs", NS))}
        cases.append(CheckCase(shot.get("name", "?"), inputs, signals(shot.find("d:checkOutputs", NS))))
    return cases


def array_program_source(model: DaveModel, name: str = "program") -> tuple[str, dict, list]:
    """The same calculations as plain scalar code on one float array, for a compiler (numba) to take
    whole: `name`(v, k, clamp_count, clamp_far), v indexed as model.variables (inputs and initial values
    filled in; each computed value written in place), k every table's grids and data in one array (so
    the code holds no global arrays, and numba can cache it and whatever calls it). Limits on inputs
    are applied here too. Every clamp site has a counter j: clamp_count[j] counts its clamps and clamp_far[j] (starting at the
    bound) keeps the farthest value. Returns the source (the caller provides `math`, `_bisect(grid, x)`
    and `_no_piece(owner)`), k, and the (name, what, bound) of each counter."""
    index = {key: i for i, key in enumerate(model.variables)}
    local = {key: f"v{i}" for key, i in index.items()}
    scope: dict = {"math": math}
    clamps: list = []

    def warning(name: str, x: str, bound: float, what: str) -> str:
        j = len(clamps)
        clamps.append((name, what, float(bound)))
        b = _literal(bound)
        return f"clamp_count[{j}] += 1; clamp_far[{j}] = {x} if abs({x} - {b}) > abs(clamp_far[{j}] - {b}) else clamp_far[{j}]"

    lines = []
    for key in _inputs_read(model):
        lines.append(f"    {local[key]} = v[{index[key]}]")
        lines += _limit_lines(model.variables[key], local[key], "    ", warning)
    for key in model.order:
        var, value = model.variables[key], local[key]
        if isinstance(model.tables.get(key), UngriddedTable):
            raise DaveMLError(f"{model.path.name}: '{key}' is an ungridded table, which is not compiled")
        if key in model.tables:
            table = model.tables[key]
            lines += [f"    {line}" for line in _table_source(
                table, [local[n] for n in table.independents], [model.variables[n].name for n in table.independents],
                f"{name}_{value}", scope, warning, arrays=True)]
            lines.append(f"    {value} = {name}_{value}")
        else:
            lines.append(f"    {value} = {_expression(var.math, local, key, model.path)}")
        lines += _limit_lines(var, value, "    ", warning)
        lines.append(f"    v[{index[key]}] = {value}")
    lines.append("    return 0")
    head, pool, start = [f"def {name}(v, k, clamp_count, clamp_far):"], [], 0
    for constant, values in scope.items():
        if constant != "math":
            head.append(f"    {constant} = k[{start}:{start + len(values)}]")
            pool.append(np.asarray(values, float))
            start += len(values)
    return "\n".join(head + lines), (np.concatenate(pool) if pool else np.zeros(1)), clamps
