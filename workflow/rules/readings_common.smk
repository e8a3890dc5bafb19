# Helpers of the reading-space rules (workflow/rules/readings.smk): the inputs of the tables and figures.
# The reading space (docs/reading_space.md): the design's readings (the default, one axis at a time, the
# posterior's factor grid, the seed replicates) are variants in BY_KEY (common.smk), known at parse time, so
# their stages have the ordinary keys and run as the ordinary keyed jobs of the ordinary rules; no reading
# waits for another's audit (no checkpoint).


def reading_audit(rid):
    return stage_path("audit", READING_RECORDS[rid]["audit"]["key"], "audit")


def row_audits(rows):
    """The audits of the readings ``rows`` as inputs (the script reads them from the rows' audit keys)."""
    return {"audits": sorted({reading_audit(r["reading_id"]) for r in rows})}


# What the latents read (pdnstudy.readings.latents): the default's regulation (its series, which the
# regulation stage wrote) and the config's sections of the regulation, registered at parse time like every
# snapshot.
LATENT_CONFIG = snapshot("seed", "simulation", "plant", "controllers", "metrics", "regulation", "calibration")


def readings_inputs(wildcards):
    return {**row_audits(READING_ROWS), "space": READING_SPACE_FILE, "claims": "data/claims.yaml",
            "likelihood": "data/likelihood.yaml", "cfg": LATENT_CONFIG,
            "series": stage_path("regulation", READING_RECORDS["default"]["regulation"]["key"], "series"),
            "style": "workflow/report/pdnstudy.mplstyle", "lib": lib("readings")}


def row_params(rows):
    return [{"reading_id": r["reading_id"], "role": r["role"], "reading": r["reading"],
             "overrides": r.get("overrides", {}), "audit_key": READING_RECORDS[r["reading_id"]]["audit"]["key"]}
            for r in rows]
