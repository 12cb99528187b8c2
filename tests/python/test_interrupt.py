"""Ctrl-C during long calls (issue 14): ``run``, ``sweep``, ``cdock.distributed.sweep``,
a big ``Allocator.allocate`` batch and big ``spectrum_currents`` and
``maxwellian_floating_potential`` batches (issue 24) raise
``KeyboardInterrupt`` within about a second of SIGINT, and never a ``PanicException``.

Each call runs in a subprocess. A second thread of that process sends the SIGINT as soon
as it gets the GIL after the call began (for the distributed sweep, once a case runs on
the cluster): Python's switch interval is set to 1000 s until then, so that thread runs
when the call releases the GIL to work, not before the call. No test sleeps and hopes
that a call is still running: each call works for seconds, and the signal reaches it
working on any machine. The time from the signal to the ``KeyboardInterrupt`` is
measured in the child. That the calls release the GIL is tested in ``test_demo.py`` and
``test_sweep.py`` (``conftest.stopped_by_another_thread``).
On main (a23fc64) every one of these calls ran to its end (12 s for the hybrid run,
every case of the sweep) before the interrupt was raised, sometimes as
``pyo3_runtime.PanicException`` ("Failed to access NumPy array API capsule").
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

from conftest import SCENARIOS

#: A hybrid docking with a 20 ms control period: 1.6 million control steps, about 10 s
#: per run in a release build (the shipped scenarios take under a second).
LONG = (
    f"cdock.Scenario({str(SCENARIOS / 'hybrid.toml')!r})"
    ".with_overrides({'simulation.control_period_s': 0.02})"
)

#: What each case calls; each takes far longer than the signal needs to arrive. Its
#: inputs are made in ``SETUP`` (before the signalling thread starts), so that the
#: signal reaches the call, not the making of its arguments.
CALLS = {
    "run": "cdock.run(long)",
    "sweep": "cdock.sweep([long] * 4, workers=2)",
    "distributed": "cdock.distributed.sweep([long] * 2, client)",
    "allocate": "cdock.Allocator().allocate(forces, targets)",
    "spectrum": (
        "cdock.spectrum_currents(phis, energies, electrons, ions, area_m2=1.0, trapezoids=100_000)"
    ),
    "maxwellian": (
        "cdock.maxwellian_floating_potential(n_e=densities, t_e=1e3, n_i=1e6, t_i=1e3, area_m2=1.0)"
    ),
}


#: Set-up before the signalling thread starts: the inputs, and the distributed case's
#: in-process cluster (its start-up takes a few seconds, and Ctrl-C is about the sweep,
#: not the cluster's start).
SETUP = {
    "run": f"long = {LONG}\n",
    "sweep": f"long = {LONG}\n",
    "distributed": (
        f"long = {LONG}\n"
        "import cdock.distributed, distributed\n"
        "cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=2, "
        "processes=False, dashboard_address=None)\n"
        "client = distributed.Client(cluster)\n"
        "\n"
        "def ready() -> bool:\n"
        "    # A case runs on the cluster's worker (a thread of this process).\n"
        "    return any(w.state.executing for w in cluster.workers.values())\n"
    ),
    "allocate": textwrap.dedent(
        """\
        forces = np.tile([2e-4, -1e-4, 5e-5], (500_000, 1))
        targets = np.tile([0.0, 10.0, 0.0], (500_000, 1))
        """
    ),
    # A million potentials at the most trapezoids: minutes of work (issue 24: on main
    # KeyboardInterrupt came 16.9 s after Ctrl-C for one potential at 10^9 trapezoids).
    "spectrum": textwrap.dedent(
        """\
        energies = np.geomspace(1.0, 1e5, 50)
        electrons = 1e10 * np.exp(-energies / 1e3)
        ions = 1e8 * np.exp(-energies / 1e4)
        phis = np.linspace(-1e3, 1e3, 1_000_000)
        """
    ),
    # 30 million floating potentials: about a minute of work (2 us a root here).
    "maxwellian": "densities = np.full(30_000_000, 1e6)\n",
}

SCRIPT = """\
import os
import signal
import sys
import threading
import time
import numpy as np
import cdock

# Ctrl-C's default: a shell without job control (a CI runner, `cmd &` in a script) starts
# its background commands with SIGINT ignored, and Python then leaves it ignored.
signal.signal(signal.SIGINT, signal.default_int_handler)


def ready() -> bool:
    return True


{setup}
began = threading.Event()
sent: list[float] = []


def interrupt_the_call() -> None:
    began.wait()
    # The call released the GIL: it is working. Back to the usual thread switching (the
    # distributed case's threads share the GIL with the main thread's exception).
    sys.setswitchinterval(interval)
    while not ready():  # the distributed case: until a case runs on the cluster
        time.sleep(0.001)
    sent.append(time.monotonic())
    os.kill(os.getpid(), signal.SIGINT)


# Until the call releases the GIL, Python hands it over only when its holder blocks.
interval = sys.getswitchinterval()
sys.setswitchinterval(1000.0)
threading.Thread(target=interrupt_the_call, daemon=True).start()
try:
    began.set()
    {call}
except KeyboardInterrupt:
    print(f"KeyboardInterrupt {{time.monotonic() - sent[0]:.6f}}", flush=True)
    sys.exit(3)
print("finished", flush=True)
"""

#: The most the call may take from SIGINT to ``KeyboardInterrupt``, s. It needs the
#: binding's 50 ms poll plus one control step (or allocator row) and a join, about 0.05 to
#: 0.1 s here; 2 s allows a machine an order of magnitude slower, or loaded, and is still
#: "within about a second" of what a user waits for.
WITHIN_S = 2.0


@pytest.mark.parametrize("name", sorted(CALLS))
def test_ctrl_c_raises_keyboard_interrupt_within_a_second(name: str) -> None:
    script = SCRIPT.format(setup=SETUP[name], call=CALLS[name])
    # A bound on the whole child (its imports, the cluster, the call) against a hang.
    out = subprocess.run(
        [sys.executable, "-c", script],
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
        timeout=120,
        check=False,
    )
    assert "PanicException" not in out.stderr, out.stderr
    assert "panicked" not in out.stderr, out.stderr
    line = out.stdout.strip().splitlines()[-1] if out.stdout.strip() else ""
    word, _, took = line.partition(" ")
    assert word == "KeyboardInterrupt", (out.stdout, out.stderr)
    assert out.returncode == 3, (out.stdout, out.stderr)
    assert float(took) < WITHIN_S, f"{name}: KeyboardInterrupt {took} s after SIGINT"
