# Software of every rule (documentation and `--sdm conda`); the default run uses the active venv.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python>=3.11
  - numpy>=2.0
  - scipy>=1.14
  - pandas>=2.2
  - statsmodels>=0.14
  - scikit-posthocs>=0.9
  - matplotlib>=3.9
  - pyyaml>=6.0
  - jsonschema>=4.20
  - pip
  - pip:
      - -e ../..
