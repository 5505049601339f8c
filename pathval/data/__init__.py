"""Bundled example tasks (shipped with the package)."""
