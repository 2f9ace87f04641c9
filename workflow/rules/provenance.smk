# The run's provenance record: package version, git commit, the validated config.


rule provenance:
    output:
        results("provenance.json"),
    log:
        results("logs/provenance.log"),
    params:
        config=config,
    script:
        "../scripts/provenance.py"


ALL_TARGETS.append(rules.provenance.output[0])
