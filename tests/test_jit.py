"""The numba kernels' disk cache: stamped over every module that defines kernels."""

from pathlib import Path

import numpy as np

import park_env
from park_env.core import jit
from park_env.core.geometry import pose_collides
from park_env.envs import step_kernel

PACKAGE = Path(park_env.__file__).resolve().parent


def test_every_kernel_module_is_in_the_cache_stamp():
    # The stamp finds kernel modules by their import line: a module that decorates with
    # @kernel any other way would keep stale compiled code of the kernels it calls.
    users = [p for p in PACKAGE.rglob("*.py") if "@kernel" in p.read_text()]
    assert len(users) >= 7
    for path in users:
        assert jit._MARKER.decode() in path.read_text(), path


def test_kernels_use_the_stamped_cache():
    for dispatcher in (pose_collides, step_kernel.advance_rows):
        assert type(dispatcher._cache).__name__ == "KernelCache"
        assert dispatcher._cache._impl.locator.get_source_stamp() == jit.kernel_sources_stamp()


def test_kernel_matches_its_python_source():
    rng = np.random.default_rng(0)
    poses = rng.uniform([-1.0, -1.0, -np.pi], [1.0, 1.0, np.pi], (200, 3))
    boxes = np.array([[[-0.5, 0.5, 1.0, 2.0], [2.0, 3.0, -1.0, 1.0]]])
    compiled = np.array([pose_collides(*p, boxes[0], -2.0, 2.5, 4.0, 1.8, 0.8) for p in poses])
    python = np.array(
        [pose_collides.py_func(*p, boxes[0], -2.0, 2.5, 4.0, 1.8, 0.8) for p in poses]
    )
    np.testing.assert_array_equal(compiled, python)
    assert 0 < compiled.sum() < len(poses)


def test_compiled_on_disk_tells_a_cached_kernel_from_an_uncached_one():
    import numba

    assert pose_collides(0.0, 0.0, 0.0, np.zeros((0, 4)), -2.0, 2.5, 4.0, 1.8, 0.8) in (0, 1)
    assert jit.compiled_on_disk(pose_collides)  # compiled (or loaded) above, so cached

    @numba.njit(cache=False)
    def twice(x):
        return 2 * x

    assert twice(1.0) == 2.0
    assert not jit.compiled_on_disk(twice)  # no disk cache at all
