"""Run `snakemake --lint` and fail on any finding other than the advice to give every rule a conda
or container environment (the study runs in one Python environment, pinned by requirements.lock).
The text output is parsed: ``Lints for <where>:`` headers, then one ``* <finding>`` line each."""

import re
import subprocess
import sys

ACCEPTED = ("Specify a conda environment or container for each rule.",)

proc = subprocess.run([sys.executable, "-m", "snakemake", "--lint"], capture_output=True, text=True)
where, findings = None, []
for line in (proc.stdout + proc.stderr).splitlines():
    if line.startswith("Lints for "):
        where = line.removeprefix("Lints for ").rstrip(":")
    elif (match := re.match(r"\s+\* (.+?):?$", line)) and where:
        findings.append((where, match.group(1)))
bad = [f"{where}: {title}" for where, title in findings if not title.startswith(ACCEPTED)]
print(f"snakemake --lint: {len(findings)} findings, {len(findings) - len(bad)} accepted (conda/container advice)")
if bad or not findings and proc.returncode:
    sys.exit("\n".join(bad) or f"snakemake --lint failed without findings:\n{proc.stderr}")
