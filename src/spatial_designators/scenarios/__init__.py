"""Scenarios: the thesis's table setting in projection, its pictures and reports."""
