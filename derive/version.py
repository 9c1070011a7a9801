"""The toolkit version (one place, read by the package, the CLI and the code generators)."""

__version__ = "0.1.0"
