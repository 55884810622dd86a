"""Exceptions of the vtolkit module."""


class ScenarioError(ValueError):
    """A scenario or an override is invalid (the CLI's exit status 2).

    ``str(err)`` is the message ``vtolkit run`` prints on stderr, ``file:line:col: key: message``.
    Attributes: ``file`` (the scenario's source: its path, ``<string>``, ``<dict>`` or
    ``<command line --set>`` for an override), ``line`` and ``column`` (1-based), ``key`` (the dotted
    key, or ``""``) and ``message`` (what was expected, without the location).
    """

    def __init__(self, text, file="", line=1, column=1, key="", message=None):
        super().__init__(text)
        self.file = file
        self.line = line
        self.column = column
        self.key = key
        self.message = text if message is None else message

    def __reduce__(self):  # picklable with its attributes (for process pools)
        return (type(self), (str(self), self.file, self.line, self.column, self.key, self.message))
