"""Progress on stderr: a tqdm bar (with its ETA) for sweeps, optimisations and reports.

Every function that takes ``progress=`` reads it the same way (:func:`enabled`):
None (the default) shows progress when stderr is a terminal, True always, False
never. tqdm is imported by :func:`bar`, when first used, so that ``import runner``
stays fast.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from tqdm import tqdm


def enabled(progress: bool | None) -> bool:
    """Whether to show progress: ``progress``, or for None whether stderr is a terminal.

    Raises
    ------
    ValueError
        ``progress`` is neither None, True nor False.
    """
    if progress is None:
        isatty = getattr(sys.stderr, "isatty", None)
        return bool(isatty is not None and isatty())
    if not isinstance(progress, bool):
        raise ValueError(f"progress: expected None (a bar on a terminal), True or False, "
                         f"got {progress!r}")
    return progress


def bar(progress: bool | None, total: int | None, unit: str, desc: str) -> tqdm:
    """A tqdm bar on stderr, cleared when closed; disabled unless :func:`enabled`.

    Parameters
    ----------
    progress : bool, optional
        As :func:`enabled`.
    total : int, optional
        The count the bar reaches (None: unknown, the bar counts without an ETA).
    unit : str
        What it counts (``"point"``, ``"candidate"``, ``"stage"``).
    desc : str
        The label before the bar (``"sweep"``).

    Returns
    -------
    tqdm.tqdm
        Use it as a context manager, so that it closes on an error or Ctrl-C.
        Its ``update`` is not atomic: from several threads, call it under
        ``bar.get_lock()``.
    """
    from tqdm import tqdm

    return tqdm(total=total, file=sys.stderr, disable=not enabled(progress), unit=unit,
                desc=desc, leave=False, dynamic_ncols=True)
