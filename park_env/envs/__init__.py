"""Gymnasium environments of park_env: configuration, suites, metrics and rendering."""
