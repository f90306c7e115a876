"""``@record`` classes answer ==, hash() and repr() as ``@dataclass(frozen=True)`` would have generated them.

Every record class of the package is found by importing every module, and held against a twin built
by the standard library from the same fields (with their compare, hash and repr flags), on instances
whose fields hold small values, some shared and some not.
"""

from __future__ import annotations

import dataclasses
import importlib
import pickle
import pkgutil

import numpy as np
import pytest

import ffplan
from ffplan import records
from ffplan.records import record


def _record_classes() -> list[type]:
    found = {}
    for info in pkgutil.walk_packages(ffplan.__path__, "ffplan."):
        if info.name.startswith("ffplan.scenes"):
            continue  # the scenes' value objects are the standard library's frozen dataclasses, as @record goes
        module = importlib.import_module(info.name)
        for value in vars(module).values():
            if isinstance(value, type) and dataclasses.is_dataclass(value) and value.__module__ == module.__name__:
                if dataclasses.fields(value) and value.__dataclass_params__.frozen:
                    found[f"{value.__module__}.{value.__qualname__}"] = value
    return [found[name] for name in sorted(found)]


CLASSES = _record_classes()


def test_every_frozen_dataclass_of_the_package_is_a_record():
    assert len(CLASSES) >= 40
    # @dataclass(frozen=True) generates __eq__ (its params say eq=True); @record asks it for none
    made_by_stdlib = [c.__qualname__ for c in CLASSES if c.__dataclass_params__.eq]
    assert made_by_stdlib == []
    assert all(c.__eq__ is records._eq or "__eq__" in vars(c) for c in CLASSES)


def _twin(cls: type) -> type:
    """``cls``'s fields, flags and name, made by ``@dataclass(frozen=True)`` alone."""
    namespace = {"__annotations__": {}, "__qualname__": cls.__qualname__, "__module__": cls.__module__}
    for f in dataclasses.fields(cls):
        namespace["__annotations__"][f.name] = object
        namespace[f.name] = dataclasses.field(default=None, compare=f.compare, hash=f.hash, repr=f.repr)
    return dataclasses.dataclass(frozen=True)(type(cls.__name__, (), namespace))


def _instances(cls: type, twin: type, seed: int):
    """Pairs (record instance, twin instance) with the same field values, set without ``__init__``."""
    names = [f.name for f in dataclasses.fields(cls)]
    pairs = []
    for k in range(4):
        values = {name: (seed + k * (i % 2)) % 3 if i % 3 else f"v{k % 2}" for i, name in enumerate(names)}
        mine, theirs = object.__new__(cls), object.__new__(twin)
        for name, value in values.items():
            object.__setattr__(mine, name, value)
            object.__setattr__(theirs, name, value)
        pairs.append((mine, theirs))
    return pairs


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__qualname__)
def test_a_record_compares_hashes_and_shows_as_the_generated_methods(cls):
    twin = _twin(cls)
    pairs = _instances(cls, twin, seed=1) + _instances(cls, twin, seed=2)
    for a, ta in pairs:
        if cls.__repr__ is records._repr:
            assert repr(a) == repr(ta)
        if cls.__hash__ is records._hash:
            assert hash(a) == hash(ta)
        for b, tb in pairs:
            if cls.__eq__ is records._eq:
                assert (a == b) == (ta == tb)
                assert (a != b) == (ta != tb)
        assert a.__eq__(object()) is NotImplemented or cls.__eq__ is not records._eq


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__qualname__)
def test_a_record_stays_frozen(cls):
    obj = object.__new__(cls)
    name = dataclasses.fields(cls)[0].name
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(obj, name, 1)
    with pytest.raises(dataclasses.FrozenInstanceError):
        delattr(obj, name)


def test_the_shared_methods_follow_the_field_flags_subclasses_and_self_reference():
    @record
    class Base:
        a: int
        b: list = dataclasses.field(compare=False, repr=False)  # unhashable, but neither compared nor hashed
        c: int = dataclasses.field(default=0, hash=False)

    @record(slots=True, kw_only=True)
    class Child(Base):
        d: str = "x"

    one, same, other = Base(1, [1]), Base(1, [2], 0), Base(1, [1], 5)
    assert one == same and hash(one) == hash(same) and repr(one) == "test_the_shared_methods_follow_the_field_flags_" \
        "subclasses_and_self_reference.<locals>.Base(a=1, c=0)"
    assert one != other and hash(one) == hash(other)  # c is compared but not hashed
    kid = Child(a=1, b=[], c=0)
    assert kid != one and one != kid  # only the very same class compares equal
    assert repr(kid).endswith("Child(a=1, c=0, d='x')")
    assert dataclasses.replace(kid, d="y").d == "y"
    assert [f.name for f in dataclasses.fields(kid)] == ["a", "b", "c", "d"] and "__slots__" in vars(Child)

    @record
    class Box:
        inside: list

    box = Box([])
    box.inside.append(box)
    assert repr(box).endswith("Box(inside=[...])")


def test_records_pickle_and_replace_as_before():
    from ffplan.manoeuvres.parking import plan_park
    from ffplan.profiles import resolve_vehicle

    car = resolve_vehicle("car")  # slots
    assert pickle.loads(pickle.dumps(car)) == car and hash(pickle.loads(pickle.dumps(car))) == hash(car)
    clearances = plan_park(car, 6.2).clearances
    again = pickle.loads(pickle.dumps(clearances))
    assert again == clearances and repr(again) == repr(clearances)
    assert dataclasses.replace(car, wheelbase=2.5).wheelbase == 2.5 and dataclasses.replace(car, wheelbase=2.5) != car


def test_a_plan_read_back_from_a_pickle_holds_the_registered_curve_and_compares_equal():
    from ffplan.curves import CURVES
    from ffplan.curves.fitted import fitted_member
    from ffplan.manoeuvres.parking import plan_park
    from ffplan.profiles import resolve_vehicle

    chosen = plan_park(resolve_vehicle("car"), 6.2).chosen
    again = pickle.loads(pickle.dumps(chosen))
    assert again.curve is chosen.curve and again == chosen
    for curve in CURVES.values():
        assert pickle.loads(pickle.dumps(curve)) is curve
    member = fitted_member([0.3, -0.1], sigma=0.5)  # not registered: it pickles by value, and compares by value
    back = pickle.loads(pickle.dumps(member))
    assert back == member and back is not member and repr(back) == repr(member)
    assert np.array_equal(back.g(np.linspace(0.0, 1.0, 9)), member.g(np.linspace(0.0, 1.0, 9)))


def test_a_record_keeps_the_methods_its_class_writes():
    @record
    class Own:
        a: int

        def __eq__(self, other):
            return True

        def __repr__(self):
            return "mine"

    assert Own(1) == Own(2) and repr(Own(1)) == "mine"
    assert hash(Own(1)) == hash(Own(1))  # a hash from the fields, as @dataclass(frozen=True) adds beside __eq__

    @record(repr=False)
    class Plain:
        a: int

    assert repr(Plain(1)).startswith("<") and Plain(1) == Plain(1)


def _chain(decorate_base, decorate_child):
    """A base with field a and a subclass adding x, each made by the decorator given."""

    @decorate_base
    class Base:
        a: int

    @decorate_child
    class Child(Base):
        x: int = 0

    return Base, Child


@pytest.mark.parametrize("child_options", [dict(eq=False), dict(repr=False), dict(eq=False, repr=False), {}])
def test_a_subclass_that_inherits_the_shared_methods_answers_by_its_base_fields_as_the_generated_ones_do(
        child_options):
    # a user's @dataclass(frozen=True, eq=False) subclass of a plan inherits the base's __eq__/__hash__;
    # a generated one compares (hashes, shows) the base's fields only, and so must the shared one
    mine = _chain(record, dataclasses.dataclass(frozen=True, **child_options))
    theirs = _chain(dataclasses.dataclass(frozen=True), dataclasses.dataclass(frozen=True, **child_options))
    for (Base, Child) in (mine, theirs):
        one, other = Child(1, 2), Child(1, 3)
        Child.answers = (one == other, hash(one) == hash(other), repr(one).rsplit(".", 1)[-1], Base(1) == one)
    assert mine[1].answers == theirs[1].answers
    if "repr" in child_options:
        assert mine[1].answers[2] == "Child(a=1)"


def test_a_record_subclass_with_repr_false_shows_its_base_fields_as_a_generated_repr():
    Base, Child = _chain(record, record(repr=False))
    assert repr(Child(1, 2)).endswith("Child(a=1)") and Child(1, 2) != Child(1, 3)  # eq is its own


def test_a_record_whose_class_sets_hash_none_stays_unhashable_as_with_dataclass():
    @record
    class Unhashable:
        a: int
        __hash__ = None

    @dataclasses.dataclass(frozen=True)
    class Twin:
        a: int
        __hash__ = None

    for cls in (Unhashable, Twin):
        with pytest.raises(TypeError, match="unhashable"):
            hash(cls(1))
    assert Unhashable(1) == Unhashable(1)


def test_park_and_moveoff_answers_pickle_and_read_back_equal_in_another_process():
    # the answer classes are made on first use; pickle must find them by name, not in their maker's locals
    import subprocess
    import sys

    plans = [ffplan.park("car", gap=6.2), ffplan.park("car", gap=5.0, kerb=0.3),
             ffplan.moveoff("car", space_ahead=0.3, space_behind=1.0),
             ffplan.moveoff("truck", space_ahead=0.5, space_behind=5.0, kerb=0.4)]
    assert [p.moves for p in plans[1:2]] == [2] and plans[3].feasible and plans[3].as_dict()["moves"] == 2
    for plan in plans:
        again = pickle.loads(pickle.dumps(plan))
        assert type(again) is type(plan) and again == plan and repr(again) == repr(plan)
        assert again.as_dict() == plan.as_dict()
    code = ("import pickle, sys; plans = pickle.loads(sys.stdin.buffer.read()); "
            "print([p.as_dict()['moves'] for p in plans], [p.feasible for p in plans])")
    out = subprocess.run([sys.executable, "-c", code], input=pickle.dumps(plans), capture_output=True, check=True)
    assert out.stdout.decode().split() == "[1, 2, 2, 2] [True, True, True, True]".split()


def test_plans_holding_arrays_compare_as_arrays_where_the_generated_method_raises():
    import copy

    import ffplan

    plan = ffplan.lanechange("car", speed=25.0)  # its trajectory and polynomial hold numpy arrays
    assert plan == pickle.loads(pickle.dumps(plan)) and plan == copy.deepcopy(plan)
    assert plan == ffplan.lanechange("car", speed=25.0) and not plan != ffplan.lanechange("car", speed=25.0)
    assert plan != ffplan.lanechange("car", speed=20.0)

    @record
    class Samples:
        name: str
        values: np.ndarray
        parts: tuple = ()

    a = Samples("a", np.array([1.0, np.nan, 3.0]), (np.arange(3), {"k": np.ones(2)}))
    same = Samples("a", np.array([1.0, np.nan, 3.0]), (np.arange(3), {"k": np.ones(2)}))
    assert a == same  # NaN where NaN, in nested tuples and dicts too
    assert a != Samples("a", np.array([1.0, np.nan, 3.5]), a.parts)
    assert a != Samples("a", np.array([1.0, np.nan]), a.parts)  # another shape
    assert a != Samples("a", a.values, (np.arange(3), {"k": np.zeros(2)}))
    assert a != Samples("b", a.values, a.parts)

    @dataclasses.dataclass(frozen=True)
    class Generated:
        values: np.ndarray

    with pytest.raises(ValueError):  # what the generated method does: the difference is deliberate
        Generated(np.arange(3.0)) == Generated(np.arange(3.0))
