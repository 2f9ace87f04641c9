"""Rule gallery: the results gallery (Markdown page and reduced PNGs) from a finished run."""

import json
import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w")

from eccpta.provenance import atomic_output
from eccpta.report.gallery import (
    gallery_markdown,
    headline_markdown,
    nres_markdown,
    read_headline,
    shrink_png,
    summary_lines,
)

sm = snakemake
page = Path(sm.output.page)
figures = []
for source, target, title in zip(sm.input.figures, sm.output.figures, sm.params.titles, strict=True):
    with atomic_output(target) as tmp:
        shrink_png(source, tmp)
    figures.append((title, Path(target).relative_to(page.parent).as_posix()))
headline = read_headline(sm.input.headline)
text = gallery_markdown(
    provenance=json.loads(Path(sm.input.provenance).read_text()),
    provenance_path=sm.input.provenance,
    config_name=sm.params.config_name,
    summary=summary_lines(Path(sm.input.comparison).read_text()),
    nres=nres_markdown(headline),
    headline=headline_markdown(headline, sm.params.e0),
    figures=figures,
)
with atomic_output(page) as tmp:
    tmp.write_text(text)
print(f"{page}: {len(figures)} figures", file=sys.stderr)
