"""Every public name of the fbsched module says what it is (issue 28): classes, their methods and properties
(with units and shapes), and the module's functions. pybind11 writes a signature line for every function;
a name whose docstring is only that line, or empty, fails here."""
import inspect
import re

import fbsched


def _text_beyond_signature(doc):
    if not doc:
        return ""
    lines = [line for line in doc.strip().splitlines()]
    if lines and lines[0].startswith("Overloaded function"):
        # "1. name(sig)" lines are signatures; the rest is what the overloads say.
        return " ".join(line.strip() for line in lines[1:] if line.strip() and not re.match(r"^\d+\. ", line.strip()))
    # A pybind11 docstring starts with the signature "name(...) -> ..."; what follows is the description.
    if lines and "(" in lines[0] and (lines[0].split("(")[0].isidentifier() or "->" in lines[0]):
        lines = lines[1:]
    return " ".join(line.strip() for line in lines if line.strip())


def _public(obj):
    return [(n, v) for n, v in vars(obj).items() if not n.startswith("_")]


def test_every_public_name_is_documented():
    undocumented = []
    assert _text_beyond_signature(fbsched.__doc__), "module"
    for name, value in _public(fbsched):
        if inspect.ismodule(value):
            continue
        if inspect.isclass(value):
            if not (value.__doc__ or "").strip():
                undocumented.append(name)
            if issubclass(value, BaseException):
                continue
            for member, attr in _public(value):
                if isinstance(attr, property):
                    doc = attr.__doc__ or (attr.fget.__doc__ if attr.fget else "")
                    if len(_text_beyond_signature(doc)) < 8:
                        undocumented.append(f"{name}.{member}")
                elif callable(attr) or isinstance(attr, (staticmethod, classmethod)):
                    fn = attr.__func__ if isinstance(attr, (staticmethod, classmethod)) else attr
                    if len(_text_beyond_signature(getattr(fn, "__doc__", ""))) < 8:
                        undocumented.append(f"{name}.{member}()")
        elif callable(value):
            if len(_text_beyond_signature(value.__doc__)) < 8:
                undocumented.append(f"{name}()")
    assert not undocumented, "undocumented: " + ", ".join(undocumented)


def test_the_check_itself_fails_on_a_bare_signature():
    # The test above must be able to fail: a pybind11 signature alone is not documentation.
    assert _text_beyond_signature("observe(self: fbsched.Survey, ra_deg: float) -> dict\n") == ""
    assert _text_beyond_signature("observe(self: fbsched.Survey) -> dict\n\nRecords a visit, deg.\n")
    assert _text_beyond_signature("") == ""
    assert _text_beyond_signature("Overloaded function.\n\n1. f(x: int) -> int\n\n2. f(x: str) -> int\n") == ""
