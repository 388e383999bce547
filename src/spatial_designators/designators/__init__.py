"""Designators (location, object, action), their chains, and the resolution loop."""

from .designator import ActionDesignator as ActionDesignator
from .designator import Designator as Designator
from .designator import LocationDesignator as LocationDesignator
from .designator import ObjectDesignator as ObjectDesignator
from .designator import equate as equate
from .resolver import DEFAULT_MAX_CONSECUTIVE_REJECTIONS as DEFAULT_MAX_CONSECUTIVE_REJECTIONS
from .resolver import ResolutionStats as ResolutionStats
from .resolver import Resolver as Resolver
from .resolver import SolutionStream as SolutionStream
from .rules import pose_from_term as pose_from_term
from .verdicts import Verdict as Verdict
