"""profiles/slurm covers the workflow: every rule is either a local rule (Snakefile) or has a memory
and a runtime request, doubled on the retry; account and partition are left to the user."""

import re
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
PROFILE = ROOT / "profiles" / "slurm" / "config.yaml"


def rule_names() -> set[str]:
    """Every rule of the workflow (Snakefile and workflow/rules/*.smk)."""
    sources = [ROOT / "Snakefile", *sorted((ROOT / "workflow" / "rules").glob("*.smk"))]
    return {name for path in sources for name in re.findall(r"^rule (\w+):", path.read_text(), re.M)}


def local_rules() -> set[str]:
    """The rule names of the Snakefile's ``localrules:`` directive."""
    match = re.search(r"^localrules:\s*\n((?:[ \t]+\w+,?[ \t]*\n?)+)", (ROOT / "Snakefile").read_text(), re.M)
    assert match, "Snakefile has no localrules: directive"
    return set(re.findall(r"\w+", match.group(1)))


def profile_request(rule: str, resource: str, attempt: int = 1) -> int:
    """The slurm profile's set-resources value of ``rule`` at ``attempt``."""
    value = yaml.safe_load(PROFILE.read_text())["set-resources"][rule][resource]
    return int(eval(str(value), {"attempt": attempt}))


def test_every_cluster_rule_has_memory_and_runtime():
    profile = yaml.safe_load(PROFILE.read_text())
    rules, local = rule_names(), local_rules()
    assert local <= rules, f"localrules names no rule: {local - rules}"
    requests = profile["set-resources"]
    assert set(requests) == rules - local, (
        f"rules without a request in {PROFILE.name} (add one or make them local): {rules - local - set(requests)}; "
        f"requests for no cluster rule: {set(requests) - (rules - local)}"
    )
    for rule, resources in requests.items():
        assert set(resources) == {"mem_mb", "runtime"}, rule
        for resource in resources:
            first = profile_request(rule, resource)
            assert first > 0 and profile_request(rule, resource, attempt=2) == 2 * first, (rule, resource)


def test_account_and_partition_are_left_to_the_user():
    """A default-resources key here would hide a site profile's and be replaced by the command line."""
    profile = yaml.safe_load(PROFILE.read_text())
    assert profile["executor"] == "slurm"
    assert "default-resources" not in profile
