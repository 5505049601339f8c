"""pathval: certified validation of planar compliant-motion paths under uncertainty."""
__all__: list[str] = []
