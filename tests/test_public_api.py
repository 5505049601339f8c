"""The public surface: every name a package exports exists."""
import exactgeo
import pathval


def test_every_public_name_is_importable():
    """Fails if a package's ``__all__`` lists a name the package does not define (then
    ``from exactgeo import *`` raises)."""
    for pkg in (exactgeo, pathval):
        missing = [n for n in pkg.__all__ if not hasattr(pkg, n)]
        assert not missing, f"{pkg.__name__}.__all__ names undefined {missing}"
