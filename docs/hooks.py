"""mkdocs hooks (mkdocs.yml, ``hooks:``): the docstrings' Sphinx roles, read as plain code.

Some docstrings name objects the Sphinx way (:func:`load_shot`); markdown renders the
role as text before the code span. The role is dropped, the code span kept.
"""

from __future__ import annotations

import re
from typing import Any

_ROLE = re.compile(r":(?:func|class|meth|mod|attr|data|obj|exc):(?=<code)")


def on_page_content(html: str, **kwargs: Any) -> str:
    return _ROLE.sub("", html)
