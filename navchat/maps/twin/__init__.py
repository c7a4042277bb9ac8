"""The Providence twin: the paper's 30 km and 80 km environments, rebuilt from real places.

:mod:`~navchat.maps.twin.places` lays out towns, villages and protected areas,
:mod:`~navchat.maps.twin.names` and :mod:`~navchat.maps.twin.vocab` name what is
placed in them, :mod:`~navchat.maps.twin.coast` draws the bay, and
:mod:`~navchat.maps.twin.generate` writes the whole as a real ``.osm.pbf``.
"""

__all__ = ["TWIN_VERSION"]

#: Bumped whenever the generated file changes, so cached twins are rebuilt. Kept here, not
#: in the generator, so that opening a cached twin does not import the generator.
# 5: the real towns (namesakes with their state) and real facilities; 6: populations on
# boundaries; 7: namesakes' municipal populations
TWIN_VERSION = 7
