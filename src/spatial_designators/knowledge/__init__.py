"""The knowledge base: object types, table-setting slots and global numbers, as data.

The packaged ``default.toml`` holds the thesis (2012) values; :class:`Knowledge` loads and
validates it (or any other document), hands out frozen values, and makes overridden copies.
:func:`install_knowledge` shows it to the rule engine: the three costmap facts rules read
(:func:`knowledge_facts`) and the host predicate ``(knowledge KEY ?value)``.
:func:`knowledge_for_world` adds derived entries for the types a world registered (scene
``object_types``) that the knowledge base does not know.
"""

from __future__ import annotations

from .base import Knowledge as Knowledge
from .base import deep_merge as deep_merge
from .facts import KnowledgePredicate as KnowledgePredicate
from .facts import install_knowledge as install_knowledge
from .facts import knowledge_entries as knowledge_entries
from .facts import knowledge_facts as knowledge_facts
from .model import SHAPE_CLASSES as SHAPE_CLASSES
from .model import SUPPORT_SIDES as SUPPORT_SIDES
from .model import GlobalSettings as GlobalSettings
from .model import ObjectTypeInfo as ObjectTypeInfo
from .model import PlacedTypeInfo as PlacedTypeInfo
from .model import ShapeClass as ShapeClass
from .model import SupportInfo as SupportInfo
from .model import SupportPaddings as SupportPaddings
from .model import SupportSide as SupportSide
from .model import TableSettingInfo as TableSettingInfo
from .schema import KnowledgeValueError as KnowledgeValueError
from .schema import UnknownKnowledgeKeyError as UnknownKnowledgeKeyError
from .world_types import knowledge_for_world as knowledge_for_world
