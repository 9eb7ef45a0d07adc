"""Agents for park_env: the expert, baselines and learned policies."""
