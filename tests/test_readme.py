"""The README works as written: its Python example runs, its links and the files it names exist."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_the_python_example_runs(capsys):
    (code,) = re.findall(r"```python\n(.*?)```", README, re.S)
    namespace = {}
    exec(compile(code, "README.md", "exec"), namespace)
    printed = [float(x) for x in capsys.readouterr().out.split()]
    assert len(printed) == 2 and all(x > 0 for x in printed)
    assert printed[1] <= printed[0] * (1 + 1e-6)  # a fitted timing model never adds SNR here
    assert set(namespace["err"]) >= {"d_zeta_rel", "d_fk_rel", "sky_area_deg2"}


def test_every_link_and_named_file_exists():
    links = re.findall(r"\]\(([^)#]+)\)", README)
    named = re.findall(r"`((?:docs|config|profiles|workflow|benchmarks|\.ci)/[^`*<> ]+)`", README)
    named += [n for n in ("requirements.lock", "CITATION.cff", "LICENSE", "CHANGELOG.md") if n in README]
    missing = [p for p in {*links, *named} if not p.startswith("http") and not (ROOT / p).exists()]
    assert len(links) >= 10 and not missing, missing


def test_the_test_command_is_the_one_ci_runs():
    commands = re.findall(r"```bash\n(.*?)```", README, re.S)
    assert any(c.strip().endswith("pip install -e '.[test]' && pytest") for c in commands)
    ci = (ROOT / ".ci" / "run").read_text()
    assert re.search(r"^pytest \|\| status=\$\?", ci, re.M)
