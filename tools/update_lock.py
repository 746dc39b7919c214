"""Write the lock file from what a virtual environment holds, and say what changed.

Run by ``make upgrade`` after it has installed the newest versions that ``pyproject.toml`` allows into a fresh
``.venv``: ``python tools/update_lock.py requirements.lock`` (with that venv's python). The lock lists every
distribution of the venv (runtime, test and tool dependencies and theirs, pip and setuptools included) as
``name==version``, sorted by name; ``make run`` and ``make test`` install with it as pip constraints.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

HEADER = """\
# The exact versions `make run` and `make test` install (pip constraints), written by `make upgrade`
# (tools/update_lock.py) from a fresh .venv holding the newest versions pyproject.toml allows, after which the
# whole suite ran on them. pyproject.toml keeps the ranges; this file keeps what was tested. Do not edit by hand.
"""


def canonical(name: str) -> str:
    """The PEP 503 normalised name (``PySide6_Essentials`` and ``pyside6-essentials`` are one distribution)."""
    return re.sub(r"[-_.]+", "-", name).lower()


def read_pins(text: str) -> dict[str, tuple[str, str]]:
    """``{canonical name: (name as written, version)}`` of the ``name==version`` lines of a lock or freeze."""
    pins = {}
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if "==" in line and not line.startswith("-"):
            name, version = (part.strip() for part in line.split("==", 1))
            pins[canonical(name)] = (name, version)
    return pins


def frozen_pins(python: str) -> dict[str, tuple[str, str]]:
    """The distributions installed in ``python``'s environment, the project's own editable install left out."""
    out = subprocess.run(
        [python, "-m", "pip", "freeze", "--all", "--exclude-editable", "--disable-pip-version-check"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    pins = read_pins(out)
    pins.pop("shapemorph", None)
    return pins


def changes(old: dict[str, tuple[str, str]], new: dict[str, tuple[str, str]]) -> list[str]:
    """One line per distribution added, removed or moved to another version, sorted by name."""
    lines = []
    for key in sorted(old.keys() | new.keys()):
        if key not in old:
            lines.append(f"  + {new[key][0]}=={new[key][1]}")
        elif key not in new:
            lines.append(f"  - {old[key][0]}=={old[key][1]}")
        elif old[key][1] != new[key][1]:
            lines.append(f"  ~ {new[key][0]}: {old[key][1]} -> {new[key][1]}")
    return lines


def write_lock(path: Path, pins: dict[str, tuple[str, str]]) -> None:
    """Write ``pins`` to ``path`` atomically (a temporary file in the same folder, then a rename)."""
    body = HEADER + "".join(f"{name}=={version}\n" for _, (name, version) in sorted(pins.items()))
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as handle:
            handle.write(body)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python tools/update_lock.py LOCKFILE", file=sys.stderr)
        return 2
    path = Path(args[0])
    old = read_pins(path.read_text()) if path.exists() else {}
    new = frozen_pins(sys.executable)
    write_lock(path, new)
    diff = changes(old, new)
    print(f"{path}: {len(new)} pinned, {len(diff)} changed" + (":" if diff else ""))
    print("\n".join(diff) if diff else "  (no version changed)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
