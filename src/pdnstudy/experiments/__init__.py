"""The experiments of Section 4: regulation, disturbance and owl tracking (``runs``), the Monte Carlo under
parametric uncertainty (``montecarlo``), and the result tables of the output contract (``tables``).
Importing this package imports none of them."""
