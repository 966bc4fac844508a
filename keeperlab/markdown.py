"""A generated Markdown file read from another folder: the reproduction report is written for
``paper/README.md``, and the notebooks that write it show it from ``notebooks/`` (live, in
JupyterLab) and ``paper/notebooks/`` (executed). Relative links and images resolve against
the reader's folder, so they are rewritten for it."""

import os
import posixpath
import re

_LINK = re.compile(r"\]\(([^)\s]+)\)")  # the target of [text](target) and ![alt](target)
_ABSOLUTE = re.compile(r"^([a-zA-Z][a-zA-Z0-9+.-]*:|/|#)")  # a scheme, a root, an anchor


def rebase_links(markdown, written_for, read_from):
    """``markdown`` whose relative link targets resolve from folder ``written_for``, with
    those targets rewritten to resolve from folder ``read_from`` (URLs, absolute paths and
    in-page anchors are left alone)."""
    prefix = os.path.relpath(written_for, read_from).replace(os.sep, "/")

    def rebase(match):
        target = match.group(1)
        if _ABSOLUTE.match(target):
            return match.group(0)
        path, hash_, anchor = target.partition("#")
        return f"]({posixpath.normpath(posixpath.join(prefix, path))}{hash_}{anchor})"

    return _LINK.sub(rebase, markdown)
