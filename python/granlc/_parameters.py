"""Keywords to granlc parameters (docs/python.md "Keywords").

The names and defaults are not listed here: they come from each command's own
ParameterSet (core/ParameterSet.hpp) through ``_granlc.parameters``. A keyword is the
parameter's key with '-' spelt '_' (``tail_tol`` for ``--tail-tol``); a value becomes the
text the command line would get, so that the CLI's parsing, ranges and messages apply.
"""
import difflib
import math
import os

from . import _granlc

# Options of the command-line front end itself (cli/driver/Driver.hpp), as keywords.
FRONT_END_KEYWORDS = ("config", "out")

_cache = {}


def keywords(command):
    """{snake_case keyword: parameter info} of a registered command."""
    if command not in _cache:
        _cache[command] = {p["key"].replace("-", "_"): p for p in _granlc.parameters(command)}
    return _cache[command]


def _number_text(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else str(value)
    return None


def value_text(value):
    """The command-line text of a Python value (bool, number, str, path, sequence)."""
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    if hasattr(value, "item") and getattr(value, "ndim", None) == 0:  # numpy scalars
        value = value.item()
    text = _number_text(value)
    if text is not None:
        return text
    try:
        return ",".join(value_text(v) for v in value)
    except TypeError:
        return str(value)


def unknown_keyword(command, name):
    known = list(keywords(command)) + list(FRONT_END_KEYWORDS)
    close = difflib.get_close_matches(name, known, n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else f" (known: {', '.join(sorted(known))})"
    return TypeError(f"{command}() got an unexpected keyword argument '{name}'{hint}")


def to_parameters(command, kw):
    """[(kebab-case key, text)] of the keywords; TypeError for an unknown keyword."""
    known = keywords(command)
    given = []
    for name, value in kw.items():
        if name not in known:
            raise unknown_keyword(command, name)
        given.append((known[name]["key"], value_text(value)))
    return given
