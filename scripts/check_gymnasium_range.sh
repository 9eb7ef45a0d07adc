#!/usr/bin/env bash
# The env tests on the lowest gymnasium park_env supports (the lower bound of its gymnasium
# requirement in pyproject.toml), in a fresh virtual environment; CI's .ci/run tests the
# latest. With --rllib, ray[rllib] is installed too and the RLlib example's test runs.
#
#   bash scripts/check_gymnasium_range.sh [--rllib] [VENV_DIR]   (default: .venv-gymnasium-lowest)
#
# A few minutes on two cores (installing torch and the rest dominates), more with --rllib.
set -euo pipefail
cd "$(dirname "$0")/.."
rllib=0
if [[ "${1:-}" == "--rllib" ]]; then rllib=1; shift; fi
venv="${1:-.venv-gymnasium-lowest}"
lowest=$(grep -oP '"gymnasium>=\K[0-9.]+' pyproject.toml)
if [[ -z "$lowest" ]]; then
    echo "no 'gymnasium>=X' requirement in pyproject.toml" >&2
    exit 1
fi
python3 -m venv --clear "$venv"
. "$venv/bin/activate"
export MPLBACKEND=Agg SDL_VIDEODRIVER=dummy SDL_AUDIODRIVER=dummy
python -m pip install --quiet --upgrade pip
# torch first, pinned, CPU build: a torch that pip resolves from PyPI is the multi-gigabyte CUDA one.
python -m pip install --quiet torch==2.13.0
extra=()
if [[ $rllib == 1 ]]; then extra=("ray[rllib]"); fi
python -m pip install --quiet -e ".[dev]" "gymnasium==${lowest}.*" "${extra[@]}"
python -c "import gymnasium; print('gymnasium', gymnasium.__version__)"
python -m pytest -m "not slow" -n 2 -p no:cacheprovider \
    tests/test_envs.py tests/test_vector_env.py tests/test_make_vec.py tests/test_examples.py \
    tests/test_plan_bank.py tests/test_start_share.py tests/test_config.py
