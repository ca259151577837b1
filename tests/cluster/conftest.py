"""A one-node SLURM cluster on localhost for the cluster tests (``make test-cluster``).

The fixture installs Debian's slurm-wlm and munge if needed (root only), starts munged, slurmctld
and slurmd from a generated configuration in a temporary folder (``tools/slurm-localhost.sh``)
and stops exactly those daemons, by PID, at the end of the session.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "tools" / "slurm-localhost.sh"


def _free_port_pair() -> int:
    """A port p with p and p + 1 free on localhost (slurmctld, slurmd)."""
    for _ in range(50):
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        if port >= 65535:
            continue
        with socket.socket() as s2:
            try:
                s2.bind(("127.0.0.1", port + 1))
            except OSError:
                continue
        return port
    raise RuntimeError("no free pair of ports")


@pytest.fixture(scope="session")
def slurm_cluster(tmp_path_factory):
    """A running one-node cluster (partition ``debug``): ``SLURM_CONF``, ``bin`` (client
    wrappers to put first on PATH) and ``dir``."""
    if os.name != "posix" or os.geteuid() != 0:
        pytest.skip("the SLURM cluster test needs root (it installs slurm-wlm/munge and runs slurmd)")
    if shutil.which("apt-get") is None and shutil.which("slurmctld") is None:
        pytest.skip("slurm-wlm is not installed and apt-get is not available (Debian/Ubuntu only)")
    install = subprocess.run([str(SCRIPT), "install"], capture_output=True, text=True, timeout=900)
    if install.returncode != 0:
        pytest.skip(f"could not install slurm-wlm and munge: {install.stderr.strip()[-500:]}")
    # A short path: munge's socket path must stay below the UNIX socket limit (108 bytes).
    folder = Path(os.environ.get("CLOUDSIG_SLURM_DIR", "")) if os.environ.get("CLOUDSIG_SLURM_DIR") else None
    if folder is None:
        import tempfile

        folder = Path(tempfile.mkdtemp(prefix="cloudsig-slurm-"))
    env = {**os.environ, "SLURM_PORT": str(_free_port_pair())}
    started = subprocess.run([str(SCRIPT), "start", str(folder)], capture_output=True, text=True,
                             timeout=180, env=env)
    try:
        if started.returncode != 0:
            logs = "\n".join(f"--- {p.name}\n{p.read_text(errors='replace')[-1500:]}"
                             for p in sorted((folder / "log").glob("*.log")))
            pytest.fail(f"the local SLURM cluster did not start:\n{started.stdout}\n{started.stderr}\n{logs}")
        yield {"SLURM_CONF": str(folder / "slurm.conf"), "bin": str(folder / "bin"), "dir": str(folder)}
    finally:
        subprocess.run([str(SCRIPT), "stop", str(folder)], capture_output=True, text=True, timeout=120)
        if not os.environ.get("CLOUDSIG_SLURM_DIR"):
            shutil.rmtree(folder, ignore_errors=True)
