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
Files hold pickles: the cache dir must be the user's own.
"""

from __future__ import annotations

import hashlib
import json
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
from functools import cache
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from tqdm import tqdm

from park_env.core.path import PathSamples
from park_env.core.planner import Plan
from park_env.core.vehicle import vehicle_preset
from park_env.task.suites import EpisodeSpec, get_suite, sample_episode
from park_env.task.tracking import PATH_FIELDS

CACHE_DIR_VARIABLE = "PARK_ENV_CACHE_DIR"
FORMAT_VERSION = 2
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

    @property
    def file_name(self) -> str:
        c = "-curriculum" if self.curriculum else ""
        return f"seeds{self.seeds.start}-{self.seeds.stop}-episodes{self.episodes}{c}.bank"

    def path(self, root: Path | None = None, code: str | None = None) -> Path:
        base = cache_dir() if root is None else root
        return base / "plan_bank" / bank_key(self.vehicle, self.suite, code) / self.file_name


# -- building ----------------------------------------------------------------------------------
class Entry(NamedTuple):
    """Where one episode is in a bank file (bytes): its record, the path's columns (float64,
    ``PATH_FIELDS`` × ``samples``) and the full plan (zlib) right after them."""

    offset: int
    length: int
    columns: int
    samples: int
    full: int


Stream = list[tuple[StateKey, bytes, bytes, bytes]]  # seed_stream's draws


def seed_stream(seed: int, vehicle: str, suite: str, episodes: int, curriculum: bool) -> Stream:
    """The first ``episodes`` draws of ``seed``'s stream: (state before, the record a reset
    reads, its reference path's columns, the full plan compressed)."""
    rng = seeded_generator(seed)
    out = []
    for _ in range(episodes):
        before = state_key(rng)
        assert before is not None
        episode = sample_episode(rng, vehicle, suite)
        after = state_key(rng)
        assert after is not None
        out.append((before, *_records(episode, after)))
        if curriculum:
            rng.uniform()  # draw_episode's start share: one double, whatever its range
    return out


def _records(episode: EpisodeSpec, after: StateKey) -> tuple[bytes, bytes, bytes]:
    plan, path = episode.plan, episode.plan.path
    assert path is not None and plan.speed is not None  # sample_episode returns feasible plans
    columns = np.stack([getattr(path, f) for f in PATH_FIELDS]).astype(np.float64, casting="no")
    record = (episode.scene, episode.disturbance, episode.start_pose, plan.speed, plan.reason)
    full = zlib.compress(pickle.dumps(plan, protocol=pickle.HIGHEST_PROTOCOL), 1)
    head = pickle.dumps((record, after), protocol=pickle.HIGHEST_PROTOCOL)
    return head, columns.tobytes(), full


def _stream_job(
    args: tuple[int, str, str, int, bool],
) -> list[tuple[StateKey, bytes, bytes, bytes]]:
    return seed_stream(*args)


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
    streams: Iterator[Stream]
    with _workers(n) as pool:
        streams = pool.imap(_stream_job, jobs) if pool is not None else map(_stream_job, jobs)
        entries: dict[StateKey, Entry] = {}
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as f:
                offset = 0
                for stream in streams:
                    for key, head, columns, full in stream:
                        padding = -(offset + len(head)) % 8  # columns 8-byte aligned
                        at = offset + len(head) + padding
                        samples = len(columns) // (8 * len(PATH_FIELDS))
                        entries[key] = Entry(offset, len(head), at, samples, len(full))
                        f.write(head + bytes(padding) + columns + full)
                        offset = at + len(columns) + len(full)
                    bar.update(spec.episodes)
                index = pickle.dumps(
                    {"spec": spec, "entries": entries}, protocol=pickle.HIGHEST_PROTOCOL
                )
                f.write(index)
                f.write(_TRAILER.pack(offset))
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
    ``reason``, ``speed``, ``path``) at once, every other field read on first use (equal to the
    planner's). Pickled or copied, it becomes the planner's full :class:`Plan`."""

    @staticmethod
    def read(
        scene: Any, reason: str, speed: float, path: PathSamples, full: tuple[mmap.mmap, int, int]
    ) -> BankedPlan:
        plan = object.__new__(BankedPlan)
        plan.__dict__.update(
            scene=scene, feasible=True, reason=reason, speed=speed, path=path, _source=full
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


@dataclass
class PlanBank:
    """Episodes by generator state, read from a bank file (memory-mapped: an episode is
    unpickled when drawn)."""

    spec: BankSpec
    path: Path
    _entries: dict[StateKey, Entry] = field(repr=False)
    _data: mmap.mmap = field(repr=False)
    hits: int = 0
    misses: int = 0

    @staticmethod
    def open(path: Path) -> PlanBank:
        # Mapped with its page tables filled at once (where the OS can): a draw then reads
        # memory instead of faulting in the pages of its episode.
        flags = mmap.MAP_SHARED | getattr(mmap, "MAP_POPULATE", 0)
        with path.open("rb") as f:
            data = mmap.mmap(f.fileno(), 0, flags=flags, prot=mmap.PROT_READ)
        (offset,) = _TRAILER.unpack(data[-_TRAILER.size :])
        index = pickle.loads(data[offset : -_TRAILER.size])
        return PlanBank(index["spec"], path, index["entries"], data)

    def __len__(self) -> int:
        return len(self._entries)

    def states(self) -> set[StateKey]:
        return set(self._entries)

    def draw(self, rng: np.random.Generator) -> EpisodeSpec | None:
        """The episode ``sample_episode(rng, vehicle, suite)`` draws, with ``rng`` moved on as
        it would be; ``None`` (and ``rng`` untouched) if the bank never reached its state."""
        key = state_key(rng)
        where = self._entries.get(key) if key is not None else None
        if where is None:
            self.misses += 1
            return None
        record, after = pickle.loads(self._data[where.offset : where.offset + where.length])
        scene, disturbance, start_pose, speed, reason = record
        # The path's columns are read in place (read-only): a reset copies them once, into
        # the batch's reference.
        size = len(PATH_FIELDS) * where.samples
        columns = np.frombuffer(self._data, np.float64, size, where.columns)
        path = PathSamples(*columns.reshape(len(PATH_FIELDS), where.samples))
        full_at = where.columns + 8 * size
        plan = BankedPlan.read(scene, reason, speed, path, (self._data, full_at, where.full))
        set_state(rng, after)
        self.hits += 1
        return EpisodeSpec(scene, disturbance, start_pose, plan)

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
