"""drumpost names the history columns of a pair dump from the log's pair_style; its table must be
the one the pack's LIGGGHTS adapters register (their add_history_value calls, in order)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from drumpost.pairs import _MODEL_HISTORY

DETAIL = Path(__file__).resolve().parents[2] / "contact_models" / "liggghts" / "detail"
ADAPTERS = {
    ("tangential", "lsd"): ("tangential_model_lsd_impl.h", "lsd_"),
    ("rolling_friction", "lsd"): ("rolling_model_lsd_impl.h", "lsd_"),
    ("cohesion", "liquid_bridge"): ("cohesion_model_liquid_bridge_impl.h", "lb_"),
}


def registered_history(header: Path, prefix: str) -> tuple[str, ...]:
    """History names in the order the adapter's constructor registers them."""
    text = header.read_text()
    first, last = text.index("add_history_value"), text.rindex("add_history_value")
    # from just before the first call (the bridge adapter lists its names in an array there)
    # to the end of the line of the last one
    ctor = text[max(0, first - 600) : text.index("\n", last)]
    names = re.findall(r'"(' + prefix + r'\w+)"', ctor)
    return tuple(dict.fromkeys(names))


@pytest.mark.parametrize("key", sorted(ADAPTERS))
def test_history_names_match_the_adapter(key: tuple[str, str]) -> None:
    header, prefix = ADAPTERS[key]
    assert _MODEL_HISTORY[key] == registered_history(DETAIL / header, prefix)
