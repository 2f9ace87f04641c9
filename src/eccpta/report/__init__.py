"""The study's headline table and the comparison with the paper (results/tables, results/report)."""
