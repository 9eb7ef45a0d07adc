"""Ray as the engine of evaluations and sweeps (the optional extra ``park_env[ray]``).

* :func:`ray_session`: a local Ray on ``workers`` CPUs, or the running cluster at ``address``
  (``ray start --head`` on one node, ``ray start --address HEAD:6379`` on the others); a Ray
  already initialised in this process (a test's, a notebook's) is used as it is.
* :func:`map_tasks`: ``fn(shared, item)`` for every item as a Ray task of one CPU, results
  (or the exception of a task that failed after :data:`RETRIES` further attempts) in the
  order they finish. ``shared`` goes to the object store once and is fetched once per worker
  process; the items and results travel with their tasks. The evaluation
  (:func:`agents.evaluate.evaluate`, ``backend="ray"``) and the sweep (:mod:`agents.sweep`)
  run on it.

Workers import park_env from their own Python environment: on a cluster every node needs
the same park_env installed (a local Ray's workers inherit this process's environment).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

RETRIES = 2  # further attempts of a failed task
MAX_LOCAL_WORKERS = 64


def _ray() -> Any:
    try:
        import ray
    except ImportError:
        raise ValueError(
            "the ray backend needs Ray: pip install 'park_env[ray]' (or \"ray[tune]\")"
        ) from None
    return ray


@contextmanager
def ray_session(workers: int | None, address: str | None = None) -> Iterator[Any]:
    """Ray connected to ``address``, or a local Ray on ``workers`` CPUs; shut down on exit
    when this call started it."""
    ray = _ray()
    if ray.is_initialized():
        yield ray
        return
    if address is None and (workers is None or not 1 <= workers <= MAX_LOCAL_WORKERS):
        raise ValueError(f"a local Ray needs 1 to {MAX_LOCAL_WORKERS} workers, got {workers!r}")
    options: dict[str, Any] = {"include_dashboard": False}
    if address is None:
        options["num_cpus"] = workers
    else:
        options["address"] = address
    try:
        ray.init(**options)
    except (ConnectionError, RuntimeError) as e:
        raise ValueError(f"cannot start or reach Ray at {address or 'local'!r}: {e}") from None
    try:
        yield ray
    finally:
        ray.shutdown()


_SHARED: dict[str, Any] = {}  # in a worker process: the shared value of the running job


def _call(fn: Callable[[Any, Any], Any], shared_ref: list[Any], item: Any) -> Any:
    """In a Ray worker: ``fn(shared, item)`` with ``shared`` fetched once per process."""
    import ray

    key = shared_ref[0].hex()
    if key not in _SHARED:
        _SHARED.clear()
        _SHARED[key] = ray.get(shared_ref[0])
    return fn(_SHARED[key], item)


def map_tasks(
    fn: Callable[[Any, Any], Any],
    shared: Any,
    items: Sequence[Any],
    workers: int | None,
    address: str | None = None,
    retry_exceptions: bool = True,
) -> Iterator[tuple[Any, Any]]:
    """``(item, fn(shared, item))`` as each task finishes, at most ``workers`` in flight (all
    at once when None); a task that still fails after :data:`RETRIES` further attempts (a
    worker that died; an exception too with ``retry_exceptions``) yields its exception.
    ``fn`` must be importable by the workers (a module-level function)."""
    with ray_session(workers, address) as ray:
        remote = ray.remote(num_cpus=1, max_retries=RETRIES, retry_exceptions=retry_exceptions)
        task = remote(_call)
        shared_ref = [ray.put(shared)]  # in a list: the task receives the reference itself
        pending: dict[Any, Any] = {}
        queue = list(items)
        while queue or pending:
            while queue and (workers is None or len(pending) < workers):
                item = queue.pop(0)
                pending[task.remote(fn, shared_ref, item)] = item
            done, _ = ray.wait(list(pending), num_returns=1)
            item = pending.pop(done[0])
            try:
                yield item, ray.get(done[0])
            except ray.exceptions.RayError as e:
                cause = getattr(e, "cause", None)
                yield item, cause if isinstance(cause, Exception) else e
