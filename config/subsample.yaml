# The study on its subsample only: draw 0 of each of the 3240 distributions in every preset (the
# populations are still all drawn, as the h_th and convention studies sample them). Merged on top of
# config/config.yaml:  snakemake --cores 2 --configfile config/subsample.yaml
resolve:
  draws: [0]               # the headline preset (paper) resolves the subsample too
