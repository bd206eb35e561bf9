"""Offline planning: guide paths found before the camera moves (``follow_plan``).

``guide.py`` is the pre-pass (a dynamic programme over time layers and candidate
camera positions, then a smoothing spline); ``follow.py`` the cost that follows the
guide and reports stalls; ``build.py`` the builder of ``follow_plan`` entries.
"""
