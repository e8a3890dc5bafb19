"""The paper's method (Section 3.1, 4.1): the 100 workspace points, the gain calibration (a sweep of every
candidate gain, then the choice among them), the RBF interpolation networks (eq. 9-12) and the owl path.

Modules: ``workspace``, ``calibration``, ``calibration_sweep``, ``rbf``, ``owl``.
Importing this package imports none of them."""
