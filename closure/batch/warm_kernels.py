"""Preloaded by the forkserver of `process_pool`: the compiled kernel, loaded once.

Importing this module calls `closure.kernels.warm()`, so every worker the
server forks starts with the kernel of `force_closure` in memory instead of
importing numba and reading its disk cache in every worker.
"""

from .. import kernels

kernels.warm()
