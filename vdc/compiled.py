"""Compile CasADi functions to C with the system compiler and call them through ctypes.

The generated C code is hashed; the shared library is cached under ``$VDC_CACHE_DIR``
(default ``~/.cache/vdc``) by that hash, so a model is compiled once per machine. The library is
called directly with ctypes on preallocated numpy buffers, which removes the CasADi call and
conversion overhead (tens of microseconds per call) from the sampled-data loop. When no C
compiler is found, or the build fails, the CasADi virtual machine is used and a warning is
logged: results are the same, only slower.
"""

from __future__ import annotations

import ctypes
import hashlib
import logging
import os
import shutil
import subprocess
import tempfile
import threading
from pathlib import Path

import casadi as ca
import numpy as np

__all__ = [
    "NativeFunction", "NumericFunction", "build_library", "cache_directory", "compile_function",
    "compiler",
]

logger = logging.getLogger(__name__)

COMPILER_FLAGS = ("-O2", "-fPIC", "-shared")
"""-O2: -O3 and -march=native measured no faster on the Magic Formula plant."""


def compiler() -> str | None:
    """Path of the C compiler (``$CC``, else gcc, else cc), or ``None`` if there is none."""
    for candidate in (os.environ.get("CC"), "gcc", "cc"):
        if candidate and shutil.which(candidate):
            return shutil.which(candidate)
    return None


def cache_directory() -> Path:
    """Folder of the compiled libraries."""
    return Path(os.environ.get("VDC_CACHE_DIR", Path.home() / ".cache" / "vdc"))


class NativeFunction:
    """A compiled CasADi function with dense inputs and outputs, called through ctypes.

    Calling it with numpy arrays returns numpy arrays shaped like the CasADi outputs. Each
    thread has its own buffers and work arrays, so threads may call one function at once;
    ctypes releases the GIL during the call, so they run in parallel
    (:func:`vdc.simulation.batch.simulate_batch`).

    Parameters
    ----------
    library : pathlib.Path
        The shared library built from the function's generated C (:func:`build_library`).
    function : casadi.Function
        The function it was generated from (names, shapes and sparsity of its arguments).
    """

    def __init__(self, library: Path, function: ca.Function) -> None:
        self._library = ctypes.CDLL(str(library))
        name = function.name()
        self._entry = getattr(self._library, name)
        self._entry.restype = ctypes.c_int
        sizes = [ctypes.c_longlong() for _ in range(4)]
        getattr(self._library, f"{name}_work")(*(ctypes.byref(v) for v in sizes))
        self._work_sizes = tuple(max(int(v.value), 1) for v in sizes)
        self._in_shapes = [function.size_in(i) for i in range(function.n_in())]
        self._out_shapes = [function.size_out(i) for i in range(function.n_out())]
        for i in range(function.n_out()):
            if function.sparsity_out(i).nnz() != np.prod(self._out_shapes[i]):
                raise ValueError(f"output {i} of {name} is not dense")
        self._local = threading.local()

    def _buffers(self) -> _Buffers:
        buffers = getattr(self._local, "buffers", None)
        if buffers is None:
            buffers = self._local.buffers = _Buffers(self._in_shapes, self._out_shapes,
                                                     self._work_sizes)
        return buffers

    def views(self, *arguments) -> tuple[np.ndarray, ...]:
        """Evaluate; the results are views of this thread's buffers, valid until its next
        call.

        Parameters
        ----------
        arguments : numpy.ndarray or float
            One dense value per input of the function, in its order.
        """
        buffers = self._buffers()
        for view, flat, value, shape in zip(buffers.input_views, buffers.inputs, arguments,
                                            self._in_shapes, strict=True):
            if isinstance(value, np.ndarray) and value.shape == shape:
                view[...] = value
            elif isinstance(value, np.ndarray) and value.ndim == 1 and shape[1] == 1:
                flat[...] = value  # a vector into its column
            else:
                view[...] = np.reshape(value, shape)
        status = self._entry(buffers.arg, buffers.res, buffers.iw, buffers.w, 0)
        if status != 0:
            raise RuntimeError(f"compiled function returned status {status}")
        return buffers.output_views

    def __call__(self, *arguments) -> tuple[np.ndarray, ...]:
        return tuple(view.copy() for view in self.views(*arguments))


class _Buffers:
    """One thread's input and output buffers and work arrays of a :class:`NativeFunction`."""

    def __init__(self, in_shapes, out_shapes, work_sizes) -> None:
        n_arg, n_res, n_iw, n_w = work_sizes
        inputs = [np.zeros(np.prod(shape)) for shape in in_shapes]
        outputs = [np.zeros(np.prod(shape)) for shape in out_shapes]
        pointer = ctypes.POINTER(ctypes.c_double)
        self.arg = (pointer * n_arg)(*(b.ctypes.data_as(pointer) for b in inputs))
        self.res = (pointer * n_res)(*(b.ctypes.data_as(pointer) for b in outputs))
        self.iw = (ctypes.c_longlong * n_iw)()
        self.w = (ctypes.c_double * n_w)()
        self.inputs = inputs
        self.input_views = [b.reshape(s, order="F") for b, s in zip(inputs, in_shapes,
                                                                    strict=True)]
        self.output_views = tuple(b.reshape(s, order="F") for b, s in zip(outputs, out_shapes,
                                                                         strict=True))
        self._outputs = outputs  # the pointers above point into these and the inputs


def build_library(source: Path, stem: str, flags: tuple[str, ...] = COMPILER_FLAGS,
                  only_cached: bool = False) -> Path | None:
    """Compile C ``source`` to a shared library cached by the hash of the code and ``flags``.

    Returns the library's path, or ``None`` (with a warning logged) when there is no compiler
    or the build fails. A library already in the cache is not rebuilt; with ``only_cached``,
    one that is not in the cache is not built either (``None``, no warning).

    Parameters
    ----------
    source : pathlib.Path
        The C file to compile.
    stem : str
        The library's file name without hash or suffix.
    flags : tuple of str
        The compiler's flags (part of the cache key).
    only_cached : bool
        Return a library only when it is already in the cache (never compile).
    """
    cc = compiler()
    if cc is None:
        logger.warning("no C compiler found: %s runs on the CasADi virtual machine", stem)
        return None
    digest = hashlib.sha256(source.read_bytes() + " ".join(flags).encode()).hexdigest()[:20]
    library = cache_directory() / f"{stem}_{digest}.so"
    if only_cached and not library.exists():
        return None
    if not library.exists():
        library.parent.mkdir(parents=True, exist_ok=True)
        partial = library.with_suffix(f".{os.getpid()}.tmp")
        build = subprocess.run([cc, *flags, str(source), "-o", str(partial), "-lm"],
                               capture_output=True, text=True, check=False)
        if build.returncode != 0:
            logger.warning("compiling %s failed, using the CasADi virtual machine:\n%s",
                           stem, build.stderr[-2000:])
            return None
        partial.replace(library)
    return library


class NumericFunction:
    """A CasADi function called on numpy arrays, returning numpy arrays.

    Parameters
    ----------
    function : casadi.Function
        The function, evaluated on CasADi's virtual machine.
    """

    def __init__(self, function: ca.Function) -> None:
        self.function = function

    def __call__(self, *arguments) -> tuple[np.ndarray, ...]:
        """Evaluate: one numpy array per output.

        Parameters
        ----------
        arguments : numpy.ndarray or float
            One dense value per input of the function, in its order.
        """
        return tuple(np.array(value) for value in self.function.call(list(arguments)))

    views = __call__
    """Same as calling (the compiled variant returns views of its buffers instead)."""



def compile_function(function: ca.Function, only_cached: bool = False):
    """The function compiled to C and wrapped by :class:`NativeFunction`, or, when that cannot
    be done, a :class:`NumericFunction` on the CasADi virtual machine. With ``only_cached``,
    compiled only when its library is already in the cache.

    Parameters
    ----------
    function : casadi.Function
        The function to compile.
    only_cached : bool
        Compile only when its library is already in the cache (a VM function otherwise).
    """
    with tempfile.TemporaryDirectory() as work:
        source_name = f"{function.name()}.c"
        generator = ca.CodeGenerator(source_name, {"with_header": False})
        generator.add(function)
        generator.generate(work + os.sep)
        library = build_library(Path(work) / source_name, function.name(),
                                only_cached=only_cached)
    if library is None:
        return NumericFunction(function)
    return NativeFunction(library, function)
