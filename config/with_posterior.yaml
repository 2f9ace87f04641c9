# The full study with the posterior check of the Fisher errors in `rule all` (docs/fisher.md,
# "Posterior check"; needs the `posterior` extra, about 3 h more on 2 cores): the comparison report
# then states, per parameter, above which SNR the Fisher errors can be quoted, and each Fisher claim
# of the SKA gets the check's verdict. Layered on config/config.yaml:
#   snakemake --cores 2 --configfile config/with_posterior.yaml
resolve:
  posterior:
    in_report: true
