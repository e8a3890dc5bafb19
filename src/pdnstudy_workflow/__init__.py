"""The pipeline's plumbing, beneath the Snakemake rules: what a stage is and where its files go.

* ``registry``: the stages (the config entries each key covers, the stages each reads, its files, the rule
  that writes its manifest, its chunks) and the result tables;
* ``keys``: content-addressed stage keys from the config entries and upstream keys;
* ``layout``: the paths of a stage's files under ``results/<stage>/<key>/``;
* ``deps``: the library files a script imports (a rule's code inputs);
* ``verify``: manifests, the checks of what a stage reads, the start and end of a job;
* ``stages``: one function per rule (``stages.<rule>.run``), the job runner and the worker pool.

It imports the library below it (``config``, ``io`` and, in the stages, the science modules and the
audit); of the library, only ``cli`` and ``readings.jobs`` (the readings' DAG helpers) import it.
Importing this package imports none of its modules.
"""
