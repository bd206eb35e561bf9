"""The built-in checks of ``expect:``, one module per key (``<key>.py``: ``evaluate``).

Each check's file model is in ``shotkit.shotfile.expect`` (its registry, ``CHECKS``,
names the evaluator by path); ``common.py`` has the result and its helpers.
"""
