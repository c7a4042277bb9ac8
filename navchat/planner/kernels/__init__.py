"""The planner's compiled kernels: the loops numba compiles, and how they are run.

Each module here holds only loops over numpy arrays in the subset of Python
that numba compiles, and imports nothing but numpy and each other, so that
``setup.py`` can compile them ahead of time (:mod:`~navchat.planner.kernels.aot`)
without the rest of nav-chat. The planner's own modules call them:

* :mod:`~navchat.planner.kernels.greatcircle` -- great-circle metres on radians;
* :mod:`~navchat.planner.kernels.segments` -- letters along straight segments, shortcuts;
* :mod:`~navchat.planner.kernels.search` -- the product A* and its heuristic;
* :mod:`~navchat.planner.kernels.staged` -- where the automaton moves on;
* :mod:`~navchat.planner.kernels.semantic` -- the semantic filter's A*;
* :mod:`~navchat.planner.kernels.corners` -- the first corner that keeps the letters;
* :mod:`~navchat.planner.kernels.visibility` -- the lazy A* over candidate corners.

:mod:`~navchat.planner.kernels.compiled` decides, once per process, whether
they run compiled ahead of time or under numba's JIT.
"""
