"""Which state a place is in, and the state a typed name is qualified by ("Scituate, RI").

The Providence twin keeps towns of one name in two states (Scituate, RI and
Scituate, MA), each tagged ``is_in:state`` / ``addr:state``; real OSM
extracts may carry the same tags. Grounding and ``--bind`` / ``--start``
read the state here, so a name with its state means that state's place.

>>> state_said("Scituate, RI"), state_said("scituate massachusetts"), state_said("Boston")
(('scituate', 'RI'), ('scituate', 'MA'), ('Boston', ''))
"""

from __future__ import annotations

import re

from navchat.maps.hmap import HierarchicalMap
from navchat.maps.normalize import normalize_name

__all__ = ["STATE_CODES", "state_of", "state_said"]

#: How people write the states in range of the twin, and their postal codes.
STATE_CODES = {
    "ri": "RI", "r i": "RI", "rhode island": "RI", "ma": "MA", "m a": "MA", "mass": "MA",
    "massachusetts": "MA", "ct": "CT", "c t": "CT", "conn": "CT", "connecticut": "CT",
}  # fmt: skip
_STATE_SAID = re.compile(
    r"^(.*?\S)\s*,?\s+(" + "|".join(re.escape(s) for s in STATE_CODES) + r")\.?$"
)


def state_said(text: str) -> tuple[str, str]:
    """The name and the state it is qualified by, ``(text, "")`` when none is said."""
    m = _STATE_SAID.match(normalize_name(text))
    if m is None or not m.group(1).strip(" ,"):
        return text, ""
    return m.group(1).strip(" ,"), STATE_CODES[m.group(2)]


def state_of(hmap: HierarchicalMap, level: str, index: int) -> str:
    """The state a location lies in ("RI"): its own tag, else its city's; "" when unknown."""
    lv = hmap.level(level)
    tags = lv.tags[index]
    state = tags.get("is_in:state") or tags.get("addr:state") or ""
    if state or level == "city" or "city" not in lv.parents:
        return state
    j = int(lv.parents["city"][index])
    return state_of(hmap, "city", j) if j >= 0 else ""
