"""What each referring expression is for, read from the words around it.

The translation model can misread a command in the most harmful way: "go to
Middletown; avoid Newport and Portsmouth" read as visiting all three. The
words around a place settle most of its role without any model, so the
translator checks every reading it considers against them
(:func:`agrees`) and flies none that contradicts them.

Rules, for each place mention in order (the *gap* is the text between the
previous mention, or the start, and this one):

1. A gap that only continues a list (",", "and", "or", ", and", "as well
   as") gives the mention the role of the one before: every place of "avoid
   X and Y" is avoided, every place of "visit X, Y and Z" is visited.
2. Otherwise the role comes from the last cue in the gap:

   - **within** (stay inside it): "stay in/inside/within", "remain in",
     "keep to", "don't leave", "without leaving", "never go outside";
   - **avoid**: "avoid", "stay out of", "stay/keep away from", "keep/stay/steer
     clear of", "keep off", "skip", "bypass", "go around", "not through", or a
     negation ("never", "don't", "do not", "without", "no", "not", "can't")
     followed only by words of moving ("never *go through*", "without *ever
     passing through*", "at no point should you *enter*"), "instead of (going to)",
     "rather than", a negated stop ("don't stop in", "never stay at", "do not land on");
   - **condition** ("whenever you visit X" makes X an antecedent, which a
     reading must not make an obligation): "whenever", "if", "every time",
     "each time", "should you", "in case", "right after", "immediately after";
   - **after** (no constraint: "after you visit X" is mostly a sequence,
     sometimes a condition): "after you", "once", "when", "as soon as";
   - **return**: "back to", "return to", "again" after the name;
   - **start** (no constraint): "from", "starting at";
   - **through**: "via", "through", "by way of", "passing", "use", "take"
     ("use the bridge to get to X");
   - **goal**: a verb of going or searching ("go to", "find", "reach",
     "swing by", ...), "to", "then", "first", "finally", "until", "before".

3. A place named by what it is not ("the room that is not yellow", "the
   non red room", "the opposite of the red room") is **avoid**.
4. After the mention, "is off limits", "is a no-go zone", "must be avoided", "isn't
   allowed", "should not be entered", "excluded" make it **avoid**; after a list, every
   place of the list that has no other cue ("X and Y are a no-fly zone").
5. No cue: **unknown** (no constraint).

A return to the start with no place named ("and come back", "return home",
"back to where you started") is found separately (:func:`return_at`).

>>> r = read_roles("go to Middletown; avoid Newport and Portsmouth",
...                [(6, 16), (24, 31), (36, 46)])
>>> r.roles
('goal', 'avoid', 'avoid')
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from navchat.ltl.formula import (
    And,
    Equiv,
    Formula,
    Implies,
    Not,
    Or,
    Prop,
    Release,
    StrongRelease,
    Until,
    WeakUntil,
)
from navchat.ltl.occurrences import occurrences

__all__ = [
    "CONSTRAINING",
    "LIST_ONLY",
    "Roles",
    "agrees",
    "children",
    "disagreements",
    "limited",
    "occurrences",
    "read_roles",
    "return_at",
]


def _words(text: str) -> frozenset[str]:
    return frozenset(text.split())


# Roles that constrain a reading (the others say nothing about polarity).
CONSTRAINING = frozenset({"goal", "through", "avoid", "within", "return"})

# A gap that only continues a list of places (rule 1).
LIST_ONLY = re.compile(r"\s*(?:,|,?\s*(?:and|or|nor|as well as|plus|&)|,\s*(?:and|or)\s+also)\s*")
_NEGATOR = re.compile(
    r"\b(?:never|don'?t|do not|does not|doesn'?t|not|without|no|can'?t|cannot|mustn'?t|instead of|"
    r"rather than|except|"
    r"must not|shouldn'?t|should not|won'?t|will not|nowhere near|avoid(?:s|ed|ing)?|"
    r"refrain from|(?:stay|keep|steer)(?:ing)? (?:well |far )?(?:clear|away|out)(?: of| from)?|"
    r"skip(?:ping)?|bypass(?:ing)?)\b"
)
# Words that may sit between a negation and the place it governs.
_MOVING = _words(
    """
    ever once even at any time point no circumstances under should you we it the robot drone
    truck go goes going went gone enter entering get getting into in to inside within near
    close anywhere pass passing through thru fly flying over drive driving cross crossing
    across visit visiting set foot come coming touch touching cut cutting past by via
    head heading make allowed want wish like i we would ever reach reaching hit hitting arrive
    arriving land landing find finding permitted are is be to will must can need wander stray
    up down use using travel traveling travelling route routing end up pop swing let yourself
    trespass trespassing intrude on onto step stepping of fly over overfly overflying ride
    walk walking move moving navigate navigating even flies enters passes drives crosses
    visits reaches travels goes heads cuts touches way ways detour detours
    """
)
_CUES: tuple[tuple[str, re.Pattern[str]], ...] = tuple(
    (role, re.compile(pattern))
    for role, pattern in (
        ("within", r"\b(?<!not )(?<!never )(?<!n't )(?<!dont )(?:stay|staying|stays|remain|"
                   r"remaining|keep|keeping)\s+(?:\w+\s+)?(?:in|inside|within)(?:\s+the\s+(?:boundaries|bounds|limits|borders|"
                   r"confines)\s+of)?\b"),
        ("within", r"\b(?:don'?t|do not|never|without|not|no)\s+(?:ever\s+)?(?:leave|leaving|exit|"
                   r"exiting|go(?:ing)? outside(?: of)?|stray(?:ing)? (?:outside|from|out of)|"
                   r"step(?:ping)? outside(?: of)?)\b"),
        ("within", r"\bkeep(?:ing)?\s+to\b"),
        ("avoid", r"\bavoid(?:s|ed|ing)?\b"),
        ("avoid", r"(?:\bnever|n't|\bdont|\bnot)\s+(?:ever\s+)?(?:stay|stop|remain|linger|"
                  r"loiter|hover|park|land|wait)(?:s|ing|ping)?\s+(?:\w+\s+)?"
                  r"(?:in|inside|within|at|on|over)\b"),
        ("avoid", r"\b(?:stay|staying|keep|keeping|steer|steering|stays)\s+(?:well\s+|far\s+)?"
                  r"(?:clear|away|out)\b(?:\s+of|\s+from)?"),
        ("avoid", r"\b(?:keep|keeping)\s+(?:off|your distance from|a distance from)\b"),
        ("avoid", r"\b(?:skip|skipping|skips|bypass|bypassing|skirt|skirting|circumvent|"
                  r"circumventing|dodge|dodging|shun|shunning|exclude|excluding|except)\b"),
        ("avoid", r"\b(?:go|going|goes|route|routing|fly|flying|flies|drive|driving|steer|detour|"
                  r"head|heading|work|make your way|swing|skirt)\s+(?:a)?round\b"),
        ("avoid", r"\bstay(?:ing)?\s+outside(?:\s+of)?\b"),
        ("avoid", r"\bother than\b"),
        ("condition", r"\b(?:whenever|(?<!only )(?<!even )if|every time|each time|"
                      r"(?<!at )any ?time|should you|in case|provided|right after|"
                      r"immediately after|(?:every|each|any) visit to)\b"),
        ("after", r"\b(?:as soon as|(?<!right )(?<!immediately )after (?:you|we|it)|once|"
                  r"when)\b"),
        ("return", r"\b(?:back to|return to|returning to|come back to|go back to|head back to|"
                   r"fly back to|back at)\b"),
        ("start", r"\b(?:from|starting (?:at|from|in)|leaving from|departing from)\s*$"),
        ("through", r"\b(?:via|through|thru|by way of|passing|pass|cutting|across|over|use|using|"
                    r"take|taking)\b"),
        ("goal", r"\b(?:to|towards?|visit\w*|find\w*|locate\w*|reach\w*|search\w*|look\w* for|"
                 r"hit|at|for|by|into|then|first|finally|lastly|next|until|till|before|after|"
                 r"survey\w*|inspect\w*|patrol\w*|explore\w*|check out|see|tour|deliver\w*|"
                 r"end up|onward|on|track\w* down|seek|pick up|land(?:s|ing)?(?: in| on| at)?|"
                 r"destination(?: is)?|(?:goal|target|objective) is)\b"),
    )
)  # fmt: skip
_AFTER_AVOID = re.compile(
    r"\s*(?:is|are|'s)\s+(?:strictly\s+|totally\s+|completely\s+|both\s+)?"
    r"(?:off[- ]?limits|forbidden|out of bounds|a no[- ](?:fly|go)\b|not (?:allowed|permitted)|"
    r"prohibited|excluded|closed|restricted|to be avoided|dangerous|unsafe|hazardous|blocked|"
    r"a hazard|(?:a\s+)?danger(?:ous)?\s+zone|under construction|a no[- ]go)"
    r"|\s*(?:must|should) be avoided|\s*(?:must|should|may|can)(?:'t| ?not) be (?:entered|crossed"
    r"|visited|flown)|\s*(?:isn't|aren't) (?:allowed|permitted)|\W*(?:excluded|off[- ]?limits)"
    r"|\s*as\s+(?:an?\s+)?(?:no[- ](?:go|fly)|off[- ]?limits|forbidden|exclusion)"
    r"|\W*(?:\w+\W+){0,3}?(?:stay|keep|steer)\s+(?:well\s+|far\s+)?(?:away|clear|out)"
    r"(?:\s+(?:of|from)\s+(?:it|them|there|both|those|these))?\W*$"
    r"|\W*(?:so\s+|please\s+)?avoid\s+(?:it|them|both|those|these|there)\b"
    r"|\W*(?:no|nope|never|not there|not that one)\W*$"  # "Lincoln yes, Pawtucket no"
)
# Before the first place, nothing but these: a bare name first ("Lincoln please") is a goal.
_OPENING = re.compile(
    r"^\W*(?:(?:ok|okay|alright|right|so|now|hey|hi|please|robot|drone|truck|rover|next|"
    r"new task|task|first)\W+)*$"
)
_BARE_AFTER = re.compile(r"^\s*(?:please\b|[.!]|,\s*(?:please|thanks|then)\b)")
# An explicit time limit: only these make an avoidance hold for a while (README).
_LIMIT = re.compile(
    r"\b(?:on (?:the|your|its) way|until|till|til|before|beforehand|en route|along the way|"
    r"prior to|up to the point|as long as|while (?:you|it|we)(?:'re| are) (?:going|heading|on)|"
    r"once|after|whenever|if|on the trip|as you go|on the journey|for now|for the moment|"
    r"during the trip)\b"
)
_AGAIN = re.compile(r"\s*(?:again|once more)\b")
_RETURN_HOME = re.compile(
    r"\b(?:come|coming|go|fly|head|get|drive|travel|bring \w+)\s+(?:right\s+)?back\b(?!\s+to\s+"
    r"(?!(?:the\s+)?(?:start|starting point|beginning|base|home|where)))"
    r"|\breturn(?:ing)?\s+(?:home|to\s+(?:the\s+)?(?:start|starting point|beginning|base|"
    r"launch|home|where (?:you|we|it) (?:started|began|took off)))"
    r"|\breturn(?:ing)?\s*(?:[.!?,]|$|\s+(?:afterwards|after that|at the end|when done|"
    r"after|asap|please|thanks|now))"
    r"|\bback\s+(?:home|to\s+(?:the\s+)?(?:start|starting point|beginning|base|where))"
    r"|\b(?:come|coming|go|going|fly|flying|head|heading|get|drive|travel|return)\s+(?:right\s+)?"
    r"(?:home|to base)\b"
    r"|\bround[- ]trip\b|\band\s+back\s*(?:[.!?,]|$)"
)


@dataclass(frozen=True)
class Roles:
    """The role of each mention (in order) and whether the command returns to its start."""

    roles: tuple[str, ...]
    returns: bool = False


def _norm(text: str) -> str:
    return text.lower().replace("\u2019", "'")


def _negated(gap: str) -> int:
    """End position of a negation that governs the next place, or -1."""
    best = -1
    for m in _NEGATOR.finditer(gap):
        words = re.findall(r"[a-z']+", gap[m.end() :])
        if all(w in _MOVING for w in words):
            best = max(best, m.start())
            break  # the first governing negation covers the rest
    return best


# A place named by what it is not, right before its name: "the room that is not yellow",
# "the non red room", "any room other than the kitchen".
_NOT_DESCRIBED = re.compile(
    r"(?:\bnon-?\s*|\b(?:that|which|who)\s+(?:is|are)\s+not\s+(?:the\s+)?|"
    r"\b(?:that|which)\s+(?:isn'?t|aren'?t)\s+(?:the\s+)?|\bopposite\s+of\s+(?:the\s+)?)$"
)


def _role(gap: str, after: str, prev: str | None) -> str:
    if _AFTER_AVOID.match(after) or _NOT_DESCRIBED.search(gap):
        return "avoid"
    if re.match(r"\s*means\b", after):
        return "condition"  # "going to X means you must ..."
    if prev is not None and LIST_ONLY.fullmatch(gap):
        return prev
    cues = [(m.end(), role) for role, rx in _CUES for m in rx.finditer(gap)]
    neg = _negated(gap)
    within = [end for end, role in cues if role == "within"]
    if within and max(within) > neg:
        return "within"
    if neg >= 0:
        return "avoid"
    # "whenever you visit X": X is an antecedent, whatever verb follows the
    # condition in the same clause.
    clause = max((m.end() for m in re.finditer(r"[,;.:]", gap)), default=0)
    for kind in ("condition", "after"):
        if any(role == kind and end > clause for end, role in cues):
            return kind
    if not cues:
        return "unknown"
    last = max(end for end, _ in cues)
    # Several cues may end together ("back to" is also "to"): the first listed wins.
    for role, _ in _CUES:
        if (last, role) in cues:
            return role
    return "unknown"


def read_roles(text: str, spans: Sequence[tuple[int, int]]) -> Roles:
    """The role of every mention ``spans`` (character offsets, in order) of ``text``.

    See the module docstring for the rules.
    """
    low = _norm(text)
    roles: list[str] = []
    prev_end = 0
    for i, (s, e) in enumerate(spans):
        nxt = spans[i + 1][0] if i + 1 < len(spans) else len(text)
        gap, after = low[prev_end:s], low[e:nxt]
        role = _role(gap, after, roles[-1] if roles else None)
        if not roles and role == "unknown" and _OPENING.match(gap) and _BARE_AFTER.match(after):
            role = "goal"  # "Lincoln please, and no Pawtucket"; "Lincoln. Avoid Pawtucket."
        if role in ("goal", "through", "unknown") and _AGAIN.match(after):
            role = "return"
        roles.append(role)
        prev_end = e
    # "Cumberland and Pawtucket are a no-fly zone": the cue after a list covers all of it.
    for i in range(len(spans) - 2, -1, -1):
        gap = low[spans[i][1] : spans[i + 1][0]]
        after = low[spans[i + 1][1] : spans[i + 2][0] if i + 2 < len(spans) else len(text)]
        if roles[i] == "unknown" and LIST_ONLY.fullmatch(gap) and _AFTER_AVOID.match(after):
            roles[i] = "avoid"
    return Roles(tuple(roles), return_at(text, spans) is not None)


def return_at(text: str, spans: Sequence[tuple[int, int]] = ()) -> int | None:
    """Where the command's return to its start is said ("and come back"), None: nowhere."""
    low = _norm(text)
    for s, e in reversed(spans):  # the places' own words never count
        low = low[:s] + " " * (e - s) + low[e:]
    return None if (found := _RETURN_HOME.search(low)) is None else found.start()


# -- checking a reading against the roles ----------------------------------


def limited(text: str) -> bool:
    """Whether the command limits something in time ("on the way to", "until", "before")."""
    return _LIMIT.search(_norm(text)) is not None


def disagreements(
    f: Formula, roles: Mapping[str, Sequence[str]], unlimited: bool = False
) -> list[str]:
    """Why reading ``f`` contradicts the ``roles`` of its propositions (empty: it agrees).

    Parameters
    ----------
    f : Formula
        A reading, over the same proposition names as ``roles``.
    roles : mapping
        Proposition → the roles of its mentions (a place named twice has two).
    unlimited : bool
        The command has no time limit (``not limited(text)``): an avoided
        place must then be avoided throughout (``G(!x)``).
    """
    occ = occurrences(f)
    why: list[str] = []
    for name, rs in roles.items():
        pos, neg, under_g, neg_g = occ.get(name, (False, False, False, False))
        kinds = set(rs)
        wants_visit = bool(kinds & {"goal", "through", "return"})
        if "avoid" in kinds and not wants_visit and pos:
            why.append(f"{name} is to be avoided but the reading enters it")
        if "avoid" in kinds and not neg:
            why.append(f"{name} is to be avoided but the reading never keeps out of it")
        elif "avoid" in kinds and unlimited and not neg_g:
            why.append(f"{name} is to be avoided throughout but the reading avoids it only a while")
        if wants_visit and not pos:
            why.append(f"{name} is to be visited but the reading never goes there")
        if "within" in kinds and not under_g:
            why.append(f"{name} is to be stayed inside but the reading lets the route leave it")
        if "within" in kinds and neg and "avoid" not in kinds:
            why.append(f"{name} is to be stayed inside but the reading keeps out of it")
        if kinds == {"condition"} and _required(f, name):
            why.append(f"{name} is a condition ('if you visit it') but the reading must go there")
        visits = sum(1 for r in rs if r in ("goal", "through", "return"))
        if "return" in kinds and visits >= 2 and _positive_count(f, name) < 2:
            why.append(f"{name} is to be visited twice but the reading visits it once")
    return why


def agrees(f: Formula, roles: Mapping[str, Sequence[str]], unlimited: bool = False) -> bool:
    """Whether reading ``f`` agrees with the ``roles`` (see :func:`disagreements`)."""
    return not disagreements(f, roles, unlimited)


def _required(f: Formula, name: str) -> bool:
    """Whether ``name`` occurs positively outside the condition of an implication."""
    found = False

    def walk(g: Formula, pos: bool) -> None:
        nonlocal found
        if isinstance(g, Prop):
            found = found or (g.name == name and pos)
        elif isinstance(g, Not):
            walk(g.arg, not pos)
        elif isinstance(g, Implies):
            walk(g.right, pos)  # the condition itself obliges nothing
        elif isinstance(g, Equiv):
            return  # each side is the other's condition
        else:
            for child in children(g):
                walk(child, pos)

    walk(f, True)
    return found


def _positive_count(f: Formula, name: str) -> int:
    """How many positive occurrences of ``name`` the formula has."""
    count = 0

    def walk(g: Formula, pos: bool) -> None:
        nonlocal count
        if isinstance(g, Prop):
            count += g.name == name and pos
        elif isinstance(g, Not):
            walk(g.arg, not pos)
        elif isinstance(g, Implies):
            walk(g.left, not pos)
            walk(g.right, pos)
        else:
            for child in children(g):
                walk(child, pos)

    walk(f, True)
    return count


def children(g: Formula) -> tuple[Formula, ...]:
    """The direct subformulas of ``g``."""
    if isinstance(g, And | Or):
        return tuple(g.args)
    if isinstance(g, Until | WeakUntil | Release | StrongRelease | Equiv):
        return (g.left, g.right)
    arg = getattr(g, "arg", None)
    return (arg,) if arg is not None else ()
