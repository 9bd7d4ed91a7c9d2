"""A software prefetch hint for numba kernels (``llvm.prefetch``).

The event loop knows which records the next bucket will need long before it
reads them; asking for them early hides memory latency at large n.  Under
``NUMBA_DISABLE_JIT=1`` the hint is a no-op.
"""

import numba
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

if numba.config.DISABLE_JIT:

    def prefetch_row(arr, i):
        """No-op without the compiler."""

else:
    from llvmlite import ir

    @intrinsic
    def prefetch_row(typingctx, arr, i):
        """Hint the CPU to fetch the cache line of ``arr[i, 0]`` (a 2-d array)."""
        sig = types.void(arr, i)

        def codegen(context, builder, signature, args):
            aryty = signature.args[0]
            ary = context.make_array(aryty)(context, builder, args[0])
            zero = context.get_constant(types.intp, 0)
            row = context.cast(builder, args[1], signature.args[1], types.intp)
            ptr = cgutils.get_item_pointer(context, builder, aryty, ary, [row, zero], wraparound=False)
            i8p = ir.IntType(8).as_pointer()
            i32 = ir.IntType(32)
            fnty = ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32])
            fn = cgutils.get_or_insert_function(builder.module, fnty, "llvm.prefetch.p0")
            # read, high temporal locality, data cache
            builder.call(fn, [builder.bitcast(ptr, i8p), i32(0), i32(3), i32(1)])
            return context.get_dummy_value()

        return sig, codegen
