rule workspace:
    """Fig. 1b: the 100 desired positions, 50 training / 50 held-out."""
    input:
        lib=lib("workspace", "model"),
    output:
        points="results/workspace/points.csv",
    params:
        cfg=sections(config, "workspace", "plant"),
        setpoints_deg=[config["regulation"]["setpoint_deg"], *config["montecarlo"]["setpoints_deg"]],
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/workspace.log",
    script:
        "../scripts/workspace.py"
