"""park_env: a benchmark for continuous-curvature parallel parking."""

__version__ = "0.1.0"
