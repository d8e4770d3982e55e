"""granlc: orientation statistics of sheared elongated grains, from Python.

Each function runs the granlc command of the same name (docs/cli.md gives every parameter)
and returns its JSON summary as a dict, with the result file's contents under "data"
(the layout of ``load``). Keywords are the command's parameters with '_' for '-'
(``tail_tol`` for ``--tail-tol``), plus ``out`` (keep the result file there) and ``config``
(a TOML file, as ``--config``). Errors: ``InputError`` (a ValueError, the CLI's exit 2) with
the CLI's message, ``NumericalError`` (a RuntimeError, exit 3), TypeError for an unknown
keyword. See docs/python.md.
"""
from . import _granlc
from ._load import load
from ._parameters import keywords
from ._run import InputError, NumericalError, run_command, run_equilibrium

__version__ = _granlc.__version__
__all__ = ["solve", "equilibrium", "jeffery", "jsd", "analyze", "import_trajectory", "load", "parameters",
           "InputError", "NumericalError"]


def solve(**kw):
    """granlc solve: the steady state of the Smoluchowski equation (docs/solve.md)."""
    return run_command("solve", [], kw)


def equilibrium(**kw):
    """granlc equilibrium: every Maier-Saupe / Parsons-Lee branch (docs/model.md §2.1).
    Without ``out``/``config`` it runs directly, without a file ("data" has no /config)."""
    return run_equilibrium(kw)


def jeffery(**kw):
    """granlc jeffery: the noise-free Jeffery reference from an isotropic start."""
    return run_command("jeffery", [], kw)


def jsd(a, b, **kw):
    """granlc jsd A B: sqrt(JSD) between two polar distributions (granlc HDF5 or CSV files)."""
    return run_command("jsd", [a, b], kw)


def analyze(run, **kw):
    """granlc analyze RUN: re-measure a granlc dem run file with the paper's diagnostics."""
    return run_command("analyze", [run], kw)


def import_trajectory(*files, **kw):
    """granlc import FILE...: a LAMMPS / LIGGGHTS / MercuryDPM trajectory as a granlc run file
    (docs/import.md); give ``out`` to keep the run file for analyze and calibrate."""
    return run_command("import", list(files), kw)


def parameters(command):
    """{keyword: {"key", "type", "default", "unit", "help", "choices"}} of a command."""
    return dict(keywords(command))


def _document(function, command):
    rows = [f"    {name} = {p['default'] or repr('')}  ({p['type']}{', ' + p['unit'] if p['unit'] else ''})"
            for name, p in keywords(command).items()]
    function.__doc__ += "\n\nKeywords (defaults from the command's ParameterSet):\n" + "\n".join(rows)


for _function, _command in ((solve, "solve"), (equilibrium, "equilibrium"), (jeffery, "jeffery"),
                            (jsd, "jsd"), (analyze, "analyze"), (import_trajectory, "import")):
    _document(_function, _command)
