"""A first designator: the resolver, a rule, a generator and a validator.

Run: ``python examples/01_first_designator.py``
"""

from spatial_designators.designators import Resolver
from spatial_designators.errors import DesignatorResolutionError

resolver = Resolver()

# A (pose P) property resolves to that pose through the rule-based generator.
here = resolver.location("((pose (1.0 2.0 0.0)))")
print("pose designator ->", here.reference())

# Generators propose candidates, validators judge them (lower priority runs first).
resolver.register_generator("grid", lambda d: ((x, 0.0) for x in range(10)), priority=20)
resolver.register_validator("even-x", lambda d, s: s[0] % 2 == 0, priority=5)
d = resolver.location()
print("first solution   ->", d.reference())
print("next solution    ->", d.next_solution().reference())
print("chain            ->", list(resolver.location().solutions()))

# An impossible description fails with diagnostics.
resolver.register_validator("never", lambda d, s: False, priority=6)
try:
    resolver.location().reference()
except DesignatorResolutionError as e:
    print("unresolvable     ->", e)
