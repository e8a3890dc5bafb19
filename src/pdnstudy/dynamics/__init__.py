"""The arm and its closed loop: Table 1's model (eq. 1-2), the control laws (eq. 5, 8, 18), the sampled-data
simulator and its continuous-time twin, the metrics (eq. 19-20, settling, torques), the metric bank (every
declared definition measured in one pass) and the Lyapunov check (eq. 13-17).

Modules: ``model``, ``controllers``, ``simulate``, ``continuous``, ``metrics``, ``metric_bank``, ``stability``.
Importing this package imports none of them."""
