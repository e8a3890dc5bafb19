"""The statistics of Section 4.2: the tests (``tests``: Lilliefors, Kruskal–Wallis, Dunn, the paired
tests), the bootstrap (``bootstrap``: percentile CIs of medians, plain, stratified and paired), and the Monte
Carlo tables built from them (``analysis``). Importing this package imports none of them."""
