"""Running a granlc command from Python (docs/python.md "Design").

General path: the registered command runs in this process through the command-line front
end (``_granlc.run_command``: cli/driver/Driver.hpp) with ``--json --quiet --out FILE``;
the result is its JSON summary plus the file read by ``load`` under "data". Direct path
(equilibrium without ``out``/``config``): the command's own computation and layout without
a file (``_granlc.direct_equilibrium``: python/DirectEquilibrium.hpp).
"""
import json
import math
import os
import tempfile

from . import _granlc
from ._load import load
from ._parameters import FRONT_END_KEYWORDS, to_parameters, value_text

InputError = _granlc.InputError
NumericalError = _granlc.NumericalError


def _numeric(v):
    if isinstance(v, list):
        return all(_numeric(x) for x in v)
    return v is None or (isinstance(v, (int, float)) and not isinstance(v, bool))


def convert(v):
    """JSON summary values as Python values: null is NaN (the CLI writes non-finite
    numbers as null), non-empty lists of numbers numpy arrays."""
    import numpy as np

    if isinstance(v, dict):
        return {k: convert(x) for k, x in v.items()}
    if isinstance(v, list):
        if v and _numeric(v):
            return np.array(convert_nulls(v), dtype=float)
        return [convert(x) for x in v]
    return math.nan if v is None else v


def convert_nulls(v):
    if isinstance(v, list):
        return [convert_nulls(x) for x in v]
    return math.nan if v is None else v


def _error(command, status, err):
    """The exception for a non-zero exit status, with the CLI's message."""
    kinds = {2: ("error", InputError), 3: ("numerical error", NumericalError)}
    label, cls = kinds.get(status, ("internal error", RuntimeError))
    if status == 130:
        label = "interrupted"
    lines = err.decode("utf-8", "replace").splitlines()
    for prefix in (f"granlc {command}: {label}: ", "granlc: error: "):
        for line in reversed(lines):
            if line.startswith(prefix):
                return cls(line[len(prefix):])
    return cls(" ".join(lines) or f"granlc {command} failed with status {status}")


def _arguments(command, out, front, given, positionals):
    args = [command, "--json", "--quiet", f"--out={out}"]
    if "config" in front:
        args.append(f"--config={value_text(front['config'])}")
    for key, text in given:  # --key=VALUE, so that a value may start with '-'; "" apart
        args += [f"--{key}={text}"] if text else [f"--{key}", ""]
    return args + ["--"] + [os.fspath(p) for p in positionals]


def _summary(out):
    lines = out.decode("utf-8", "replace").strip().splitlines()
    return convert(json.loads(lines[-1]))


def run_command(command, positionals, kw):
    """Run `granlc COMMAND` with keywords `kw`: the summary dict with the file under "data"."""
    front = {k: kw.pop(k) for k in FRONT_END_KEYWORDS if k in kw}
    given = to_parameters(command, kw)
    with tempfile.TemporaryDirectory(prefix="granlc-py-") as tmp:
        out = os.fspath(front["out"]) if "out" in front else os.path.join(tmp, f"granlc-{command}.h5")
        status, stdout, stderr = _granlc.run_command(_arguments(command, out, front, given, positionals))
        if status != 0:
            raise _error(command, status, stderr)
        result = _summary(stdout)
        result["data"] = load(out)
    result["output"] = out if "out" in front else None
    return result


def run_equilibrium(kw):
    """equilibrium: the direct path unless a file is asked for (out) or read (config)."""
    if any(k in kw for k in FRONT_END_KEYWORDS):
        return run_command("equilibrium", [], kw)
    summary, data = _granlc.direct_equilibrium(to_parameters("equilibrium", kw))
    result = convert(json.loads(summary))
    result["output"] = None
    result["data"] = data
    return result
