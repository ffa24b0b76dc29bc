"""Every public function, method and record of smoothride has a numpydoc docstring that documents
its parameters and its result, with units (issue 13, item 7), as python-control's
``docstrings_test.py`` polices its own package.

The rules, for every public object (its name and its module's names free of a leading ``_``,
defined in the smoothride module that is walked, not imported into it):

(a) it has a docstring;
(b) every parameter of its signature appears in its ``Parameters`` section (``self``/``cls`` and
    a property's getter excepted; ``*args``/``**kwargs`` written with or without their stars;
    names may be grouped, ``a, b : float``);
(c) every documented parameter is in the signature (none misspelt, none left over);
(d) a function that returns a value (a return annotation other than ``None``, or a
    ``return <value>`` in its own body) has a ``Returns`` section, a generator a ``Yields``;
(e) every parameter, return or field whose documented type is a real number or an array of them
    (the type names ``float``, ``numeric``, ``array_like``, ``ndarray`` or ``array``, and is not
    an array ``of int``/``of bool``/``of str``) carries a unit in square brackets in its
    description, ``[m/s^2]``, ``[N s/m]``, or ``[-]`` when it is dimensionless (the brackets must
    hold a letter, ``-`` or ``%``: a range such as ``[0, 1]`` is no unit), unless its name
    is in :data:`UNITLESS`; a parameter or field documented without a type fails too (else (e)
    could be dodged), ``*args``/``**kwargs`` excepted.

Every docstring must parse as numpydoc (an unknown section fails).  A public dataclass (or named
tuple) documents each of its fields under ``Parameters`` or ``Attributes`` in the class
docstring, by the same rules (b), (c) and (e); its ``__init__`` is the generated one and is not
checked.  Any other public class with an ``__init__`` of its own documents that method's
parameters in the class docstring, by rules (b), (c) and (e).  numba-compiled kernels are checked through their
``py_func``.  Every violation is reported at once, ``module.qualname: what is wrong``.
"""

from __future__ import annotations

import ast
import dataclasses
import importlib
import inspect
import pkgutil
import re
import textwrap
import warnings

import pytest

import smoothride

docscrape = pytest.importorskip("numpydoc.docscrape")

#: being edited concurrently; docstrings to be completed next.  A module (or package, with all its
#: modules) listed here is walked but its violations are not failures; once it has none, the
#: second test asks for it to be taken off this list.
PENDING = {
    "smoothride.commands",
}

#: names of real-valued parameters, returns or fields that have no unit at all, not even [-]
#: (a number of the kind below, not a physical quantity), with the reason for each
UNITLESS = {
    "seed": "a random generator's seed: a label for a stream of numbers",
    "index": "a position in an array",
    "indices": "positions in an array",
    "mask": "which entries are selected",
}

_NUMERIC_TYPE = re.compile(r"\b(float|numeric|array_like|ndarray|array)\b")
_NON_REAL_ARRAY = re.compile(r"\bof (int|bool|str)")
_UNIT = re.compile(r"\[[^\[\]]*[A-Za-z%-][^\[\]]*\]")  # [m/s^2], [-], [%]; not a range such as [0, 1]


def _pending(module: str) -> bool:
    return any(module == p or module.startswith(p + ".") for p in PENDING)


def _modules():
    yield smoothride
    for info in pkgutil.walk_packages(smoothride.__path__, "smoothride."):
        if any(part.startswith("_") for part in info.name.split(".")):
            continue
        yield importlib.import_module(info.name)


def _public_objects():
    """(module name, qualified name, kind, object) of every public function, method, property and
    class defined in the package; kind is 'function', 'property' or 'class'."""
    for module in _modules():
        for name, obj in vars(module).items():
            if name.startswith("_"):
                continue
            if inspect.isclass(obj):
                if obj.__module__ != module.__name__:
                    continue
                yield module.__name__, name, "class", obj
                for attr, raw in vars(obj).items():
                    if attr.startswith("_"):
                        continue
                    member = raw.__func__ if isinstance(raw, (staticmethod, classmethod)) else raw
                    if isinstance(member, property):
                        yield module.__name__, f"{name}.{attr}", "property", member.fget
                    elif inspect.isfunction(member):
                        yield module.__name__, f"{name}.{attr}", "function", member
            else:
                func = getattr(obj, "py_func", obj)  # a numba dispatcher: the Python function
                if inspect.isfunction(func) and func.__module__ == module.__name__:
                    yield module.__name__, name, "function", func


def _names(param) -> list[str]:
    return [n.strip().lstrip("*") for n in param.name.split(",") if n.strip()]


def _unit_problems(where: str, entries, what: str) -> list[str]:
    problems = []
    for entry in entries:
        names = _names(entry) or [entry.type]
        label = ", ".join(names)
        if not entry.type.strip() and not entry.name.startswith("*"):  # ``**options`` may go untyped
            problems.append(f"{where}: {what} {label!r} has no type")
            continue
        numeric = _NUMERIC_TYPE.search(entry.type) and not _NON_REAL_ARRAY.search(entry.type)
        if numeric and not set(names) & set(UNITLESS) and not _UNIT.search(" ".join(entry.desc)):
            problems.append(f"{where}: {what} {label!r} ({entry.type}) has no [unit] in its description")
    return problems


def _returns_value(func) -> tuple[bool, bool]:
    """(returns a value, is a generator), from the annotation and the function's own body."""
    try:
        source = textwrap.dedent(inspect.getsource(func))
    except (OSError, TypeError):
        return False, False
    tree = ast.parse(source).body[0]
    returns, generator = False, False
    stack = list(ast.iter_child_nodes(tree))
    while stack:
        node = stack.pop()
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
            continue  # a nested function's returns are its own
        if isinstance(node, ast.Return) and node.value is not None and not (
                isinstance(node.value, ast.Constant) and node.value.value is None):
            returns = True
        if isinstance(node, (ast.Yield, ast.YieldFrom)):
            generator = True
        stack.extend(ast.iter_child_nodes(node))
    annotation = getattr(tree, "returns", None)
    if annotation is not None:
        text = ast.unparse(annotation)
        if text not in ("None", "NoReturn"):
            returns = returns or not text.startswith(("Iterator", "Generator", "Iterable"))
    return returns, generator


def _parse(doc: str, where: str, problems: list[str]):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            return docscrape.NumpyDocString(doc)
        except (ValueError, UserWarning) as error:  # numpydoc warns of unknown sections
            problems.append(f"{where}: docstring does not parse as numpydoc ({error})")
            return None


def _parameter_problems(where: str, func, parsed) -> list[str]:
    """Rules (b), (c) and (e) for the parameters of ``func`` documented in ``parsed``."""
    problems = []
    signature = inspect.signature(func)
    expected = [name for name in signature.parameters if name not in ("self", "cls")]
    documented = [n for p in parsed["Parameters"] + parsed["Other Parameters"] for n in _names(p)]
    missing = [name for name in expected if name not in documented]
    extra = [name for name in documented if name not in expected]
    if missing:
        problems.append(f"{where}: parameters not in 'Parameters': {', '.join(missing)}")
    if extra:
        problems.append(f"{where}: documented parameters not in the signature: {', '.join(extra)}")
    return problems + _unit_problems(where, parsed["Parameters"] + parsed["Other Parameters"], "parameter")


def _check_function(where: str, func, kind: str) -> list[str]:
    problems = []
    doc = inspect.getdoc(func)
    if not doc:
        return [f"{where}: no docstring"]
    parsed = _parse(doc, where, problems)
    if parsed is None:
        return problems
    if kind == "property":
        return problems  # a property's docstring describes its value; it takes no parameters
    problems += _parameter_problems(where, func, parsed)
    returns, generator = _returns_value(func)
    if generator and not parsed["Yields"]:
        problems.append(f"{where}: a generator without a 'Yields' section")
    elif returns and not generator and not parsed["Returns"]:
        problems.append(f"{where}: returns a value but has no 'Returns' section")
    problems += _unit_problems(where, parsed["Returns"] + parsed["Yields"], "return")
    return problems


def _fields(cls) -> list[str] | None:
    if dataclasses.is_dataclass(cls):
        return [f.name for f in dataclasses.fields(cls)]
    if issubclass(cls, tuple) and hasattr(cls, "_fields"):
        return list(cls._fields)
    return None


def _check_class(where: str, cls) -> list[str]:
    problems = []
    doc = cls.__doc__
    if not doc or (_fields(cls) is not None and doc.startswith(cls.__name__ + "(")):
        return [f"{where}: no docstring"]  # a dataclass without one gets its signature as __doc__
    parsed = _parse(inspect.cleandoc(doc), where, problems)
    fields = _fields(cls)
    if parsed is None:
        return problems
    if fields is None:  # an ordinary class documents its own __init__'s parameters, numpydoc's way
        init = None if getattr(cls, "_is_protocol", False) else vars(cls).get("__init__")  # a Protocol: typing's
        return problems + (_parameter_problems(where, init, parsed) if inspect.isfunction(init) else [])
    entries = parsed["Parameters"] + parsed["Attributes"]
    documented = [n for p in entries for n in _names(p)]
    missing = [name for name in fields if name not in documented]
    if missing:
        problems.append(f"{where}: fields not in 'Parameters' or 'Attributes': {', '.join(missing)}")
    extra = [n for p in parsed["Parameters"] for n in _names(p) if n not in fields]
    extra += [n for p in parsed["Attributes"] for n in _names(p) if n not in fields and not hasattr(cls, n)]
    if extra:
        problems.append(f"{where}: documented fields not in the record: {', '.join(extra)}")
    return problems + _unit_problems(where, entries, "field")


def _violations() -> dict[str, tuple[int, list[str]]]:
    """Module name -> (how many objects were checked in it, every violation found in it)."""
    checked: dict[str, int] = {}
    found: dict[str, list[str]] = {}
    for module, qualname, kind, obj in _public_objects():
        where = f"{module}.{qualname}"
        problems = _check_class(where, obj) if kind == "class" else _check_function(where, obj, kind)
        checked[module] = checked.get(module, 0) + 1
        found.setdefault(module, []).extend(problems)
    return {module: (checked[module], found[module]) for module in checked}


_CACHE: dict[str, tuple[int, list[str]]] = {}


def _all_violations() -> dict[str, tuple[int, list[str]]]:
    if not _CACHE:
        _CACHE.update(_violations())
    return _CACHE


def test_public_api_docstrings_document_parameters_returns_and_units():
    found = _all_violations()
    problems = [p for module, (_, found) in sorted(found.items()) if not _pending(module) for p in found]
    checked = sum(n for n, _ in found.values())
    head = f"{len(problems)} docstring problems in {checked} public objects:\n"
    assert not problems, head + "\n".join(problems)


def test_pending_modules_still_have_work_left():
    """PENDING stays honest: every entry names modules of the package, and an entry whose checked
    objects all pass is taken off (the click commands of ``smoothride.commands`` are not Python
    functions by the time they are module attributes, so that entry may check nothing)."""
    modules = {m.__name__ for m in _modules()}
    unknown = [p for p in PENDING if not any(m == p or m.startswith(p + ".") for m in modules)]
    assert not unknown, f"PENDING names no module of the package: {unknown}"
    found = _all_violations()
    done = []
    for entry in sorted(PENDING):
        mine = [found[m] for m in found if m == entry or m.startswith(entry + ".")]
        if sum(n for n, _ in mine) and not any(problems for _, problems in mine):
            done.append(entry)
    assert not done, f"these PENDING modules pass every rule now; take them off PENDING: {done}"
