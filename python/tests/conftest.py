"""Shared fixtures: the benchmark maps (MAWPF_MAPS or ../shared/maps), the CLI binary, scenarios."""
import os
import pathlib
import subprocess

import pytest

import mawpf

REPO = pathlib.Path(__file__).resolve().parents[2]


def maps_dir() -> pathlib.Path:
    env = os.environ.get("MAWPF_MAPS")
    return pathlib.Path(env) if env else REPO.parent / "shared" / "maps"


@pytest.fixture(scope="session")
def maps() -> pathlib.Path:
    path = maps_dir()
    assert (path / "random-32-32-10.map").is_file(), f"benchmark maps not found in {path} (set MAWPF_MAPS)"
    return path


@pytest.fixture(scope="session")
def binary() -> str:
    """The mawpf executable (MAWPF_BINARY, set by CTest, or build/mawpf)."""
    path = os.environ.get("MAWPF_BINARY", str(REPO / "build" / "mawpf"))
    assert os.access(path, os.X_OK), f"mawpf binary not found at {path} (set MAWPF_BINARY)"
    return path


@pytest.fixture(scope="session")
def scen_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("scen")


def make_scen(maps, scen_dir, name: str, agents: int, seed: int = 0) -> pathlib.Path:
    """A scenario written by mawpf.generate (the same file as `mawpf gen`)."""
    path = scen_dir / f"{name}-{agents}-{seed}.scen"
    if not path.exists():
        mawpf.generate(maps / f"{name}.map", agents, seed=seed, output=path)
    return path


def run(binary: str, *args) -> subprocess.CompletedProcess:
    return subprocess.run([binary, *map(str, args)], capture_output=True, text=True, timeout=120)
