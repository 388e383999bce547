"""The codes of the solving machine: predicate-table entry kinds, control constructs, choice points.

Shared by the rule base (which refuses clauses for a control construct) and the machine
(:mod:`.solver`, which dispatches on the codes).
"""

from __future__ import annotations

from types import MappingProxyType

# Entry kinds of the predicate table.
CONTROL, DET, NONDET, CLAUSES = 0, 1, 2, 3

(AND, OR, NOT, TRUE, FAIL, CUT, ONCE, CALL, ITE, SOFT, FINDALL, BAGOF, SETOF, FORALL) = range(14)

CONTROL_ARITY: MappingProxyType[str, tuple[int, int, int]] = MappingProxyType(
    {  # name -> (code, minimum arity, maximum arity)
        "and": (AND, 0, 1 << 30),
        "or": (OR, 0, 1 << 30),
        "not": (NOT, 1, 1),
        "true": (TRUE, 0, 0),
        "fail": (FAIL, 0, 0),
        "cut": (CUT, 0, 0),
        "once": (ONCE, 1, 1),
        "call": (CALL, 1, 1 << 30),
        "->": (ITE, 2, 3),
        "*->": (SOFT, 2, 3),
        "findall": (FINDALL, 3, 3),
        "bagof": (BAGOF, 3, 3),
        "setof": (SETOF, 3, 3),
        "forall": (FORALL, 2, 2),
    }
)

# Choice-point kinds.
CP_ITER, CP_CLAUSES, CP_BRANCH, CP_RESUME, CP_SOFT, CP_COLLECT = range(6)
