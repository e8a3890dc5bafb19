# The config snapshots of the rules with fixed outputs (see snapshot() in common.smk).
localrules:
    config_snapshot,


rule config_snapshot:
    """The config entries a fixed-path rule reads, in a file named by their hash."""
    output:
        "results/config/{hash}.json",
    wildcard_constraints:
        hash=r"[0-9a-f]{12}",
    log:
        "logs/config_snapshot/{hash}.log",
    run:
        # in the config's own order (tables follow it); the name is the hash of the sorted content
        Path(output[0]).write_text(json.dumps(SNAPSHOTS[wildcards.hash], indent=2) + "\n")
