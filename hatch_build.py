"""Build hook: compile ergocli's C rows when a wheel is built (``pip install``, editable too).

``ergocli/model/wrapping/cylinder_rows.c`` is plain C (no Python headers) and becomes
``_cylinder_rows.so`` next to it, loaded with ctypes at run time
(``ergocli/model/wrapping/cylinder_native.py``). It is built with the system's C compiler
(``$CC``, else Python's, else ``cc``), without fused multiply-adds or fast-math, so that its
numbers equal the numpy rows' bit for bit. Without a compiler the build goes on, says so, and
ergocli uses the numpy rows: the same numbers, more slowly.
"""

from __future__ import annotations

import os
import shlex
import subprocess
import sys
import sysconfig
from pathlib import Path

from hatchling.builders.hooks.plugin.interface import BuildHookInterface

SOURCE = Path("ergocli", "model", "wrapping", "cylinder_rows.c")
FLAGS = ["-O2", "-std=c99", "-fPIC", "-shared", "-ffp-contract=off", "-fno-fast-math"]


def library_name() -> str:
    suffix = ".dylib" if sys.platform == "darwin" else ".dll" if os.name == "nt" else ".so"
    return "_cylinder_rows" + suffix


def compiler() -> list[str]:
    cc = os.environ.get("CC") or sysconfig.get_config_var("CC") or "cc"
    return shlex.split(cc)


def build(root: Path) -> Path | None:
    """Compile the rows into the source tree; the library's path, or None (and why, on
    stderr) when it could not be built."""
    source = root / SOURCE
    target = source.with_name(library_name())
    tmp = target.with_name(target.name + ".tmp")
    cmd = [*compiler(), *FLAGS, "-o", str(tmp), str(source), "-lm"]
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    except (OSError, subprocess.TimeoutExpired) as e:
        print(f"ergocli: no compiled cylinder rows ({e}); the numpy rows will be used",
              file=sys.stderr)  # fmt: skip
        return None
    if done.returncode != 0:
        print(f"ergocli: compiling {SOURCE} failed; the numpy rows will be used:\n"
              f"{done.stderr[-2000:]}", file=sys.stderr)  # fmt: skip
        tmp.unlink(missing_ok=True)
        return None
    os.replace(tmp, target)  # a running ergo never loads a half-written library
    return target


class NativeRowsHook(BuildHookInterface):
    """hatchling's custom build hook (``[tool.hatch.build.targets.wheel.hooks.custom]``)."""

    def initialize(self, version: str, build_data: dict) -> None:
        target = build(Path(self.root))
        if target is None:
            return
        build_data["pure_python"] = False
        build_data["infer_tag"] = True  # the library is for this platform and Python only
        if version == "standard":  # an editable install loads it from the source tree
            build_data["force_include"][str(target)] = str(SOURCE.with_name(target.name))
