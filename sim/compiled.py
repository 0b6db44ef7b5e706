"""A rollout Function compiled to machine code, cached on disk.

CasADi writes the C of one sample step ``wmr_sample_step(joint, t, dt, gains,
world) -> (joint_next, row)``; a fixed loop (below) calls it for every sample of a
run and writes the rows straight into a numpy buffer.  CasADi's own
``mapaccum`` evaluates the same step interpreted (about 4.5 us a sample) or,
when code-generated, through a hierarchy of copies (about 1.8 us a sample);
the loop runs it at the speed of the C simulator (about 0.4 us).

The shared library is keyed by the SHA-256 of its C source, so a changed
model never reuses a stale build, and is written to a temporary name and
renamed, so parallel runs never load a half-written file.  Without a C
compiler (or with ``WMR_ASMC_COMPILE=0``) :func:`rollout` returns None and the
caller falls back to the interpreted ``mapaccum``.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi as ca
import numpy as np

from wmr_asmc.util.cache import cache_directory

__all__ = ["Rollout", "rollout"]

_LOOP = r"""
/* The loop over samples: row k is evaluated at joint state k.  joint_last
 * receives the state of the last row, joint_next the state after it (where
 * a following chunk starts). */
int wmr_rollout(const casadi_real *joint_start, const casadi_real *times, int count,
                const casadi_real *dt, const casadi_real *gains, const casadi_real *world,
                casadi_real *rows, casadi_real *joint_last, casadi_real *joint_next)
{
    casadi_real joint[@NJ@], following[@NJ@];
    const casadi_real *arg[@SZ_ARG@];
    casadi_real *res[@SZ_RES@];
    casadi_int iw[@SZ_IW@ + 1];
    casadi_real w[@SZ_W@ + 1];
    int k, i;
    for (i = 0; i < @NJ@; ++i) joint[i] = joint_start[i];
    arg[2] = dt; arg[3] = gains; arg[4] = world;
    for (k = 0; k < count; ++k) {
        arg[0] = joint; arg[1] = times + k;
        res[0] = following; res[1] = rows + (long)k * @NROW@;
        if (wmr_sample_step(arg, res, iw, w, 0)) return 1;
        for (i = 0; i < @NJ@; ++i) {
            joint_last[i] = joint[i];
            joint[i] = following[i];
        }
    }
    for (i = 0; i < @NJ@; ++i) joint_next[i] = joint[i];
    return 0;
}
"""


class Rollout:
    """``run(joint, times, dt, gains, world) -> (rows, joint_last, joint_next)``:
    the rows, the state at the last row and the state after it."""

    def __init__(self, library: Path, joint_size: int, row_size: int):
        self._library = ctypes.CDLL(str(library))
        self._function = self._library.wmr_rollout
        pointer = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")
        self._function.argtypes = [pointer, pointer, ctypes.c_int, pointer, pointer, pointer,
                                   pointer, pointer, pointer]
        self._function.restype = ctypes.c_int
        self.joint_size, self.row_size = joint_size, row_size

    def run(self, joint, times, dt, gains, world):
        times = np.ascontiguousarray(times, dtype=np.float64)
        rows = np.empty((len(times), self.row_size))
        last, following = np.empty(self.joint_size), np.empty(self.joint_size)
        status = self._function(np.ascontiguousarray(joint, dtype=np.float64), times,
                                len(times), np.array([dt], dtype=np.float64),
                                np.ascontiguousarray(gains, dtype=np.float64),
                                np.ascontiguousarray(world, dtype=np.float64), rows, last,
                                following)
        if status != 0:
            raise RuntimeError("compiled rollout: the step returned an error")
        return rows, last, following


def rollout(advance: ca.Function) -> Rollout | None:
    """The compiled loop over ``advance``, or None without a compiler.

    ``advance`` must be named ``wmr_sample_step`` (a name of our own: a plain
    ``advance`` would bind to the legacy glibc regexp function of that name).
    """
    if advance.name() != "wmr_sample_step":
        raise ValueError(f"advance is named {advance.name()!r}, must be 'wmr_sample_step'")
    compiler = shutil.which(os.environ.get("CC", "cc"))
    if os.environ.get("WMR_ASMC_COMPILE", "1") == "0" or compiler is None:
        return None
    with tempfile.TemporaryDirectory() as folder:
        generator = ca.CodeGenerator("advance.c", {"with_header": False})
        generator.add(advance)
        generator.generate(folder + "/")
        source = (Path(folder) / "advance.c").read_text()
    sizes = {"@NJ@": advance.numel_in(0), "@NROW@": advance.numel_out(1),
             "@SZ_ARG@": advance.sz_arg(), "@SZ_RES@": advance.sz_res(),
             "@SZ_IW@": advance.sz_iw(), "@SZ_W@": advance.sz_w()}
    loop = _LOOP
    for marker, value in sizes.items():
        loop = loop.replace(marker, str(value))
    source += loop
    # No fused multiply-add: the compiled loop must give the interpreter's bits
    # on every architecture (gcc contracts a*b+c by default on aarch64).
    flags = ["-O2", "-ffp-contract=off", "-shared", "-fPIC"]
    key = hashlib.sha256((source + " ".join(flags)).encode()).hexdigest()[:20]
    directory = cache_directory()
    library = directory / f"rollout_{key}.so"
    if not library.exists():
        try:
            directory.mkdir(parents=True, exist_ok=True)
            handle, temporary = tempfile.mkstemp(dir=directory, suffix=".so.tmp")
            os.close(handle)
        except OSError:
            return None  # an unwritable cache only costs speed
        source_path = Path(temporary).with_suffix(".c")
        try:
            source_path.write_text(source)
            subprocess.run([compiler, *flags, str(source_path), "-o", temporary, "-lm"],
                           check=True, capture_output=True, text=True)
            os.replace(temporary, library)
        except (OSError, subprocess.CalledProcessError):
            return None
        finally:
            source_path.unlink(missing_ok=True)
            Path(temporary).unlink(missing_ok=True)
    return Rollout(library, advance.numel_in(0), advance.numel_out(1))
