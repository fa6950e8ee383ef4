"""The MuJoCo executor (issue 3, in progress): the robot model and the arena builder.

``mjcf`` is pure (no MuJoCo import); ``model`` compiles it.
"""
