"""pdnstudy: a reproducible audit of PD control with RBF-network gains (Muñiz-Montero et al., 2025): the science.

The model and its closed loop (``dynamics``), the paper's method (``method``), the experiments of Section 4
(``experiments``), their statistics (``stats``), the claims audit (``audit``), the reading space (``readings``),
the figures (``plots``) and the report's pages (``report``); the config and its checks (``config``,
``checks``) and file helpers (``io``). Arrays and tables in and out; no Snakemake and no result paths: the
workflow that runs it is the package ``pdnstudy_workflow``, which this one never imports.
"""

__version__ = "0.1.0"
