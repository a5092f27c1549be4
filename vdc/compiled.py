"""Compile CasADi functions to C with the system compiler, with a clean fallback.

The generated C code is hashed; the shared library is cached under
``$VDC_CACHE_DIR`` (default ``~/.cache/vdc``) by that hash, so a model is compiled once per
machine. When no C compiler is found, or the build fails, the CasADi virtual machine function
is returned unchanged and a warning is logged: results are the same, only slower.
"""

from __future__ import annotations

import hashlib
import logging
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi as ca

__all__ = ["cache_directory", "compile_function", "compiler"]

logger = logging.getLogger(__name__)

COMPILER_FLAGS = ("-O2", "-fPIC", "-shared")
"""-O2: the MF plant's period function builds in seconds and runs ~5× faster than the VM."""


def compiler() -> str | None:
    """Path of the C compiler (``$CC``, else gcc, else cc), or ``None`` if there is none."""
    for candidate in (os.environ.get("CC"), "gcc", "cc"):
        if candidate and shutil.which(candidate):
            return shutil.which(candidate)
    return None


def cache_directory() -> Path:
    """Folder of the compiled libraries."""
    return Path(os.environ.get("VDC_CACHE_DIR", Path.home() / ".cache" / "vdc"))


def compile_function(function: ca.Function) -> ca.Function:
    """The same function, compiled to a shared library (or unchanged if that cannot be done)."""
    cc = compiler()
    if cc is None:
        logger.warning("no C compiler found: %s runs on the CasADi virtual machine",
                       function.name())
        return function
    with tempfile.TemporaryDirectory() as work:
        source_name = f"{function.name()}.c"
        generator = ca.CodeGenerator(source_name, {"with_header": False})
        generator.add(function)
        generator.generate(work + os.sep)
        source = Path(work) / source_name
        digest = hashlib.sha256(source.read_bytes()).hexdigest()[:20]
        library = cache_directory() / f"{function.name()}_{digest}.so"
        if not library.exists():
            library.parent.mkdir(parents=True, exist_ok=True)
            partial = library.with_suffix(f".{os.getpid()}.tmp")
            build = subprocess.run(
                [cc, *COMPILER_FLAGS, str(source), "-o", str(partial), "-lm"],
                capture_output=True, text=True, check=False,
            )
            if build.returncode != 0:
                logger.warning("compiling %s failed, using the CasADi virtual machine:\n%s",
                               function.name(), build.stderr[-2000:])
                return function
            partial.replace(library)
    return ca.external(function.name(), str(library))
