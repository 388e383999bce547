"""Spatial relations: closest edges, directional fields, near/far radii, table-setting slots.

The geometry modules are pure numpy; the rule modules that turn designator properties into
costmaps build on them.
"""
