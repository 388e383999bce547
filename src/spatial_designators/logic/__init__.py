"""The logic engine: s-expression terms, unification and a lazy Prolog-style rule base.

A re-creation of CRAM's ``cram_prolog`` as far as location designators need it::

    from spatial_designators.logic import RuleBase

    rb = RuleBase()
    rb.add("(<- (p ?x) (member ?x (1 2)))")
    list(rb.query("(p ?x)"))  # [{"?x": 1}, {"?x": 2}]

See :mod:`.terms` for what a term is, :mod:`.reader` for the syntax, :mod:`.unify` for the
unification rules, :mod:`.solver` for how cut and laziness work and :mod:`.builtins` for the
built-in predicates.

Every query is bounded: proof depth (``max_depth``, :class:`SolveDepthError`), inference steps
(``max_steps``, :class:`StepLimitError`) and the length of lists the built-ins build
(``max_list_length``, :class:`ListLengthError`); set them on :class:`RuleBase` (and
``max_steps`` per query). Comparison, unification and copying of terms are iterative.
"""

from __future__ import annotations

from .compare import terms_equal as terms_equal
from .compare import unique_terms as unique_terms
from .errors import BuiltinArgumentError as BuiltinArgumentError
from .errors import InvalidClauseError as InvalidClauseError
from .errors import ListLengthError as ListLengthError
from .errors import ResourceLimitError as ResourceLimitError
from .errors import SolveDepthError as SolveDepthError
from .errors import StepLimitError as StepLimitError
from .errors import TermDepthError as TermDepthError
from .errors import UnknownFunctionError as UnknownFunctionError
from .reader import MAX_DEPTH as MAX_DEPTH
from .reader import read as read
from .reader import read_all as read_all
from .reader import to_text as to_text
from .rulebase import DEFAULT_MAX_DEPTH as DEFAULT_MAX_DEPTH
from .rulebase import DEFAULT_MAX_LIST_LENGTH as DEFAULT_MAX_LIST_LENGTH
from .rulebase import DEFAULT_MAX_STEPS as DEFAULT_MAX_STEPS
from .rulebase import HostPredicate as HostPredicate
from .rulebase import RuleBase as RuleBase
from .substitution import Substitution as Substitution
from .terms import FreshVar as FreshVar
from .terms import Symbol as Symbol
from .terms import Term as Term
from .terms import Var as Var
from .terms import fresh_var as fresh_var
from .terms import is_number as is_number
from .terms import term_variables as term_variables
from .terms import to_python as to_python
from .terms import to_term as to_term
from .unify import atoms_equal as atoms_equal
from .unify import is_ground as is_ground
from .unify import substitute as substitute
from .unify import unify as unify
from .unify import walk as walk

__all__ = [
    "DEFAULT_MAX_DEPTH",
    "DEFAULT_MAX_LIST_LENGTH",
    "DEFAULT_MAX_STEPS",
    "MAX_DEPTH",
    "BuiltinArgumentError",
    "FreshVar",
    "HostPredicate",
    "InvalidClauseError",
    "ListLengthError",
    "ResourceLimitError",
    "RuleBase",
    "SolveDepthError",
    "StepLimitError",
    "Substitution",
    "Symbol",
    "Term",
    "TermDepthError",
    "UnknownFunctionError",
    "Var",
    "atoms_equal",
    "fresh_var",
    "is_ground",
    "is_number",
    "read",
    "read_all",
    "substitute",
    "term_variables",
    "terms_equal",
    "to_python",
    "to_term",
    "to_text",
    "unify",
    "unique_terms",
    "walk",
]
