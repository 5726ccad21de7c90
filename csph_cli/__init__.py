"""csph: 2D weakly compressible SPH for wave flumes (Yeganeh-Bakhtiary et al. 2010)."""

__version__ = "0.1.0"
