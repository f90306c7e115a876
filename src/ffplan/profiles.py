"""Vehicle profiles: YAML files, their validation, and where they are found.

This is the only module that imports ``yaml``. A profile is a mapping with the
fields below (metres and degrees); the field names are a contract that other
tools write to::

    name: car                 # required; the file must be <name>.yaml in a profile directory
    description: ...          # optional free text
    width: 1.6                # W
    front_overhang: 0.6       # TF
    wheelbase: 2.4            # L
    rear_overhang: 0.8        # TB
    length: 3.8               # optional TL; must equal TF + L + TB within 1 mm
    max_steer_deg: 40         # φmax, in (0, 90)
    offset: 2.4               # default lateral offset Y of a parallel transfer
    track: 1.5                # optional rear track; defaults to the width

Profiles are looked up by name in, first, the directory given by
``--vehicles-dir`` (or else the directories in ``FFPLAN_VEHICLES``, separated
by ``os.pathsep``), then the built-in profiles shipped inside the package.
A ``--vehicle`` value that names an existing file, or ends in ``.yaml``/``.yml``,
is read as a path. Vehicle files of Autoware, CommonRoad and MATLAB
(``vehicleDimensions``) are recognised from their content and mapped by
:mod:`ffplan.formats`.
"""

from __future__ import annotations

import datetime
import difflib
import errno
import functools
import os
import re
import stat
from collections.abc import Iterable, Iterator
from dataclasses import replace
from pathlib import Path

import yaml

from ffplan.errors import FieldError, InputError, ProfileError
from ffplan.records import record
from ffplan.validation import check_path, escape, file_name_problem, quote, show_path
from ffplan.vehicle import Vehicle, check_length

__all__ = [
    "ENV_VAR",
    "REQUIRED_FIELDS",
    "OPTIONAL_FIELDS",
    "ProfileDir",
    "builtin_dir",
    "profile_dirs",
    "load_profile",
    "resolve_vehicle",
    "list_profiles",
    "builtin_names",
    "import_file",
    "yaml_text",
]

ENV_VAR = "FFPLAN_VEHICLES"
REQUIRED_FIELDS = ("name", "width", "front_overhang", "wheelbase", "rear_overhang", "max_steer_deg", "offset")
OPTIONAL_FIELDS = ("description", "length", "track")
_ALL_FIELDS = REQUIRED_FIELDS + OPTIONAL_FIELDS
_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
_LENGTH_TOLERANCE = 1e-3  # m, between `length` and TF + L + TB
_SUFFIXES = (".yaml", ".yml")


@record
class ProfileDir:
    """A directory searched for profiles, and how it was named (for messages)."""

    path: Path
    label: str  # "built-in", "--vehicles-dir" or "FFPLAN_VEHICLES"


def builtin_dir() -> Path:
    """The directory of the built-in profiles inside the installed package.

    Running from a source checkout without installing, the top-level
    ``vehicles/`` directory is used instead.
    """
    packaged = Path(__file__).resolve().parent / "vehicles"
    if packaged.is_dir():
        return packaged
    return Path(__file__).resolve().parents[2] / "vehicles"


def profile_dirs(vehicles_dir: Path | str | None = None, environ: dict[str, str] | None = None) -> list[ProfileDir]:
    """The directories searched for profiles, in order of precedence.

    ``vehicles_dir`` (the ``--vehicles-dir`` option) replaces ``FFPLAN_VEHICLES``;
    the built-in profiles are always searched last.
    """
    env = os.environ if environ is None else environ
    dirs: list[ProfileDir] = []
    if vehicles_dir is not None:
        path = check_path(vehicles_dir, "--vehicles-dir")
        if not _is_dir(path, "option --vehicles-dir"):
            raise InputError(f"option --vehicles-dir: no such directory {show_path(path)}")
        dirs.append(ProfileDir(path, "--vehicles-dir"))
    elif env.get(ENV_VAR):
        for part in env[ENV_VAR].split(os.pathsep):
            if not part:
                continue
            try:
                path = check_path(part, ENV_VAR)
            except InputError as exc:
                raise InputError(f"environment variable {ENV_VAR}: {exc.message}") from None
            if not _is_dir(path, f"environment variable {ENV_VAR}"):
                raise InputError(f"environment variable {ENV_VAR}: no such directory {show_path(path)}")
            dirs.append(ProfileDir(path, ENV_VAR))
    dirs.append(ProfileDir(builtin_dir(), "built-in"))
    return dirs


def _is_dir(path: Path, where: str) -> bool:
    """Whether ``path`` is a directory; InputError naming ``where`` when the system will not say (EACCES)."""
    try:
        return stat.S_ISDIR(os.stat(path).st_mode)
    except (FileNotFoundError, NotADirectoryError):
        return False
    except OSError as exc:
        raise InputError(f"{where}: cannot read {show_path(path)} ({exc.strerror or exc})") from None


def _kind(path: Path) -> str | None:
    """``'file'``, ``'directory'``, ``'other'`` or None (nothing there) for ``path``.

    ProfileError "cannot read" when the system refuses to look (a directory on the way that may not be
    searched: EACCES), rather than the OSError that Path.is_file() lets through.
    """
    try:
        mode = os.stat(path).st_mode
    except (FileNotFoundError, NotADirectoryError):
        return None
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            return None
        raise ProfileError(path, None, f"cannot read it ({exc.strerror or type(exc).__name__})") from None
    return "file" if stat.S_ISREG(mode) else "directory" if stat.S_ISDIR(mode) else "other"


#: Largest profile file read, bytes: a profile is a dozen lines; anything far larger is not one.
MAX_PROFILE_BYTES = 64 * 1024
#: Deepest nesting of YAML collections composed (a profile needs 1: one mapping).
MAX_DEPTH = 16
#: Longest integer literal read (digits): longer ones stay text and are refused as numbers.
_MAX_INT_TEXT = 100


class _StrictLoader(yaml.SafeLoader):
    """Safe YAML (no object construction) that refuses duplicate keys, non-scalar keys, aliases and deep nesting.

    Aliases (``*name``) are refused outright: they are never needed in a profile
    and are the means of an expansion bomb ("billion laughs"). Nesting deeper
    than :data:`MAX_DEPTH` is refused before the composer could recurse.
    """

    _depth = 0

    def compose_node(self, parent, index):  # noqa: ANN001 - PyYAML's signature
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise yaml.composer.ComposerError(
                None, None, "aliases (*name) are not allowed in a profile; write the value out", event.start_mark
            )
        if self.check_event(yaml.SequenceStartEvent, yaml.MappingStartEvent):
            self._depth += 1
            if self._depth > MAX_DEPTH:
                event = self.peek_event()
                raise yaml.composer.ComposerError(
                    None, None, f"nested more than {MAX_DEPTH} levels deep", event.start_mark
                )
            try:
                return super().compose_node(parent, index)
            finally:
                self._depth -= 1
        return super().compose_node(parent, index)


def _construct_mapping(loader: _StrictLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    seen: dict[object, yaml.Node] = {}
    for key_node, _ in node.value:
        if not isinstance(key_node, yaml.ScalarNode):
            raise yaml.constructor.ConstructorError(
                None, None, "a field name must be a word, not a list or mapping", key_node.start_mark
            )
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {quote(key)}", key_node.start_mark
            )
        seen[key] = key_node
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


def _construct_int(loader: _StrictLoader, node: yaml.ScalarNode) -> object:
    """An integer, unless its text is absurdly long: then the text (refused later as "not a number", bounded)."""
    text = loader.construct_scalar(node)
    if len(text) > _MAX_INT_TEXT:
        return text
    return yaml.SafeLoader.construct_yaml_int(loader, node)


def _construct_float(loader: _StrictLoader, node: yaml.ScalarNode) -> object:
    text = loader.construct_scalar(node)
    if len(text) > _MAX_INT_TEXT:
        return text
    return yaml.SafeLoader.construct_yaml_float(loader, node)


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_StrictLoader.add_constructor("tag:yaml.org,2002:int", _construct_int)
_StrictLoader.add_constructor("tag:yaml.org,2002:float", _construct_float)


def yaml_text(text: str) -> str:
    """``text`` as a profile writes it so that it reads back as this very text.

    Plain where YAML reads the plain word as text (``car``, ``ego-2``); else in double quotes
    (JSON's escapes, which YAML reads too): YAML 1.1 reads ``yes``, ``no``, ``on``, ``off``,
    ``true``, ``null``, ``~``, ``123``, ``0x10``, ``1_000``, ``1.5`` and ``2001-01-01`` as a bool,
    nothing, a number or a date, so a profile named so must be written ``name: "yes"``. So that
    every YAML reader agrees (YAML 1.2 reads ``1e3`` as a number, other YAML 1.1 readers ``y`` and
    ``n`` as bools), a word that starts with a digit, and ``y`` and ``n``, are quoted too.
    """
    import json

    tag = yaml.resolver.Resolver().resolve(yaml.ScalarNode, text, (True, False))
    plain = (tag == "tag:yaml.org,2002:str" and text == text.strip() and _PLAIN_RE.match(text) is not None
             and not text[:1].isdigit() and text not in ("y", "Y", "n", "N"))
    return text if plain else json.dumps(text, ensure_ascii=True)


#: Words that YAML reads plainly as themselves (no indicator, quote, blank or comment character).
_PLAIN_RE = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")


def _read_bounded(path: Path) -> bytes:
    """The bytes of ``path``, refused (without reading it whole) when over :data:`MAX_PROFILE_BYTES`."""
    with open(path, "rb") as handle:
        size = os.fstat(handle.fileno()).st_size
        if size > MAX_PROFILE_BYTES:
            raise ProfileError(path, None, f"is {size} bytes; a profile may be at most {MAX_PROFILE_BYTES} bytes "
                                           f"({MAX_PROFILE_BYTES // 1024} KiB)")
        data = handle.read(MAX_PROFILE_BYTES + 1)
    if len(data) > MAX_PROFILE_BYTES:
        raise ProfileError(path, None, f"is more than {MAX_PROFILE_BYTES} bytes; a profile may be at most "
                                       f"{MAX_PROFILE_BYTES} bytes ({MAX_PROFILE_BYTES // 1024} KiB)")
    return data


def _read_yaml(path: Path) -> object:
    try:
        text = _read_bounded(path).decode("utf-8")
    except FileNotFoundError:
        raise ProfileError(path, None, "no such file") from None
    except UnicodeDecodeError as exc:
        raise ProfileError(path, None, f"cannot read it: not UTF-8 text (byte {exc.start + 1})") from None
    except OSError as exc:
        raise ProfileError(path, None, f"cannot read it ({exc.strerror or exc.__class__.__name__})") from None
    try:
        data = yaml.load(text, Loader=_StrictLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        script = _matlab_script(text, path)
        if script is not None:
            return script
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        if path.suffix == ".m":
            raise ProfileError(path, None, f"a MATLAB script without a vehicleDimensions(...) call (and not YAML: "
                                           f"{escape(_cut(str(problem)))}{where}); ffplan reads the literal call, "
                                           "or a vehicleDimensions table as YAML or JSON") from None
        raise ProfileError(path, None, f"malformed YAML{where}: {escape(_cut(str(problem)))}") from None
    except (ValueError, RecursionError, MemoryError, OverflowError) as exc:  # a YAML value PyYAML cannot hold
        raise ProfileError(path, None, f"malformed YAML: {type(exc).__name__}: {escape(_cut(str(exc)))}") from None
    if not isinstance(data, dict) or ("name" not in data and "vehicleDimensions" in text and not _known(data)):
        script = _matlab_script(text, path)  # a one-line script reads as YAML text
        if script is not None:
            return script
        if path.suffix == ".m":
            raise ProfileError(path, None, "a MATLAB script without a vehicleDimensions(...) call; ffplan reads the "
                                           "literal call, or a vehicleDimensions table as YAML or JSON")
    return data


def _matlab_script(text: str, path: Path):  # -> ffplan.formats.MatlabScript | None
    """A MATLAB script's vehicleDimensions call as a table (:func:`ffplan.formats.matlab_script`), or None."""
    if "vehicleDimensions" not in text:
        return None
    from ffplan.formats import matlab_script

    return matlab_script(text, path)


def _known(data: dict) -> bool:
    from ffplan.formats import detect

    return detect(data) is not None


def _cut(text: str, limit: int = 120) -> str:
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _unknown_key_message(key: str) -> str:
    close = difflib.get_close_matches(key, _ALL_FIELDS, n=1, cutoff=0.6)
    hint = f"; did you mean '{close[0]}'?" if close else f"; valid fields are {', '.join(_ALL_FIELDS)}"
    return f"unknown field{hint}"


def vehicle_from_mapping(data: object, source: str | Path) -> Vehicle:
    """Validate a parsed profile mapping and build the :class:`Vehicle`.

    Raises
    ------
    ProfileError
        Naming ``source`` and the first offending field.
    """
    if not isinstance(data, dict):
        kind = "empty" if data is None else f"a {type(data).__name__}"
        raise ProfileError(source, None, f"must be a mapping of field: value, got {kind}")
    for key, value in data.items():
        if not isinstance(key, str):
            raise ProfileError(source, None, f"field names must be words, got {quote(key)}")
        if key not in _ALL_FIELDS:
            raise ProfileError(source, escape(key[:60]), _unknown_key_message(key[:200]))
        if isinstance(value, (list, dict, set, tuple)):
            raise ProfileError(source, key, f"must be a single value, not {quote(value)}")
    missing = [name for name in REQUIRED_FIELDS if name not in data]
    if missing:
        raise ProfileError(source, missing[0], f"missing (required fields: {', '.join(REQUIRED_FIELDS)})")
    name = data["name"]
    if not isinstance(name, str) or not _NAME_RE.match(name):
        hint = ""
        if name is None or isinstance(name, (bool, int, float, datetime.date)):  # a word YAML read as no text
            stem = Path(str(source)).stem
            example = stem if _NAME_RE.match(stem) else "yes"
            hint = (" (YAML reads an unquoted yes, no, on, off, true, false, null, number or date as such: "
                    f'write the name in quotes, e.g. name: "{escape(example[:60])}")')
        raise ProfileError(source, "name", f"must be a word of letters, digits, '_', '-' or '.', got {quote(name)}"
                                           + hint)
    description = data.get("description", "")
    if description is None:
        description = ""
    if not isinstance(description, str):
        raise ProfileError(source, "description", f"must be text, got {quote(description)}")
    try:
        vehicle = Vehicle(
            name=name,
            width=data["width"],
            front_overhang=data["front_overhang"],
            wheelbase=data["wheelbase"],
            rear_overhang=data["rear_overhang"],
            max_steer_deg=data["max_steer_deg"],
            offset=data["offset"],
            track=data.get("track"),
            description=description,
            source=str(source),
        )
    except FieldError as exc:
        raise ProfileError(source, exc.field, exc.message) from None
    if "length" in data:
        try:
            length = check_length(data["length"], "length")
        except FieldError as exc:
            raise ProfileError(source, "length", exc.message) from None
        if abs(length - vehicle.length) > _LENGTH_TOLERANCE:
            raise ProfileError(
                source,
                "length",
                f"{length:g} m does not equal front_overhang + wheelbase + rear_overhang = "
                f"{vehicle.length:g} m (tolerance 1 mm); correct it or leave it out",
            )
    return vehicle


@functools.lru_cache(maxsize=256)
def _load_cached(path: str, _mtime_ns: int, _size: int, label: str) -> Vehicle:
    data = _read_yaml(Path(path))
    if label != "built-in":  # the built-in profiles are ffplan's own: no need to load the foreign formats
        from ffplan import formats  # Autoware, CommonRoad, MATLAB files: recognised from the content

        if formats.detect(data) is not None:
            return formats.import_vehicle(data, path)[0]
    vehicle = vehicle_from_mapping(data, path)
    if label == "built-in":
        vehicle = replace(vehicle, source="built-in")
    return vehicle


#: The profile files read in this process, (device, inode) → path, so that no output replaces one
#: (:func:`ffplan.output.atomic_writer` asks :func:`read_profile`); the command line forgets them per run.
_READ: dict[tuple[int, int], Path] = {}


def read_profile(st_dev: int, st_ino: int) -> Path | None:
    """The profile file read here that is the file (st_dev, st_ino), if any."""
    return _READ.get((st_dev, st_ino))


def forget_reads() -> None:
    """Forget the profile files read so far (a new command line run in the same process)."""
    _READ.clear()


def load_profile(path: Path | str, *, label: str = "file") -> Vehicle:
    """Read and validate one profile file (cached on path and modification time)."""
    path = Path(path)
    try:
        st = path.stat()
    except (FileNotFoundError, NotADirectoryError):
        raise ProfileError(path, None, "no such file") from None
    except OSError as exc:
        raise ProfileError(path, None, f"cannot read it ({exc.strerror or exc.__class__.__name__})") from None
    if not stat.S_ISREG(st.st_mode):
        raise ProfileError(path, None, "is a directory, not a profile file" if stat.S_ISDIR(st.st_mode)
                           else "is not a file")
    if len(_READ) < 1024:  # a batch of many profiles keeps the first thousand: outputs are checked against them
        _READ.setdefault((st.st_dev, st.st_ino), path)
    return _load_cached(str(path), st.st_mtime_ns, st.st_size, label)


def _profile_files(directory: Path) -> Iterator[Path]:
    try:
        children = sorted(directory.iterdir())
    except OSError as exc:
        raise InputError(f"the profile directory {show_path(directory)} cannot be read: {exc.strerror or exc}") from None
    for child in children:
        if child.suffix in _SUFFIXES and _kind(child) == "file":
            yield child


def _find_in(directory: ProfileDir, name: str) -> Path | None:
    for suffix in _SUFFIXES:
        candidate = directory.path / f"{name}{suffix}"
        if _kind(candidate) == "file":
            return candidate
    return None


def _load_named(path: Path, directory: ProfileDir) -> Vehicle:
    vehicle = load_profile(path, label=directory.label)
    if vehicle.name != path.stem:
        raise ProfileError(
            path, "name", f"{quote(vehicle.name)} does not match the file name {show_path(path.name)}; rename one of them"
        )
    return vehicle


def _looks_like_path(spec: str) -> bool:
    if spec.endswith(_SUFFIXES) or "/" in spec or os.sep in spec:
        return True
    try:
        return _kind(Path(spec)) == "file"
    except ProfileError:  # a name that cannot be looked at here is looked up as a name
        return False


def available_names(dirs: Iterable[ProfileDir]) -> list[str]:
    """Names of the profiles in ``dirs`` (without loading them)."""
    names: set[str] = set()
    for directory in dirs:
        names.update(path.stem for path in _profile_files(directory.path))
    return sorted(names)


def resolve_vehicle(spec: str, vehicles_dir: Path | str | None = None) -> Vehicle:
    """The vehicle named ``spec`` (a profile name or a path to a YAML file).

    Raises
    ------
    FieldError
        Field ``vehicle``, when no profile of that name exists (lists the known names).
    ProfileError
        When the profile file exists but is invalid.
    """
    if not spec:
        raise FieldError("vehicle", "must name a profile or a YAML file")
    try:
        check_path(spec, "vehicle")
    except InputError as exc:
        raise FieldError("vehicle", getattr(exc, "message", str(exc))) from None
    directory_words = (f"{show_path(spec)} is a directory; give a profile name or a YAML file "
                       "(a directory of profiles is given with --vehicles-dir)")
    if _looks_like_path(spec):
        kind = _kind(Path(spec))
        if spec.endswith(("/", os.sep)) and kind != "directory":  # Path('car.yaml/') is Path('car.yaml')
            raise FieldError("vehicle", file_name_problem(spec) or directory_words)
        if kind is None:
            raise FieldError("vehicle", f"no such profile file {show_path(spec)}")
        if kind == "directory":
            raise FieldError("vehicle", directory_words)
        return load_profile(Path(spec))
    dirs = profile_dirs(vehicles_dir)
    for directory in dirs:
        found = _find_in(directory, spec)
        if found is not None:
            return _load_named(found, directory)
    try:
        here = _kind(Path(spec))
    except ProfileError:
        here = None
    if here == "directory":  # a directory in the working directory, named like a profile
        raise FieldError("vehicle", directory_words)
    known = available_names(dirs)
    close = difflib.get_close_matches(spec, known, n=1)
    hint = f"did you mean '{close[0]}'? " if close else ""
    raise FieldError(
        "vehicle", f"no vehicle {quote(spec)}; {hint}known: {', '.join(known)} (or give a path to a YAML file)"
    )


def list_profiles(vehicles_dir: Path | str | None = None) -> tuple[list[Vehicle], list[ProfileError]]:
    """Every profile found, first of each name in order of precedence, and the files that failed."""
    vehicles: list[Vehicle] = []
    errors: list[ProfileError] = []
    seen: set[str] = set()
    for directory in profile_dirs(vehicles_dir):
        for path in _profile_files(directory.path):
            if path.stem in seen:
                continue
            seen.add(path.stem)
            try:
                vehicles.append(_load_named(path, directory))
            except ProfileError as exc:
                errors.append(exc)
    return vehicles, errors


def import_file(path: Path | str, *, name: str | None = None,
                name_note: str | None = None):  # -> (Vehicle, formats.Imported | None)
    """Read a profile or a foreign vehicle file (:mod:`ffplan.formats`): the Vehicle and, if foreign, how it was mapped."""
    from ffplan import formats

    path = Path(path)
    load_profile(path)  # the file's own checks (exists, is a file, readable, valid)
    data = _read_yaml(path)
    if formats.detect(data) is None:
        return vehicle_from_mapping(data if name is None else {**data, "name": name}, path), None
    return formats.import_vehicle(data, path, name=name, name_note=name_note)


def builtin_names() -> list[str]:
    """Names of the built-in profiles."""
    return available_names([ProfileDir(builtin_dir(), "built-in")])
