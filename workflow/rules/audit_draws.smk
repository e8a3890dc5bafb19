# The default's audit over its independent Monte Carlo draws and its margin curve (pdnstudy.audit.draws):
# not a keyed stage; it reads the audits of the default's draws (config `draws`).
rule audit_draws:
    """The default's audit over its independent Monte Carlo draws (config `draws`): every result claim's verdict
    in each draw and the range of the headline's counts; and the margin curve (the default's counts under
    scaled margins)."""
    input:
        unpack(lambda w: audit_table_paths(BY_KEY["audit"][KEY["audit"]]["inputs"])),
        audits=DRAW_AUDITS,
        manifests=[a.replace("audit.csv", "manifest.json") for a in DRAW_AUDITS],
        claims="data/claims.yaml",
        margins="data/margins.yaml",
        cfg=snapshot("definitions"),
        lib=lib("audit_draws"),
    output:
        draws=f"results/audit_draws/{DRAWS_KEY}/draws.csv",
        counts=f"results/audit_draws/{DRAWS_KEY}/count_range.csv",
        margin_curve=f"results/audit_draws/{DRAWS_KEY}/margin_curve.csv",
    conda:
        "../envs/pdnstudy.yaml"
    log:
        "logs/audit_draws/draws.log",
    script:
        "../scripts/audit_draws.py"
