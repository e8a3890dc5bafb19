"""pdnstudy: a reproducible audit of PD control with RBF-network gains (Muñiz-Montero et al., 2025)."""

__version__ = "0.1.0"
