"""walkrun's typed errors (include/walkrun/core/errors.h, include/walkrun/io/plan_reader.h) as Python exceptions.

The C++ module raises these with the fields the C++ types carry; str(error) is the C++ message.
"""


class ScenarioError(ValueError):
    """An invalid scenario: which field, what was expected, what was found.

    Attributes:
        field: the field path, e.g. ``sequences[1].footsteps[0].foot`` (``line L, column C`` for YAML syntax).
        expected: what is wrong, starting with "expected", e.g. ``expected a positive finite number``.
        got: the value found, e.g. ``-1``.
        path: the scenario file, when it came from one (else None).
    """

    def __init__(self, message, field="", expected="", got="", path=None):
        super().__init__(message)
        self.field = field
        self.expected = expected
        self.got = got
        self.path = path


class PlanningError(ValueError):
    """A valid scenario the planner cannot follow (an unreachable apex, a pulling leg force, ...).

    Attributes:
        sequence: index of the scenario sequence (None when unknown).
        where: the stance or phase within it, e.g. ``stance 3`` ("" if not specific).
        reason: what is wrong, in the form "expected ..., got ...".
        limit: the limit that was hit, with its value and unit ("" if none).
    """

    def __init__(self, message, sequence=None, where="", reason="", limit=""):
        super().__init__(message)
        self.sequence = sequence
        self.where = where
        self.reason = reason
        self.limit = limit


class PlanFormatError(ValueError):
    """A plan.json that is not a plan walkrun can load (walkrun.load_plan).

    Attributes:
        path: the file read.
        field: the JSON path of the offending value, e.g. ``phases[3].segment.x[2]`` (``byte N`` for bad JSON).
        expected: what was expected, starting with "expected".
        got: what was found ("nothing" for a missing key).
    """

    def __init__(self, message, path="", field="", expected="", got=""):
        super().__init__(message)
        self.path = path
        self.field = field
        self.expected = expected
        self.got = got


class FileError(OSError):
    """A file that cannot be read or written; the message names it and the reason."""
