# Software of every rule (documentation and `--sdm conda`); the default run uses the active venv.
# Python from conda-forge, every package at the exact version of requirements/lock.txt (the environment
# the committed reports were made with), then this project.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - pip:
      - -r ../../requirements/lock.txt
      - -e ../..   # its dependencies are all pinned above, so pip adds nothing
