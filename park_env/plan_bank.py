"""A bank of pre-planned episodes: a reset that reads its scene and plan instead of planning.

An env's episodes come from its generator alone: :func:`park_env.task.suites.sample_episode` is a
pure function of the generator's state (and of the vehicle, the suite and the planner's code),
and the state it leaves behind is too. So each seed's stream of episodes is fixed in advance,
whatever the policy does, and a bank can hold it: for every generator state reached along the
streams of some seeds, the episode drawn from it and the state after the draw. A lookup by
state (:meth:`PlanBank.draw`) either returns exactly what :func:`sample_episode` would have
returned and moves the generator on exactly as it would have, or misses (a state the bank never
reached), and the caller plans as before. A bank therefore changes no episode, observation or
reward; it only makes resets cheaper. It cannot leak held-out scenes either: a generator meets
only the states of its own seed's stream, so an env seeded with training seeds gets the
training scenes, banked or not.

Streams (:class:`BankSpec`): per seed (``seed`` as given to ``reset(seed=...)``), the first
``episodes`` draws. ``curriculum`` follows the stream of an env with a start curriculum
(``start_share`` above 0), which draws one more number after every episode.

Storage: one file per spec under ``<cache dir>/plan_bank/<key>/`` where the key is a hash of
everything a plan depends on (:func:`bank_key`: the vehicle, the suite, the planner's default
config and the source code of :mod:`park_env.core`, :mod:`park_env.task.suites` and this module, and
the numpy version), so a changed planner never reuses a stale bank. The cache dir is
``$PARK_ENV_CACHE_DIR``, else ``$XDG_CACHE_HOME/park_env``, else ``~/.cache/park_env``. A file
is written to a temporary name and renamed, so an interrupted build leaves nothing half-written.
A file holds flat tables (one row per episode) and the paths' columns, which a process maps once
and reads in place, and each planner's full plan as a compressed pickle, read only when a field
of the plan that a reset does not need is asked for: the cache dir must be the user's own.
"""

from __future__ import annotations

import hashlib
import json
import math
import mmap
import multiprocessing
import os
import pickle
import struct
import tempfile
import zlib
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field, fields
from functools import cache, cached_property
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray
from tqdm import tqdm

from park_env.core.path import PathSamples
from park_env.core.planner import Plan
from park_env.core.scene import Scene
from park_env.core.vehicle import vehicle_preset
from park_env.task.suites import Disturbance, EpisodeSpec, get_suite, sample_episode
from park_env.task.tracking import PATH_FIELDS, path_pieces

CACHE_DIR_VARIABLE = "PARK_ENV_CACHE_DIR"
FORMAT_VERSION = 3  # flat tables (2: a pickle per episode)
_TRAILER = struct.Struct("<Q")  # the index's offset, at the end of a bank file
StateKey = tuple[int, int, int, int]  # PCG64 state, increment, has_uint32, uinteger


# -- generator states --------------------------------------------------------------------------
def seeded_generator(seed: int) -> np.random.Generator:
    """The generator of ``reset(seed=seed)`` (gymnasium's ``seeding.np_random``)."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))


def state_key(rng: np.random.Generator) -> StateKey | None:
    """The generator's full state as a hashable key (``None`` for a bit generator other than
    PCG64, which a bank never holds)."""
    s = rng.bit_generator.state
    if s["bit_generator"] != "PCG64":
        return None
    return (s["state"]["state"], s["state"]["inc"], s["has_uint32"], s["uinteger"])


def set_state(rng: np.random.Generator, key: StateKey) -> None:
    state, inc, has_uint32, uinteger = key
    rng.bit_generator.state = {
        "bit_generator": "PCG64",
        "state": {"state": state, "inc": inc},
        "has_uint32": has_uint32,
        "uinteger": uinteger,
    }


# -- what a bank is keyed by -------------------------------------------------------------------
def cache_dir() -> Path:
    """Where banks live (see the module docstring); not created here."""
    explicit = os.environ.get(CACHE_DIR_VARIABLE)
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "park_env"


@cache
def code_fingerprint() -> str:
    """sha256 of the source of everything a sampled episode depends on."""
    root = Path(__file__).parent
    files = [*sorted((root / "core").rglob("*.py")), root / "task" / "suites.py", Path(__file__)]
    h = hashlib.sha256()
    for f in files:
        h.update(f.relative_to(root).as_posix().encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def bank_key(vehicle: str, suite: str, code: str | None = None) -> str:
    """The hash naming the banks of ``vehicle`` on ``suite`` (``code``: the code fingerprint,
    default :func:`code_fingerprint`)."""
    from park_env.core.planner import PlannerConfig

    description = {
        "format": FORMAT_VERSION,
        "vehicle": vehicle_preset(vehicle).to_dict(),
        "suite": get_suite(suite).to_dict(),
        "planner": repr(PlannerConfig()),  # sample_episode plans with the default config
        "code": code_fingerprint() if code is None else code,
        "numpy": np.__version__,
    }
    text = json.dumps(description, sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


@dataclass(frozen=True)
class BankSpec:
    """The episode streams of a bank: the first ``episodes`` of each seed in ``seeds``."""

    vehicle: str
    suite: str
    seeds: range
    episodes: int
    curriculum: bool = False  # an extra draw after every episode (a start curriculum's stream)

    def __post_init__(self) -> None:
        vehicle_preset(self.vehicle)  # raise naming an unknown preset or suite
        get_suite(self.suite)
        if not isinstance(self.seeds, range) or self.seeds.step != 1 or len(self.seeds) == 0:
            raise ValueError(
                f"BankSpec.seeds must be a non-empty range of step 1, got {self.seeds!r}"
            )
        if self.seeds.start < 0:
            raise ValueError(f"BankSpec.seeds must be >= 0, got {self.seeds!r}")
        e = self.episodes
        if isinstance(e, bool) or not isinstance(e, int) or e < 1:
            raise ValueError(f"BankSpec.episodes must be an integer >= 1, got {e!r}")

    def to_dict(self) -> dict[str, Any]:
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        return {**d, "seeds": [self.seeds.start, self.seeds.stop]}

    @staticmethod
    def from_dict(d: dict[str, Any]) -> BankSpec:
        return BankSpec(**{**d, "seeds": range(*d["seeds"])})

    @property
    def file_name(self) -> str:
        c = "-curriculum" if self.curriculum else ""
        return f"seeds{self.seeds.start}-{self.seeds.stop}-episodes{self.episodes}{c}.bank"

    def path(self, root: Path | None = None, code: str | None = None) -> Path:
        base = cache_dir() if root is None else root
        return base / "plan_bank" / bank_key(self.vehicle, self.suite, code) / self.file_name


# -- the bank file -----------------------------------------------------------------------------
# Every episode is a row of flat tables (scene, disturbance, start pose, speed, generator
# states before and after the draw, where its path and pieces are), its path a (PATH_FIELDS ×
# samples) float64 block in the file; only the planner's full plan (read on first use of a
# field a reset does not need) is a compressed pickle.
SCENE_FIELDS = tuple(f.name for f in fields(Scene) if f.name != "vehicle")
DISTURBANCE_FIELDS = ("steer_lag", "speed_lag", "wheelbase_scale")  # then pose_noise_std's 3
_WORD = (1 << 64) - 1


def _state_words(key: StateKey) -> tuple[int, ...]:
    """A generator state as six uint64 words (state and increment are 128-bit)."""
    state, inc, has_uint32, uinteger = key
    return (state >> 64, state & _WORD, inc >> 64, inc & _WORD, has_uint32, uinteger)


def _state_key(words: list[int]) -> StateKey:
    return ((words[0] << 64) | words[1], (words[2] << 64) | words[3], words[4], words[5])


class BankedEpisode(NamedTuple):
    """One banked draw as :func:`seed_stream` returns it: the table row, the path's columns,
    the full plan (compressed pickle) and the plan's reason."""

    before: tuple[int, ...]
    after: tuple[int, ...]
    scene: tuple[float, ...]
    disturbance: tuple[float, ...]
    start_pose: tuple[float, float, float]
    speed: float
    pieces: list[tuple[int, int]]
    columns: bytes
    full: bytes
    reason: bytes


def seed_stream(
    seed: int, vehicle: str, suite: str, episodes: int, curriculum: bool
) -> list[BankedEpisode]:
    """The first ``episodes`` draws of ``seed``'s stream."""
    rng = seeded_generator(seed)
    out = []
    for _ in range(episodes):
        before = state_key(rng)
        assert before is not None
        episode = sample_episode(rng, vehicle, suite)
        after = state_key(rng)
        assert after is not None
        out.append(_record(episode, vehicle, before, after))
        if curriculum:
            rng.uniform()  # draw_episode's start share: one double, whatever its range
    return out


def _floats(what: str, values: tuple[Any, ...]) -> tuple[float, ...]:
    """``values``, which must be Python floats: a table of float64 gives them back exactly."""
    if not all(type(v) is float for v in values):
        raise TypeError(f"a plan bank stores {what} as floats, got {values!r}")
    return values


def _record(episode: EpisodeSpec, vehicle: str, before: StateKey, after: StateKey) -> BankedEpisode:
    plan, path, scene, d = episode.plan, episode.plan.path, episode.scene, episode.disturbance
    assert path is not None and plan.speed is not None  # sample_episode returns feasible plans
    if scene.vehicle != vehicle_preset(vehicle) or episode.start_progress or episode.start_steer:
        raise ValueError(f"a plan bank holds the suite's episodes of {vehicle!r} as drawn")
    columns = np.stack([getattr(path, f) for f in PATH_FIELDS]).astype(np.float64, casting="no")
    return BankedEpisode(
        _state_words(before),
        _state_words(after),
        _floats("a scene", tuple(getattr(scene, f) for f in SCENE_FIELDS)),
        _floats("a disturbance", (*(getattr(d, f) for f in DISTURBANCE_FIELDS), *d.pose_noise_std)),
        _floats("a start pose", tuple(episode.start_pose)),  # type: ignore[arg-type]
        _floats("a speed", (plan.speed,))[0],
        path_pieces(path),
        columns.tobytes(),
        zlib.compress(pickle.dumps(plan, protocol=pickle.HIGHEST_PROTOCOL), 1),
        plan.reason.encode(),
    )


def _stream_job(args: tuple[int, str, str, int, bool]) -> list[BankedEpisode]:
    return seed_stream(*args)


class _TableWriter:
    """Collects the tables' rows while the episodes' data is written."""

    def __init__(self) -> None:
        self.rows: dict[str, list[Any]] = {name: [] for name in TABLES}
        self.pieces: list[tuple[int, int]] = []

    def add(self, e: BankedEpisode, columns_at: int, full_at: int, reason_at: int) -> None:
        self.rows["before"].append(e.before)
        self.rows["after"].append(e.after)
        self.rows["values"].append((*e.scene, *e.disturbance, *e.start_pose, e.speed))
        samples = len(e.columns) // (8 * len(PATH_FIELDS))
        where = (columns_at, samples, full_at, len(e.full), reason_at, len(e.reason))
        self.rows["where"].append((*where, len(self.pieces), len(e.pieces)))
        self.pieces += e.pieces

    def arrays(self) -> dict[str, np.ndarray]:
        out = {name: np.array(rows, dtype=TABLES[name]) for name, rows in self.rows.items()}
        out["piece_bounds"] = np.array(self.pieces, dtype=np.int64).reshape(-1, 2)
        return out


# name: dtype of every table (one row per episode; piece_bounds: one row per piece)
TABLES = {
    "before": np.uint64,  # (E, 6) generator state words before the draw
    "after": np.uint64,  # (E, 6) and after it
    # (E, 20): SCENE_FIELDS, DISTURBANCE_FIELDS and pose_noise_std, start pose, plan speed
    "values": np.float64,
    # (E, 8): byte offset of the path's (PATH_FIELDS × samples) block and samples, offset and
    # length of the compressed full plan and of the plan's reason (utf-8), first row in
    # piece_bounds and number of pieces
    "where": np.int64,
}
POSE_NOISE_FIELDS = ("pose_noise_x", "pose_noise_y", "pose_noise_heading")
START_POSE_FIELDS = ("start_pose_x", "start_pose_y", "start_pose_heading")
# Column of each value in the "values" table, and of each entry in the "where" table.
VALUE_COLUMNS = {
    name: k
    for k, name in enumerate(
        (*SCENE_FIELDS, *DISTURBANCE_FIELDS, *POSE_NOISE_FIELDS, *START_POSE_FIELDS, "plan_speed")
    )
}
_SCENE_END = len(SCENE_FIELDS)
_START_POSE = VALUE_COLUMNS["start_pose_x"]  # the start pose's three columns, then the speed
WHERE_COLUMNS = {
    name: k
    for k, name in enumerate(
        (
            "path_byte",
            "samples",
            "full_byte",
            "full_length",
            "reason_byte",
            "reason_length",
            "piece_first",
            "piece_count",
        )
    )
}


def build(spec: BankSpec, path: Path, workers: int | None = None, progress: bool = True) -> None:
    """Plan every episode of ``spec`` (seeds spread over ``workers`` processes, default one per
    usable core) and write the bank file ``path`` atomically."""
    jobs = [(s, spec.vehicle, spec.suite, spec.episodes, spec.curriculum) for s in spec.seeds]
    n = workers if workers is not None else len(os.sched_getaffinity(0))
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    bar = tqdm(
        total=len(jobs) * spec.episodes,
        desc=f"planning a bank of {spec.vehicle}/{spec.suite} scenes",
        unit="scene",
        disable=not progress,
    )
    streams: Iterator[list[BankedEpisode]]
    with _workers(n) as pool:
        streams = pool.imap(_stream_job, jobs) if pool is not None else map(_stream_job, jobs)
        tables = _TableWriter()
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as f:
                offset = 0

                def write(data: bytes) -> int:  # at an 8-byte boundary; returns where
                    nonlocal offset
                    f.write(bytes(-offset % 8))
                    offset += -offset % 8
                    at, offset = offset, offset + len(data)
                    f.write(data)
                    return at

                for stream in streams:
                    for e in stream:
                        tables.add(e, write(e.columns), write(e.full), write(e.reason))
                    bar.update(spec.episodes)
                layout = {}
                for name, array in tables.arrays().items():
                    layout[name] = (write(array.tobytes()), array.dtype.str, array.shape)
                header = {"format": FORMAT_VERSION, "spec": spec.to_dict(), "tables": layout}
                f.write(_TRAILER.pack(write(json.dumps(header).encode())))
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        finally:
            bar.close()


@contextmanager
def _workers(n: int) -> Iterator[Any]:
    """A process pool of ``n`` workers, or ``None`` for one (plan in this process)."""
    if n == 1:
        yield None
        return
    pool = multiprocessing.get_context("fork").Pool(n)
    try:
        yield pool
    finally:
        pool.terminate()
        pool.join()


# -- using a bank ------------------------------------------------------------------------------
EAGER_PLAN_FIELDS = ("scene", "feasible", "reason", "speed", "path")  # what a reset reads
LAZY_PLAN_FIELDS = tuple(f.name for f in fields(Plan) if f.name not in EAGER_PLAN_FIELDS)


class BankedPlan(Plan):
    """A feasible :class:`Plan` read from a bank: what a reset needs (``scene``, ``feasible``,
    ``reason``, ``speed``, ``path``, and the path's ``pieces``) at once, every other field read
    on first use (equal to the planner's). Pickled or copied, it becomes the planner's full
    :class:`Plan`."""

    pieces: np.ndarray  # (P, 2) first and last sample of each piece: tracking.path_pieces

    @staticmethod
    def read(
        scene: Any,
        reason: str,
        speed: float,
        path: PathSamples,
        pieces: np.ndarray,
        full: tuple[mmap.mmap, int, int],
    ) -> BankedPlan:
        plan = object.__new__(BankedPlan)
        plan.__dict__.update(
            scene=scene,
            feasible=True,
            reason=reason,
            speed=speed,
            path=path,
            pieces=pieces,
            _source=full,
        )
        return plan

    def full_plan(self) -> Plan:
        """The planner's plan, as it was banked."""
        d = self.__dict__
        if "_full" not in d:
            data, offset, length = d["_source"]
            d["_full"] = pickle.loads(zlib.decompress(data[offset : offset + length]))
        full: Plan = d["_full"]
        return full

    def __reduce__(self) -> tuple[Any, tuple[Plan]]:
        return _same, (self.full_plan(),)


def _same(plan: Plan) -> Plan:
    return plan


def _lazy(name: str) -> property:
    return property(lambda self: getattr(self.full_plan(), name), doc=f"The plan's {name}.")


for _name in LAZY_PLAN_FIELDS:
    setattr(BankedPlan, _name, _lazy(_name))


class ResetTables(NamedTuple):
    """A bank's tables as a batch's reset reads them (:meth:`PlanBank.reset_tables`): rows
    of ``values`` and ``where`` by episode (columns: :data:`VALUE_COLUMNS`,
    :data:`WHERE_COLUMNS`), the paths' pieces and the file's float64 words, where the path of
    episode e has ``where[e, samples]`` values per field of :data:`PATH_FIELDS`, field after
    field, from word ``where[e, path_byte] // 8``."""

    values: NDArray[np.float64]
    where: NDArray[np.int64]
    piece_bounds: NDArray[np.int64]
    words: NDArray[np.float64]


@dataclass
class PlanBank:
    """Episodes by generator state, read from a bank file: its tables are read once (memory-
    mapped, no copy), an episode's objects are built from them when it is drawn."""

    spec: BankSpec
    path: Path
    _entries: dict[StateKey, int] = field(repr=False)
    _tables: dict[str, np.ndarray] = field(repr=False)
    _data: mmap.mmap = field(repr=False)
    _after: list[StateKey] = field(repr=False)  # each episode's generator state after its draw
    hits: int = 0
    misses: int = 0

    @staticmethod
    def open(path: Path) -> PlanBank:
        # Mapped with its page tables filled at once (where the OS can): a draw then reads
        # memory instead of faulting in the pages of its episode.
        flags = mmap.MAP_SHARED | getattr(mmap, "MAP_POPULATE", 0)
        with path.open("rb") as f:
            data = mmap.mmap(f.fileno(), 0, flags=flags, prot=mmap.PROT_READ)
        (at,) = _TRAILER.unpack(data[-_TRAILER.size :])
        header = json.loads(data[at : -_TRAILER.size])
        if header.get("format") != FORMAT_VERSION:
            raise ValueError(f"{path} is not a plan bank of format {FORMAT_VERSION}")
        tables = {}
        for name, (offset, dtype, shape) in header["tables"].items():
            count = math.prod(shape)
            tables[name] = np.frombuffer(data, np.dtype(dtype), count, offset).reshape(shape)
        entries = {_state_key(w): e for e, w in enumerate(tables["before"].tolist())}
        after = [_state_key(w) for w in tables["after"].tolist()]
        return PlanBank(BankSpec.from_dict(header["spec"]), path, entries, tables, data, after)

    def __len__(self) -> int:
        return len(self._entries)

    def states(self) -> set[StateKey]:
        return set(self._entries)

    def draw(self, rng: np.random.Generator) -> EpisodeSpec | None:
        """The episode ``sample_episode(rng, vehicle, suite)`` draws, with ``rng`` moved on as
        it would be; ``None`` (and ``rng`` untouched) if the bank never reached its state."""
        (e,) = self.draw_rows([rng]).tolist()
        return None if e < 0 else self.episode(e)

    def draw_rows(self, rngs: list[np.random.Generator]) -> NDArray[np.int64]:
        """:meth:`draw` of each generator as the episode's row in the tables (−1 where the bank
        never reached its state, that generator untouched), no episode object built."""
        out = np.empty(len(rngs), dtype=np.int64)
        entries, after = self._entries, self._after
        for j, rng in enumerate(rngs):
            key = state_key(rng)
            e = entries.get(key, -1) if key is not None else -1
            if e >= 0:
                set_state(rng, after[e])
            out[j] = e
        missed = int(np.count_nonzero(out < 0))
        self.misses += missed
        self.hits += len(rngs) - missed
        return out

    @cached_property
    def reset_tables(self) -> ResetTables:
        """The tables a batch's reset reads (read in place, never written)."""
        t, data = self._tables, self._data
        if t["values"].shape[1:] != (len(VALUE_COLUMNS),):
            raise ValueError(f"{self.path}: its values table is not of {list(VALUE_COLUMNS)}")
        if np.any(t["where"][:, WHERE_COLUMNS["path_byte"]] % 8):
            raise ValueError(f"{self.path}: a path's columns are not 8-byte aligned")
        words = np.frombuffer(data, np.float64, len(data) // 8)
        return ResetTables(t["values"], t["where"], t["piece_bounds"], words)

    def episode(self, e: int) -> EpisodeSpec:
        """Episode ``e`` of the bank (its row in the tables)."""
        t, data = self._tables, self._data
        values = t["values"][e].tolist()
        columns_at, samples, full_at, full_length, reason_at, reason_length, first, count = t[
            "where"
        ][e].tolist()
        scene_values = dict(zip(SCENE_FIELDS, values[:_SCENE_END], strict=True))
        scene = Scene(**scene_values, vehicle=vehicle_preset(self.spec.vehicle))
        d = values[_SCENE_END:_START_POSE]
        disturbance = Disturbance(d[0], d[1], d[2], (d[3], d[4], d[5]))
        # The path's columns are read in place (read-only): a reset copies them once, into
        # the batch's reference.
        size = len(PATH_FIELDS) * samples
        columns = np.frombuffer(data, np.float64, size, columns_at)
        path = PathSamples(*columns.reshape(len(PATH_FIELDS), samples))
        pieces = t["piece_bounds"][first : first + count]
        reason = data[reason_at : reason_at + reason_length].decode()
        x, y, heading, speed = values[_START_POSE:]
        plan = BankedPlan.read(scene, reason, speed, path, pieces, (data, full_at, full_length))
        return EpisodeSpec(scene, disturbance, (x, y, heading), plan)

    def check_matches(self, vehicle: str, suite: str) -> None:
        """``ValueError`` unless the bank holds episodes of ``vehicle`` on ``suite``."""
        if (self.spec.vehicle, self.spec.suite) != (vehicle, suite):
            raise ValueError(
                f"the plan bank holds {self.spec.vehicle!r} on {self.spec.suite!r}, "
                f"the env draws {vehicle!r} on {suite!r}"
            )


def load_or_build(
    spec: BankSpec,
    root: Path | None = None,
    workers: int | None = None,
    progress: bool = True,
) -> PlanBank:
    """The bank of ``spec`` from the cache (``root``, default :func:`cache_dir`), built first if
    it is not there (a cold start pays once, with a progress bar)."""
    path = spec.path(root)
    if not path.exists():
        build(spec, path, workers, progress)
    return PlanBank.open(path)
