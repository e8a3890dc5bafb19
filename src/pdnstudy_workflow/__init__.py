"""The workflow package: the plumbing beneath the Snakemake rules, what a stage is and where its files go.

* ``registry``: the stages (each one's entry, read from its module ``stages.<stage>``: the config entries its
  key covers, the stages it reads, its files, the rule that writes its manifest, its chunks, the tables it
  publishes) and the result tables;
* ``keys``: content-addressed stage keys from the config entries and upstream keys;
* ``layout``: the paths of a stage's files under ``results/<stage>/<key>/``;
* ``deps``: the files of both packages a script imports (a rule's code inputs);
* ``verify``: manifests, the checks of what a stage reads, the start and end of a job;
* ``stages``: one module per keyed stage (its entry and ``run(job)``), the Monte Carlo's chunk job beside it;
* ``job``: one job in a process (its log, its failure in one line); ``workers``: the warm worker pool, and a
  job in a process of its own (``--sdm conda``);
* ``readings``: the reading space's stage records, audits and DAG helpers; ``cli``: the ``pdnstudy`` command.

It imports the science package ``pdnstudy`` (the config, files and, in the stages, the science they run); the
science imports nothing of it (``tests/workflow/test_packages.py``). Importing this package imports none of
its modules.
"""
