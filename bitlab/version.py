"""The package version, on floor 0 so that provenance records can read it without importing the package root."""

__all__ = ["__version__"]

__version__ = "0.1.0"
