import json
import os
from pathlib import Path

import pytest
import torch

# The suite's models are tiny: one thread avoids contention with anything else running.
torch.set_num_threads(1)

REPO = Path(__file__).resolve().parents[2]
FIXTURES = REPO / "tests" / "fixtures"
SHARED = REPO.parent / "shared"


def load_fixture(name: str) -> dict:
    return json.loads((FIXTURES / name).read_text())


@pytest.fixture
def shared_dir() -> Path:
    """../shared beside the checkout: skipped visibly where absent, a failure under CI's
    RLANIMATE_REQUIRE_SHARED=1."""
    if (SHARED / "mixamo").is_dir():
        return SHARED
    if os.environ.get("RLANIMATE_REQUIRE_SHARED") == "1":
        pytest.fail(f"RLANIMATE_REQUIRE_SHARED=1 but {SHARED / 'mixamo'} is missing")
    pytest.skip(f"../shared/mixamo not found at {SHARED}: skipping tests on real Mixamo data")


@pytest.fixture(scope="session")
def procedural_dataset(tmp_path_factory) -> Path:
    """The procedural dataset (seed 1) built by the TypeScript CLI, as a user would build it."""
    import subprocess

    out = tmp_path_factory.mktemp("data") / "procedural"
    cmd = [
        "node",
        str(REPO / "bin" / "rlanimate.mjs"),
        "dataset",
        "--source",
        "procedural",
        "--out",
        str(out),
        "--no-contact-sheet",
    ]
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    return out
