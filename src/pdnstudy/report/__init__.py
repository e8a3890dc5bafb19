"""The reproduction report: its pages (``pages``: the headline and the detail pages, rendered from the
pipeline's tables) and the rows of its at-a-glance figures (``summary``). Importing this package imports
none of them."""
