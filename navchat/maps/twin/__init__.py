"""The Providence twin: the paper's 30 km and 80 km environments, rebuilt from real places.

:mod:`~navchat.maps.twin.places` lays out towns, villages and protected areas,
:mod:`~navchat.maps.twin.names` and :mod:`~navchat.maps.twin.vocab` name what is
placed in them, :mod:`~navchat.maps.twin.coast` draws the bay, and
:mod:`~navchat.maps.twin.generate` writes the whole as a real ``.osm.pbf``.
"""
