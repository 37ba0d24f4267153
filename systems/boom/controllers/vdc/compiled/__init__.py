"""The VDC step compiled with numba (issue 12): one kernel per control sample.

Only the kernel modules (``vdc/compiled/_*.py``) import numba, and only
when a controller asks for the compiled step; importing :mod:`vdc` or this
package imports nothing heavy.
"""
