"""A throw-away single-node SLURM cluster on localhost, for the tests marked ``slurm``.

It uses Debian's packages (slurmctld, slurmd, slurm-client, munge) and runs every daemon in the
foreground as a child of the test process, so that stopping the cluster ends exactly the
processes it started. Facts it relies on (Slurm 22.05, munge 0.5.15,
snakemake-executor-plugin-slurm 2.8):

- munged refuses a socket unless its directory and every parent are world-traversable, so the
  cluster lives in a fresh 0755 directory under /tmp (pytest's temporary directories are 0700).
- Without a slurmdbd, ``sacct`` answers nothing, and the plugin's default status query (sacct)
  never learns that a job ended. Runs on this cluster pass ``--slurm-status-command squeue``,
  and MinJobAge keeps finished jobs visible to squeue far longer than the plugin's status
  interval (the plugin warns when MinJobAge < 3 x ``--slurm-init-seconds-before-status-checks``).
- Inside an allocation the jobstep plugin removes SLURM_CONF (with every SLURM_* variable but the
  job ids) before its ``srun``; an ``srun`` wrapper first on PATH sets it again.
- The postinst scripts start no service where there is no init system (as in CI); where there is
  one, the packaged services would hold the fixed ports 6817/6818, and start() stops with that.
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time
from pathlib import Path

PACKAGES = ("slurmctld", "slurmd", "slurm-client", "munge")
PORTS = {"slurmctld": 6817, "slurmd": 6818}
#: the default partition, and a second one the tests name to show the requested one is used
DEFAULT_PARTITION, PARTITION = "main", "eccpta"

SLURM_CONF = """\
ClusterName=eccpta-ci
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={slurmctld_port}
SlurmdPort={slurmd_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={base}/munge/munge.socket.2
StateSaveLocation={base}/state
SlurmdSpoolDir={base}/spool
SlurmctldPidFile={base}/run/slurmctld.pid
SlurmdPidFile={base}/run/slurmd.pid
SlurmctldLogFile={base}/log/slurmctld.log
SlurmdLogFile={base}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
MpiDefault=none
SwitchType=switch/none
MailProg=/bin/true
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MinJobAge=3600
KillWait=5
InactiveLimit=0
NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={memory} State=UNKNOWN
PartitionName={default_partition} Nodes={host} Default=YES MaxTime=INFINITE State=UP
PartitionName={partition} Nodes={host} Default=NO MaxTime=INFINITE State=UP
"""


def missing_packages() -> list[str]:
    """The packages of PACKAGES that dpkg does not list as installed."""
    missing = []
    for package in PACKAGES:
        proc = subprocess.run(["dpkg-query", "-W", "-f=${Status}", package], capture_output=True, text=True)
        if proc.returncode != 0 or proc.stdout.strip() != "install ok installed":
            missing.append(package)
    return missing


def install_packages() -> str | None:
    """Install the missing packages with apt-get; the reason they cannot be, or None."""
    if not shutil.which("dpkg-query"):
        return "not a Debian system (no dpkg-query): cannot install " + " ".join(PACKAGES)
    missing = missing_packages()
    if not missing:
        return None
    if os.geteuid() != 0:
        return f"packages {' '.join(missing)} missing and installing them needs root"
    if not shutil.which("apt-get"):
        return f"packages {' '.join(missing)} missing and there is no apt-get"
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    for cmd in (["apt-get", "update"], ["apt-get", "install", "-y", "--no-install-recommends", *missing]):
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
        except subprocess.TimeoutExpired:
            return f"'{' '.join(cmd)}' did not finish in 600 s"
        if proc.returncode != 0:
            return f"'{' '.join(cmd)}' failed (exit {proc.returncode}): {proc.stderr.strip()[-800:]}"
    return None


def _port_in_use(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            sock.bind(("127.0.0.1", port))
        except OSError:
            return True
    return False


class LocalSlurmCluster:
    """munged, slurmctld and slurmd on localhost with their files under one directory in /tmp."""

    def __init__(self):
        self.base = Path(tempfile.mkdtemp(prefix="eccpta-slurm-", dir="/tmp"))
        self.base.chmod(0o755)
        self.conf = self.base / "slurm.conf"
        self._procs: list[tuple[str, subprocess.Popen]] = []

    @property
    def env(self) -> dict:
        """The environment for SLURM clients and snakemake: SLURM_CONF and the srun wrapper."""
        return {**os.environ, "SLURM_CONF": str(self.conf), "PATH": f"{self.base / 'bin'}:{os.environ['PATH']}"}

    def start(self):
        """Write the configuration, start the daemons and wait until the node is idle."""
        busy = [f"{name} port {port}" for name, port in PORTS.items() if _port_in_use(port)]
        if busy:
            raise RuntimeError(
                f"{', '.join(busy)} already in use on this machine (another SLURM "
                "cluster running?); stop it before running the SLURM tests"
            )
        for sub in ("munge", "state", "spool", "run", "log", "bin"):
            (self.base / sub).mkdir(mode=0o755)
        key = self.base / "munge" / "munge.key"
        key.write_bytes(os.urandom(1024))
        key.chmod(0o400)
        host = socket.gethostname().split(".")[0]
        cpus, memory = self._node_hardware()
        self.conf.write_text(
            SLURM_CONF.format(
                host=host,
                base=self.base,
                cpus=cpus,
                memory=memory,
                default_partition=DEFAULT_PARTITION,
                partition=PARTITION,
                slurmctld_port=PORTS["slurmctld"],
                slurmd_port=PORTS["slurmd"],
            )
        )
        wrapper = self.base / "bin" / "srun"
        wrapper.write_text(f'#!/bin/sh\nexport SLURM_CONF="{self.conf}"\nexec /usr/bin/srun "$@"\n')
        wrapper.chmod(0o755)

        munge_socket = self.base / "munge" / "munge.socket.2"
        self._spawn(
            "munged",
            [
                "munged",
                "--foreground",
                f"--socket={munge_socket}",
                f"--key-file={key}",
                f"--pid-file={self.base / 'run' / 'munged.pid'}",
                f"--seed-file={self.base / 'munge' / 'munged.seed'}",
                f"--log-file={self.base / 'log' / 'munged.log'}",
            ],
        )
        self._wait(lambda: munge_socket.exists(), "munged to create its socket", 20)
        self._spawn("slurmctld", ["slurmctld", "-D", "-c"])
        self._wait(lambda: self._query(["scontrol", "ping"]).endswith("is UP"), "slurmctld to answer", 30)
        self._spawn("slurmd", ["slurmd", "-D"])
        self._wait(lambda: "idle" in self._query(["sinfo", "-h", "-o", "%t"]), "the node to be idle", 60)

    def stop(self):
        """Cancel every job, then stop the daemons this object started (SIGTERM, then SIGKILL)."""
        if any(name == "slurmctld" and proc.poll() is None for name, proc in self._procs):
            subprocess.run(
                ["scancel", "--full", "--user", str(os.getuid())], env=self.env, capture_output=True, timeout=30
            )
            try:
                self._wait(
                    lambda: not self._query(["squeue", "-h", "-t", "RUNNING,COMPLETING"]),
                    "the cancelled jobs to end",
                    30,
                )
            except RuntimeError:
                pass  # the SIGTERM/SIGKILL below still ends the daemons
        for _name, proc in reversed(self._procs):  # slurmd, slurmctld, munged
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
                try:
                    proc.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait(timeout=15)
        self._procs.clear()

    def remove(self):
        """Delete the cluster's directory (after stop())."""
        shutil.rmtree(self.base, ignore_errors=True)

    def log_tail(self, name: str, chars: int = 4000) -> str:
        """The end of a daemon's log (slurmctld, slurmd, munged)."""
        path = self.base / "log" / f"{name}.log"
        return path.read_text(errors="replace")[-chars:] if path.exists() else f"({path} does not exist)"

    def jobs(self) -> list[dict]:
        """Every job slurmctld still holds (MinJobAge keeps finished ones for an hour)."""
        fields = ("id", "comment", "partition", "account", "state", "mem", "limit")
        out = self._query(["squeue", "-h", "-t", "all", "-o", "%i|%k|%P|%a|%T|%m|%l"])
        return [dict(zip(fields, line.split("|"))) for line in out.splitlines() if line]

    def _node_hardware(self) -> tuple[int, int]:
        """CPUs and 90% of the RealMemory [MB] that ``slurmd -C`` reports for this machine."""
        out = subprocess.run(["slurmd", "-C"], capture_output=True, text=True, check=True).stdout
        fields = dict(item.split("=", 1) for item in out.split() if "=" in item)
        return int(fields["CPUs"]), int(0.9 * int(fields["RealMemory"]))

    def _spawn(self, name: str, cmd: list[str]):
        log = open(self.base / "log" / f"{name}.out", "w")
        self._procs.append(
            (
                name,
                subprocess.Popen(
                    cmd,
                    env=self.env,
                    stdout=log,
                    stderr=subprocess.STDOUT,
                    stdin=subprocess.DEVNULL,
                    start_new_session=True,
                ),
            )
        )
        log.close()

    def _query(self, cmd: list[str]) -> str:
        proc = subprocess.run(cmd, env=self.env, capture_output=True, text=True, timeout=30)
        return proc.stdout.strip() if proc.returncode == 0 else ""

    def _wait(self, ready, what: str, timeout: float):
        deadline = time.monotonic() + timeout
        while not ready():
            dead = [name for name, proc in self._procs if proc.poll() is not None]
            if dead or time.monotonic() > deadline:
                reason = f"{', '.join(dead)} exited" if dead else f"no success after {timeout:.0f} s"
                logs = "\n".join(
                    f"--- {n}:\n{self.log_tail(n)}\n{(self.base / 'log' / f'{n}.out').read_text()[-2000:]}"
                    for n, _ in self._procs
                )
                raise RuntimeError(f"waiting for {what}: {reason}\n{logs}")
            time.sleep(0.2)
