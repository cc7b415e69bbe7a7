"""The one exception type a user may cause.

Anything raised as `UserError` is a problem with the user's input (a file, a
flag, a YAML field); the command line prints its message as one line on
stderr and exits with status 2. Every other exception is a bug and keeps its
traceback.
"""


class UserError(Exception):
    """Bad input from the user: shown as one line, exit status 2."""
