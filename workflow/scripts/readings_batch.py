"""Rule `readings_batch`: the small stages of a batch of readings, in this one process (pdnstudy.batch)."""
from pdnstudy.batch import run_jobs
from pdnstudy.io import get_logger, write_json

sm = snakemake  # noqa: F821
log = get_logger(sm.log[0], name="pdnstudy.batch")
stages = sm.params.stages
log.info("batch %s: %d readings, %d stage keys, %d jobs", sm.wildcards.batch, len(sm.params.readings), len(stages),
         sum(len(s["jobs"]) for s in stages))
done = run_jobs(stages, log)
write_json({"batch": sm.wildcards.batch, "readings": sm.params.readings,
            "stages": [[s["stage"], s["key"]] for s in stages], **done}, sm.output.marker)
log.info("batch %s done: %d stage keys run, %d reused", sm.wildcards.batch, len(done["ran"]), len(done["reused"]))
