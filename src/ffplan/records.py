"""``@record``: a frozen dataclass whose equality, hash and repr are written once for every class.

ffplan's answers are frozen dataclasses (plans, limits, vehicles, routes).
``@dataclass(frozen=True)`` writes six methods for each class as source text
and compiles them (``__init__``, ``__repr__``, ``__eq__``, ``__hash__``,
``__setattr__``, ``__delattr__``: one ``exec`` apiece on Python 3.11). A
command imports some 30 of these classes: 22-32 ms of every start of
``ffplan park`` on a 2-core VM, measured with a timing wrapper.
``@record`` takes about 10 ms of that away (the import of park's modules,
61 -> 52 ms, median of alternating runs).

``@record`` asks the standard library for the three methods that depend on
the class (``__init__`` and the two that make it frozen) and gives it the
other three from this module, shared, reading the fields from
:func:`dataclasses.fields`. They answer as the generated ones do:

* ``a == b``: only between instances of the very same class, comparing the
  fields with ``compare=True`` as a tuple (``NotImplemented`` otherwise).
  One deliberate difference: where a field holds a numpy array (a plan's
  trajectory, a polynomial's coefficients) the generated method raises
  numpy's "truth value of an array is ambiguous"; here such fields compare
  as arrays, equal in shape and elements (NaN equal to NaN), so a plan
  equals its copy read back from a pickle;
* ``hash(a)``: the hash of the tuple of fields with ``hash=True``, or with
  ``compare=True`` where ``hash`` is not given (equal objects, equal hashes);
* ``repr(a)``: ``Name(field=value, ...)`` over the fields with ``repr=True``,
  ``...`` for an object that contains itself.

A method the class defines itself is kept, as with ``@dataclass``;
``repr=False`` leaves the repr to the class (or its base), as it does there.
The class is a dataclass in every other respect: :func:`dataclasses.fields`,
:func:`dataclasses.replace`, :func:`dataclasses.asdict`, ``__match_args__``,
slots, pickling and :class:`dataclasses.FrozenInstanceError` all work as
before. ``tests/test_records.py`` holds every record class against the
methods ``@dataclass(frozen=True)`` would have generated.
"""

from __future__ import annotations

import dataclasses
import reprlib
from operator import attrgetter
from typing import Any, Callable, TypeVar, dataclass_transform

__all__ = ["record"]

T = TypeVar("T", bound=type)


class _Spec:
    """The fields a record class compares, hashes and shows, read once per class.

    Each method reads the fields of the class it was given to (the first in ``cls``'s MRO that holds it),
    as a generated method reads those of the class it was generated for: a subclass that inherits it
    (``@record(repr=False)``, ``@dataclass(frozen=True, eq=False)``, ...) is compared, hashed or shown
    by its base's fields, not by its own.
    """

    __slots__ = ("compared", "hashed", "shown")

    def __init__(self, cls: type) -> None:
        compared = dataclasses.fields(_owner(cls, "__eq__", _eq))
        hashed = dataclasses.fields(_owner(cls, "__hash__", _hash))
        self.compared = _getter(tuple(f.name for f in compared if f.compare))
        self.hashed = _getter(tuple(f.name for f in hashed if (f.compare if f.hash is None else f.hash)))
        self.shown = tuple(f.name for f in dataclasses.fields(_owner(cls, "__repr__", _repr)) if f.repr)


def _owner(cls: type, name: str, method: Callable) -> type:
    """The class of ``cls``'s MRO that was given ``method`` as ``name`` (``cls`` if none was)."""
    for klass in cls.__mro__:
        if klass.__dict__.get(name) is method:
            return klass
    return cls


def _getter(names: tuple[str, ...]) -> Callable[[Any], tuple]:
    """The named attributes of an object as a tuple (also for one name, or none)."""
    if not names:
        return lambda obj: ()
    if len(names) == 1:
        get = attrgetter(names[0])
        return lambda obj: (get(obj),)
    return attrgetter(*names)


def _spec(cls: type) -> _Spec:
    spec = cls.__dict__.get("__record_spec__")
    if spec is None:
        spec = _Spec(cls)
        setattr(cls, "__record_spec__", spec)
    return spec


def _eq(self, other):
    if other.__class__ is self.__class__:
        compared = _spec(self.__class__).compared
        mine, theirs = compared(self), compared(other)
        try:
            return mine == theirs
        except ValueError:  # a field holds a numpy array, whose == answers element by element
            return _same(mine, theirs)
    return NotImplemented


def _same(a: object, b: object) -> bool:
    """``a == b`` for values that may hold numpy arrays: arrays are equal in shape and elements (NaN to NaN)."""
    if a is b:
        return True
    import numpy as np  # loaded already: there is an array to compare

    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        try:
            return bool(np.array_equal(a, b, equal_nan=True))
        except TypeError:  # not numbers, where NaN means nothing
            return bool(np.array_equal(a, b))
    if isinstance(a, (tuple, list)) and type(a) is type(b):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    return bool(a == b)


def _hash(self) -> int:
    return hash(_spec(self.__class__).hashed(self))


@reprlib.recursive_repr()
def _repr(self) -> str:
    shown = ", ".join(f"{name}={getattr(self, name)!r}" for name in _spec(self.__class__).shown)
    return f"{self.__class__.__qualname__}({shown})"


@dataclass_transform(frozen_default=True)
def record(cls: T | None = None, /, *, repr: bool = True, kw_only: bool = False,
           slots: bool = False) -> Any:
    """``@dataclass(frozen=True, ...)`` with the shared ``__eq__``, ``__hash__`` and ``__repr__`` above.

    Use it bare (``@record``) or with the :func:`dataclasses.dataclass` options it passes on
    (``@record(slots=True)``, ``@record(kw_only=True, repr=False)``).
    """

    def wrap(cls: T) -> T:
        own = dict(cls.__dict__)
        made = dataclasses.dataclass(cls, frozen=True, eq=False, repr=False, kw_only=kw_only, slots=slots)
        if "__eq__" not in own:
            made.__eq__ = _eq
        own_hash = own.get("__hash__", dataclasses.MISSING)
        if own_hash is dataclasses.MISSING or (own_hash is None and "__eq__" in own):
            # not written by the class (Python sets None beside its own __eq__); a class's own
            # ``__hash__ = None`` stays, unhashable, as @dataclass(frozen=True) leaves it
            made.__hash__ = _hash
        if repr and "__repr__" not in own:
            made.__repr__ = _repr
        return made

    return wrap if cls is None else wrap(cls)
