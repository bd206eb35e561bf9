"""``shotkit check``: shots as CI regression tests.

``expectations.py`` evaluates a shot's ``expect:`` on a measured run; ``golden.py``
writes and compares the reviewable text goldens; ``artifacts.py`` draws what shows why a
check failed; ``run.py`` runs shots and gathers the verdicts; ``formats.py`` writes them
as a table, JSON, JUnit XML or GitHub annotations.
"""
