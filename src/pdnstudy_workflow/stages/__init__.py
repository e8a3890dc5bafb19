"""The keyed stages, one module per stage (``docs/architecture.md``, "A new stage"): its registry entry
(``STAGE``) and the function its rule's job runs; the Monte Carlo's chunk job is a module of its own.

``<rule>.run(job)`` does what the rule's job does: ``job`` carries the files Snakemake gives the job
(``input``, ``output``, ``log``), its ``params`` (the key's record), ``wildcards``, ``rule`` and its
``logger`` (``job.job_log``). The rules call them from ``run:`` blocks through ``workers.run_stage``: in warm
worker processes of a local run on several cores, in the job's own thread otherwise (``job.run_job``).
Each starts with ``pdnstudy_workflow.verify.start_job`` (inputs checked against their manifests) and ends with
``finish_job`` (the stage's manifest). Importing this package imports no stage.
"""
