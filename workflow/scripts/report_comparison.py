"""Rule report_comparison: the headline table and the comparison with the paper."""

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from eccpta.constants import YR
from eccpta.provenance import atomic_output, write_csv
from eccpta.report.comparison import comparison_markdown, comparison_summary, comparison_table
from eccpta.report.headline import headline_table
from eccpta.report.posterior_check import posterior_section
from eccpta.resolve.catalogue import read_resolved

sm = snakemake
presets = sm.params.presets
sources = {p: pd.concat([read_resolved(f)[0] for f in sm.input[f"resolved_{p}"]], ignore_index=True) for p in presets}
fisher = {
    p: pd.concat(
        [pd.read_csv(f, keep_default_na=False, na_values=[""]) for f in sm.input[f"fisher_{p}"]], ignore_index=True
    )
    for p in presets
}
spans = {a: float(t) * YR for a, t in sm.params.span_yr.items()}
spans["ska_white"] = spans["ska"]
drift = {p: pd.concat([pd.read_csv(f) for f in sm.input[f"drift_{p}"]], ignore_index=True) for p in presets}
drift_files = [f for p in presets for f in sm.input[f"drift_{p}"]]
n_resolved = sum(len(sm.input[f"resolved_{p}"]) for p in presets)
n_fisher = sum(len(sm.input[f"fisher_{p}"]) for p in presets)
headline = headline_table(
    pd.read_csv(sm.input.presets),
    sources,
    fisher,
    spans,
    sm.params.subsample_draws,
    drift,
    snr_thresholds=sm.params.custom_snr_threshold,
)
write_csv(sm.output.headline, headline, float_format="%.6g")
conventions = pd.read_csv(sm.input.conventions)
context = {
    "headline_preset": presets[0],
    "conventions": conventions,
    "decomposition": pd.read_csv(sm.input.decomposition),
    "fisher": fisher[presets[0]],
}
if sm.input.robustness:
    context["robustness"] = pd.read_csv(sm.input.robustness[0])
sections = []
if sm.input.posterior:
    context["posterior"], context["posterior_by_e"] = (pd.read_csv(path) for path in sm.input.posterior)
    context["posterior_preset"] = sm.params.posterior_preset
    sections = posterior_section(
        context["posterior"],
        fisher.get(sm.params.posterior_preset),
        sm.params.posterior_preset,
        by_e=context["posterior_by_e"],
    )
table = comparison_table(headline, context, presets)
write_csv(sm.output.table, table)
cited = [
    sm.output.headline,
    sm.input.presets,
    sm.input.conventions,
    sm.input.decomposition,
    *sm.input.robustness,
    *sm.input.posterior,
    *drift_files,
    f"{n_resolved} resolved catalogues (resolve/<preset>/chunk~*.h5)",
    f"{n_fisher} Fisher tables (fisher/<preset>/fisher_chunk~*.csv)",
]
with atomic_output(sm.output.markdown) as tmp:
    tmp.write_text(
        comparison_markdown(
            table,
            headline_preset=presets[0],
            sources=cited,
            summary=comparison_summary(headline, presets, conventions),
            sections=sections,
        )
    )
print(table[["key", *(c for c in table.columns if c.startswith("verdict_"))]].to_string(index=False), file=sys.stderr)
