"""Checks of user input shared by the front ends: an option's value against its field's type.

Each system's own ranges are in its ``options.py`` (the dataclasses' ``__post_init__``); this module
only makes a value of the wrong type a one-line error naming the option, the value and what is
allowed, before the dataclass compares it (``'<' not supported between instances of 'float' and
'str'``).
"""

from __future__ import annotations

from typing import Any

_TYPE_WORDS = {"float": "a number", "int": "an integer", "bool": "true or false", "str": "text", "None": "none"}


def check_option_type(key: str, value: Any, annotation: Any, *, what: str) -> None:
    """Refuse ``value`` for option ``key`` unless it has the type the field's annotation names (``float``,
    ``int``, ``bool``, ``str``, ``None`` and unions of them; other annotations are left to the dataclass).

    One line naming the option, the value and what is allowed; an ``int`` passes as a ``float``, a
    ``bool`` as nothing but a ``bool``.
    """
    text = annotation if isinstance(annotation, str) else getattr(annotation, "__name__", str(annotation))
    names = [t.strip() for t in text.replace("Optional[", "").rstrip("]").split("|")]
    if not names or any(n not in _TYPE_WORDS for n in names):
        return
    ok = ((value is None and "None" in names)
          or (isinstance(value, bool) and "bool" in names)
          or (not isinstance(value, bool) and isinstance(value, int) and ("int" in names or "float" in names))
          or (isinstance(value, float) and "float" in names)
          or (isinstance(value, str) and "str" in names))
    if not ok:
        allowed = " or ".join(_TYPE_WORDS[n] for n in names)
        raise ValueError(f"{what} {key}={value!r}: must be {allowed}, got {type(value).__name__}")
