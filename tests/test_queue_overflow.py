"""The queue's rare paths at large n, forced on a few grains (found by an attack review of issue 12's change).

Both cases run the kernels as plain Python (``NUMBA_DISABLE_JIT=1``, in a
subprocess) so that the large-n thresholds, frozen into compiled kernels,
can be lowered to a few grains.
"""

import os
import subprocess
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"

# Five grains: slot 1 due at t = 2 (bucket 0), slot 4 at 3 (bucket 1).  Bucket
# 1's row is full and the spill list (capacity 1) too, so the new entry of
# slot 2 (due at 2.2, bucket 1), held in the pending buffer of the large-n
# path, cannot be written when the pop moves on to bucket 1.
OVERFLOW = """
import sys, numpy as np
import granular_gas as gg
from granular_gas.state import KernelState
from granular_gas.driver import RENORM_BELOW
from granular_gas.impl import engine as E, layout as L, queue as Q
Q.PREFETCH_ABOVE_SLOTS = 0 if sys.argv[1] == "on" else 1 << 60
log = []
orig = E.gap_time
E.gap_time = lambda t, h, g: (log.append(t), orig(t, h, g))[1]
p = gg.RunParameters(n=5, length=10.0, alpha=1.0, x0=[1.0, 2.0, 2.1, 5.0, 6.5], v0=[1.0, 0.0, 0.0, 0.0, -1.0], tau_end=100)
st = KernelState(p, RENORM_BELOW)
T = st.rec[:, L.T]
w = 0.5 * (T[1] + T[1] * 1.1)
st.qf[Q.QF_WIDTH] = w; st.qf[Q.QF_INV_WIDTH] = 1.0 / w
st.rows[:] = 0
st.rows[0, 0] = 1; st.rows[0, 1] = 1
st.rows[1, 0] = 15; st.rows[1, 1:] = 4
st.spill = np.array([4], dtype=np.int32)
st.qs[Q.Q_CUR] = 0; st.qs[Q.Q_YEAR_END] = st.rows.shape[0]; st.qs[Q.Q_NSPILL] = 1
st.qs[Q.Q_NENTRIES] = 17; st.qs[Q.Q_NFINITE] = 2
if sys.argv[2] == "stop":
    st.ef[L.E_T_STOP] = 2.5  # the time limit falls between the lost entry's event and the next
    print("first", st.advance(10**9, 3), st.ef[L.E_T_NOW])
    st.ef[L.E_T_STOP] = np.inf
log.clear()
st.advance(10**9, 3)
print("times", [round(float(t), 9) for t in log[::2]])
"""

# A ring of 400 with one approaching pair (slot 5, due at t ~ 200): with a
# sample of every 25th slot none is pending.
SPARSE = """
import numpy as np
import granular_gas as gg, granular_gas.driver as driver
from granular_gas.impl import layout as L, queue as Q
Q.WIDTH_SAMPLE = 16
n = 400
x = np.concatenate([np.arange(1.0, 6.0), 405.0 + np.arange(n - 5)])
v = ((np.arange(n) - 5) % n) / n
v -= v.mean()
run = driver.Run(gg.RunParameters(n=n, length=900.0, alpha=0.9, boundary="periodic", x0=list(x), v0=list(v), tau_end=None,
                                  t_end=250.0))
st = run.state
print("pending", np.flatnonzero(np.isfinite(st.rec[:, L.T])).tolist(), "width", st.qf[Q.QF_WIDTH], "entries", int(st.qs[Q.Q_NENTRIES]))
"""


def _python(code, *args):
    env = dict(os.environ, NUMBA_DISABLE_JIT="1", PYTHONPATH=str(SRC))
    out = subprocess.run([sys.executable, "-c", code, *args], env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_an_entry_lost_from_the_pending_buffer_is_refilled_before_the_next_pop():
    # the small-n path writes entries at once (and refills when they do not
    # fit): its order of events is the truth; the pending buffer must keep it,
    # also when the lost entry's event lies beyond the call's time limit
    for stop in ("go", "stop"):
        plain = _python(OVERFLOW, "off", stop)
        pending = _python(OVERFLOW, "on", stop)
        times = eval(plain.split("times")[1])
        assert times == sorted(times) and times[0] == (2.0 if stop == "go" else 3.0), plain
        assert pending == plain  # same events, same order (and for "stop" the same first call)


def test_the_width_estimate_finds_pending_events_its_sample_misses():
    # the sample of every 25th slot holds no pending event; the width must
    # still come from the one pending (a width of 1 would put it 200 buckets
    # ahead, beyond the 128-bucket year, and the queue would stay empty)
    out = _python(SPARSE)
    pending, width = out.split("width")
    assert "[5]" in pending
    w, entries = width.split("entries")
    assert float(w) > 100 and int(entries) == 1, out
