"""The one way user text reaches generated C: identifiers checked, strings escaped.

Model, state, input, output and parameter names become C identifiers (and
CasADi function names); descriptions and units become C string literals or
comments (the manifest, which holds them all, is written as the bytes of a
char array). Nothing else of a user's text is written into C.
"""

from __future__ import annotations

import re

#: C99/C11 keywords and the names a C compiler or the C library reserves at file scope.
C_KEYWORDS = frozenset({
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double",
    "else", "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long",
    "register", "restrict", "return", "short", "signed", "sizeof", "static", "struct",
    "switch", "typedef", "union", "unsigned", "void", "volatile", "while", "_Alignas",
    "_Alignof", "_Atomic", "_Bool", "_Complex", "_Generic", "_Imaginary", "_Noreturn",
    "_Static_assert", "_Thread_local", "asm", "fortran",
})

_IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")


def check_identifier(what: str, name: object) -> str:
    """Return ``name`` when it can be a C identifier and a CasADi name, else raise ValueError.

    A name starts with a letter, holds only ASCII letters, digits and single
    underscores, does not end with an underscore (CasADi's rules for function
    names) and is no C keyword.

    Parameters
    ----------
    what : str
        What the name is, for the message (``"model name"``, ``"state name"``, ...).
    name : object
        The user's name.
    """
    if not isinstance(name, str) or not _IDENTIFIER.match(name) or "__" in name \
            or name.endswith("_") or name in C_KEYWORDS:
        raise ValueError(
            f"{what}: expected a C identifier (an ASCII letter, then letters, digits and "
            f"single underscores, not ending in '_', not a C keyword), got {name!r}")
    return name


def c_string(text: object) -> str:
    """``text`` as a C99 string literal, quotes included, every byte outside printable ASCII,
    and the quote, backslash and ``?`` (trigraphs), written as an octal escape."""
    out = []
    for byte in str(text).encode("utf-8"):
        char = chr(byte)
        if 0x20 <= byte < 0x7F and char not in '"\\?':
            out.append(char)
        else:
            out.append(f"\\{byte:03o}")
    return '"' + "".join(out) + '"'


def c_comment(text: object, what: str = "text") -> str:
    """``text`` fit for the inside of a C block comment: printable ASCII on one line.

    Raises ValueError, naming ``what`` (``"model 'm' description"``), for text that
    would end the comment (``*/``); other characters outside printable ASCII
    (newlines, tabs, non-ASCII letters) become spaces.
    """
    text = str(text)
    if "*/" in text:
        raise ValueError(f"{what}: expected text without '*/' (it would end a C comment), "
                         f"got {text!r}")
    return "".join(c if 0x20 <= ord(c) < 0x7F else " " for c in text)


def format_literal(text: object) -> str:
    """``text`` as a C string literal safe as a ``printf`` format: each ``%`` doubled."""
    return c_string(str(text).replace("%", "%%"))
