"""InputError: bad input (a missing dataset, a malformed file); main.py exits with status 2
and the granlc command reports the message as a granlc InputError."""


class InputError(Exception):
    pass
