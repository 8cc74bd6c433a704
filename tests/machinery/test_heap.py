"""engine/heap.py: the allocator setting is best effort and never stops a render."""
import ctypes

from renderer.engine import heap


def _fresh(monkeypatch):
    monkeypatch.setattr(heap, "_done", False)


def test_a_platform_whose_c_library_cannot_be_opened_renders_with_the_defaults(monkeypatch):
    """On Windows `ctypes.CDLL(None)` raises TypeError; a missing library raises OSError."""
    for error in (TypeError("CDLL(None)"), OSError("no libc")):
        _fresh(monkeypatch)

        def refuse(*args, error=error, **kwargs):
            raise error
        monkeypatch.setattr(ctypes, "CDLL", refuse)
        assert heap.keep_freed_memory() is False


def test_a_c_library_without_mallopt_renders_with_the_defaults(monkeypatch):
    _fresh(monkeypatch)

    class NoMallopt:
        def __init__(self, *args, **kwargs):
            pass
    monkeypatch.setattr(ctypes, "CDLL", NoMallopt)
    assert heap.keep_freed_memory() is False


def test_mallopt_is_called_once_with_both_thresholds(monkeypatch):
    _fresh(monkeypatch)
    calls = []

    class FakeLibc:
        def __init__(self, *args, **kwargs):
            def mallopt(param, value):
                calls.append((param, value))
                return 1
            self.mallopt = mallopt
    monkeypatch.setattr(ctypes, "CDLL", FakeLibc)
    assert heap.keep_freed_memory() is True
    assert heap.keep_freed_memory() is True        # the second call sets nothing again
    assert sorted(calls) == sorted([(heap._M_MMAP_THRESHOLD, heap.MMAP_THRESHOLD),
                                    (heap._M_TRIM_THRESHOLD, heap.TRIM_THRESHOLD)])
