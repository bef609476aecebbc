"""The owner of one library handle, shared by every class that holds one."""
import ctypes as C


class _Handle:
    """Owns one library handle: close(), `with`, or the garbage collector frees it."""

    _h = C.c_void_p()
    _lib = None   # the loaded library (set by the package when it loads it)
    _free = None  # the magcal_*_free function's name

    def close(self):
        if self._h:
            getattr(self._lib, self._free)(self._h)
            self._h = C.c_void_p()

    __del__ = close

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
