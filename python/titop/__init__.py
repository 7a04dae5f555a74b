"""titop -- ctypes binding of libtitop (uncertain LFT models of flexible spacecraft).

Parameters (Param), uncertain LFTs with their algebra, evaluation, sampling and reduction
(LFT), the TITOP elements and the tree assembly (Body, Tree), spacecraft specs (Spec), and
the .mat / CSV export (LFT.write_mat, LFT.read_mat, LFT.write_csv, LFT.write_samples), and the
nonlinear simulator (Sim: runs, numpy histories, linearisation, controllers).
Matrices are numpy arrays; the library's column-major storage maps to Fortran order.
Every library failure raises titop.Error carrying the library's message.

The shared library is found through $TITOP_LIB, else next to this package in a build tree
(build/libtitop.so), else by the system loader. Runs on Debian's /usr/bin/python3 with
python3-numpy.
"""
from ._lib import Error, version
from .lft import LFT, Param
from .elements import Body, Tree
from .spec import Spec
from . import metrics
from .sim import Sim

__all__ = ["Error", "Param", "LFT", "Body", "Tree", "Spec", "metrics", "Sim", "version"]
