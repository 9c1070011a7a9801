"""The generated C library for Python, and where the package finds its files. Imports nothing of the
derivation: it only runs the committed generated C.

* ``compiled``: the library compiled into the package at install time (no compiler at run time);
* ``cbridge``: the library compiled now, for tests that vary compiler, flags or sources;
* ``clib``: the ctypes wrapper both use; ``batch.c``: the C batch shim both compile;
* ``resources``: templates and generated files, from the checkout or the installed package;
* ``digest``: the sha256 that ties a compiled module to its generated C sources.
"""
