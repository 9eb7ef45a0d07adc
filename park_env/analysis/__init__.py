"""Analyses of the planner over families of scenes (core only: no gymnasium)."""
