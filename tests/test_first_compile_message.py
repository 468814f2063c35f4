"""The first run after an install says, once, on stderr, that the kernels are compiled."""

from __future__ import annotations

import pytest
from numba import njit

from crankfilm.cli.compiling import MESSAGE, announce_compiling, stop_announcing


@pytest.fixture()
def fresh_process_listener():
    # An earlier test in this process may have run a command that compiled a kernel (a
    # fresh install compiles them all) and so already spent the listener's one message.
    stop_announcing()
    yield
    stop_announcing()


def _function_of(module: str):
    """A fresh (uncached) kernel whose module is ``module``: numba compiles it on its
    first call."""
    namespace = {"__name__": module}
    exec("def twice(x):\n    return 2.0 * x\n", namespace)
    return njit(namespace["twice"])


def test_compiling_a_crankfilm_kernel_says_so_once_on_stderr_and_nothing_else_does(
        capsys, fresh_process_listener):
    announce_compiling()
    announce_compiling()  # a second call does not listen twice
    assert _function_of("not_crankfilm.probe")(1.0) == 2.0
    assert capsys.readouterr().err == ""
    assert _function_of("crankfilm.probe_one")(1.0) == 2.0
    assert _function_of("crankfilm.probe_two")(1.5) == 3.0
    out = capsys.readouterr()
    assert out.err.splitlines() == [MESSAGE] and out.out == ""


def test_a_kernel_read_back_from_numba_s_cache_fires_no_compile_event(tmp_path, monkeypatch):
    # What the message rests on: a cache hit (cache=True, as every kernel of crankfilm)
    # loads the kernel without the event; only the first process compiles.
    from numba.core import event

    (tmp_path / "probe_kernels.py").write_text(
        "from numba import njit\n\n\n@njit(cache=True)\ndef thrice(x):\n    return 3.0 * x\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    import probe_kernels

    with event.install_recorder("numba:compile") as first:
        assert probe_kernels.thrice(1.0) == 3.0
    fresh = type(probe_kernels.thrice)(probe_kernels.thrice.py_func,
                                       targetoptions=probe_kernels.thrice.targetoptions)
    fresh.enable_caching()
    with event.install_recorder("numba:compile") as again:
        assert fresh(2.0) == 6.0
    assert len(first.buffer) == 2 and again.buffer == []  # start and end of one compile
