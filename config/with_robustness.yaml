# The full study with the robustness study in `rule all` (docs/resolve.md, "Which claims are
# robust"): the comparison report's cause column then cites, for each claim that differs, the
# variant that moves it most. Layered on config/config.yaml:
#   snakemake --cores 2 --configfile config/with_robustness.yaml
robustness:
  enabled: true
