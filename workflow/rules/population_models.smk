# MBHB population-model library (paper Sect. 4.1; docs/population_models.md):
# all candidate combinations of GSMF x pair fraction x merger timescale x MBH-bulge relation,
# their GWB amplitude A_yr, and the n_models selected in the A_yr range.


rule population_models:
    output:
        candidates=results("model_library/candidates.csv"),
        models=results("model_library/models.csv"),
        provenance=results("model_library/models.provenance.json"),
    log:
        results("logs/population_models.log"),
    params:
        section=config["population_models"],
    script:
        "../scripts/population_models.py"


ALL_TARGETS.extend(
    [
        rules.population_models.output.models,
        rules.population_models.output.candidates,
    ]
)
