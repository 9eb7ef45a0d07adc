"""The shipped policies: ``results/policies/manifest.json`` lists them with their sha256.

::

    {"format": "park_env.policy_manifest/1",
     "policies": [{"file": "residual_ppo_bc_seed0.zip", "sha256": "…",
                   "sidecar_sha256": "…"}]}

File names are relative to the manifest's folder. A policy in a folder with a manifest that
lists it is verified before it is read: a changed model file or sidecar raises ``ValueError``
naming the file and both hashes. The evaluation's default agents include the policies of the
manifest shipped with the source tree (:data:`SHIPPED_MANIFEST`), never a folder's ``*.zip``.
``python -m agents.manifest DIR`` (re)writes the manifest of the ``*.zip`` files in ``DIR``.
"""

from __future__ import annotations

import hashlib
import json
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

MANIFEST_NAME = "manifest.json"
MANIFEST_FORMAT = "park_env.policy_manifest/1"
SHIPPED_MANIFEST = Path(__file__).resolve().parents[1] / "results" / "policies" / MANIFEST_NAME


def sha256(content: bytes) -> str:
    return hashlib.sha256(content).hexdigest()


@dataclass(frozen=True)
class ManifestEntry:
    path: Path  # the model file
    sha256: str
    sidecar_sha256: str | None  # None: the policy has no sidecar


def read_manifest(path: str | Path) -> list[ManifestEntry]:
    """The entries of a manifest file (``ValueError`` naming it when malformed)."""
    where = Path(path)
    try:
        values = json.loads(where.read_text())
        if values.get("format") != MANIFEST_FORMAT:
            raise ValueError(f"format must be {MANIFEST_FORMAT!r}, got {values.get('format')!r}")
        entries = []
        for item in values["policies"]:
            name = str(item["file"])
            if Path(name).name != name or not name.endswith(".zip"):
                raise ValueError(f"file must be a .zip name in the manifest's folder: {name!r}")
            entries.append(
                ManifestEntry(where.parent / name, str(item["sha256"]), item.get("sidecar_sha256"))
            )
    except (OSError, json.JSONDecodeError, KeyError, TypeError, AttributeError) as e:
        raise ValueError(f"cannot read the policy manifest {str(where)!r}: {e!r}") from None
    except ValueError as e:
        raise ValueError(f"policy manifest {str(where)!r}: {e}") from None
    return entries


def manifest_entry(policy: Path) -> ManifestEntry | None:
    """The entry of ``policy`` in the manifest of its folder, if there is one that lists it."""
    manifest = policy.parent / MANIFEST_NAME
    if not manifest.is_file():
        return None
    for entry in read_manifest(manifest):
        if entry.path.name == policy.name:
            return entry
    return None


def check_hash(file: Path, content: bytes, expected: str, manifest: Path) -> None:
    actual = sha256(content)
    if actual != expected:
        raise ValueError(
            f"{str(file)!r} does not match the policy manifest {str(manifest)!r}: "
            f"sha256 {actual}, manifest {expected}; refusing to load it"
        )


def shipped_policies(manifest: Path = SHIPPED_MANIFEST) -> list[Path]:
    """The model files a manifest lists (none when the manifest is absent)."""
    return [e.path for e in read_manifest(manifest)] if manifest.is_file() else []


def write_manifest(folder: str | Path) -> Path:
    """Write ``folder/manifest.json`` with the hashes of its ``*.zip`` files and sidecars."""
    root = Path(folder)
    policies = []
    for zip_file in sorted(root.glob("*.zip")):
        sidecar = zip_file.with_suffix(".json")
        policies.append(
            {
                "file": zip_file.name,
                "sha256": sha256(zip_file.read_bytes()),
                "sidecar_sha256": sha256(sidecar.read_bytes()) if sidecar.is_file() else None,
            }
        )
    path = root / MANIFEST_NAME
    path.write_text(json.dumps({"format": MANIFEST_FORMAT, "policies": policies}, indent=1) + "\n")
    return path


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if len(args) != 1 or not Path(args[0]).is_dir():
        print(
            "usage: python -m agents.manifest DIR (a folder of policy .zip files)", file=sys.stderr
        )
        return 2
    print(f"wrote {write_manifest(args[0])}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
