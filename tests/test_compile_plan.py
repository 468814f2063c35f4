"""The compile plan: a cold cache compiled on every core before a command computes.

What it rests on: the plan names real kernels with argument types that read back
exactly; numba's cache says truthfully whether it holds a kernel; the processes compile
each kernel once, a caller after its callees, and one that dies leaves its kernels to the
others; and the plan covers what the commands compile (a command after the plan compiles
nothing: it says nothing about compiling).
"""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time

import pytest

from crankfilm.cli.compiling import MESSAGE, PRECOMPILE_ENV
from crankfilm.film import precompile
from crankfilm.film._compile_plan import PLAN

TAGS = {"piston", "run-finite", "run-short"}


def test_every_plan_entry_is_a_kernel_with_types_that_read_back_exactly():
    for i, (module, name, args, callees, tags) in enumerate(PLAN):
        d = precompile._dispatcher(module, name)
        assert hasattr(d, "compile") and d.py_func.__module__ == module, (module, name)
        types = [precompile.parse_type(a) for a in args]
        assert [precompile.type_text(t) for t in types] == list(args)
        assert [getattr(t, "ndim", 0) for t in types] == [a.count(",") + ("[" in a)
                                                          for a in args]
        assert all(c < i for c in callees), f"{name}: a callee after its caller"
        assert tags and set(tags) <= TAGS
    for tag in TAGS:
        assert precompile.kernels_for(tag), tag


def test_the_cache_lookup_tells_a_cold_kernel_from_a_cached_one(tmp_path, monkeypatch):
    (tmp_path / "plan_probe_kernels.py").write_text(
        "from numba import njit\n\n\n@njit(cache=True)\ndef scaled(x, a):\n"
        "    return a * x\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    import plan_probe_kernels as probe

    sig = (precompile.parse_type("float64[:, ::1]"), precompile.parse_type("float64"))
    assert precompile._cached(probe.scaled, sig) is False
    probe.scaled.compile(sig)
    fresh = type(probe.scaled)(probe.scaled.py_func, targetoptions=probe.scaled.targetoptions)
    fresh.enable_caching()
    assert precompile._cached(fresh, sig) is True
    other = (precompile.parse_type("readonly float64[:, ::1]"), sig[1])
    assert precompile._cached(fresh, other) is False


def _graph() -> list:
    """Six fake kernels: 0, 1 leaves; 2 calls 0 and 1; 3 a leaf; 4 calls 2 and 3; 5 calls 4."""
    callees = [(), (), (0, 1), (), (2, 3), (4,)]
    return [("m", f"k{i}", (), c, frozenset({"piston"})) for i, c in enumerate(callees)]


def _compiler(log: list, lock: threading.Lock, who: str, seconds: float = 0.02):
    def compile_one(kernel):
        with lock:
            log.append(("start", who, kernel[1], time.monotonic()))
        time.sleep(seconds)
        with lock:
            log.append(("end", who, kernel[1], time.monotonic()))
    return compile_one


def test_two_workers_compile_each_kernel_once_and_a_caller_after_its_callees(tmp_path):
    plan, log, lock = _graph(), [], threading.Lock()
    order = list(range(len(plan)))
    other = threading.Thread(target=precompile.work, args=(tmp_path, order[::-1], plan),
                             kwargs={"compile_one": _compiler(log, lock, "helper")})
    other.start()
    precompile.work(tmp_path, order, plan, peers=other.is_alive,
                    compile_one=_compiler(log, lock, "main"))
    other.join(5)
    starts = [e for e in log if e[0] == "start"]
    assert sorted(e[2] for e in starts) == sorted(k[1] for k in plan)  # each once
    assert {e[1] for e in starts} == {"main", "helper"}  # both took a share
    end = {e[2]: e[3] for e in log if e[0] == "end"}
    for e in starts:
        i = int(e[2][1:])
        assert all(end[f"k{c}"] <= e[3] for c in plan[i][3]), e


def test_kernels_a_dead_helper_took_are_compiled_by_the_survivor(tmp_path):
    plan, log, lock = _graph(), [], threading.Lock()
    for i in (3, 4):  # taken by a helper that died before it finished them
        (tmp_path / f"{i}.taken").touch()
    precompile.work(tmp_path, list(range(len(plan))), plan, peers=lambda: False,
                    compile_one=_compiler(log, lock, "main", 0.0))
    assert sorted(e[2] for e in log if e[0] == "end") == sorted(k[1] for k in plan)


def test_a_helper_stops_when_told_and_leaves_the_rest(tmp_path):
    plan, log, lock = _graph(), [], threading.Lock()
    precompile.work(tmp_path, [0, 1, 2], plan, stop=lambda: len(log) >= 2,
                    compile_one=_compiler(log, lock, "helper", 0.0))
    assert [e[2] for e in log if e[0] == "end"] == ["k0"]


def test_a_plan_compiled_on_two_processes_leaves_nothing_to_compile(tmp_path, monkeypatch):
    # A plan of two real kernels (a caller and its callee) in a module of their own; the
    # helper process reads the same plan (the path travels in PYTHONPATH).
    (tmp_path / "plan_pair_kernels.py").write_text(
        "from numba import njit\n\n\n@njit(cache=True)\ndef leaf(x):\n    return x + 1.0\n"
        "\n\n@njit(cache=True)\ndef root(a):\n    return leaf(a[0])\n")
    (tmp_path / "plan_pair.py").write_text(
        "PLAN = (('plan_pair_kernels', 'leaf', ('float64',), (), frozenset(['piston'])),\n"
        "        ('plan_pair_kernels', 'root', ('float64[::1]',), (0,),"
        " frozenset(['piston'])))\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(
        [str(tmp_path), *filter(None, [os.environ.get("PYTHONPATH")])]))
    assert precompile.to_compile("piston", "plan_pair") == [0, 1]
    assert precompile.to_compile("run-short", "plan_pair") == []
    precompile.compile_plan([0, 1], helpers=1, plan="plan_pair")
    assert precompile.to_compile("piston", "plan_pair") == []
    code = ("from crankfilm.film import precompile as p\n"
            "print(p.missing([0, 1], 'plan_pair'))\n")
    fresh = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           check=True)
    assert fresh.stdout.strip() == "[]"  # a new process reads both back from the cache


@pytest.mark.slow
def test_after_the_plan_the_commands_compile_no_kernel(tmp_path):
    # The plan compiled on two processes into an empty cache; then the commands in that
    # cache, each kernel at its first call: none may compile (a stale plan would).
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"), PRECOMPILE_ENV: "0"}
    code = ("from crankfilm.film import precompile as p\n"
            "todo = sorted({i for t in ('piston', 'run-finite', 'run-short') "
            "for i in p.kernels_for(t)})\n"
            "assert p.missing(todo) == todo\n"
            "p.compile_plan(todo, helpers=1)\n"
            "assert p.missing(todo) == []\n")
    subprocess.run([sys.executable, "-c", code], env=env, check=True, timeout=600)
    quick = ["--set", "numerics.steps_per_cycle=90", "--set", "numerics.max_cycles=3"]
    for args in (["piston", *quick], ["run", "--out", str(tmp_path / "f"), *quick],
                 ["run", "--bearing-model", "short", "--out", str(tmp_path / "s"), *quick]):
        done = subprocess.run([sys.executable, "-m", "crankfilm", *args], env=env,
                              capture_output=True, text=True, timeout=600)
        assert MESSAGE not in done.stderr, f"crankfilm {' '.join(args)} compiled a kernel"
