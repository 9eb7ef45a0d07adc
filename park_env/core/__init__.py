"""The pure core of park_env: vehicle, scene, exact geometry and the beta-spline planner.

Nothing here imports gymnasium, pygame or matplotlib.
"""
