"""Designators (location, object, action), their chains, and the resolution loop."""

from .description import MAX_NESTING as MAX_NESTING
from .description import MAX_PROPERTIES as MAX_PROPERTIES
from .description import DescriptionLimitError as DescriptionLimitError
from .designator import ActionDesignator as ActionDesignator
from .designator import Designator as Designator
from .designator import LocationDesignator as LocationDesignator
from .designator import ObjectDesignator as ObjectDesignator
from .designator import equate as equate
from .keys import SINGLE_VALUED_KEYS as SINGLE_VALUED_KEYS
from .keys import ConflictingValuesError as ConflictingValuesError
from .keys import EmptyDescriptionError as EmptyDescriptionError
from .resolver import DEFAULT_MAX_CONSECUTIVE_REJECTIONS as DEFAULT_MAX_CONSECUTIVE_REJECTIONS
from .resolver import ResolutionStats as ResolutionStats
from .resolver import Resolver as Resolver
from .resolver import SolutionStream as SolutionStream
from .rules import pose_from_term as pose_from_term
from .verdicts import Rejected as Rejected
from .verdicts import Verdict as Verdict
