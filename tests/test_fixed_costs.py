"""The fixed costs of a solve at size (issue [16]): the travel matrices built on every
core give the serial kernel's numbers to the bit, and reading, building and checking
grow linearly with the moves."""

from __future__ import annotations

import time

import numpy as np
import pytest
import yaml

import yardopt
from yardopt.generate import day
from yardopt.io import write_instance
from yardopt.io.instance_file.document import _Loader
from yardopt.model.checks import identifier
from yardopt.motion import KinematicModel, kernels
from yardopt.motion.swing import SwingLimitedModel
from yardopt.timing.problem import build_problem

from .conftest import ROOT


def _points(rng: np.random.Generator, n: int) -> np.ndarray:
    points = np.column_stack(
        [rng.uniform(0, 700, n), rng.uniform(0, 40, n), rng.uniform(1.0, 9.0, n)]
    )
    points[: n // 10, :2] = np.round(points[: n // 10, :2])  # shared spots: a straight hoist
    return points


@pytest.mark.parametrize("tabled", [False, True], ids=["axes", "tables"])
def test_the_parallel_kernel_writes_the_serial_kernels_units(tabled):
    rng = np.random.default_rng(3)
    frm, to = _points(rng, 301), _points(rng, 257)
    to[:30, :2] = frm[:30, :2]
    axes = np.array([1.92, 0.1, 1.67, 0.3])
    tables = (
        np.stack([np.concatenate([[0.3, 0.05], np.sort(rng.uniform(0, 300, 600))])] * 2)
        if tabled
        else np.zeros((0, 3))
    )
    _, serial = kernels.travel_matrix(frm, to, axes, tables, 9.8, 1.0, 0.2, 1e-3, 0.1)
    out = np.full((303, 259), -1, np.int32)  # a view inside a bigger matrix, as a problem's
    kernels.travel_units_into(frm, to, axes, tables, 9.8, 1.0, 0.2, 1e-3, 0.1, out[1:-1, 1:-1])
    assert np.array_equal(out[1:-1, 1:-1], serial)
    assert (out[0] == -1).all() and (out[-1] == -1).all() and (out[:, 0] == -1).all()


@pytest.mark.parametrize(
    "model", [KinematicModel(), SwingLimitedModel("zv")], ids=["kinematic", "zv"]
)
def test_a_models_matrix_into_out_is_its_matrix(model):
    instance = yardopt.read_instance(ROOT / "instances" / "mixed_150.yaml")
    crane = instance.cranes[0]
    alone = model.matrix(crane, instance.drops, instance.picks, loaded=False, unit=0.1)
    out = np.zeros((instance.n_moves, instance.n_moves), np.int32)
    got = model.matrix(crane, instance.drops, instance.picks, loaded=False, unit=0.1, out=out)
    assert got is out and np.array_equal(out, alone)
    with pytest.raises(ValueError, match="int32"):
        model.matrix(crane, instance.drops, instance.picks, loaded=False, unit=0.1, out=out[1:])


class _ReturnsBlocks:
    """A caller's model with a compiled matrix that knows nothing of ``out``."""

    name = "blocks"

    def __init__(self) -> None:
        self.inner = KinematicModel()

    def duration(self, crane, frm, to, *, loaded):
        return self.inner.duration(crane, frm, to, loaded=loaded)

    def matrix(self, crane, frm, to, *, loaded, unit=0.0):
        return self.inner.matrix(crane, frm, to, loaded=loaded, unit=unit)


def test_a_model_without_out_still_builds_the_same_problem():
    instance = yardopt.read_instance(ROOT / "instances" / "mixed_150.yaml")
    ours = build_problem(instance, models=[KinematicModel()])
    theirs = build_problem(instance, models=[_ReturnsBlocks()])
    assert np.array_equal(ours.matrices, theirs.matrices)


def test_cranes_of_one_kind_share_one_matrix_built_once():
    instance = day(2, 6, 30, 3, 8.0, seed=4)
    problem = build_problem(instance)
    assert problem.matrices.shape[0] == 1 and list(problem.matrix_of) == [0, 0, 0]
    assert (problem.matrices[:, 0] == 0).all() and (problem.matrices[:, :, 0] == 0).all()


def test_can_serve_is_crane_can_serve_of_every_move():
    instance = day(3, 8, 40, 3, 10.0, seed=2)
    for crane in instance.cranes:
        mask = instance.can_serve(crane)
        assert mask.tolist() == [
            instance.crane_can_serve(crane, i) for i in range(instance.n_moves)
        ]
        assert instance.window(0) == instance._window(0)


SCALARS = [
    "", "~", "null", "Null", "NULL", "true", "True", "yes", "no", "on", "off", "y", "n",
    "0", "7", "-3", "+4", "0x1F", "0b101", "0o17", "017", "08", "1_000", "12:30", "1:30.5",
    "3.5", "-2.5e+3", "1e3", ".5", ".inf", "-.Inf", ".nan", "2001-12-14",
    "2001-12-14t21:59:43.10-05:00",
    "<<", "=", "TR02-U01", "flatcar TR02W01 slot A", "lane L1 x 40.5", "- a", "#x", "émile",
]  # fmt: skip


def test_the_loaders_resolver_tags_every_scalar_as_yaml_does():
    loader = _Loader("")
    try:
        for value in SCALARS:
            for implicit in ((True, False), (False, True), (False, False)):
                ours = loader.resolve(yaml.ScalarNode, value, implicit)
                theirs = yaml.resolver.BaseResolver.resolve(
                    loader, yaml.ScalarNode, value, implicit
                )
                assert ours == theirs, (value, implicit)
        for kind in (yaml.SequenceNode, yaml.MappingNode):
            assert loader.resolve(kind, None, (True, False)) == (
                yaml.resolver.BaseResolver.resolve(loader, kind, None, (True, False))
            )
    finally:
        loader.dispose()


def test_an_id_with_any_space_is_refused():
    for bad in ("a b", "a\tb", " a", "a\u00a0b", "a\u2003b", "a\x85b"):
        with pytest.raises(yardopt.ModelError):
            identifier(bad, "id")
    assert identifier("TR02-U01", "id") == "TR02-U01"


def _best_of(runs: int, work) -> float:
    best = float("inf")
    for _ in range(runs):
        began = time.perf_counter()
        work()
        best = min(best, time.perf_counter() - began)
    return best


def test_reading_building_and_checking_grow_linearly(tmp_path):
    # one crane over a long day: twice the trains and trucks, twice the moves
    sizes = []
    for trains, trucks in ((6, 150), (12, 300)):
        path = tmp_path / f"day_{trains}.yaml"
        write_instance(day(trains, 25, trucks, 1, 48.0 * trains / 6, tracks=4, seed=1), path)
        sizes.append(path)
    read = [_best_of(3, lambda p=p: yardopt.read_instance(p)) for p in sizes]
    instances = [yardopt.read_instance(p) for p in sizes]
    assert 1.8 < instances[1].n_moves / instances[0].n_moves < 2.2
    results = [yardopt.solve(i, "nearest") for i in instances]  # compiles what it needs
    checked = []
    for instance, result in zip(instances, results, strict=True):
        source = yardopt.sources.as_source(instance)
        problem = source.problem(None)
        checked.append(_best_of(2, lambda s=source, p=problem, r=result: s.attach(p, r)))
    built = [_best_of(2, lambda i=i: build_problem(i)) for i in instances]
    # the matrices are n^2 by nature; the rest of the build is linear and small beside them
    assert read[1] < 3 * read[0], read
    assert checked[1] < 3 * checked[0], checked
    assert built[1] < 5 * built[0], built


class _Usual(_Loader):
    """The loader as it was: every document built by the usual constructor."""

    def construct_document(self, node):
        return yaml.constructor.BaseConstructor.construct_document(self, node)


DOCUMENTS = [
    "a: 1\nb: [1, 2.5, x, null, true, ~, '7']\nc: {d: {e: [[], {}]}}\n",
    "- {id: M1, from: flatcar W1 slot A, to: lane L1 x 40.5, weight: 29.3, release: 11488.4}\n",
    "base: &b {x: 1, y: 2}\nother: *b\n",
    "base: &b {x: 1}\nmerged: {<<: *b, y: 2}\n",
    "a: 1\na: 2\n",
    "1: a\ntrue: b\n",
    "? [1, 2]\n: x\n",
    "~: 1\nnull: 2\n",
    "when: 2001-12-14\n",
    "blob: !!binary aGVsbG8=\n",
    "s: !!set {a, b}\n",
    "t: 12:30\nu: 0100\nv: !!int 0100\n",
    "x: 1e3\ny: .inf\nz: 1_000\nw: 0x1F\n",
    "= : 3\n",
    "",
    "just a text\n",
]


@pytest.mark.parametrize("text", DOCUMENTS)
def test_a_document_reads_as_the_usual_constructor_reads_it(text):
    def load(loader_class):
        loader = loader_class(text)
        try:
            return "ok", loader.get_single_data()
        except yaml.YAMLError as err:
            return "error", str(err)
        finally:
            loader.dispose()

    ours, usual = load(_Loader), load(_Usual)
    assert ours == usual
    if ours[0] == "ok":
        assert repr(ours[1]) == repr(usual[1])  # 1 and 1.0 and True told apart


def _compress_per_stretch(x, routes, start, end):
    """The breakpoints as they were found before: the turns of each free stretch alone."""
    horizon = x.size - 1
    times, xs, nodes, cursor = [0], [float(x[0])], [-1], 0
    spans = [(int(start[j]), int(end[j]), int(j)) for j in routes] + [(horizon, horizon, -1)]
    for s, e, j in spans:
        if s > cursor:
            seg = x[cursor : s + 1]
            for t in np.flatnonzero(np.abs(np.diff(np.diff(seg))) > 1e-9) + 1:
                times.append(cursor + int(t))
                xs.append(float(seg[t]))
                nodes.append(-1)
            if j < 0:
                times.append(s)
                xs.append(float(x[s]))
                nodes.append(-1)
        if j >= 0:
            times += [s, e]
            xs += [float(x[s]), float(x[e])]
            nodes += [j, j]
            cursor = e
    return np.array(times, np.int64), np.array(xs), np.array(nodes, np.int64)


@pytest.mark.parametrize("seed", range(5))
def test_a_trajectorys_breakpoints_are_found_as_before(seed):
    from yardopt.timing.interference import _compress

    rng = np.random.default_rng(seed)
    steps = rng.choice([-1.0, 0.0, 0.5, 1.0], size=400) * rng.integers(1, 4, size=400)
    x = np.concatenate([[10.0], 10.0 + np.cumsum(steps)])
    bounds = np.sort(rng.choice(np.arange(1, 400), size=20, replace=False)).reshape(-1, 2)
    start, end = np.zeros(11, np.int64), np.zeros(11, np.int64)
    start[1:], end[1:] = bounds[:, 0], bounds[:, 1]
    routes = list(range(1, 11))
    for ours, before in zip(
        _compress(x, routes, start, end), _compress_per_stretch(x, routes, start, end), strict=True
    ):
        assert np.array_equal(ours, before)


def test_a_yard_source_builds_a_problem_once_while_it_is_held():
    import copy
    import gc
    import pickle

    source = yardopt.sources.as_source(yardopt.read_instance(ROOT / "instances" / "mixed_150.yaml"))
    problem = source.problem(None)
    assert source.problem(None) is problem  # bench asks, then yardopt.solve asks again
    assert source.problem("makespan") is not problem
    assert pickle.loads(pickle.dumps(source)) == source == copy.deepcopy(source)
    del problem
    gc.collect()
    assert all(ref() is None for ref in source._built.values())  # keeps no matrix alive
