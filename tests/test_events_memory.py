"""ArrayMemory, the event backend's numpy memory, against the reference Memory (section 2.3)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmmap.memory import STALE, ArrayMemory, Memory, PerfectMemory

N = 8

ops = st.lists(
    st.tuples(
        st.sampled_from(["see", "forget", "hear", "merge", "copy", "forget_where"]),
        st.integers(0, N - 1),
        st.sampled_from([1.0, 49.5, 99.0, 50.0, 0.5]),
        st.integers(0, 4),
        st.lists(st.booleans(), min_size=N, max_size=N),
    ),
    max_size=50,
)


def _apply(m, other, op, z, w, t, mask):
    if op == "see":
        m.see(z, t)
    elif op == "forget":
        m.forget(z, t)
    elif op == "hear":
        m.hear(z, w, t)
    elif op == "merge":
        other.see(z, t)
        other.hear((z + 3) % N, w, t + 1)
        m.merge(other)
    elif op == "copy":
        other.forget(z, t)
        m.copy_from(other)
    elif isinstance(m, ArrayMemory):
        m.forget_where(np.array(mask), np.full(N, float(t)))
    else:
        for zz in range(N):
            if mask[zz]:
                m.forget(zz, float(t))


@settings(max_examples=150, deadline=None)
@given(ops)
def test_same_results_as_memory(sequence):
    """Entry for entry, the same w, tau, threshold, known set and score as Memory."""
    ref, ref_other = Memory(N), Memory(N)
    arr, arr_other = ArrayMemory(N), ArrayMemory(N)
    t = 0
    for op, z, w, dt, mask in sequence:
        t += dt
        _apply(ref, ref_other, op, z, w, t, mask)
        _apply(arr, arr_other, op, z, w, t, mask)
        assert arr.w.tolist() == ref.w
        assert arr.tau.tolist() == ref.tau
        h_ref, h_arr = ref.threshold(), arr.threshold()
        assert (h_ref is None) == (h_arr is None)
        if h_ref is not None:
            assert h_arr == pytest.approx(h_ref, rel=1e-12)
        assert arr.known() == ref.known()
        assert arr.score([0, 3, 5]) == ref.score([0, 3, 5])
        assert arr.known_entries() == ref.known_entries()


def test_forget_where_counts_changed_weights():
    m = ArrayMemory(4)
    m.see(0, 1)
    m.see(1, 1)
    m.forget(1, 2)  # already stale
    changed = m.forget_where(np.array([True, True, True, False]), np.array([5.0, 6.0, 7.0, 8.0]))
    assert changed == 1  # zone 0 only: zone 1 was already 1, zone 2 has w = 0
    assert m.w.tolist() == [STALE, STALE, 0.0, 0.0]
    assert m.tau.tolist() == [5.0, 6.0, 0.0, 0.0]


def test_perfect_learning_takes_what_it_is_told():
    """The ideal mode's rule 3: a newer told entry replaces the hearer's (section 4.1)."""
    m = PerfectMemory(3)
    assert m.hear(0, 99.0, 2.0)
    assert m.w[0] == 99.0
    assert not m.hear(0, 1.0, 1.0)  # older: ignored, as in rule 3
    assert m.hear(0, 1.0, 3.0)
    assert m.w[0] == STALE
    other = PerfectMemory(3)
    other.see(1, 4.0)
    other.see(0, 2.0)
    assert m.merge(other)
    assert m.w.tolist() == [STALE, 99.0, 0.0]  # zone 0: other's tau 2 < 3, kept
    assert m.tau.tolist() == [3.0, 4.0, 0.0]
