"""DAVE-ML 2.0 (AIAA S-119) model files: variables, MathML calculations, gridded tables, check cases.

A DAVEfunc file declares variables (`variableDef`: a constant `initialValue`, a model input, or a
`calculation` in content MathML), breakpoint sets (`breakpointDef`), gridded tables
(`griddedTableDef`: data in C order, the last breakpoint changing fastest) and functions that look a
dependent variable up in a table from independent variables (`function`, with each independent
variable's `min`, `max` and `extrapolate`). The model is evaluated as a graph: every variable is
computed once its dependencies are, in an order fixed when the file is read (a cycle or a reference to
an undefined variable is an error naming the variable).

Interpolation is multilinear (S-119's default). `extrapolate="neither"` (and an absent attribute)
clamps the independent variable to [min, max] and records a warning for the caller; "min"/"max"/"both"
extrapolate linearly on that side. `checkData/staticShot` cases are the file's own self-checks:
`check_cases()` evaluates each and compares every `checkOutputs` signal within its `tol`.

Units are the file's own (ft, deg, slug, ...): callers convert at the boundary (see units.py).
"""
from __future__ import annotations

import math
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
    tables: dict[str, Table]  # dependent varID -> table
    order: list[str]  # evaluation order of every computed variable
    checks: list[CheckCase] = field(default_factory=list)

    def __post_init__(self):
        self.by_name = {v.name: k for k, v in self.variables.items()}

    # ------------------------------------------------------------------ evaluation

    def var_id(self, key: str) -> str:
        """A varID from a varID or a variable name (S-119 standard names, as check cases use)."""
        if key in self.variables:
            return key
        if key in self.by_name:
            return self.by_name[key]
        raise DaveMLError(f"{self.path.name}: no variable '{key}'")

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
        look-ups and input limits are appended to `warnings` when given."""
        values: dict[str, float] = {}
        given = {self.var_id(k): float(v) for k, v in (inputs or {}).items()}
        for key, var in self.variables.items():
            if key in given:
                values[key] = self._limited(var, given[key], warnings)
            elif var.math is None and key not in self.tables:
                if var.initial is None:
                    if var.is_input:
                        raise DaveMLError(f"{self.path.name}: input '{var.name}' ({key}) has no value and no "
                                          "initialValue")
                    continue
                values[key] = var.initial
        for key in self.order:
            if key in given:
                continue
            value = (self._lookup(self.tables[key], values, warnings) if key in self.tables
                     else _eval_math(self.variables[key].math, values, self, key))
            values[key] = self._limited(self.variables[key], value, warnings)
        return values

    @staticmethod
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

    def _lookup(self, table: Table, values: dict, warnings) -> float:
        point = []
        for name, (lo, hi, extrapolate) in zip(table.independents, table.limits):
            x = values[name]
            lo_ok = extrapolate in ("min", "both")
            hi_ok = extrapolate in ("max", "both")
            if x < lo and not lo_ok:
                _warn(warnings, self.variables[name].name, x, lo, "below the table range")
                x = lo
            elif x > hi and not hi_ok:
                _warn(warnings, self.variables[name].name, x, hi, "above the table range")
                x = hi
            point.append(x)
        return _multilinear(table.breakpoints, table.data, point)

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


# ---------------------------------------------------------------------- interpolation


def _multilinear(breakpoints: list[np.ndarray], data: np.ndarray, point: list[float]) -> float:
    """Multilinear interpolation on a regular grid (linear extrapolation outside, as asked)."""
    index, weight = [], []
    for bp, x in zip(breakpoints, point):
        if len(bp) == 1:
            index.append(0)
            weight.append(0.0)
            continue
        i = int(np.clip(np.searchsorted(bp, x, side="right") - 1, 0, len(bp) - 2))
        index.append(i)
        weight.append((x - bp[i]) / (bp[i + 1] - bp[i]))
    total = 0.0
    for corner in range(1 << len(point)):
        w = 1.0
        idx = []
        for k in range(len(point)):
            upper = (corner >> k) & 1
            if len(breakpoints[k]) == 1:
                if upper:
                    w = 0.0
                    break
                idx.append(0)
                continue
            w *= weight[k] if upper else 1.0 - weight[k]
            idx.append(index[k] + upper)
        if w != 0.0:
            total += w * data[tuple(idx)]
    return float(total)


# ---------------------------------------------------------------------- MathML

_NARY = {"plus": lambda a: math.fsum(a), "times": lambda a: math.prod(a),
         "max": max, "min": min, "and": all, "or": any}
_UNARY = {"abs": abs, "sin": math.sin, "cos": math.cos, "tan": math.tan, "arcsin": math.asin,
          "arccos": math.acos, "arctan": math.atan, "exp": math.exp, "ln": math.log, "floor": math.floor,
          "ceiling": math.ceil, "not": lambda x: not x, "root": math.sqrt}
_BINARY = {"divide": lambda a, b: a / b, "power": lambda a, b: a**b, "lt": lambda a, b: a < b,
           "gt": lambda a, b: a > b, "leq": lambda a, b: a <= b, "geq": lambda a, b: a >= b,
           "eq": lambda a, b: a == b, "neq": lambda a, b: a != b, "arctan2": math.atan2}


def _tag(element: ET.Element) -> str:
    return element.tag.rsplit("}", 1)[-1]


def _eval_math(node: ET.Element, values: dict, model: DaveModel, owner: str):
    tag = _tag(node)
    if tag == "cn":
        return float(node.text.strip())
    if tag == "ci":
        name = node.text.strip()
        if name not in values:
            raise DaveMLError(f"{model.path.name}: variable '{owner}' uses '{name}', which has no value")
        return values[name]
    if tag == "piecewise":
        for piece in node:
            if _tag(piece) == "piece":
                expression, condition = list(piece)
                if _eval_math(condition, values, model, owner):
                    return _eval_math(expression, values, model, owner)
            elif _tag(piece) == "otherwise":
                return _eval_math(list(piece)[0], values, model, owner)
        raise DaveMLError(f"{model.path.name}: variable '{owner}': no piece of a piecewise applies")
    if tag == "apply":
        children = list(node)
        op = _tag(children[0])
        if op == "piecewise" and len(children) == 1:  # <apply><piecewise>..., as the F-16 files write it
            return _eval_math(children[0], values, model, owner)
        args = [_eval_math(c, values, model, owner) for c in children[1:]]
        if op == "minus":
            return -args[0] if len(args) == 1 else args[0] - args[1]
        if op in _NARY:
            return _NARY[op](args)
        if op in _UNARY and len(args) == 1:
            return _UNARY[op](args[0])
        if op in _BINARY and len(args) == 2:
            return _BINARY[op](*args)
        raise DaveMLError(f"{model.path.name}: variable '{owner}': MathML operator '{op}' with {len(args)} "
                          "arguments is not supported")
    if tag in ("math", "semantics"):
        return _eval_math(list(node)[0], values, model, owner)
    raise DaveMLError(f"{model.path.name}: variable '{owner}': MathML element '{tag}' is not supported")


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
        table = defn.find("d:griddedTableDef", NS) if defn is not None else None
        if table is None and defn is not None and defn.find("d:griddedTableRef", NS) is not None:
            ref = defn.find("d:griddedTableRef", NS).get("gtID")
            table = shared_tables.get(ref) or next((t for t in root.iter(f"{{{NS['d']}}}griddedTableDef")
                                                    if t.get("gtID") == ref), None)
        if table is None:
            raise DaveMLError(f"{path}: function '{fname}': only gridded tables are supported (no table found)")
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


def _evaluation_order(path: Path, variables: dict, tables: dict) -> list[str]:
    deps = {}
    for key, var in variables.items():
        if key in tables:
            deps[key] = set(tables[key].independents)
        elif var.math is not None:
            deps[key] = _references(var.math)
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
