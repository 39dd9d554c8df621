"""Calls between separately compiled kernels: a compiled function called through its address, and a value handed on
through an untyped pointer.

They let the fused draw's rasterizer (tinygl.pipeline.fused_raster) be compiled once for every program: a program's
module hands it the address of its fragment loop and a pointer to its uniforms, whose type only that loop knows.
A direct numba call would instead compile the rasterizer's code again into every program (numba links a callee's
machine code into each caller and optimizes it there). Under NUMBA_DISABLE_JIT=1 an "address" is the Python function
itself and a pointer the value, so the same code runs as plain Python.
"""
from __future__ import annotations

from typing import Any, Callable

import numba
from numba import types
from numba.core import cgutils, errors
from numba.extending import intrinsic

DISABLE_JIT = bool(numba.config.DISABLE_JIT)


def uniform_type(samplers: int) -> types.Type:
    """The numba type of fused.kernel_uniforms' value for a program with this many sampler uniforms: the packed
    float64 array, or (floats, ((texels, levels, params), ...), fragment ctx, rec, vertex ctx)."""
    floats = types.float64[::1]
    if not samplers:
        return floats
    texture = types.Tuple((types.uint8[::1], types.int64[:, ::1], types.int64[::1]))
    return types.Tuple((floats, types.UniTuple(texture, samplers), floats, types.float64[:, :, ::1], floats))


def jit_address(dispatcher: Any, signature: types.Type) -> int | Callable:
    """The address of ``dispatcher`` compiled for ``signature`` (compiled, or loaded from numba's cache, first),
    to be called through ``function_at(signature)``; the Python function itself when the JIT is off."""
    if DISABLE_JIT:
        return dispatcher
    dispatcher.compile(signature.args)
    result = dispatcher.overloads[signature.args]
    return result.library.get_pointer_to_function(result.fndesc.llvm_func_name)


def function_at(signature: types.Type) -> Callable:
    """``at(address)`` in compiled code: the function of this signature at ``address`` (from jit_address), callable
    as any compiled function (numba's calling convention, exceptions included)."""
    if DISABLE_JIT:
        return lambda address: address
    ftype = types.FunctionType(signature)

    @intrinsic
    def at(typingctx, address):
        def codegen(context, builder, sig, args):
            fn = cgutils.create_struct_proxy(ftype)(context, builder)
            voidptr = context.get_value_type(types.voidptr)
            fn.jit_addr = builder.inttoptr(args[0], voidptr)
            fn.c_addr = voidptr(None)
            fn.py_addr = voidptr(None)
            return fn._getvalue()
        return ftype(types.int64), codegen
    return at


def _stash(typingctx, value, expected):
    if value != expected.instance_type:
        raise errors.TypingError(f"fused kernel: a value of type {value} stashed where the callee takes "
                                 f"{expected.instance_type}")

    def codegen(context, builder, sig, args):
        slot = cgutils.alloca_once_value(builder, args[0])
        return builder.bitcast(slot, context.get_value_type(types.voidptr))
    return types.voidptr(value, expected), codegen


def _unstash(typingctx, pointer, typ):
    value_type = typ.instance_type

    def codegen(context, builder, sig, args):
        value = builder.load(builder.bitcast(args[0], context.get_value_type(value_type).as_pointer()))
        if context.enable_nrt:   # the caller owns what a call returns
            context.nrt.incref(builder, value_type, value)
        return value
    return value_type(pointer, typ), codegen


if DISABLE_JIT:
    def stash(value: Any, expected: Any) -> Any:
        """The value itself (compiled: a pointer to it, valid until the calling kernel returns)."""
        return value

    def unstash(pointer: Any, typ: Any) -> Any:
        """The value itself (compiled: the value of type ``typ`` that ``pointer`` points to)."""
        return pointer
else:
    # stash(value, expected type): a pointer to value (in the caller's frame: valid until it returns); a typing
    # error unless value has the expected type. unstash(pointer, type): the value it points to.
    stash = intrinsic(_stash)
    unstash = intrinsic(_unstash)
