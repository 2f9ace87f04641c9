"""The results gallery's pieces: PNG reduction, the N_res and headline tables, the summary."""

import numpy as np
import pandas as pd
from PIL import Image

from eccpta.report.gallery import config_label, headline_markdown, nres_markdown, shrink_png, summary_lines


def test_a_large_png_is_reduced_below_the_limit_deterministically(tmp_path):
    rng = np.random.default_rng(0)
    Image.fromarray(rng.integers(0, 256, (900, 900, 3), dtype=np.uint8)).save(tmp_path / "big.png")
    assert (tmp_path / "big.png").stat().st_size > 2_000_000
    shrink_png(tmp_path / "big.png", tmp_path / "a.png", max_bytes=300_000)
    shrink_png(tmp_path / "big.png", tmp_path / "b.png", max_bytes=300_000)
    assert (tmp_path / "a.png").stat().st_size <= 300_000
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    assert Image.open(tmp_path / "a.png").width < 900


def test_a_small_png_is_copied_unchanged(tmp_path):
    Image.new("RGB", (50, 40), (10, 20, 30)).save(tmp_path / "small.png")
    shrink_png(tmp_path / "small.png", tmp_path / "out.png")
    assert (tmp_path / "out.png").read_bytes() == (tmp_path / "small.png").read_bytes()


def _headline():
    rows = [
        ("n_res", "paper", "all", "mpta", 0.0, "", 4, 2, 7, np.nan),
        ("n_res", "paper", "all", "ska", 0.0, "", 32, 24, 43, np.nan),
        ("n_res", "timing", "subsample", "ska", 0.0, "", 18, 11, 25, np.nan),
        ("median_z", "paper", "all", "ska", 0.0, "", 0.5, np.nan, np.nan, 120),
        ("median_z", "paper", "all", "ska", 0.5, "", 0.4, np.nan, np.nan, 100),
        ("white_excess", "timing", "subsample", "ska_white", np.nan, "median over e0", 0.31, np.nan, np.nan, np.nan),
    ]
    return pd.DataFrame(
        rows, columns=["quantity", "conventions", "populations", "array", "e0", "selection", "value", "p16", "p84", "n"]
    )


def test_nres_table_has_one_row_per_preset_and_e0():
    lines = nres_markdown(_headline()).splitlines()
    assert lines[0] == "| preset (populations) | e0 | mpta | ska |"
    assert lines[2:] == ["| paper (all) | 0 | 4 [2, 7] | 32 [24, 43] |", "| timing (subsample) | 0 | – | 18 [11, 25] |"]


def test_headline_table_keeps_the_requested_e0_and_the_rows_without_one():
    text = headline_markdown(_headline(), [0.0])
    assert "| median_z | ska | 0 |  | 0.5 (n = 120) | – |" in text
    assert "0.4" not in text  # e0 = 0.5 not requested
    assert "| white_excess | ska_white |  | median over e0 | – | 0.31 |" in text


def test_summary_is_the_text_between_the_title_and_the_table_notes():
    md = "# Title\n\nN_res line\n- published\n\nIn the table, ...\n| a |"
    assert summary_lines(md) == "N_res line\n- published"


def test_config_label_names_the_base_config_first_and_joins_the_overlays():
    assert config_label(["config/config.yaml"]) == "`config/config.yaml`"
    two = config_label(["config/with_posterior.yaml", "config/config.yaml"])
    assert two == "`config/config.yaml` with `config/with_posterior.yaml`"
    three = config_label(["config/config.yaml", "config/with_robustness.yaml", "config/with_posterior.yaml"])
    assert three == "`config/config.yaml` with `config/with_robustness.yaml` and `config/with_posterior.yaml`"
