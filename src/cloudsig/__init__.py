"""cloudsig: recognize objects from their 3-D point clouds with shape-distribution signatures.

The package implements the three phases of the dissertation the project reproduces
(data collection, Chapter 3; feature extraction, Chapter 4 and Appendix A; learning and
feature impact, Chapter 5) as pure, typed functions. The Snakemake workflow in the
repository root only wires them together.
"""

__version__ = "0.1.0"
