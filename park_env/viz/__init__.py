"""Drawing: :mod:`~park_env.viz.render` (top-down frames with pygame, for the envs'
``render()``) and :mod:`~park_env.viz.plotting` (matplotlib figures of plans and episodes).

Each module imports its drawing library at the top, so importing this package alone pulls in
neither; it imports :mod:`park_env.core` and the task layer, never the envs or the agents.
"""
