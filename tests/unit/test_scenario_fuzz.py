"""Fuzz the scenario loader and validator: mutated run, study and vehicle files (values replaced by
hostile ones, keys deleted or added, bytes inserted or cut) are either valid or refused with
:class:`~study.shared.errors.InputError` problems naming the file, never another exception, and each one
is decided within :data:`EXAMPLE_LIMIT_S`.

The default run tries about 950 files in roughly 20 s; ``-m slow`` tries ten times as many."""
from __future__ import annotations

import copy
import functools
import io
import shutil
import signal
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from ruamel.yaml import YAML  # noqa: E402

import study.config.loader as loader  # noqa: E402
from study.shared.errors import InputError, Problem  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
#: Longest time one file may take to be validated or refused [s].
EXAMPLE_LIMIT_S = 5.0
#: (file in scenarios/, examples in the default run); ``-m slow`` runs ten times as many.
TARGETS = {"run": ("checks/trench_2p7_6kmh.yaml", 700), "study": ("quick.yaml", 120),
           "vehicle": ("vehicles/reference.yaml", 120)}

HOSTILE_NUMBERS = [0, -1, 1e300, -1e300, 1e-300, 10 ** 30, 2 ** 63, float("inf"), float("-inf"), float("nan"),
                   1e8, 1e5, 0.5, 3]
HOSTILE_TEXT = ["", "../..", "/etc/passwd", "../vehicles/reference.yaml", "\x00", "\x1b[31m", "true", "1e8",
                ".inf", "~", "*a", "&a", "!!python/object:os.system", "x" * 300, "grid", "lhs", "trench"]
VALUES = st.one_of(
    st.none(), st.booleans(), st.integers(min_value=-10 ** 40, max_value=10 ** 40),
    st.floats(allow_nan=True, allow_infinity=True), st.sampled_from(HOSTILE_NUMBERS),
    st.text(max_size=12), st.sampled_from(HOSTILE_TEXT),
    st.lists(st.one_of(st.integers(), st.floats(), st.booleans()), max_size=4),
    st.dictionaries(st.sampled_from(["type", "x", "width_m", "min", "max"]), st.integers(), max_size=2))
TEXT_BYTES = st.one_of(st.binary(min_size=1, max_size=8),
                       st.sampled_from([b"\x00", b"\x1b", b"\xff\xfe", b"&a ", b"*a", b": ", b"- ", b"[", b"{",
                                        b"\n  ", b"\t", b"!!binary ", b"<<: *x\n", b"---\n", b"..."]))


@pytest.fixture(scope="module")
def fuzz_dir(tmp_path_factory) -> Path:
    """A copy of scenarios/ (mutated files sit where the originals do, so relative paths resolve)."""
    dest = tmp_path_factory.mktemp("fuzz") / "scenarios"
    shutil.copytree(REPO / "scenarios", dest)
    return dest


@pytest.fixture(scope="module", autouse=True)
def cached_vehicle():
    """The unmutated reference vehicle, loaded once: run and study examples resolve it every time
    (30 ms), which would leave a few hundred examples in the time budget."""
    original = loader.load_vehicle
    loader.load_vehicle = functools.lru_cache(maxsize=8)(original)
    yield
    loader.load_vehicle = original


def _paths(node, prefix=()):
    """Every (path, value) in a plain document, the root included."""
    yield prefix, node
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _paths(value, prefix + (key,))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from _paths(value, prefix + (i,))


def _mutate_structure(data: st.DataObject, document: dict) -> dict:
    doc = copy.deepcopy(document)
    for _ in range(data.draw(st.integers(1, 3), label="mutations")):
        paths = [p for p, _ in _paths(doc) if p]
        if not paths:
            break
        path = data.draw(st.sampled_from(paths), label="path")
        parent = doc
        for part in path[:-1]:
            parent = parent[part]
        action = data.draw(st.sampled_from(["replace", "replace", "replace", "delete", "add", "nest"]),
                           label="action")
        if action == "replace":
            parent[path[-1]] = data.draw(VALUES, label="value")
        elif action == "delete":
            del parent[path[-1]]
        elif action == "add" and isinstance(parent, dict):
            parent[data.draw(st.sampled_from(["typo_m", "kind", "type", "vehicle", "base", "levels"]))] = \
                data.draw(VALUES, label="added")
        elif action == "nest":
            parent[path[-1]] = [parent[path[-1]]]
    return doc


def _dump(document) -> bytes:
    stream = io.StringIO()
    yaml = YAML(typ="rt", pure=True)
    yaml.allow_unicode = False
    yaml.dump(document, stream)
    return stream.getvalue().encode("utf-8")


def _mutate_text(data: st.DataObject, text: bytes) -> bytes:
    for _ in range(data.draw(st.integers(1, 3), label="edits")):
        at = data.draw(st.integers(0, len(text)), label="at")
        edit = data.draw(st.sampled_from(["insert", "cut", "repeat"]), label="edit")
        if edit == "insert":
            text = text[:at] + data.draw(TEXT_BYTES, label="bytes") + text[at:]
        elif edit == "cut":
            text = text[:at] + text[at + data.draw(st.integers(1, 40), label="cut"):]
        else:
            span = text[at:at + data.draw(st.integers(1, 80), label="span")]
            text = text[:at] + span * data.draw(st.integers(2, 50), label="times") + text[at:]
    return text


class _TooSlow(Exception):
    pass


def _alarm(signum, frame):
    raise _TooSlow(f"a mutated file took more than {EXAMPLE_LIMIT_S} s")


def _check(path: Path, content: bytes) -> None:
    path.write_bytes(content)
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, EXAMPLE_LIMIT_S)
    try:
        loader.validate_file(path)
    except InputError as exc:
        assert exc.problems and all(isinstance(p, Problem) and isinstance(p.line, int) and str(p)
                                    for p in exc.problems)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _fuzz(kind: str, fuzz_dir: Path, scale: int) -> None:
    relative, examples = TARGETS[kind]
    original = fuzz_dir / relative
    text = (REPO / "scenarios" / relative).read_bytes()
    document = YAML(typ="safe", pure=True).load(text)
    target = original.with_name(f"fuzzed_{kind}.yaml")

    @settings(max_examples=examples * scale, deadline=None, derandomize=True, database=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
    @given(data=st.data())
    def example(data):
        if data.draw(st.booleans(), label="text level"):
            content = _mutate_text(data, text)
        else:
            content = _dump(_mutate_structure(data, document))
        _check(target, content)

    example()


@pytest.mark.parametrize("kind", sorted(TARGETS))
def test_mutated_files_are_valid_or_refused_with_problems(fuzz_dir, kind):
    _fuzz(kind, fuzz_dir, scale=1)


@pytest.mark.slow
@pytest.mark.parametrize("kind", sorted(TARGETS))
def test_many_more_mutated_files(fuzz_dir, kind):
    _fuzz(kind, fuzz_dir, scale=10)
