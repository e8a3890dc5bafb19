"""The pipeline's stage functions, one module per rule (``docs/architecture.md``, "A new stage").

``<rule>.run(job)`` does what the rule's job does: ``job`` carries the files Snakemake gives the job
(``input``, ``output``, ``log``), its ``params`` (the key's record), ``wildcards``, ``rule`` and its
``logger`` (``job.job_log``). The rules call them from ``run:`` blocks through ``job.run_job``, in threads
of the Snakemake process with the default profile, or in a job process of their own on a cluster.
Each starts with ``pdnstudy.verify.start_job`` (inputs checked against their manifests) and ends with
``finish_job`` (the stage's manifest). Importing this package imports no stage.
"""
