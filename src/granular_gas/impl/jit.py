"""Compiler flags for every numba kernel, in one place.

``fastmath`` stays off: the engine relies on IEEE semantics (exact scaling by
powers of two, monotone rounding of ``a - b`` and ``a + b``) to make the
velocity renormalisation bit-transparent and collisions never re-approach.

numba's on-disk cache is on (``GRANULAR_GAS_NUMBA_CACHE=0`` turns it off):
compiling the event loop takes several seconds, loading it a fraction of one.
The cache races when several processes compile at once (numba issues 4807,
10128), so the workflow warms it in a single job before the parallel ones
start (``granular_gas.warm_up``).  numba invalidates a cached kernel only
when the file that defines it changes, but a kernel also freezes the
constants of ``layout.py`` and inlines helpers of other files: the cache is
therefore keyed on all of ``impl/`` (:data:`SOURCES_DIGEST`), so that editing
any kernel source recompiles every kernel.
``NUMBA_DISABLE_JIT=1`` runs everything as plain Python (slow, but readable
tracebacks and coverage).

The cache lives in ``__pycache__`` next to the sources, or in
``$NUMBA_CACHE_DIR`` when set (a read-only install needs it, or a writable
home).  Where there is no writable place, the kernels compile in every
process, with one message saying so.  Every cache file carries a SHA-256 of
its contents: a truncated or damaged file (numba has no check of its own and
failed, or loaded damaged code) is compiled again and rewritten, with a
message.
"""

import hashlib
import os
import pathlib
import pickle
import sys

import numba
from numba.core.caching import FunctionCache, IndexDataCacheFile

CACHE = os.environ.get("GRANULAR_GAS_NUMBA_CACHE", "1") == "1"

_OPTIONS = dict(nogil=True, fastmath=False, boundscheck=False, error_model="numpy")


def _sources_digest():
    h = hashlib.sha256()
    for path in sorted(pathlib.Path(__file__).parent.glob("*.py")):
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


SOURCES_DIGEST = _sources_digest()


_said = set()


def _say_once(what, text):
    if what not in _said:
        _said.add(what)
        try:
            print(f"granular-gas: numba cache: {text}", file=sys.stderr, flush=True)
        except (OSError, ValueError):
            pass


class _CheckedFiles(IndexDataCacheFile):
    """numba's index and data files, each payload preceded by its SHA-256."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._version = f"{numba.__version__}+sha256"  # files without the digest read as another version

    def _dump(self, obj):
        data = super()._dump(obj)
        return hashlib.sha256(data).digest() + data

    def _damaged(self, path, why):
        _say_once(path, f"{path} is damaged ({why}); compiling the kernel instead, and rewriting the entry")
        return None

    def _checked(self, path, data):
        if len(data) < 32 or hashlib.sha256(data[32:]).digest() != data[:32]:
            return self._damaged(path, "its checksum does not match")
        return pickle.loads(data[32:])

    def _load_index(self):
        try:
            with open(self._index_path, "rb") as f:
                version = pickle.load(f)
                data = f.read()
        except FileNotFoundError:
            return {}
        except Exception as err:  # truncated or damaged: any unpickling error
            self._damaged(self._index_path, type(err).__name__)
            return {}
        if version != self._version:
            return {}
        try:
            loaded = self._checked(self._index_path, data)
        except Exception as err:
            loaded = self._damaged(self._index_path, type(err).__name__)
        if not isinstance(loaded, tuple) or len(loaded) != 2 or not isinstance(loaded[1], dict):
            return {}
        stamp, overloads = loaded
        return overloads if stamp == self._source_stamp else {}

    def _load_data(self, name):
        path = self._data_path(name)
        with open(path, "rb") as f:
            data = f.read()
        return self._checked(path, data)


class _SourcesCache(FunctionCache):
    """numba's on-disk cache of a kernel, its entries keyed also on :data:`SOURCES_DIGEST`,
    its files checked (:class:`_CheckedFiles`); whatever fails in it compiles the kernel instead."""

    def __init__(self, py_func):
        super().__init__(py_func)
        self._cache_file = _CheckedFiles(cache_path=self._cache_path, filename_base=self._impl.filename_base,
                                         source_stamp=self._impl.locator.get_source_stamp())

    def _index_key(self, sig, codegen):
        return (*super()._index_key(sig, codegen), SOURCES_DIGEST)

    def load_overload(self, sig, target_context):
        try:
            return super().load_overload(sig, target_context)
        except Exception as err:
            _say_once(self._cache_path, f"cannot load {self._py_func.__name__} from {self._cache_path} ({type(err).__name__}: {err}); compiling it instead")
            return None

    def save_overload(self, sig, data):
        try:
            super().save_overload(sig, data)
        except Exception as err:
            _say_once(self._cache_path, f"cannot save {self._py_func.__name__} in {self._cache_path} ({type(err).__name__}: {err}); "
                      "it compiles again in the next process")


def _cached(kernel):
    """Give ``kernel`` its on-disk cache, or none (with one message) where there is no writable place."""
    if CACHE and not numba.config.DISABLE_JIT:
        try:
            kernel._cache = _SourcesCache(kernel.py_func)  # what njit(cache=True) sets up, with the key above
        except RuntimeError as err:  # numba: "no locator available"
            _say_once("locator", f"no writable folder for the compiled kernels ({err}); the kernels compile in every "
                      "process (30-60 s). Set NUMBA_CACHE_DIR to a writable folder (or GRANULAR_GAS_NUMBA_CACHE=0 to "
                      "compile without a cache and without this message)")
    return kernel


def jit(func):
    """Compile a kernel with the project's flags.

    ``inline="always"``: numba inlines a kernel (at its IR level) into every
    compiled caller, which for the small hot helpers that take arrays removes
    the call and, with it, the atomic reference counting of every array
    argument, which otherwise costs more than the helper's own work inside
    the event loop.  It is dear in compile time (each call site gets a copy
    of the helper's IR, typed again): helpers of scalars take
    :func:`jit_call`.  Called from Python, a kernel is an ordinary compiled
    function.
    """
    return _cached(numba.njit(inline="always", **_OPTIONS)(func))


def jit_call(func):
    """Compile a kernel as a function of its own (``inline="never"`` for numba).

    Compiled once, whatever its callers; LLVM then decides at the machine-code
    level.  The small helpers of scalars (``_u`` is called at every array
    access of the event loop) it inlines into their callers: the same
    code as numba's inlining without its compile cost, and scalars carry no
    reference counts.  The branches taken rarely (the tight-pair and wall
    updates) or about once per bucket (flushing the pending entries) stay
    calls: kept out of the loop, they leave the common path's code and
    registers alone; an array argument (``_flush``'s) costs its reference
    counting once per call, not once per event.  The event loop
    (``engine._events``) is one too: inlined into ``advance`` it would save
    one call per chunk of events, at a compile cost.
    """
    return _cached(numba.njit(inline="never", **_OPTIONS)(func))
