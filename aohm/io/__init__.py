"""File formats: figure files, the native film text, BVH, raster films (adapters by suffix)."""
