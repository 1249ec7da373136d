"""Shared helpers for the crossdyn post-processing scripts: now the
crossdyn package's crossdyn.plot (python/crossdyn/plot.py), found beside
this script (../python) or installed; this module re-exports it so that
`import xdplot` keeps working."""
import os
import sys

def _find_package():
    """Use the crossdyn package beside this script (the source or build
    tree: ../python), else the installed one."""
    here = os.path.dirname(os.path.abspath(__file__))
    for d in (os.path.join(here, "..", "python"),
              os.path.join(here, "..", "..", "python")):
        if os.path.isfile(os.path.join(d, "crossdyn", "__init__.py")):
            sys.path.insert(0, os.path.abspath(d))
            return


_find_package()
from crossdyn.plot import *  # noqa: E402,F401,F403
from crossdyn.plot import plt  # noqa: E402,F401
